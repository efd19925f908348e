"""The moving track model: the beam-on-elastic-foundation lumping, its YAML, the P2 resonance in a run."""

import math

import numpy as np
import pytest
from scipy import signal

from railsim.cli import main
from railsim.config.schema import TrackInput
from railsim.track.model import TrackLumped, lumped_track, p2_frequency, series
from tests.conftest import ROOT


def test_series_kelvin_elements():
    # two equal springs in series halve; the low-frequency damping of (k, c) + (k, c) in series is c/2,
    # and a rigid second element (k2 -> inf) leaves the first
    assert series(2.0, 4.0, 2.0, 4.0) == pytest.approx((1.0, 2.0))
    assert series(3.0, 5.0, 1e12, 7.0) == pytest.approx((3.0, 5.0), rel=1e-9)


def test_lumped_track_by_hand():
    # Zhai et al. 2004's pad 65 MN/m + ballast 137.75 MN/m in series: 44.16 MN/m per support; over 0.6 m
    # k_f = 73.6 MN/m^2; 60E1 EI = 6.380 MN m^2 gives beta = (k_f / 4 EI)^(1/4) = 1.3033 1/m;
    # Hetenyi's point stiffness 2 k_f / beta = 112.9 MN/m; Rayleigh mass 1.5 (60.21 + 125.5/0.6) / beta
    track = TrackInput(length=100).structure.lumped()
    k_support = 65e6 * 137.75e6 / (65e6 + 137.75e6)
    modulus = k_support / 0.6
    beta = (modulus / (4 * 6.380e6)) ** 0.25
    assert beta == pytest.approx(1.3033, abs=1e-3)
    assert track.vertical_stiffness == pytest.approx(2 * modulus / beta, rel=1e-9)
    assert track.vertical_stiffness == pytest.approx(112.9e6, rel=1e-3)
    assert track.mass == pytest.approx(1.5 * (60.21 + 125.5 / 0.6) / beta, rel=1e-9)
    c_support = (75e3 * 137.75e6**2 + 58.8e3 * 65e6**2) / (65e6 + 137.75e6) ** 2
    assert track.vertical_damping == pytest.approx(1.5 * c_support / 0.6 / beta, rel=1e-9)
    # Hetenyi: the point load's deflection w0 = P beta / (2 k_f); a stiffer rail spreads the load further
    stiff = lumped_track(65e6, 75e3, 137.75e6, 58.8e3, 125.5, 0.6, 60.21, 4 * 6.380e6, 50e6, 6e4)
    assert stiff.vertical_stiffness == pytest.approx(track.vertical_stiffness * 4 ** 0.25, rel=1e-9)


def test_p2_frequency_two_mass_limits():
    # a very stiff contact spring: the wheel and the rail move together on the track spring
    track = TrackLumped(mass=300.0, lateral_stiffness=5e7, lateral_damping=0.0, vertical_stiffness=1e8,
                        vertical_damping=0.0)
    assert p2_frequency(700.0, track, 1e14) == pytest.approx(math.sqrt(1e8 / 1000.0) / (2 * math.pi), rel=1e-6)
    # the IRICo car's unsprung mass per wheel (half a 1.5 t wheelset) on Zhai's track: 40-100 Hz
    assert 40.0 < p2_frequency(750.0, TrackInput(length=100).structure.lumped(), 1.6e9) < 100.0


@pytest.mark.parametrize("setting, message", [
    ("scenario.track.structure.sleeper_mass=-125 kg", "sleeper_mass"),
    ("scenario.track.structure.ballast_damping=58 MN/m", "ballast_damping"),
    ("scenario.track.structure.model=elastic", "model"),
])
def test_bad_track_structure_is_one_line_naming_the_key(setting, message, capsys):
    assert main(["validate", str(ROOT / "examples" / "irico_dmu_tangent_fra5.yaml"), "--set", setting]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1 and "Traceback" not in err


def p2_of_the_car(scenario):
    """The IRICo car standing on ideal track with the default track masses: wheelset 1 struck downwards
    (0.05 m/s); the frequency (Hz) and the decay of its bounce relative to the car, and the two-mass estimate."""
    import exudyn as exu
    import exudyn.itemInterface as ii

    from railsim.config import build
    from railsim.exudyn_settings import solver_settings
    from railsim.vehicle.assembly import build_vehicle

    params = build.vehicle_parameters(scenario.vehicle)
    contact = build.contact_model(scenario.vehicle)
    track = scenario.track.structure.lumped()
    model = build_vehicle(params, contact, build.contact_parameters(scenario.vehicle), scenario.speed, None, True,
                          track=track)
    mbs = model.mbs
    node = model.wheelsets[0]["node"]
    velocity = list(mbs.GetNodeParameter(node, "initialVelocities"))
    mbs.SetNodeParameter(node, "initialVelocities", velocity[:2] + [-0.05] + velocity[3:])
    sensor = mbs.AddSensor(ii.SensorNode(nodeNumber=node, outputVariableType=exu.OutputVariableType.Position,
                                         storeInternal=True, writeToFile=False))
    mbs.Assemble()
    assert mbs.SolveDynamic(solver_settings(0.25, 1000, 2.5e-4), solverType=exu.DynamicSolverType.RK44)
    data = mbs.GetSensorStoredData(sensor)
    t, z = data[:, 0], data[:, 3] - data[0, 3]
    crossings = t[1:][np.diff(np.sign(z - np.mean(z[len(z) // 2:]))) != 0]
    frequency = 1.0 / (2.0 * np.mean(np.diff(crossings[:6])))
    load = params.static_wheel_load()
    hertz = 1.5 * load / (load / contact.centred_tread()["hertz_k"]) ** (2 / 3)
    return frequency, p2_frequency(0.5 * params.wheelset.mass, track, hertz)


@pytest.mark.slow
def test_p2_resonance_of_the_reference_car_in_the_usual_range():
    # the wheelset bouncing with the rail mass on the track (P2): 40-100 Hz is the usual range (e.g.
    # Jenkins et al., Railway Engineering and Control 1974, for the P2 force); the two-mass estimate
    # (wheel on the linearised Hertz spring on the rail mass) within 15 % of the struck car
    from railsim.config import load_variants

    (variant,) = load_variants(ROOT / "examples" / "irico_dmu_tangent_fra5.yaml")
    measured, estimate = p2_of_the_car(variant.spec.scenario)
    assert 40.0 < measured < 100.0
    assert measured == pytest.approx(estimate, rel=0.15)


@pytest.mark.slow
def test_run_has_no_wheel_lift_and_no_ringing(tmp_path):
    # the reference car at 120 km/h on FRA 5 with the default track, Q at 1 kHz: the wheels never lift
    # and there is no 200 Hz-class ringing (the r.m.s. of Q above 150 Hz is under 1 % of the static load)
    from railsim.results import read_timeseries

    out = tmp_path / "run"
    assert main(["run", str(ROOT / "examples" / "irico_dmu_tangent_fra5.yaml"), "-o", str(out), "--no-progress",
                 "--set", "scenario.duration=8 s", "--set", "scenario.output.sample_rate=1000 Hz",
                 "--set", "scenario.output.channels=[\"wheelset*_Q_n\"]"]) == 0
    channels, _ = read_timeseries(out / "timeseries.h5")
    loads = [channels[k] for k in channels if k.endswith("_Q_n")]
    assert len(loads) == 8 and min(np.min(q) for q in loads) > 0.0
    high = signal.sosfilt(signal.butter(4, 150.0, "high", fs=1000.0, output="sos"), channels["wheelset1_left_Q_n"])
    assert np.sqrt(np.mean(high[1000:] ** 2)) < 0.01 * 69e3
