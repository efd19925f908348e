"""scenario.output.plots: false writes the report's tables without its plots (the most of a short case's fixed
cost in a study), and the plots otherwise."""

from railsim.jobs.run import run_scenario
from tests.conftest import ROOT

SCENARIO = ROOT / "examples" / "irico_dmu_tangent_fra5.yaml"


def test_a_run_without_plots_writes_its_tables_only(tmp_path):
    summary = run_scenario(SCENARIO, tmp_path / "bare", ["scenario.duration=1 s", "scenario.output.plots=false"],
                           progress=False)
    assert summary["complete"]
    bare = tmp_path / "bare"
    assert not list(bare.glob("*.png"))
    report = (bare / "report.html").read_text()
    assert "scenario.output.plots is false" in report and "Running safety (EN 14363)" in report
    run_scenario(SCENARIO, tmp_path / "full", ["scenario.duration=1 s"], progress=False)
    names = {path.name for path in (tmp_path / "full").glob("*.png")}
    assert {"floor_accelerations.png", "floor_psd.png", "air_springs.png", "wheelsets.png"} <= names
