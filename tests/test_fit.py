"""`railsim fit`: the compiled rig it fits on, parameter recovery, outputs, and bad data."""

import csv
import json
from dataclasses import replace

import numpy as np
import pytest

from railsim.airspring import compiled_rig, model
from railsim.airspring.compiled_rig import HarmonicSettings
from railsim.airspring.fit import DataError, read_measured
from railsim.airspring.rig import RigSettings, run_rig
from railsim.cli import main
from railsim.config import load_variants
from tests.conftest import ROOT

IDENTIFIED = ROOT / "vehicles" / "airsprings" / "irico_dmu_identified.yaml"
HEADER = "amplitude_m,frequency_hz,dynamic_stiffness_n_per_m,loss_angle_deg"


def _write_csv(path, header, rows):
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(header)
        writer.writerows(rows)
    return path


# ------------------------------------------------------------------ the compiled rig against the Exudyn rig


@pytest.mark.parametrize("frequency", [0.5, 3.0, 5.5, 12.0, 20.0])
def test_compiled_rig_matches_exudyn_rig(identified, frequency):
    # two integrators of the same equations (RK4 on the compiled kernel; generalised-alpha on the connector).
    # The Exudyn rig at its defaults is within 0.005 % and 0.002 deg of converged (docs); measured here the
    # two differ by < 0.002 %, 0.001 deg, so 0.02 % and 0.005 deg leave room for the rig's own error only
    settings = RigSettings(amplitude=0.01, preload=109.8e3, settle_time=1.5)
    k_exudyn, phi_exudyn = run_rig(identified, frequency, settings).dynamic_stiffness_and_loss_angle()
    k, phi, periodicity = compiled_rig.harmonic_test(identified, 0.01, frequency, "vertical", HarmonicSettings())
    assert k == pytest.approx(k_exudyn, rel=2e-4)
    assert phi == pytest.approx(phi_exudyn, abs=5e-3)
    assert periodicity < 1e-4


def test_compiled_rig_lateral_matches_exudyn_rig(identified):
    settings = RigSettings(amplitude=0.02, direction="lateral", settle_time=1.5)
    for frequency in (0.5, 2.0, 10.0):
        k_exudyn, phi_exudyn = run_rig(identified, frequency, settings).dynamic_stiffness_and_loss_angle()
        k, phi, _ = compiled_rig.harmonic_test(identified, 0.02, frequency, "lateral", HarmonicSettings())
        assert k == pytest.approx(k_exudyn, rel=2e-4) and phi == pytest.approx(phi_exudyn, abs=5e-3)


def test_compiled_rig_is_converged_in_its_step(identified):
    # four times the steps change K_dyn by < 1e-5 and the loss angle by < 1e-4 deg (RK4 at >= 200 steps/cycle)
    for frequency in (0.5, 5.5, 20.0):
        base = compiled_rig.harmonic_test(identified, 0.005, frequency)
        fine = compiled_rig.harmonic_test(identified, 0.005, frequency,
                                          settings=HarmonicSettings(min_steps_per_cycle=800))
        assert base[0] == pytest.approx(fine[0], rel=1e-5) and base[1] == pytest.approx(fine[1], abs=1e-4)


def test_compiled_rig_linear_model_matches_closed_form(identified):
    linear = replace(identified, orifice_exponent=1.0, orifice_damping=2.0e4, haupt_sedlan=None)
    for frequency in (0.5, 4.0, 7.0, 15.0):
        k, phi, _ = compiled_rig.harmonic_test(linear, 0.01, frequency)
        exact = model.linear_complex_stiffness(frequency, linear)
        assert k == pytest.approx(abs(exact), rel=1e-6)
        assert phi == pytest.approx(np.degrees(np.angle(exact)), abs=1e-5)


def test_driven_force_of_a_sine_matches_harmonic_test(identified):
    # the time-series integrator (linear between samples) against the sine integrator, first harmonics
    frequency, amplitude, samples, cycles = 2.0, 0.01, 400, 10
    t = np.arange(cycles * samples) / (samples * frequency)
    z = amplitude * np.sin(2 * np.pi * frequency * t)
    force = compiled_rig.driven_force(identified, t, z, "vertical")
    window = slice(6 * samples, None)
    k, phi = model.dynamic_stiffness_and_loss_angle(t[window], force[window], z[window], frequency)
    k_ref, phi_ref, _ = compiled_rig.harmonic_test(identified, amplitude, frequency)
    assert k == pytest.approx(k_ref, rel=1e-4) and phi == pytest.approx(phi_ref, abs=0.01)


# ------------------------------------------------------------------ recovery


FIT_SPEC = f"""
description: synthetic three-amplitude test
air_spring:
  extends: {IDENTIFIED}
fit:
  free:
    vertical.lumped.air_mass:          {{start: 140 kg,   min: 10 kg,    max: 1000 kg}}
    vertical.lumped.elastic_stiffness: {{start: 330 N/mm, min: 50 N/mm,  max: 2000 N/mm}}
    vertical.lumped.volume_stiffness:  {{start: 260 N/mm, min: 20 N/mm,  max: 2000 N/mm}}
    vertical.lumped.orifice_damping:   {{start: 8000,     min: 100,      max: 100000}}
    haupt_sedlan.stiffness:            {{start: 70 kN/m,  min: 1 kN/m,   max: 1000 kN/m}}
"""
TRUE = {"vertical.lumped.air_mass": 198.385, "vertical.lumped.elastic_stiffness": 461.629e3,
        "vertical.lumped.volume_stiffness": 351.185e3, "vertical.lumped.orifice_damping": 11.508e3,
        "haupt_sedlan.stiffness": 96e3}  # seed paper, Figs. 13-14 captions


def _synthetic_csv(path, identified, seed=4):
    # three amplitudes x 20 frequencies from the known (paper) parameters, 1 % Gaussian noise on K and phi
    amplitudes, frequencies = [0.001, 0.005, 0.02], np.arange(0.5, 20.0, 1.0)
    rng = np.random.default_rng(seed)
    rows = []
    for amplitude in amplitudes:
        for frequency in frequencies:
            k, phi, _ = compiled_rig.harmonic_test(identified, amplitude, float(frequency))
            rows.append((amplitude, float(frequency), k * (1 + 0.01 * rng.standard_normal()),
                         phi * (1 + 0.01 * rng.standard_normal()), "vertical"))
    return _write_csv(path, HEADER.split(",") + ["direction"], rows)


@pytest.mark.slow
def test_fit_recovers_synthetic_parameters_within_5_percent(write, tmp_path, identified, capsys):
    # five free parameters from starts 20-30 % off; the standard errors are 0.2-1.8 %, so 5 % is about 3 sigma.
    # (c_h and zeta of the Haupt & Sedlan element are held: with 1 % noise K_dyn/phi data determine them to
    # 9-19 % and > 100 % only, docs/airspring.md section 6.)
    data = _synthetic_csv(tmp_path / "measured.csv", identified)
    spec = write("fit.yaml", FIT_SPEC)
    out = tmp_path / "fit"
    assert main(["fit", str(spec), "--data", str(data), "-o", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["converged"] is True
    for key, value in TRUE.items():
        assert summary["parameters"][key] == pytest.approx(value, rel=0.05), key
        assert 0 < summary["standard_errors"][key] < 0.03 * value, key
    # the residuals are the noise: 1 % in K_dyn; 1 % of phi (0.02-0.7 deg) in the loss angle
    assert 0.6 < summary["rms_stiffness_error_percent"] < 1.4
    assert summary["correlations"]["vertical.lumped.air_mass"]["vertical.lumped.air_mass"] == pytest.approx(1.0)
    for name in ("fit.png", "fit.csv", "fitted_air_spring.yaml", "spec.resolved.yaml"):
        assert (out / name).stat().st_size > 0
    assert "vertical.lumped.air_mass" in capsys.readouterr().out


@pytest.mark.slow
def test_fit_reproduces_the_paper_parameters_from_railsim_rig_output(write, tmp_path):
    # the paper's workflow (section 4): an EN 13597 test at 109.8 kN and +-10 mm, 0.5-10 Hz, and the pneumatic
    # parameters identified from it. The "test" is railsim's Exudyn rig of the identified set (defaults:
    # within 0.005 % and 0.002 deg of converged); fitting M, K_ez, K_vz, C_z on the compiled rig must return
    # the paper's values. Measured: within 0.01 %; 0.1 % allows for the rig's error.
    rig_spec = write("rig.yaml", f"""
        rig:
          preload: 109.8 kN
          amplitude: 10 mm
          frequencies: {{start: 0.5 Hz, stop: 10 Hz, step: 0.5 Hz}}
          settle_time: 1.5 s
        air_spring:
          extends: {IDENTIFIED}
        """)
    assert main(["rig", str(rig_spec), "-o", str(tmp_path / "rig"), "-j", "2", "--no-progress"]) == 0
    fit_spec = write("fit.yaml", (ROOT / "examples" / "airspring_fit_paper.yaml").read_text()
                     .replace("../vehicles", str(ROOT / "vehicles")).replace("  variant: full", "  variant: base"))
    out = tmp_path / "fit"
    assert main(["fit", str(fit_spec), "--data", str(tmp_path / "rig" / "rig.csv"), "-o", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    for key in ("vertical.lumped.air_mass", "vertical.lumped.elastic_stiffness", "vertical.lumped.volume_stiffness",
                "vertical.lumped.orifice_damping"):
        assert summary["parameters"][key] == pytest.approx(TRUE[key], rel=1e-3), key
    assert summary["converged"] and summary["rms_loss_angle_error_deg"] < 0.01


LOOP_SPEC = f"""
air_spring:
  extends: {IDENTIFIED}
fit:
  direction: lateral
  settle_time: 2 s
  free:
    horizontal.elastic_stiffness: {{start: 120 kN/m, min: 10 kN/m, max: 1000 kN/m}}
    horizontal.maxwell_stiffness: {{start: 60 kN/m, min: 1 kN/m, max: 1000 kN/m}}
    horizontal.maxwell_damping: {{start: 1.5 kN*s/m, min: 0.01 kN*s/m, max: 100 kN*s/m}}
"""


def _loop_csv(path, identified, displacement, t):
    force = compiled_rig.driven_force(identified, t, displacement, "lateral")
    rng = np.random.default_rng(3)
    force = force + 0.01 * np.std(force) * rng.standard_normal(len(t))  # 1 % noise
    return _write_csv(path, ["time_s", "displacement_m", "force_n"], zip(t, displacement, force))


def test_loop_at_one_frequency_cannot_separate_the_maxwell_element(write, tmp_path, identified, capsys):
    # at 1 Hz (paper Fig. 15) the Maxwell element K_vy + C_y (corner K_vy / (2 pi C_y) = 11.8 Hz) is nearly a
    # pure damper: one loop does not determine K_ey, K_vy and C_y together. The fit says so and exits 1.
    t = np.arange(0, 6.0, 0.005)
    data = _loop_csv(tmp_path / "loop.csv", identified, 0.02 * np.sin(2 * np.pi * t), t)
    out = tmp_path / "fit"
    assert main(["fit", str(write("fit.yaml", LOOP_SPEC)), "--data", str(data), "-o", str(out)]) == 1
    assert "do not determine all free parameters" in capsys.readouterr().err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["converged"] is False and summary["standard_errors"]["horizontal.maxwell_stiffness"] is None


def test_fitted_file_extends_and_loop_fit(write, tmp_path, identified):
    # a lateral record with the paper's 1 Hz +-20 mm loop (Fig. 15) plus +-3 mm at 12 Hz, near the Maxwell
    # element's corner, 1 % noise: K_ey, K_vy and C_y recovered within 5 %
    t = np.arange(0, 6.0, 0.002)
    w = 0.02 * np.sin(2 * np.pi * t) + 0.003 * np.sin(2 * np.pi * 12.0 * t)
    data = _loop_csv(tmp_path / "loop.csv", identified, w, t)
    out = tmp_path / "fit"
    assert main(["fit", str(write("fit.yaml", LOOP_SPEC)), "--data", str(data), "-o", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["kind"] == "force_displacement" and summary["converged"]
    truth = {"horizontal.elastic_stiffness": 154e3, "horizontal.maxwell_stiffness": 82.26e3,
             "horizontal.maxwell_damping": 1.109e3}  # Fig. 15 caption
    for key, value in truth.items():
        assert summary["parameters"][key] == pytest.approx(value, rel=0.05), key
    # the fitted file is an air-spring file: a rig spec extends it and gets the fitted values
    rig = write("rig.yaml", f"""
        rig: {{amplitude: 10 mm, frequencies: [1 Hz]}}
        air_spring: {{extends: {out / 'fitted_air_spring.yaml'}}}
        """)
    (variant,) = load_variants(rig)
    assert variant.spec.air_spring.parameters().maxwell_damping_h == pytest.approx(
        summary["parameters"]["horizontal.maxwell_damping"], rel=1e-12)


# ------------------------------------------------------------------ bad data and specs


GOOD_ROWS = [(0.01, 1.0, 5.4e5, 3.2), (0.01, 5.0, 6.9e5, 38.0), (0.01, 10.0, 1.1e6, 8.0)]


@pytest.mark.parametrize("header, rows, expected", [
    ("amplitude_m,frequency_hz,loss_angle_deg", [(0.01, 1.0, 3.0)], "missing column dynamic_stiffness_n_per_m"),
    (HEADER, [(0.01, 1.0, 5e5, 3.0), (0.01, 2.0, "nan", 3.0)], "row 3: column dynamic_stiffness_n_per_m: NaN"),
    (HEADER, [(0.01, 5.0, 5e5, 3.0), (0.02, 5.0, 6e5, 4.0)], "column frequency_hz: every row is at 5 Hz"),
    (HEADER, GOOD_ROWS + [(0.01, 12.0, -3e5, 3.0)], "row 5: column dynamic_stiffness_n_per_m: expected a dynamic "
                                                    "stiffness > 0"),
    (HEADER, GOOD_ROWS + [(0.01, 12.0, 3e5, 180.0)],
     "row 5: column loss_angle_deg: expected a loss angle in (-90, 180)"),
    (HEADER, GOOD_ROWS + [(0.01, 12.0, 3e5, -90.0)], "row 5: column loss_angle_deg"),
    (HEADER, GOOD_ROWS + [(0.01, "twelve", 3e5, 5.0)], "row 5: column frequency_hz: expected a number, got 'twelve'"),
    (HEADER + ",direction", [r + ("vertical",) for r in GOOD_ROWS[:2]] + [GOOD_ROWS[2] + ("up",)],
     "row 4: column direction: expected one of vertical, lateral, longitudinal"),
    ("time_s,displacement_m,force_n", [(0.01 * i, 0.001, 5.0) for i in range(30)],
     "column displacement_m: the displacement never changes"),
    ("time_s,displacement_m,force_n", [(0.01 * (i % 20), 0.001 * i, 5.0) for i in range(30)],
     "row 22: column time_s: time must increase"),
])
def test_bad_data_one_line_exit_2(write, tmp_path, capsys, header, rows, expected):
    data = _write_csv(tmp_path / "bad.csv", header.split(","), rows)
    spec = write("fit.yaml", FIT_SPEC)
    assert main(["fit", str(spec), "--data", str(data), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{data}: " in err and expected in err, err
    assert not (tmp_path / "out").exists()


def test_reader_takes_rig_output_with_a_variant_column(tmp_path):
    rows = [("full", 1.0, 5.4e5, 3.2, 0.01, "vertical"), ("full", 2.0, 5.2e5, 5.0, 0.01, "vertical"),
            ("pneumatic", 1.0, 4.4e5, 1.0, 0.01, "vertical")]
    path = _write_csv(tmp_path / "rig.csv", ["variant", "frequency_hz", "dynamic_stiffness_n_per_m", "loss_angle_deg",
                                             "amplitude_m", "direction"], rows)
    with pytest.raises(DataError, match="several variants"):
        read_measured(path)
    data = read_measured(path, variant="full")
    assert list(data.frequency) == [1.0, 2.0] and data.direction == ("vertical", "vertical")
    with pytest.raises(DataError, match="no rows of variant 'x'"):
        read_measured(path, variant="x")


@pytest.mark.parametrize("change, expected", [
    (("vertical.lumped.air_mass:", "vertical.lumped.airmass:"), "fit.free.vertical.lumped.airmass: not a numeric "
                                                                "parameter"),
    (("{start: 140 kg,", "{start: 1400 kg,"), "start 1400 lies outside [min, max]"),
    (("min: 10 kg,", "min: 10 m,"), "fit.free.vertical.lumped.air_mass.min: '10 m'"),
])
def test_bad_free_parameters_exit_2(write, tmp_path, capsys, change, expected, identified):
    data = _synthetic_csv(tmp_path / "measured.csv", identified)
    spec = write("fit.yaml", FIT_SPEC.replace(*change))
    assert main(["fit", str(spec), "--data", str(data), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(spec) in err and expected in err, err
