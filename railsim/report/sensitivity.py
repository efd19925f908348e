"""The sensitivity report: per output the parameters ranked by their index, with confidence intervals.

Plots only; the indices come from railsim.jobs.sensitivity.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure  # no pyplot: the user's backend and figures stay as they are

from railsim.results import save_figure

_MEASURES = {"morris": (("mu_star", "mu_star_conf", "μ* (Morris)"), ("sigma", None, "σ (Morris)")),
             "sobol": (("ST", "ST_conf", "total index S_T"), ("S1", "S1_conf", "first-order index S_1"))}


def _label(row) -> str:
    return row["parameter"].rsplit(".", 1)[-1] if not row.get("unit") else \
        f"{row['parameter'].rsplit('.', 1)[-1]} [{row['unit']}]"


def plot_indices(summary: dict, path: Path) -> bool:
    """sensitivity.png: a row of panels per output, each parameter's bar with its confidence interval."""
    indices = summary["indices"]
    if not indices:
        return False
    measures = _MEASURES[summary["method"]]
    count = len(summary["parameters"])
    figure = Figure(figsize=(11, 0.5 + (0.45 * count + 1.0) * len(indices)))
    axes = np.atleast_2d(figure.subplots(len(indices), 2, squeeze=False))
    for row_axes, (output, rows) in zip(axes, indices.items()):
        labels = [_label(row) for row in rows]
        for panel, (key, conf, title) in zip(row_axes, measures):
            values = [row[key] for row in rows]
            errors = [row[conf] for row in rows] if conf else None
            panel.barh(range(len(rows)), values, xerr=errors, capsize=3, color="tab:blue", alpha=0.8)
            panel.set_yticks(range(len(rows)), labels, fontsize="small")
            panel.invert_yaxis()
            unit = "" if summary["method"] == "sobol" else " [output's unit per range]"
            panel.set_xlabel(f"{title} of {output}{unit}", fontsize="small")
            panel.grid(True, axis="x", alpha=0.3)
            panel.ticklabel_format(axis="x", style="sci", scilimits=(-2, 4))
    figure.suptitle(f"Global sensitivity ({summary['method']}, {summary['cases']} cases); bars: "
                    f"{round(100 * summary['confidence_level'])} % confidence intervals")
    figure.tight_layout()
    save_figure(figure, path)
    return True


def write_sensitivity_report(summary: dict, output, spec_path=None) -> None:
    """sensitivity.html (and sensitivity.png) in ``output``."""
    from railsim.report import page
    from railsim.results import software_versions

    output = Path(output)
    software = software_versions()
    finished = sum(1 for status in summary["case_status"].values() if status.startswith("ok"))
    report = page.Report("railsim sensitivity", "railsim sensitivity: global sensitivity of the outputs",
                         subtitle=f"{summary['method']}, {summary['cases']} cases, {finished} finished",
                         complete=summary["complete"], software=software)
    parameters = [(p["key"], f"{p['low']:.6g} .. {p['high']:.6g} {p['unit']}".strip()) for p in summary["parameters"]]
    report.section("Inputs", page.inputs([("spec", None if spec_path is None else str(spec_path))],
                                         [("method", summary["method"]), ("samples", summary["samples"]),
                                          ("levels", summary.get("levels")), ("seed", summary["seed"]),
                                          *parameters], software))
    method = summary["method"]
    if method == "morris":
        lead = ("Morris elementary effects: μ* is the mean absolute change of the output over a step of the "
                "parameter across its whole range (the output's unit), σ their standard deviation (non-linearity "
                "or interaction); ranked by μ*.")
        header = ["parameter", "μ*", "± (95 %)", "σ", "μ"]
        keys = ("mu_star", "mu_star_conf", "sigma", "mu")
    else:
        lead = ("Sobol' indices (Saltelli's scheme): S_1 is the share of the output's variance a parameter explains "
                "alone, S_T with all its interactions; ranked by S_T.")
        header = ["parameter", "S_T", "± (95 %)", "S_1", "±"]
        keys = ("ST", "ST_conf", "S1", "S1_conf")
    report.section("Method", page.paragraph(lead + " SALib computes them; the intervals are its bootstrap's."))
    for output_name, rows in summary["indices"].items():
        table = page.table(header, [[_label(row), *(page.Cell(f"{row[key]:.4g}", numeric=True) for key in keys)]
                                    for row in rows])
        report.section(f"Output {output_name}", table)
    for output_name, note in summary["not_analysed"].items():
        report.section(f"Output {output_name}", page.paragraph(note, "warning"))
    if plot_indices(summary, output / "sensitivity.png"):
        report.section("Ranking", page.figure(output / "sensitivity.png", "Each output's indices per parameter, "
                                              "most influential on top, with their confidence intervals."))
    report.write(output / "sensitivity.html")
