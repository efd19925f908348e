"""The `railsim comfort` job: read floor accelerations (CSV or a results folder), evaluate, report.

Reads and checks input files here (errors as railsim.config.InputError); the numbers come from
railsim.comfort; plots from railsim.report.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from railsim import comfort
from railsim.comfort import indices
from railsim.config import InputError
from railsim.textio import TextFileError, read_csv

CSV_COLUMNS = ("time_s", "ax_mps2", "ay_mps2", "az_mps2")
MEASURED_CSV_NAME = "floor_accelerations.csv"  # inside a results folder: one file per measuring point
MIN_DURATION_S = indices.BLOCK_S
# Sample rates: below MIN_RATE_HZ the record misses most of the vertical weighting's band (Wb: 4-16 Hz)
# and is refused; below FULL_BAND_RATE_HZ it misses part of the 0.4-80 Hz band that EN 12299 and ISO
# 2631-1 evaluate, which the result notes.
MIN_RATE_HZ = 40.0
FULL_BAND_RATE_HZ = 160.0
# the weightings run at >= 4 kHz (railsim.comfort.weighting.MIN_FILTER_RATE): an hour is 14.4 million
# samples, 115 MB a channel, at that rate
MAX_DURATION_S = 3600.0


@dataclass
class FloorRecord:
    """Floor accelerations of one measuring point, evenly sampled."""

    name: str
    rate: float  # Hz
    ax: np.ndarray
    ay: np.ndarray
    az: np.ndarray


def read_floor_csv(path) -> FloorRecord:
    """Read ``time_s,ax_mps2,ay_mps2,az_mps2`` (any column order, more columns allowed)."""
    path = Path(path)
    try:
        table = read_csv(path, CSV_COLUMNS, "CSV file")
    except TextFileError as error:
        raise InputError(str(error)) from None
    data = table.values
    time = data[:, 0]
    if len(time) < 2:
        raise InputError(f"{path}: expected at least two samples")
    steps = np.diff(time)
    if np.any(steps <= 0):
        row = int(np.argmax(steps <= 0)) + 1
        raise InputError(f"{path}:{table.line(row)}: time_s must increase strictly "
                         f"(got {time[row - 1]:g} then {time[row]:g})")
    step = float(np.median(steps))
    uneven = np.abs(steps - step) > 0.01 * step
    if np.any(uneven):
        row = int(np.argmax(uneven)) + 1
        raise InputError(f"{path}:{table.line(row)}: time_s must be evenly spaced (step {steps[row - 1]:g} s, "
                         f"expected {step:g} s within 1 %); resample the record first")
    if time[-1] - time[0] < MIN_DURATION_S:
        raise InputError(f"{path}: record of {time[-1] - time[0]:.2f} s; at least {MIN_DURATION_S:g} s are needed")
    if time[-1] - time[0] > MAX_DURATION_S:
        raise InputError(f"{path}: record of {time[-1] - time[0]:.0f} s; the limit is {MAX_DURATION_S:g} s "
                         "(split the record into parts)")
    rate = 1.0 / step
    if rate < MIN_RATE_HZ:
        raise InputError(f"{path}: sampled at {rate:.4g} Hz; the comfort weightings need at least {MIN_RATE_HZ:g} Hz "
                         f"(content to {MIN_RATE_HZ / 2:g} Hz: Wb peaks at 4-16 Hz); resample or re-measure")
    return FloorRecord(path.stem, rate, data[:, 1], data[:, 2], data[:, 3])


def read_input(path) -> list[FloorRecord]:
    """A CSV file, or a results folder holding one ``floor_accelerations*.csv`` per measuring point."""
    path = Path(path)
    if path.is_dir():
        files = sorted(path.glob("floor_accelerations*.csv"))
        if not files:
            raise InputError(f"{path}: no {MEASURED_CSV_NAME} (or floor_accelerations_<point>.csv) in this folder")
        return [read_floor_csv(f) for f in files]
    if not path.exists():
        raise InputError(f"{path}: file not found")
    return [read_floor_csv(path)]


def evaluate(record: FloorRecord, wb: str = "Wb") -> tuple[dict, indices.WeightedChannels, dict]:
    """All comfort indices of one measuring point (railsim.comfort.evaluate_point), with their scale words and notes."""
    point = comfort.evaluate_point(record.ax, record.ay, record.az, record.rate, wb=wb)
    notes = []
    if not point.complete_zone:
        notes.append(f"record of {point.duration_s:.1f} s is shorter than the 5 min zone of EN 12299; "
                     f"N_MV and N_VD are evaluated over {point.blocks_per_zone[0]} blocks of 5 s")
    if record.rate < FULL_BAND_RATE_HZ:
        notes.append(f"sampled at {record.rate:.4g} Hz: the record holds content up to {record.rate / 2:.4g} Hz only, "
                     f"not the 80 Hz that EN 12299 and ISO 2631-1 evaluate to (>= {FULL_BAND_RATE_HZ:g} Hz needed); "
                     "indices may read low")
    if point.values["N_VA"] is None:
        notes.append("N_VA needs seat-pan and backrest channels; none given")
    result = {"point": record.name, "sample_rate_hz": record.rate, "duration_s": point.duration_s,
              "vertical_weighting": point.vertical_weighting, **point.values, "notes": notes}
    # scale_word gives "n/a" for N_VA without seat channels (None)
    result["words"] = {index.key: indices.scale_word(result[index.key], index.scale) for index in indices.INDEX_TABLE}
    return result, point.weighted, point.continuous


def format_table(result: dict) -> str:
    """The console table of one measuring point: index, value, unit, scale word, meaning, and the notes."""
    lines = [f"measuring point {result['point']}: {result['duration_s']:.1f} s at {result['sample_rate_hz']:g} Hz, "
             f"vertical weighting {result['vertical_weighting']}",
             f"{'index':<12} {'value':>9} {'unit':<6} {'scale':<28} meaning"]
    for index in indices.INDEX_TABLE:
        value = result[index.key]
        text = "n/a" if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value:.3f}"
        lines.append(f"{index.key:<12} {text:>9} {index.unit or '-':<6} {result['words'][index.key]:<28} "
                     f"{index.meaning}")
    lines += [f"note: {note}" for note in result["notes"]]
    return "\n".join(lines)
