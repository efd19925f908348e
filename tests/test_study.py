"""Studies: local processes and a real Dask cluster give the same table; failures; re-runs skip."""

import pytest

from railsim.config import InputError
from railsim.jobs.compare import expand_cases, run_study
from tests.conftest import ROOT

STUDY = f"""
scenario:
  vehicle: {{extends: {ROOT}/vehicles/irico_dmu.yaml#vehicle}}
  track: {{extends: {ROOT}/tracks/tangent_ore_low.yaml#track}}
  speed: 100 km/h
  duration: 0.6 s
variants:
  soft: {{scenario.vehicle.primary.stiffness: [10 MN/m, 5 MN/m, 0.8 MN/m]}}
  stiff: {{scenario.vehicle.primary.stiffness: [10 MN/m, 5 MN/m, 1.2 MN/m]}}
  broken: {{scenario.vehicle.primary.stiffness: [10 MN/m, 5 MN/m, -1 MN/m]}}
"""


def test_expansion_of_sweeps_and_seeds(write):
    path = write("s.yaml", STUDY.replace("variants:", "seeds: [1, 2]\nsweep:\n  parameters:\n    scenario.speed: "
                                         "[80 km/h, 100 km/h]\nvariants:"))
    cases = expand_cases(path)
    assert len(cases) == 3 * 2 * 2
    # '80 km/h' has characters a folder name cannot keep: the name carries a digest of the exact value
    assert cases[0].name.startswith("soft__speed-80kmh~") and cases[0].name.endswith("__seed1")
    assert cases[0].parameters == {"scenario.speed": "80 km/h", "seed": 1}
    assert len({c.digest for c in cases}) == len(cases) and len({c.name for c in cases}) == len(cases)


@pytest.mark.slow
def test_local_study_failure_skip_and_dask(write, tmp_path):
    path = write("s.yaml", STUDY)
    out = tmp_path / "study"
    table = run_study(path, out, jobs=2, progress=False).set_index("case")
    assert table.loc["broken", "status"] == "failed" and "expected a value >= 0" in table.loc["broken", "error"]
    assert table.loc["soft", "status"] == "ok" and table.loc["stiff", "status"] == "ok"
    assert (out / "comparison.csv").read_text().splitlines()[0].startswith("case,variant,status")
    assert (out / "comparison.html").exists() and (out / "soft" / "summary.json").exists()
    # a second run skips the finished cases; changing one parameter re-runs only that case
    again = run_study(path, out, jobs=1, progress=False).set_index("case")
    assert again.loc["soft", "status"] == "ok (skipped)" and again.loc["stiff", "status"] == "ok (skipped)"
    changed = write("s.yaml", STUDY.replace("1.2 MN/m", "1.3 MN/m"))
    third = run_study(changed, out, jobs=1, progress=False).set_index("case")
    assert third.loc["soft", "status"] == "ok (skipped)" and third.loc["stiff", "status"] == "ok"
    # a real Dask cluster (processes) gives the same numbers as the local processes
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        dask_table = run_study(changed, tmp_path / "dask", scheduler=cluster.scheduler_address,
                               progress=False).set_index("case")
    for case in ("soft", "stiff"):
        for column in ("N_MV", "Wz_vertical", "y_over_q_2m_p99_85", "q_p99_85_n"):
            assert dask_table.loc[case, column] == pytest.approx(third.loc[case, column], rel=1e-9, nan_ok=True)
        assert dask_table.loc[case, "q_p99_85_n"] > 0  # a real number, compared above
    assert dask_table.loc["broken", "status"] == "failed"


def test_a_case_folder_cannot_be_a_file_of_the_study(write):
    # DIR/summary.json is the study's own summary: a variant of that name would need DIR/summary.json/
    path = write("s.yaml", STUDY.replace("  broken:", "  summary.json:"))
    with pytest.raises(InputError, match=r"the case 'summary.json' would have the folder of a file the study writes"):
        expand_cases(path)
