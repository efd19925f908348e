"""A Dask study whose only worker dies (no nanny to restart it) ends with the lost cases named and the finished
ones kept (railsim.jobs.compare._run_dask watches the futures with a timeout on a cluster without workers)."""

from __future__ import annotations

import json
import subprocess
import time

import pytest

from railsim import results
from railsim.jobs.compare import run_study
from tests.hostile.conftest import PYTHON, SCENARIO, environment

pytestmark = [pytest.mark.slow, pytest.mark.usefixtures("no_report")]

ZIP = SCENARIO + """sweep:
  mode: zip
  parameters:
    scenario.speed: [20 m/s, 25 m/s, 60 m/s, 26 m/s]
"""


@pytest.fixture
def scheduler(tmp_path):
    """A Dask scheduler and one worker without a nanny, as separate processes."""
    address_file = tmp_path / "scheduler.json"
    common = dict(cwd=tmp_path, env=environment(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    scheduler = subprocess.Popen([PYTHON, "-m", "distributed.cli.dask_scheduler", "--port", "0", "--no-dashboard",
                                  "--scheduler-file", str(address_file)], **common)
    worker = None
    try:
        deadline = time.monotonic() + 60
        while not address_file.exists() or not address_file.read_text().strip():
            assert time.monotonic() < deadline and scheduler.poll() is None, "no scheduler"
            time.sleep(0.1)
        address = json.loads(address_file.read_text())["address"]
        worker = subprocess.Popen([PYTHON, "-m", "distributed.cli.dask_worker", address, "--no-nanny",
                                   "--nthreads", "1", "--no-dashboard"], **common)
        from distributed import Client

        with Client(address, timeout="30s") as client:
            client.wait_for_workers(1, timeout=60)
        yield address, worker
    finally:
        for process in (worker, scheduler):
            if process is not None and process.poll() is None:
                process.terminate()
                try:
                    process.wait(10)
                except subprocess.TimeoutExpired:
                    process.kill()


def test_the_only_worker_dies(scheduler, tmp_path):
    from tests.hostile import fakes

    address, worker = scheduler
    path = tmp_path / "study.yaml"
    path.write_text(ZIP)
    out = tmp_path / "out"
    started = time.monotonic()
    table = run_study(path, out, scheduler=address, run=fakes.dying_run, progress=False, lost_worker_timeout=3.0)
    elapsed = time.monotonic() - started
    assert elapsed < 60
    assert worker.poll() is not None  # it did die
    status = dict(zip(table["case"], table["status"]))
    lost = [name for name, value in status.items() if value == "lost"]
    assert "base__speed-60ms~" in " ".join(lost)
    finished = [name for name, value in status.items() if value == "ok"]
    assert finished, status  # the cases before the death are kept ...
    for name in finished:  # ... and marked done
        assert (out / name / results.COMPLETE_MARKER).exists()
    record = json.loads((out / "summary.json").read_text())
    assert record["complete"] is False
    assert "no worker for 3 s" in dict(zip(table["case"], table["error"]))[lost[0]]
