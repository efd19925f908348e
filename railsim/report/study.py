"""The comparison page of a study: table and overlay plots of what the study job gives it.

Plots only; runs no physics (railsim.jobs.compare measures the air springs on the rig).
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure  # no pyplot: the user's backend and figures stay as they are
from scipy import signal

from railsim.comfort.indices import INDEX_TABLE
from railsim.report.run import limit_decades
from railsim.results import read_timeseries, save_figure
from railsim.safety import flat_verdicts
from railsim.safety.assessment import _LABELS


def _psd_plot(cases, rows, output):
    figure = Figure(figsize=(9, 7))
    axes = figure.subplots(2, 1, sharex=True)
    for case, row in zip(cases, rows):
        path = output / case.name / "timeseries.h5"
        if not row["status"].startswith("ok") or not path.exists():
            continue
        channels, _ = read_timeseries(path)
        t = channels["time_s"]
        rate = 1.0 / (t[1] - t[0])
        for panel, axis in zip(axes, "yz"):
            f, psd = signal.welch(channels[f"floor_centre_a{axis}_mps2"], fs=rate, nperseg=min(len(t), int(10 * rate)))
            panel.loglog(f[1:], psd[1:], lw=0.8, label=case.name)
    for panel, axis in zip(axes, "yz"):
        limit_decades(panel)
        panel.set_ylabel(f"centre floor a{axis} PSD [(m/s²)²/Hz]")
        panel.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize="x-small")
    axes[-1].set_xlabel("frequency [Hz]")
    axes[0].set_title("Carbody floor acceleration PSDs per case")
    save_figure(figure, output / "comparison_psd.png")


def _index_plot(rows, parameter_keys, output):
    numeric = [key for key in parameter_keys
               if key != "seed" and all(isinstance(r.get(key), (int, float)) for r in rows)]
    if not numeric:
        return False
    key = numeric[0]
    figure = Figure(figsize=(12, 4))
    axes = figure.subplots(1, 3)
    for panel, index in zip(axes, ("N_MV", "Wz_vertical", "Wz_lateral")):
        x = np.array([r[key] for r in rows], dtype=float)
        y = np.array([r[index] for r in rows], dtype=float)
        panel.plot(x, y, "o", alpha=0.7, label="cases (seeds scatter)")
        for value in sorted(set(x)):
            mean = np.nanmean(y[x == value])
            panel.plot([value], [mean], "k_", markersize=18)
        panel.set_xlabel(f"{key} (SI units)")
        panel.set_ylabel(f"{index} [-] (worst measuring point)")
        panel.grid(True, alpha=0.4)
    axes[0].legend(fontsize="small")
    figure.tight_layout()
    save_figure(figure, output / "comparison_indices.png")
    return True


def _air_spring_plot(curves, output):
    """K_dyn and loss angle of each variant's air spring, as the study job measured them on the virtual rig."""
    if not curves:
        return False
    figure = Figure(figsize=(8, 7))
    top, bottom = figure.subplots(2, 1, sharex=True)
    for name, (frequencies, stiffness, loss_angle) in curves.items():
        top.plot(frequencies, np.asarray(stiffness) / 1e3, marker=".", label=name)
        bottom.plot(frequencies, loss_angle, marker=".", label=name)
    top.set_ylabel("air spring K_dyn [N/mm]")
    bottom.set_ylabel("loss angle [deg]")
    bottom.set_xlabel("frequency [Hz] (virtual rig, ±10 mm)")
    top.legend(fontsize="small")
    for panel in (top, bottom):
        panel.grid(True, alpha=0.4)
    save_figure(figure, output / "comparison_air_springs.png")
    return True


def write_comparison(cases, rows, parameter_keys, output, study_path=None, air_springs=None):
    """comparison.html and its plots from the study's rows; ``air_springs`` is {name: (frequency Hz, K_dyn N/m,
    loss angle deg)} of the variants' air springs on the rig (railsim.jobs.compare runs them; none: no panel)."""
    from railsim.report import page
    from railsim.results import software_versions

    images = []
    _psd_plot(cases, rows, output)
    images.append("comparison_psd.png")
    if _index_plot(rows, parameter_keys, output):
        images.append("comparison_indices.png")
    if _air_spring_plot(air_springs, output):
        images.append("comparison_air_springs.png")
    verdicts = [key for key in flat_verdicts(None) if not key.endswith("_ok") and key != "safety_passed"]
    comfort = [index for index in INDEX_TABLE if index.study]  # the comfort columns: worst measuring point
    header = ["case", "status"] + parameter_keys + [index.key for index in comfort] + [
        *verdicts, "safety_passed", "real_time_factor", "error"]

    def cell(value, row, key):
        verdict = row.get(f"{key}_ok", row.get(key) if key == "safety_passed" else None)
        if key == "case" and (output / str(value) / "report.html").exists():  # a link to the case's own report
            link = f"{page.escape(value)}/report.html"
            return page.Cell(f'<a href="{link}">{page.escape(value)}</a>', raw=True)
        if isinstance(value, bool):
            return page.Cell("yes" if value else "NO", verdict)
        if isinstance(value, float):
            return page.Cell("" if math.isnan(value) else f"{value:.4g}", verdict, numeric=True)
        return page.Cell(value, verdict)

    def scaled(value, key):
        scale = _LABELS.get(key, (None, 1.0))[1]
        return value * scale if isinstance(value, float) and not isinstance(value, bool) else value

    def title(key):
        if key in _LABELS:
            label, _, unit, _ = _LABELS[key]
            return f"{label} [{unit.strip()}]" if unit.strip() else label
        labels = {index.key: index.label + (f" [{index.unit.replace('^2', '²')}]" if index.unit else "")
                  for index in comfort}
        return {**labels, "safety_passed": "EN 14363 passed", "real_time_factor": "real-time factor"}.get(key, key)

    table = page.table([title(h) for h in header],
                       [[cell(scaled(row.get(h, ""), h), row, h) for h in header] for row in rows])
    ok = sum(str(row.get("status", "")).startswith("ok") for row in rows)
    complete = ok == len(rows)
    software = software_versions()
    report = page.Report("railsim study", "railsim compare: a study of variants",
                         subtitle=f"{len(rows)} case{'s' * (len(rows) != 1)}, {ok} finished", complete=complete,
                         software=software)
    report.section("Inputs", page.inputs([("study", None if study_path is None else str(study_path))],
                                         [("cases", len(rows)), ("parameters", ", ".join(parameter_keys) or None)],
                                         software))
    report.section("Cases", page.paragraph(f"{', '.join(index.label for index in comfort)}: worst measuring point. "
                                           "EN 14363 quantities (docs/safety.md): green within the limit, red over "
                                           "it; dQ/Q0 is information only. Each case name links to its own run "
                                           "report."), table)
    captions = {"comparison_psd.png": ("Floor acceleration spectra per case",
                                       "Welch PSDs of the centre floor's lateral and vertical accelerations "
                                       "[(m/s²)²/Hz] against frequency [Hz], one line per case."),
                "comparison_indices.png": ("Comfort indices across the cases",
                                           "N_MV, Wz vertical and Wz lateral (worst point) against the first numeric "
                                           "parameter; dots the cases, bars the mean over seeds."),
                "comparison_air_springs.png": ("Air springs of the variants",
                                               "Dynamic stiffness K_dyn [N/mm] and loss angle [deg] of each variant's "
                                               "air spring on the virtual rig (±10 mm) against frequency [Hz].")}
    for name in images:
        heading, caption = captions[name]
        report.section(heading, page.figure(output / name, caption))
    report.write(output / "comparison.html")
