"""-q and -v reach the worker processes of -j 2, and a worker says each of its lines once. The command runs in
a process of its own, so that its workers' stderr is its own (a forkserver started by an earlier test in the
same process keeps the stderr it was started with)."""

import subprocess
import sys

import pytest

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


def compare(arguments) -> str:
    """railsim's stderr for ``arguments``, run in a new process."""
    code = f"import sys\nfrom railsim.cli import main\nsys.exit(main({[str(a) for a in arguments]!r}))"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return done.stderr


@pytest.mark.slow
def test_quiet_reaches_the_workers_and_each_says_a_line_once(write, tmp_path):
    path = write("s.yaml", STUDY)
    err = compare(["compare", path, "-o", tmp_path / "a", "-j", "2", "--no-progress"])
    lines = [line for line in err.splitlines() if WARNING in line]
    assert 1 <= len(lines) <= 3 and all(line.startswith("warning: ") for line in lines)  # parent, once per worker
    assert WARNING not in compare(["-q", "compare", path, "-o", tmp_path / "b", "-j", "2", "--no-progress"])
