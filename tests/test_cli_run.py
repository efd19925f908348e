"""`railsim run` end to end on a short run: files, summary keys, units in the time series, errors."""

import json

import pytest

from railsim.cli import main
from railsim.results import read_timeseries
from tests.conftest import ROOT

SCENARIO = ROOT / "examples" / "irico_dmu_tangent_fra5.yaml"


@pytest.mark.slow
def test_short_run_writes_everything(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", str(SCENARIO), "-o", str(out), "--set", "scenario.duration=6", "--no-progress"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    for key in ("real_time_factor", "simulated_time_s", "wall_time_s", "static_wheel_loads_n", "vehicle_weight_n",
                "comfort", "safety", "complete", "software"):
        assert key in summary
    assert summary["complete"] is True and summary["simulated_time_s"] == pytest.approx(6.0, abs=0.01)
    assert len(summary["static_wheel_loads_n"]) == 8
    assert sum(summary["static_wheel_loads_n"]) == pytest.approx(summary["vehicle_weight_n"], rel=1e-3)
    assert summary["safety"]["limits"]["y_over_q"] == 0.8
    channels, units = read_timeseries(out / "timeseries.h5")
    assert units["floor_centre_az_mps2"] == "m/s^2" and units["air_spring1_force_z_n"] == "N"
    assert (out / "report.html").read_text().startswith("<!doctype html>")
    assert (out / "scenario.resolved.yaml").exists() and (out / "floor_accelerations_front.csv").exists()
    # the comfort command reads the run's folder
    assert main(["comfort", str(out), "--json"]) == 0
    assert "N_MV" in capsys.readouterr().out


def test_track_too_short_is_an_input_error(tmp_path, capsys):
    assert main(["run", str(SCENARIO), "-o", str(tmp_path / "run"), "--set", "scenario.duration=100"]) == 2
    assert "the run needs" in capsys.readouterr().err


def test_output_channels_choose_what_is_recorded(tmp_path):
    # only the channels asked for are written (and their sensors only are added), plus time
    out = tmp_path / "run"
    patterns = '["floor_centre_*", "bogie1_yaw_damper_left_force_x_n", "air_spring1_force_z_n"]'
    assert main(["run", str(SCENARIO), "-o", str(out), "--set", "scenario.duration=2", "--set",
                 f"scenario.output.channels={patterns}", "--no-progress"]) == 0
    channels, units = read_timeseries(out / "timeseries.h5")
    assert set(channels) == {"time_s", "floor_centre_ax_mps2", "floor_centre_ay_mps2", "floor_centre_az_mps2",
                             "bogie1_yaw_damper_left_force_x_n", "air_spring1_force_z_n"}
    assert units["bogie1_yaw_damper_left_force_x_n"] == "N"
    assert len(channels["bogie1_yaw_damper_left_force_x_n"]) == len(channels["time_s"])
