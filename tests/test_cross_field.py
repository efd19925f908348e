"""A run's cross-field checks live in the schema: `railsim validate` refuses what `railsim run` would."""

from pathlib import Path

import pytest

from railsim.cli import main

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = str(ROOT / "examples" / "irico_dmu_tangent_fra5.yaml")
CURVE = str(ROOT / "examples" / "irico_dmu_curve_r1200.yaml")


@pytest.mark.parametrize("path, setting, message", [
    # 100 s at 120 km/h is 3333 m, and the car twice plus 15 m: 3391 m on a 2.1 km track
    (SCENARIO, "scenario.duration=100", "track: the track is 2100 m long; the run needs 3391 m"),
    (SCENARIO, "scenario.track.gauge=1520 mm", "track.gauge 1520.0 mm differs from vehicle.contact.gauge 1435.0 mm"),
    (CURVE, "scenario.track.segments=[{type: curve, length: 3 km, radius: 1200 m, direction: left}]",
     "track.segments[0]: a run's track must start with a tangent"),
])
def test_validate_refuses_what_run_would(path, setting, message, capsys):
    assert main(["validate", path, "--set", setting]) == 2
    error = capsys.readouterr().err.strip()
    assert message in error and error.count("\n") == 0  # one line, with the file and line
    assert f"{Path(path).name}:" in error


def test_the_reference_run_fits_its_track():
    assert main(["validate", SCENARIO]) == 0 and main(["validate", CURVE]) == 0
