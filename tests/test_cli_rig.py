"""`railsim rig` end to end: files, header, rows, plots, parallel processes, errors."""

import csv
import json

import pytest

from railsim.cli import main
from tests.conftest import ROOT

SPEC = f"""
description: tiny rig study
rig:
  preload: 109.8 kN
  amplitude: 10 mm
  frequencies: [1 Hz, 6 Hz]
  settle_cycles: 4
  settle_time: 0.5 s
  measure_cycles: 2
air_spring:
  extends: {ROOT}/vehicles/airsprings/irico_dmu_identified.yaml
variants:
  full: {{}}
  pneumatic: {{air_spring.haupt_sedlan.enabled: false}}
hysteresis:
  - {{direction: lateral, amplitude: 20 mm, frequency: 1 Hz}}
"""


def test_rig_command_writes_csv_plots_and_summary(write, tmp_path, capsys):
    spec = write("spec.yaml", SPEC)
    out = tmp_path / "out"
    assert main(["rig", str(spec), "-o", str(out), "-j", "2", "--no-progress"]) == 0
    with open(out / "rig.csv", newline="") as stream:
        rows = list(csv.reader(stream))
    assert rows[0] == ["variant", "frequency_hz", "dynamic_stiffness_n_per_m", "loss_angle_deg", "amplitude_m",
                       "direction"]
    assert [(r[0], float(r[1])) for r in rows[1:]] == [("full", 1.0), ("full", 6.0), ("pneumatic", 1.0),
                                                       ("pneumatic", 6.0)]
    assert {(float(r[4]), r[5]) for r in rows[1:]} == {(0.01, "vertical")}
    for name in ("rig.png", "hysteresis.png", "hysteresis.csv", "spec.resolved.yaml"):
        assert (out / name).stat().st_size > 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["preload_n"] == {"full": 109.8e3, "pneumatic": 109.8e3}
    # the Haupt & Sedlan element adds stiffness k_h at low frequency (and 1-2 degrees of loss)
    full, pneumatic = (float(r[2]) for r in rows[1:4:2])
    assert full > pneumatic
    assert summary["variants"]["pneumatic"]["frequency_of_max_loss_angle_hz"] == 6.0
    assert summary["lumped_parameters"]["pneumatic"]["haupt_sedlan"] is None
    assert "results in" in capsys.readouterr().out


def test_rig_command_bad_spec_exits_2(write, tmp_path, capsys):
    spec = write("spec.yaml", SPEC.replace("amplitude: 10 mm", "amplitude: 10 kg"))
    assert main(["rig", str(spec), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert f"{spec}:4: rig.amplitude: expected a length" in err
    assert not (tmp_path / "out").exists()


def test_rig_jobs_must_be_positive(write, tmp_path, capsys):
    spec = write("spec.yaml", SPEC)
    assert main(["rig", str(spec), "-o", str(tmp_path / "out"), "-j", "0"]) == 2
    assert "-j/--jobs" in capsys.readouterr().err


@pytest.mark.parametrize("example", sorted((ROOT / "examples").glob("airspring_*.yaml")), ids=lambda p: p.name)
def test_examples_validate(example, capsys):
    assert main(["validate", str(example)]) == 0


def test_failed_test_is_reported_and_results_kept(write, tmp_path, capsys, monkeypatch):
    import railsim.jobs.rig as rig_job

    real_run_rig = rig_job.run_rig

    def failing_at_6_hz(parameters, frequency, settings):
        if frequency == 6.0 and parameters.haupt_sedlan is None:
            raise RuntimeError("rig simulation failed at 6.0 Hz")
        return real_run_rig(parameters, frequency, settings)

    monkeypatch.setattr(rig_job, "run_rig", failing_at_6_hz)
    spec = write("spec.yaml", SPEC)
    out = tmp_path / "out"
    assert main(["rig", str(spec), "-o", str(out), "-j", "1", "--no-progress"]) == 1
    err = capsys.readouterr().err
    assert "pneumatic at 6 Hz failed" in err and "incomplete" in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["complete"] is False and summary["failed_tests"][0]["frequency_hz"] == 6.0
    with open(out / "rig.csv", newline="") as stream:
        assert len(list(csv.reader(stream))) == 1 + 3  # the three tests that ran are kept


def test_help_lists_commands(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--help"])
    out = capsys.readouterr().out
    assert exit_info.value.code == 0 and "validate" in out and "rig" in out


# ------------------------------------------------------------------ hostile input, stopped at the mechanism


RIG_HEAD = f"""
air_spring:
  extends: {ROOT}/vehicles/airsprings/irico_dmu_identified.yaml
"""


@pytest.mark.parametrize("rig, expected", [
    ("{amplitude: 10 mm, frequencies: []}", "rig: frequencies: give at least one frequency"),
    ("{amplitude: 10 mm, frequencies: [1 MHz]}", "rig.frequencies: entry 1: expected a frequency in (0, 200] Hz"),
    ("{amplitude: 10 mm, frequencies: {start: 1 Hz, stop: 1 MHz, step: 1 Hz}}", "rig.frequencies.stop: expected a "
                                                                                 "value <= 200"),
    ("{amplitude: 10 mm, frequencies: [150 Hz], settle_time: 600 s}", "would take 27001200 time steps"),
    ("{amplitude: 10 mm, frequencies: [5 Hz], newton_tolerance: 0.5}", "rig.newton_tolerance: expected a value <= "),
])
def test_rig_hostile_settings_exit_2(write, tmp_path, capsys, rig, expected):
    spec = write("spec.yaml", f"rig: {rig}" + RIG_HEAD)
    assert main(["rig", str(spec), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{spec}:1: " in err and expected in err, err
    assert not (tmp_path / "out").exists()


def test_rig_zero_air_mass_exit_2(write, tmp_path, capsys):
    # M = 0 with K_vz > 0 has no equation of motion for w_s (eq. 3): the schema refuses it (no reservoir
    # means K_vz = C_z = 0 as well)
    spec = write("spec.yaml", f"""
        rig: {{amplitude: 10 mm, frequencies: [5 Hz]}}
        air_spring:
          extends: {ROOT}/vehicles/airsprings/irico_dmu_identified.yaml
          vertical: {{lumped: {{air_mass: 0 kg}}}}
        """)
    assert main(["rig", str(spec), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "air_spring.vertical.lumped: air_mass 0 means no reservoir" in err, err
    # and without the reservoir's parameters it is a plain spring, which runs
    spec.write_text(spec.read_text().replace("air_mass: 0 kg}", "air_mass: 0 kg, volume_stiffness: 0, "
                                                                  "orifice_damping: 0}"))
    assert main(["rig", str(spec), "-o", str(tmp_path / "out"), "--no-progress"]) == 0


def test_rig_infinite_loss_coefficient_exit_2(write, tmp_path, capsys):
    spec = write("spec.yaml", f"""
        rig: {{amplitude: 10 mm, frequencies: [5 Hz]}}
        air_spring:
          extends: {ROOT}/vehicles/airsprings/irico_dmu_physical.yaml
          vertical: {{physical: {{loss_coefficient: .inf}}}}
        """)
    assert main(["rig", str(spec), "-o", str(tmp_path / "out")]) == 2
    assert "air_spring.vertical.physical.loss_coefficient: expected a finite number" in capsys.readouterr().err


def test_rig_unresolved_air_mass_exit_2_before_running(write, tmp_path, capsys):
    # 20 steps per cycle and a near-zero air mass: the step is far longer than the air mass's time scale; the
    # generalised-alpha solver then fails or returns K_dyn ~ 1e26 N/m at -157 deg (measured), so the rig refuses
    spec = write("spec.yaml", f"""
        rig: {{amplitude: 10 mm, frequencies: [1 Hz, 20 Hz], steps_per_cycle: 20}}
        air_spring:
          extends: {ROOT}/vehicles/airsprings/irico_dmu_identified.yaml
          vertical: {{lumped: {{air_mass: 1 g}}}}
        """)
    assert main(["rig", str(spec), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{spec}:1: rig: variant base: at 1 Hz a step of 1/20 cycle is" in err
    assert "it needs steps_per_cycle >=" in err and not (tmp_path / "out").exists()


def test_rig_flags_an_unphysical_result(identified, monkeypatch):
    # the second line of defence: with the resolution check lifted, the same test returns garbage, which
    # run_rig refuses as unphysical (a passive spring's loss angle lies in 0..180 deg)
    from dataclasses import replace

    import railsim.airspring.rig as rig

    monkeypatch.setattr(rig, "RESOLUTION_LIMIT", float("inf"))
    with pytest.raises(RuntimeError, match="unphysical result at 20 Hz|rig simulation failed at 20 Hz"):
        rig.run_rig(replace(identified, air_mass=1e-3), 20.0,
                    rig.RigSettings(amplitude=0.01, steps_per_cycle=20, newton_tolerance=1e-6))


def test_rig_whose_every_test_fails_reports_incomplete(write, tmp_path, capsys, monkeypatch):
    import railsim.jobs.rig as rig_job

    def always_failing(parameters, frequency, settings):
        raise RuntimeError(f"rig simulation failed at {frequency:g} Hz")

    monkeypatch.setattr(rig_job, "run_rig", always_failing)
    spec = write("spec.yaml", SPEC)
    out = tmp_path / "out"
    assert main(["rig", str(spec), "-o", str(out), "--no-progress"]) == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err and "6 test(s) failed" in err  # 2 variants x 2 frequencies + 2 loops
    summary = json.loads((out / "summary.json").read_text())
    assert summary["complete"] is False and len(summary["failed_tests"]) == 6 and summary["variants"] == {}
    with open(out / "rig.csv", newline="") as stream:
        assert len(list(csv.reader(stream))) == 1  # the header only


def test_rig_preload_against_a_stated_pressure(write, tmp_path, capsys):
    # Table 1's 3.806 bar read as absolute carries (p0 - p_a) A_e = 2.79275 bar x 0.291 m^2 = 81.27 kN;
    # the paper's 109.8 kN test load is 35 % more: refused, naming the key
    spec = write("spec.yaml", f"""
        rig: {{preload: 109.8 kN, amplitude: 10 mm, frequencies: [2 Hz, 5 Hz], measure_cycles: 2}}
        air_spring:
          extends: {ROOT}/vehicles/airsprings/irico_dmu_physical.yaml
        """)
    assert main(["rig", str(spec), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert f"{spec}:1: rig.preload: 109.8 kN does not match" in err and "81.27 kN" in err
    # without a preload the rig loads the spring with what its pressure carries
    spec.write_text(spec.read_text().replace("preload: 109.8 kN, ", ""))
    assert main(["rig", str(spec), "-o", str(tmp_path / "out"), "--no-progress"]) == 0
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["preload_n"]["base"] == pytest.approx(2.79275e5 * 0.291, rel=1e-9)
