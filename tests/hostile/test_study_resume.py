"""Study resume rules (railsim.jobs.compare, railsim.results markers): a case is done only when its completion marker,
written last, matches its inputs and its files; folder names cannot collide; sweeps and seeds are bounded."""

from __future__ import annotations

import json
import signal
import time
import tracemalloc

import pytest

from railsim import results
from railsim.config import InputError
from railsim.jobs.compare import MAX_CASES, expand_cases, run_study
from tests.conftest import ROOT
from tests.hostile import fakes
from tests.hostile.conftest import NO_REPORT, SCENARIO, spawn

pytestmark = pytest.mark.usefixtures("no_report")

TWO_VARIANTS = SCENARIO + """variants:
  a: {scenario.speed: 30 m/s}
  b: {scenario.speed: 35 m/s}
"""


def study(tmp_path, text=TWO_VARIANTS, name="study.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def statuses(table):
    return dict(zip(table["case"], table["status"]))


def test_a_finished_case_holds_a_marker_and_is_skipped(tmp_path):
    path, out = study(tmp_path), tmp_path / "out"
    assert statuses(run_study(path, out, run=fakes.quick_run, progress=False)) == {"a": "ok", "b": "ok"}
    marker = json.loads((out / "a" / results.COMPLETE_MARKER).read_text())
    assert {"summary.json", "timeseries.h5", "scenario.resolved.yaml"} <= set(marker["outputs"])
    assert marker["outputs"]["summary.json"]["sha256"] == results.file_digest(out / "a" / "summary.json")
    again = run_study(path, out, run=fakes.quick_run, progress=False)
    assert statuses(again) == {"a": "ok (skipped)", "b": "ok (skipped)"}
    assert json.loads((out / "summary.json").read_text())["complete"] is True


@pytest.mark.parametrize("damage", ["truncated summary", "summary not json", "lost timeseries", "changed timeseries",
                                    "lost marker", "garbage marker", "marker of other inputs", "incomplete summary"])
def test_a_damaged_finished_case_is_run_again(damage, tmp_path):
    path, out = study(tmp_path), tmp_path / "out"
    run_study(path, out, run=fakes.quick_run, progress=False)
    folder = out / "a"
    summary, series, marker = folder / "summary.json", folder / "timeseries.h5", folder / results.COMPLETE_MARKER
    if damage == "truncated summary":
        summary.write_bytes(summary.read_bytes()[:10])
    elif damage == "summary not json":
        summary.write_text("{]")
    elif damage == "lost timeseries":
        series.unlink()
    elif damage == "changed timeseries":
        data = bytearray(series.read_bytes())
        data[-1] ^= 0xFF  # same size, other content
        series.write_bytes(bytes(data))
    elif damage == "lost marker":
        marker.unlink()
    elif damage == "garbage marker":
        marker.write_bytes(b"\x00\x01")
    elif damage == "marker of other inputs":
        record = json.loads(marker.read_text())
        record["input_digest"] = "0" * 16
        marker.write_text(json.dumps(record))
    else:
        record = json.loads(summary.read_text())
        record["complete"] = False
        summary.write_text(json.dumps(record))
        results.write_completion_marker(folder, json.loads(marker.read_text())["input_digest"])
    table = run_study(path, out, run=fakes.quick_run, progress=False)
    assert statuses(table) == {"a": "ok", "b": "ok (skipped)"}
    assert results.completion_problem(folder, expand_cases(path)[0].digest, ("summary.json",)) is None


def test_a_changed_input_file_reruns_the_case(tmp_path):
    profile = ROOT / "railsim" / "wheelrail" / "data" / "MBench_S1002_v3.prw"
    (tmp_path / "wheel.prw").write_bytes(profile.read_bytes())
    text = TWO_VARIANTS.replace("speed: 30 m/s\n", "speed: 30 m/s\n", 1) + \
        "  c: {scenario.vehicle.contact.wheel_profile: wheel.prw}\n"
    path, out = study(tmp_path, text), tmp_path / "out"
    run_study(path, out, run=fakes.quick_run, progress=False)
    with open(tmp_path / "wheel.prw", "a") as stream:
        stream.write("! re-measured\n")
    table = run_study(path, out, run=fakes.quick_run, progress=False)
    assert statuses(table) == {"a": "ok (skipped)", "b": "ok (skipped)", "c": "ok"}


def failing_run(scenario, resolved, folder, progress=False, extra=None):
    raise RuntimeError("solver exploded")


def test_a_rerun_first_removes_the_old_claim_of_completeness(tmp_path):
    path, out = study(tmp_path), tmp_path / "out"
    run_study(path, out, run=fakes.quick_run, progress=False)
    (out / "a" / "notes.txt").write_text("mine")  # not railsim's: kept
    changed = study(tmp_path, TWO_VARIANTS.replace("30 m/s", "31 m/s"))
    table = run_study(changed, out, run=failing_run, progress=False)
    assert statuses(table) == {"a": "failed", "b": "ok (skipped)"}
    assert "solver exploded" in dict(zip(table["case"], table["error"]))["a"]
    left = {item.name for item in (out / "a").iterdir()}
    assert left == {"notes.txt"}  # no marker, no old summary.json, no old time series


def test_sigkill_during_a_rerun_leaves_no_complete_summary(tmp_path):
    path, out = study(tmp_path), tmp_path / "out"
    run_study(path, out, run=fakes.quick_run, progress=False)
    changed = study(tmp_path, TWO_VARIANTS.replace("30 m/s", "31 m/s"))
    process = spawn(NO_REPORT + f"from railsim.jobs.compare import run_study\nfrom tests.hostile import fakes\n"
                    f"run_study({str(changed)!r}, {str(out)!r}, run=fakes.slow_run, progress=False)")
    try:
        deadline = time.monotonic() + 60
        while not (out / "a" / "started").exists():
            assert time.monotonic() < deadline and process.poll() is None, process.communicate()
            time.sleep(0.05)
        process.send_signal(signal.SIGKILL)
        process.wait(30)
    finally:
        if process.poll() is None:
            process.kill()
    left = {item.name for item in (out / "a").iterdir()}
    assert results.COMPLETE_MARKER not in left and "summary.json" not in left
    table = run_study(changed, out, run=fakes.quick_run, progress=False)
    assert statuses(table) == {"a": "ok", "b": "ok (skipped)"}


def sweep(values: str) -> str:
    return SCENARIO + f"sweep:\n  parameters:\n    scenario.speed: {values}\n"


def test_values_that_differ_in_the_fifth_digit_get_their_own_folders(tmp_path):
    cases = expand_cases(study(tmp_path, sweep("[30.001, 30.002, 30.0011, 3.00001e1]")))
    names = [case.name for case in cases]
    # 3.00001e1 is 30.0001
    assert names == ["base__speed-30.001", "base__speed-30.002", "base__speed-30.0011", "base__speed-30.0001"]


def test_values_that_a_folder_name_cannot_hold_carry_a_digest(tmp_path):
    cases = expand_cases(study(tmp_path, sweep("['30 m/s', '30m/s', '108 km/h', '+31 m/s']")))
    names = [case.name for case in cases]
    assert len(set(names)) == 4 and all("~" in name for name in names)
    assert names[0].startswith("base__speed-30ms~") and names[1].startswith("base__speed-30ms~")


def test_a_range_sweep_has_clean_values(tmp_path):
    cases = expand_cases(study(tmp_path, sweep("{start: 0.1, stop: 0.5, step: 0.1}")))
    assert [case.parameters["scenario.speed"] for case in cases] == [0.1, 0.2, 0.3, 0.4, 0.5]


@pytest.mark.parametrize("text, message", [
    (SCENARIO + "seeds: [1, 1]\n", "seeds: 1 given more than once"),
    (SCENARIO + "seeds: [1, -2]\n", "seeds: expected whole numbers"),
    (SCENARIO + "seeds: [1, true]\n", "seeds: expected whole numbers"),
    (SCENARIO + "seeds: 3\n", "seeds: expected a list"),
    (sweep("[30, 30]"), "the value 30 appears twice"),
    (sweep("{start: 1, stop: 1e9, step: 1}"), "1,000,000,000 values; a study runs at most 10000 cases"),
    (sweep("{start: 1, stop: 10, step: 0}"), "expected start <= stop and step > 0"),
    (sweep("{start: [1], stop: 10, step: 1}"), "sweep.scenario.speed"),
    (sweep("[]"), "expected at least one value"),
    (SCENARIO + "sweep:\n  parameters:\n    scenario.speed: {start: 1, stop: 200, step: 1}\n"
     "    scenario.duration: {start: 1, stop: 200, step: 1}\n", "40,000 combinations"),
    (SCENARIO + "sweep:\n  parameters: {'': [1, 2]}\n", "expected dotted keys"),
    (SCENARIO + "sweep:\n  parameters: {scenario.speed: [1, 2]}\n  modus: zip\n", "sweep.modus: unknown key"),
])
def test_bad_study_axes(text, message, tmp_path, cli):
    path = study(tmp_path, text)
    tracemalloc.start()
    started = time.monotonic()
    code, _, err = cli("compare", path, "-o", tmp_path / "out")
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert code == 2 and time.monotonic() - started < 10 and peak < 200e6
    assert message in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert MAX_CASES == 10_000


def test_failures_and_crashes_of_cases_are_rows(tmp_path):
    path, out = study(tmp_path), tmp_path / "out"
    table = run_study(path, out, run=failing_run, progress=False, jobs=2)
    assert statuses(table) == {"a": "failed", "b": "failed"}
    with pytest.raises(InputError):
        expand_cases(study(tmp_path, SCENARIO + "variants: {a: 3}\n"))
