"""Multi-objective search: NSGA-II finds the known Pareto set of a small analytic problem, posed through real
scenario keys and the study runner, keeps its constraint, dominates a poor baseline, and resumes; bad specs
are refused before any case runs."""

import numpy as np
import pytest

from railsim import results
from railsim.cli import main
from railsim.config import InputError
from railsim.jobs.optimise import load_search, pareto_mask, run_optimisation
from railsim.safety.assessment import QUANTITY_ORDER
from tests.conftest import ROOT

SPEC = f"""
scenario:
  vehicle:
    extends: {ROOT}/vehicles/irico_dmu.yaml#vehicle
    secondary: {{lateral_damper: 38 kN*s/m}}
  track: {{extends: {ROOT}/tracks/tangent_ore_low.yaml#track}}
  speed: 100 km/h
  duration: 0.4 s
optimise:
  population: 12
  generations: 12
  seed: 3
  parameters:
    scenario.vehicle.secondary.lateral_damper: {{low: 10 kN*s/m, high: 40 kN*s/m}}
    scenario.vehicle.carbody.mass: {{low: 40 t, high: 45 t}}
  objectives: [N_MV, sum_y_2m_p99_85_n]
  constraints: {{en14363: true}}
  baseline: true
"""


def analytic_run(scenario, resolved, folder, progress=False, extra=None) -> dict:
    """f1 = (x - 20)^2 / 100 as N_MV, f2 = (x - 30)^2 as (sum Y)2m with a limit of 50: x the lateral damper in
    kN s/m. Pareto set x in [20, 30]; the limit keeps x >= 30 - sqrt(50) = 22.93."""
    x = scenario.vehicle.secondary.lateral_damper / 1e3
    en14363 = {key: {"value": 0.0, "where": "-"} for key in QUANTITY_ORDER}
    en14363["sum_y_2m_p99_85_n"]["value"] = (x - 30.0) ** 2
    en14363.update(limits={"sum_y_2m_p99_85_n": 50.0}, within_limits={"sum_y_2m_p99_85_n": (x - 30) ** 2 <= 50},
                   passed=True)
    summary = {"complete": True, "message": "completed", "speed_mps": scenario.speed,
               "comfort": {"centre": {"N_MV": (x - 20.0) ** 2 / 100, "N_VD": 1.0, "Wz_vertical": 1.0,
                                      "Wz_lateral": 1.0}},
               "safety": {"en14363": en14363}, **(extra or {})}
    results.write_timeseries(folder / "timeseries.h5", {"time_s": [0.0, 0.005]}, {"time_s": "s"}, {"complete": True})
    results.write_json(folder / "summary.json", summary)
    return summary


def test_pareto_mask():
    f = np.array([[1.0, 5.0], [2.0, 2.0], [3.0, 3.0], [5.0, 1.0], [0.5, 9.0]])
    feasible = np.array([True, True, True, True, False])
    assert pareto_mask(f, feasible).tolist() == [True, True, False, True, False]


@pytest.mark.slow
def test_nsga2_finds_the_known_front_within_the_constraint(write, tmp_path):
    out = tmp_path / "opt"
    summary = run_optimisation(write("o.yaml", SPEC), out, run=analytic_run, progress=False)
    assert summary["complete"] and summary["cases"] == 12 * 12
    front = summary["pareto_front"]
    x = np.array([point["parameters"]["scenario.vehicle.secondary.lateral_damper [kN*s/m]"] for point in front])
    assert len(front) >= 6
    assert np.all(x >= 30 - np.sqrt(50) - 1e-6) and np.all(x <= 30.0 + 0.05)  # the constrained Pareto set
    assert x.min() < 23.6 and x.max() > 29.3  # spread over it
    for point, value in zip(front, x):  # each point's objectives are its own case's
        assert point["objectives"]["N_MV"] == pytest.approx((value - 20) ** 2 / 100, rel=1e-6)
    # the baseline (38 kN s/m: f = 3.24, 64, over the limit) is dominated by the front
    assert summary["baseline"]["feasible"] is False and summary["front_dominates_baseline"] is True
    assert (out / "pareto.png").stat().st_size > 10_000 and (out / "optimisation.html").exists()
    assert len((out / "optimisation.csv").read_text().splitlines()) == 1 + 144
    again = run_optimisation(write("o.yaml", SPEC), out, run=analytic_run, progress=False)  # resumed
    assert again["pareto_front"] == front


@pytest.mark.parametrize("change, message", [
    (("objectives: [N_MV, sum_y_2m_p99_85_n]", "objectives: [N_MV]"), "needs two or more objectives"),
    (("objectives: [N_MV, sum_y_2m_p99_85_n]", "objectives: [N_MV, comfort]"), "'comfort' is not an output"),
    (("constraints: {en14363: true}", "constraints: {en14363: yes please}"), "constraints.en14363"),
    (("constraints: {en14363: true}", "constraints: {bump: 1}"), "optimise.constraints: expected"),
    (("low: 40 t, high: 45 t", "low: 45 t, high: 45 t"), "an empty range"),
    (("population: 12", "population: 2"), "optimise.population: expected a whole number >= 4"),
])
def test_bad_specs_are_refused_before_any_case(change, message, write, tmp_path, capsys):
    path = write("o.yaml", SPEC.replace(*change))
    with pytest.raises(InputError, match=message):
        load_search(path)
    assert main(["optimise", str(path), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err and "Traceback" not in err


@pytest.mark.slow
def test_a_constraint_on_an_unknown_channel_is_refused_before_any_case(write, tmp_path, capsys):
    text = SPEC.replace("constraints: {en14363: true}",
                        'constraints: {channels: [{channel: "air_spring*_compresion_z_m", max_abs: 40 mm}]}')
    assert main(["optimise", str(write("o.yaml", text)), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert "optimise.constraints.channels: 'air_spring*_compresion_z_m' matches no channel" in err
    assert not list((tmp_path / "out").glob("g00_*"))


def test_validate_and_run_know_the_search_files(capsys, tmp_path):
    example = ROOT / "examples" / "optimise_secondary.yaml"
    assert main(["validate", str(example)]) == 0
    assert "valid (an optimisation of 4 generations of 8, and the baseline)" in capsys.readouterr().out
    assert main(["validate", str(ROOT / "examples" / "sensitivity_secondary.yaml")]) == 0
    assert "valid (a sensitivity study of 16 cases)" in capsys.readouterr().out
    assert main(["run", str(example), "-o", str(tmp_path / "run")]) == 2
    assert "this is an optimisation specification (scenario: with optimise:) (railsim optimise takes it)" in \
        capsys.readouterr().err
