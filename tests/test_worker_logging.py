"""-q and -v reach the worker processes of -j 2, and a worker says each of its lines once."""

import pytest

from railsim.cli import main
from tests.conftest import ROOT

STUDY = f"""
scenario:
  vehicle:
    extends: {ROOT}/vehicles/irico_dmu.yaml#vehicle
    secondary:
      air_spring:
        extends: {ROOT}/vehicles/airsprings/irico_dmu_physical.yaml
        vertical: {{lumped: null}}
  track: {{extends: {ROOT}/tracks/tangent_ore_low.yaml#track}}
  speed: 100 km/h
  duration: 0.3 s
  output: {{plots: false}}
sweep:
  parameters:
    scenario.vehicle.secondary.lateral_damper: [10 kN*s/m, 20 kN*s/m, 30 kN*s/m, 40 kN*s/m]
"""
# the physical air spring's stated pressure carries another load than the car puts on it: each case says so
WARNING = "its stated pressure carries"


@pytest.mark.slow
def test_quiet_reaches_the_workers_and_each_says_a_line_once(write, tmp_path, capfd):
    path = write("s.yaml", STUDY)
    assert main(["compare", str(path), "-o", str(tmp_path / "a"), "-j", "2", "--no-progress"]) == 0
    err = capfd.readouterr().err
    assert 1 <= sum(WARNING in line for line in err.splitlines()) <= 3  # the parent's and once per worker
    assert all(line.startswith("warning: ") for line in err.splitlines() if WARNING in line)
    assert main(["-q", "compare", str(path), "-o", str(tmp_path / "b"), "-j", "2", "--no-progress"]) == 0
    assert WARNING not in capfd.readouterr().err
