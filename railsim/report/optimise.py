"""The optimisation report: every evaluated case against the first two objectives, the Pareto front, the
baseline, and the front's table with links to each case's folder. Plots only; railsim.jobs.optimise searches."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure  # no pyplot: the user's backend and figures stay as they are

from railsim.results import save_figure
from railsim.safety.assessment import _LABELS


def _axis(name: str) -> tuple[float, str]:
    """The scale and label of an objective (EN 14363 forces in kN)."""
    if name in _LABELS:
        label, scale, unit, _ = _LABELS[name]
        return scale, f"{label} [{unit.strip() or '-'}]"
    return 1.0, f"{name} [-]"


def plot_front(summary: dict, f: np.ndarray, feasible: np.ndarray, front: np.ndarray, path: Path) -> None:
    """pareto.png: the first two objectives of every case; the front joined; the baseline a star."""
    names = summary["objectives"][:2]
    (sx, lx), (sy, ly) = _axis(names[0]), _axis(names[1])
    figure = Figure(figsize=(8, 6))
    panel = figure.subplots()
    shown = f[:, :2] * [sx, sy]
    infeasible = ~feasible & np.all(f[:, :2] < 1e29, axis=1)
    others = shown[feasible & ~front]
    panel.scatter(others[:, 0], others[:, 1], s=18, color="0.6", label="feasible cases")
    if np.any(infeasible):
        panel.scatter(shown[infeasible, 0], shown[infeasible, 1], s=22, marker="x", color="tab:orange",
                      label="infeasible (a constraint)")
    order = np.argsort(shown[front, 0])
    panel.plot(*shown[front][order].T, "o-", color="tab:red", ms=6, lw=1.2, label="Pareto front")
    baseline = summary.get("baseline")
    if baseline and baseline["status"].startswith("ok"):
        panel.plot(baseline["objectives"][names[0]] * sx, baseline["objectives"][names[1]] * sy, "k*", ms=14,
                   label="baseline (the scenario as written)")
    panel.set_xlabel(lx)
    panel.set_ylabel(ly)
    panel.grid(True, alpha=0.3)
    panel.legend(fontsize="small")
    panel.set_title(f"NSGA-II, {summary['generations']} generations of {summary['population']}: "
                    f"{summary['cases']} cases, {summary['feasible']} feasible")
    figure.tight_layout()
    save_figure(figure, path)


def write_optimisation_report(summary: dict, f, feasible, front, output, spec_path=None) -> None:
    """optimisation.html and pareto.png in ``output``."""
    from railsim.report import page
    from railsim.results import software_versions

    output = Path(output)
    software = software_versions()
    report = page.Report("railsim optimise", "railsim optimise: a Pareto front of the suspension",
                         subtitle=f"{' vs '.join(summary['objectives'])}; {len(summary['pareto_front'])} points on the "
                                  "front", complete=summary["complete"], software=software)
    parameters = [(p["key"], f"{p['low']:.6g} .. {p['high']:.6g} {p['unit']}".strip()) for p in summary["parameters"]]
    report.section("Inputs", page.inputs([("spec", None if spec_path is None else str(spec_path))],
                                         [("method", summary["method"]), ("population", summary["population"]),
                                          ("generations", summary["generations"]), ("seed", summary["seed"]),
                                          ("constraints", ", ".join(summary["constraints"]) or None), *parameters],
                                         software))
    if len(f):
        plot_front(summary, f, feasible, front, output / "pareto.png")
    verdict = summary.get("front_dominates_baseline")
    words = {True: "Some point of the front dominates the baseline (no objective worse, one better).",
             False: "No point of the front dominates the baseline.", None: "No baseline was run."}[verdict]
    titles = list(summary["pareto_front"][0]["parameters"]) if summary["pareto_front"] else []
    rows = []
    for point in sorted(summary["pareto_front"], key=lambda p: p["objectives"][summary["objectives"][0]]):
        link = page.escape(os.path.relpath(output / point["folder"] / "report.html", output))
        rows.append([page.Cell(f'<a href="{link}">{page.escape(point["case"])}</a>', raw=True),
                     *(page.Cell(f"{point['parameters'][t]:.4g}", numeric=True) for t in titles),
                     *(page.Cell(f"{point['objectives'][o] * _axis(o)[0]:.4g}", numeric=True)
                       for o in summary["objectives"])])
    report.section("Pareto front", page.paragraph(words, "note"),
                   page.table(["case", *titles, *(_axis(o)[1] for o in summary["objectives"])], rows))
    if len(f):
        report.section("Objectives", page.figure(output / "pareto.png", "Every evaluated case in the first two "
                                                 "objectives (minimised); the front in red; the baseline a star."))
    report.write(output / "optimisation.html")
