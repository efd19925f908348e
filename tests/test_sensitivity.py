"""Global sensitivity: SALib's indices on functions whose indices are known (Ishigami's Sobol' indices, a linear
model's elementary effects), the cases through the study runner, and bad specs refused before any case runs."""

import math

import numpy as np
import pytest

from railsim import results
from railsim.cli import main
from railsim.config import InputError
from railsim.jobs.sensitivity import Problem, analyze, case_count, load_problem, run_sensitivity, sample
from tests.conftest import ROOT


def ishigami(x, a=7.0, b=0.1):
    return np.sin(x[:, 0]) + a * np.sin(x[:, 1]) ** 2 + b * x[:, 2] ** 4 * np.sin(x[:, 0])


def test_sobol_indices_of_the_ishigami_function():
    # Ishigami & Homma (1990), a = 7, b = 0.1 on [-pi, pi]^3: analytic S1 = 0.3139, 0.4424, 0 and
    # ST = 0.5576, 0.4424, 0.2437 (Saltelli et al., Global Sensitivity Analysis: The Primer, 2008, 4.6).
    # N = 1024 (5120 runs): SALib's bootstrap gives +-0.05..0.06 at 95 %; each index within 0.05 of its value
    problem = Problem(["x1", "x2", "x3"], ["", "", ""], [(-math.pi, math.pi)] * 3, ["f"], "sobol", 1024, 4, 1)
    x = sample(problem)
    assert x.shape == (case_count(problem), 3) == (5120, 3)
    rows = {row["parameter"]: row for row in analyze(problem, x, ishigami(x))}
    for name, s1, st in (("x1", 0.3139, 0.5576), ("x2", 0.4424, 0.4424), ("x3", 0.0, 0.2437)):
        assert rows[name]["S1"] == pytest.approx(s1, abs=0.05) and rows[name]["ST"] == pytest.approx(st, abs=0.05)
        assert abs(rows[name]["ST"] - st) < 1.5 * rows[name]["ST_conf"] + 0.01
    assert [row["parameter"] for row in analyze(problem, x, ishigami(x))] == ["x1", "x2", "x3"]  # ranked by ST


def test_morris_effects_of_a_linear_model_are_exact():
    # y = 3 a + 0.5 b: every elementary effect over the whole range is the slope times the range, so
    # mu* = 3 x 10 and 0.5 x 100 and sigma = 0 (Morris 1991), whatever the trajectories
    problem = Problem(["a", "b"], ["", ""], [(0.0, 10.0), (100.0, 200.0)], ["y"], "morris", 6, 4, 3)
    x = sample(problem)
    rows = {row["parameter"]: row for row in analyze(problem, x, 3 * x[:, 0] + 0.5 * x[:, 1])}
    assert rows["a"]["mu_star"] == pytest.approx(30.0, rel=1e-9) and rows["b"]["mu_star"] == pytest.approx(50.0)
    assert rows["a"]["sigma"] == pytest.approx(0.0, abs=1e-9)


SPEC = f"""
scenario:
  vehicle: {{extends: {ROOT}/vehicles/irico_dmu.yaml#vehicle}}
  track: {{extends: {ROOT}/tracks/tangent_ore_low.yaml#track}}
  speed: 100 km/h
  duration: 0.4 s
sensitivity:
  method: morris
  samples: 4
  seed: 2
  parameters:
    scenario.vehicle.carbody.mass: {{low: 40 t, high: 45 t}}
    scenario.vehicle.secondary.lateral_damper: {{low: 10 kN*s/m, high: 40 kN*s/m}}
  outputs: [N_MV, Wz_lateral]
"""


def linear_run(scenario, resolved, folder, progress=False, extra=None) -> dict:
    """A case whose N_MV is linear in the carbody mass (0.1 per t) and the lateral damper (0.02 per kN s/m)."""
    mass_t = scenario.vehicle.carbody.mass / 1e3
    damper = scenario.vehicle.secondary.lateral_damper / 1e3
    comfort = {"centre": {"N_MV": 0.1 * mass_t + 0.02 * damper, "N_VD": 1.0, "Wz_vertical": 2.0,
                          "Wz_lateral": 1.0 + 0.01 * damper}}
    summary = {"complete": True, "message": "completed", "speed_mps": scenario.speed, "comfort": comfort,
               **(extra or {})}
    results.write_timeseries(folder / "timeseries.h5", {"time_s": [0.0, 0.005]}, {"time_s": "s"}, {"complete": True})
    results.write_json(folder / "summary.json", summary)
    return summary


def test_a_sensitivity_study_runs_its_cases_and_ranks_the_parameters(write, tmp_path):
    out = tmp_path / "sens"
    summary = run_sensitivity(write("s.yaml", SPEC), out, run=linear_run, progress=False)
    assert summary["complete"] and summary["cases"] == 3 * 4 and len(list(out.glob("sample*/summary.json"))) == 12
    n_mv = {row["parameter"].rsplit(".", 1)[-1]: row for row in summary["indices"]["N_MV"]}
    # mu* = slope x range in the written units: 0.1 / t x 5 t and 0.02 / (kN s/m) x 30 kN s/m
    assert n_mv["mass"]["mu_star"] == pytest.approx(0.5, rel=1e-9) and n_mv["mass"]["unit"] == "t"
    assert n_mv["lateral_damper"]["mu_star"] == pytest.approx(0.6, rel=1e-9)
    assert [row["parameter"].rsplit(".", 1)[-1] for row in summary["indices"]["N_MV"]] == ["lateral_damper", "mass"]
    assert summary["indices"]["Wz_lateral"][0]["mu_star"] == pytest.approx(0.3, rel=1e-9)
    assert (out / "sensitivity.html").exists() and (out / "sensitivity.png").stat().st_size > 5_000
    assert len((out / "samples.csv").read_text().splitlines()) == 13
    again = run_sensitivity(write("s.yaml", SPEC), out, run=linear_run, progress=False)  # resumed: nothing re-run
    assert set(again["case_status"].values()) == {"ok (skipped)"}


@pytest.mark.parametrize("change, message", [
    (("method: morris", "method: fast"), "sensitivity.method: expected morris or sobol"),
    (("low: 40 t, high: 45 t", "low: 45 t, high: 40 t"), "scenario.vehicle.carbody.mass: an empty range"),
    (("low: 10 kN*s/m", "low: -10 kN*s/m"), "sensitivity scenario.vehicle.secondary.lateral_damper"),
    (("outputs: [N_MV, Wz_lateral]", "outputs: [N_MW]"), "sensitivity.outputs: 'N_MW' is not an output"),
    (("method: morris", "method: sobol"), None),  # samples 4 is a power of 2: fine
    (("samples: 4", "samples: 6\n  method: sobol"), "needs a power of 2"),
    (("scenario.vehicle.carbody.mass:", "scenario.vehicle.carbody.masss:"), "masss"),
])
def test_bad_specs_are_refused_before_any_case(change, message, write, tmp_path, capsys):
    text = SPEC.replace(*change)
    if "samples: 6\n  method: sobol" in text:
        text = text.replace("  method: morris\n", "")
    path = write("s.yaml", text)
    if message is None:
        assert load_problem(path)[0].method == "sobol"
        return
    with pytest.raises(InputError, match=message.replace("*", r"\*").replace("[", r"\[")):
        load_problem(path)
    assert main(["sensitivity", str(path), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err and message in err
    assert not list((tmp_path / "out").glob("sample*"))


def test_the_shipped_example_is_a_valid_spec():
    problem, _ = load_problem(ROOT / "examples" / "sensitivity_secondary.yaml")
    assert problem.method == "morris" and case_count(problem) == 16
    assert problem.units == ["L", "mm", "kN*s/m"] and problem.bounds[0] == [20.0, 80.0]
