"""A study's tables show what changed: the changed values as columns with their units, the statistics over
seeds (checked against numpy on the cases' own numbers), and the plot of the results against the swept value."""

import csv
import math

import numpy as np
import pytest

from railsim import results
from railsim.jobs.compare import expand_cases, parameter_columns, run_study
from railsim.safety.assessment import QUANTITY_ORDER
from tests.conftest import ROOT

STUDY = f"""
scenario:
  vehicle: {{extends: {ROOT}/vehicles/irico_dmu.yaml#vehicle}}
  track: {{extends: {ROOT}/tracks/tangent_ore_low.yaml#track}}
  speed: 100 km/h
  duration: 0.4 s
variants:
  light: {{scenario.vehicle.carbody.mass: 40 t}}
  heavy: {{scenario.vehicle.carbody.mass: 45 t}}
sweep:
  parameters:
    scenario.speed: [80 km/h, 100 km/h]
seeds: [1, 2, 3]
"""


def fake_indices(speed_mps: float, seed: int) -> dict:
    """Made-up results that depend on the case, so that a mixed-up row would show."""
    return {"N_MV": 0.01 * speed_mps + 0.1 * seed, "N_VD": 0.02 * speed_mps, "Wz_vertical": 1.5 + 0.05 * seed,
            "Wz_lateral": 1.2 + 0.01 * speed_mps * seed}


def fake_run(scenario, resolved, folder, progress=False, extra=None) -> dict:
    """A finished case whose summary carries fake comfort and EN 14363 values."""
    seed = extra["parameters"]["seed"]["value"]
    indices = fake_indices(scenario.speed, seed)
    en14363 = {key: {"value": 0.001 * seed * scenario.speed, "where": "wheelset1_left"} for key in QUANTITY_ORDER}
    en14363.update(limits={"y_over_q_2m_p99_85": 0.8, "sum_y_2m_p99_85_n": 60e3},
                   within_limits={"y_over_q_2m_p99_85": True, "sum_y_2m_p99_85_n": True}, passed=True)
    summary = {"complete": True, "message": "completed", "speed_mps": scenario.speed,
               "comfort": {"centre": indices}, "safety": {"en14363": en14363}, **(extra or {})}
    noise = np.random.default_rng(seed).normal(size=(2, 400))
    results.write_timeseries(folder / "timeseries.h5", {"time_s": np.arange(400) / 200.0, "floor_centre_ay_mps2":
                                                       noise[0], "floor_centre_az_mps2": noise[1]},
                             {"time_s": "s"}, {"complete": True})
    results.write_json(folder / "summary.json", summary)
    return summary


def read(path):  # comparison*.csv hold 10 significant digits: compared to rel 1e-9
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def test_changed_values_are_columns_in_the_units_written(write):
    columns = {column.title: column for column in parameter_columns(expand_cases(write("s.yaml", STUDY)))}
    assert list(columns) == ["scenario.vehicle.carbody.mass [t]", "scenario.speed [km/h]", "seed"]
    assert sorted(set(columns["scenario.speed [km/h]"].values.values())) == pytest.approx([80.0, 100.0])
    assert sorted(set(columns["scenario.vehicle.carbody.mass [t]"].values.values())) == pytest.approx([40.0, 45.0])
    assert not columns["seed"].unit and set(columns["seed"].values.values()) == {1, 2, 3}


def test_values_in_several_units_or_bare_are_shown_in_si(write):
    mixed = STUDY.replace("[80 km/h, 100 km/h]", "[80 km/h, 25 m/s, 30]")
    speed = {c.title: c for c in parameter_columns(expand_cases(write("s.yaml", mixed)))}["scenario.speed [m/s]"]
    assert sorted(set(speed.values.values())) == pytest.approx([80 / 3.6, 25.0, 30.0])


def test_the_tables_carry_the_columns_and_the_statistics_over_seeds(write, tmp_path):
    out = tmp_path / "study"
    run_study(write("s.yaml", STUDY), out, run=fake_run, progress=False)
    rows = read(out / "comparison.csv")
    assert len(rows) == 12 and {"scenario.speed [km/h]", "scenario.vehicle.carbody.mass [t]", "seed"} <= set(rows[0])
    for row in rows:  # each row's results are its own case's
        speed = float(row["scenario.speed [km/h]"]) / 3.6
        assert float(row["N_MV"]) == pytest.approx(fake_indices(speed, int(row["seed"]))["N_MV"], rel=1e-9)
    seeds = read(out / "comparison_seeds.csv")
    assert len(seeds) == 4 and all(row["seeds"] == "3" and row["seeds_finished"] == "3" for row in seeds)
    for row in seeds:
        speed = float(row["scenario.speed [km/h]"]) / 3.6
        for key in ("N_MV", "Wz_lateral"):
            values = np.array([fake_indices(speed, seed)[key] for seed in (1, 2, 3)])
            assert float(row[f"{key}_mean"]) == pytest.approx(values.mean(), rel=1e-9)
            assert float(row[f"{key}_std"]) == pytest.approx(values.std(ddof=1), rel=1e-9)
            assert float(row[f"{key}_min"]) == pytest.approx(values.min(), rel=1e-9)
            assert float(row[f"{key}_max"]) == pytest.approx(values.max(), rel=1e-9)
        q = np.array([0.001 * seed * speed for seed in (1, 2, 3)])
        assert float(row["q_p99_85_n_mean"]) == pytest.approx(q.mean(), rel=1e-9)
    html = (out / "comparison.html").read_text()
    assert "scenario.speed [km/h]" in html and "Over the seeds" in html
    assert (out / "comparison_indices.png").stat().st_size > 10_000


def test_a_study_without_seeds_writes_no_seed_table(write, tmp_path):
    out = tmp_path / "study"
    text = STUDY.replace("seeds: [1, 2, 3]\n", "")

    def run(scenario, resolved, folder, progress=False, extra=None):
        extra = {**(extra or {}), "parameters": {**extra["parameters"], "seed": {"value": 1}}}
        return fake_run(scenario, resolved, folder, progress, extra)

    run_study(write("s.yaml", text), out, run=run, progress=False)
    assert not (out / "comparison_seeds.csv").exists() and len(read(out / "comparison.csv")) == 4
    assert not math.isnan(float(read(out / "comparison.csv")[0]["N_MV"]))
