"""Suspension elements placed by the description (vehicle.elements, issue 15): between two named bodies at
their attachment points, of the existing kinds (LINEAR, TABLE_DAMPER, MAXWELL); the same force in the
compiled kernel and on the readable path, and by hand; their channels; their effect on the modes; bad input
one line naming the file and key, exit 2."""

import exudyn as exu
import numpy as np
import pytest

from railsim.cli import main
from railsim.config import build, load_variants
from railsim.modes import vehicle_modes
from railsim.outputs import model_channels
from railsim.vehicle import elements as el
from tests.conftest import ROOT
from tests.test_vehicle_compiled import _run
from tests.test_vehicle_layout import VEHICLES, accelerations, built, vehicle

BASE = VEHICLES / "irico_dmu.yaml"
EXTRA = """
vehicle:
  extends: {base}#vehicle
  elements:
{elements}
"""
LATERAL = """
    - name: extra_lateral_damper
      between: [bogie1, carbody]
      at: [[0 m, 0.5 m, 0.3 m], [9.5 m, 0.5 m, -0.6 m]]
      direction: y
      damping: 20 kN*s/m
    - name: extra_table_damper
      between: [bogie2, carbody]
      at: [[0 m, -0.5 m, 0.3 m], [-9.5 m, -0.5 m, -0.6 m]]
      direction: y
      force_velocity: {velocity: [0 m/s, 0.1 m/s, 0.3 m/s], force: [0 N, 2 kN, 3 kN]}
      series_stiffness: 5 MN/m
"""


def described(write, elements: str, name: str = "extra.yaml"):
    return write(name, EXTRA.format(base=BASE, elements=elements))


@pytest.fixture(scope="module")
def fra5():
    (variant,) = load_variants(ROOT / "examples" / "irico_dmu_tangent_fra5.yaml")
    return variant.spec.scenario


def _hand_force(model, element, damping):
    """c times the relative velocity of the two marker points along the joint's y axis (body 0's frame)."""
    mbs = model.mbs
    points = []
    for body, local in ((element.body0, element.local0), (element.body1, element.local1)):
        node = body["node"]
        rotation = np.asarray(mbs.GetNodeOutput(node, exu.OutputVariableType.RotationMatrix)).reshape(3, 3)
        v = np.asarray(mbs.GetNodeOutput(node, exu.OutputVariableType.Velocity))
        w = np.asarray(mbs.GetNodeOutput(node, exu.OutputVariableType.AngularVelocity))
        points.append((rotation, v + np.cross(w, rotation @ np.asarray(local))))
    (r0, v0), (_, v1) = points
    return damping * (r0.T @ (v1 - v0))[1]


def test_a_described_damper_is_the_same_force_compiled_readable_and_by_hand(fra5, write):
    spec = vehicle(described(write, LATERAL))
    params = build.vehicle_parameters(spec)
    fast, a, _, _, others_a = _run(fra5, True, params=params)
    slow, b, _, _, others_b = _run(fra5, False, params=params)
    kinds = {e.name: e.kind for e in fast.suspension}
    # appended after the standard suspension, as LINEAR (a damper) and MAXWELL (a table damper with bushes)
    assert [e.name for e in fast.suspension][-2:] == ["extra_lateral_damper", "extra_table_damper"]
    assert kinds["extra_lateral_damper"] == el.LINEAR and kinds["extra_table_damper"] == el.MAXWELL
    assert np.max(np.abs(a - b)) < 1e-9  # the same motion to round-off, 1 s over FRA 5 track
    for name in ("extra_lateral_damper", "extra_table_damper"):
        assert abs(others_a[name][1]) > 1.0, name  # the dampers work
        assert others_a[name][1] == pytest.approx(others_b[name][1], rel=1e-6, abs=1e-6), name
    # by hand on the readable path: c times the relative lateral velocity of the attachment points
    element = next(e for e in slow.suspension if e.name == "extra_lateral_damper")
    assert others_b["extra_lateral_damper"][1] == pytest.approx(_hand_force(slow, element, 20e3), rel=1e-9)
    # its channels come from the catalogue, as every element's
    assert {"extra_lateral_damper_force_y_n", "extra_lateral_damper_displacement_y_m",
            "extra_table_damper_force_y_n"} <= set(model_channels(fast))


def _bounce(path):
    found, _, _ = vehicle_modes(vehicle(path), 120 / 3.6)
    return next(m for m in found if m.name == "carbody bounce")


def test_a_described_vertical_damper_raises_the_carbody_bounce_damping(write):
    before = _bounce(BASE)
    after = _bounce(described(write, """
    - name: bogie1_extra_vertical_damper
      between: [bogie1, carbody]
      at: [[0 m, 0 m, 0.3 m], [9.5 m, 0 m, -0.6 m]]
      direction: z
      damping: 20 kN*s/m
    - name: bogie2_extra_vertical_damper
      between: [bogie2, carbody]
      at: [[0 m, 0 m, 0.3 m], [-9.5 m, 0 m, -0.6 m]]
      direction: z
      damping: 20 kN*s/m
"""))
    # docs/vehicle.md, "Secondary vertical dampers": 14.3 % with the four vertical dampers (30 kN s/m each,
    # linearised), 1.41 % without them
    assert before.damping_ratio == pytest.approx(0.143, abs=0.001)
    # the two extra 20 kN s/m add 40/120 of what the four give: (14.3 - 1.41) % / 3 = 4.30 %; measured 4.31 %
    # (to 18.6 %), the frequency 0.998 -> 1.006 Hz
    assert after.damping_ratio - before.damping_ratio == pytest.approx((0.143 - 0.0141) / 3, rel=0.05)
    assert after.frequency_hz == pytest.approx(before.frequency_hz, rel=0.02)


def test_elements_on_a_three_bogie_car_start_unloaded(write):
    # bogie3 exists on the three-bogie layout; a spring-damper from the rear bogie to its last wheelset's axle
    # and one from the centre bogie to the carbody start at their design lengths: no force, the car settled
    path = write("three.yaml", EXTRA.format(base=VEHICLES / "irico_dmu_three_bogie.yaml", elements="""
    - name: axle_spring
      between: [bogie3, wheelset6]
      at: [[-1.25 m, 0.8 m, 0.2 m], [0 m, 0.8 m, 0 m]]
      direction: z
      stiffness: 1 MN/m
      damping: 5 kN*s/m
    - name: centre_lateral_damper
      between: [bogie2, carbody]
      at: [[0.5 m, 0 m, 0.3 m], [0 m, 0 m, -0.6 m]]
      direction: x
      damping: 50 kN*s/m
      series_stiffness: 5 MN/m
"""))
    params, model = built(vehicle(path))
    assert [e.name for e in model.suspension][-2:] == ["axle_spring", "centre_lateral_damper"]
    spring = model.suspension[-2]
    assert spring.body0 is model.bogies[2] and spring.body1 is model.wheelsets[5]
    model.mbs.Assemble()
    model.compiled.evaluate_now(model.mbs)
    last = model.compiled.latest_elements[-2:, 0:3]
    assert np.max(np.abs(last)) < 1e-6  # N: unloaded at the design position (measured 0)
    start = accelerations(model)
    for body in ["carbody", "bogie1", "bogie2", "bogie3"]:
        assert np.max(np.abs(start[body])) < 1e-9, body  # as tests/test_vehicle_layout.py without them


BAD = [
    ("""
    - {name: extra, between: [bogie3, carbody], at: [[0, 0, 0], [0, 0, 0]], direction: y, damping: 20 kN*s/m}
""", "vehicle.elements", "no body bogie3 on this car"),
    ("""
    - {name: extra, between: [bogie1, carbody], at: [[0, 0, 0], [0, 0, 0]], direction: y,
       force_velocity: {velocity: [0 m/s, 0.1 m/s, 0.3 m/s], force: [0 N, 3 kN, 2 kN]}}
""", "vehicle.elements.0.force_velocity", "monotonic"),
    ("""
    - {name: extra, between: [bogie1, carbody], at: [[0, 0, 0], [0, 0, 0]], direction: y, damping: 20 kN*s/m}
    - {name: extra, between: [bogie2, carbody], at: [[0, 0, 0], [0, 0, 0]], direction: y, damping: 20 kN*s/m}
""", "vehicle.elements", "given twice"),
    ("""
    - {name: extra, between: [bogie1, carbody], at: [[0, 0, 0], [0, 0, 0]], direction: y, damping: 20 kN*s/m,
       force_velocity: {velocity: [0 m/s, 0.1 m/s], force: [0 N, 3 kN]}}
""", "vehicle.elements.0", "not both"),
    ("""
    - {name: extra, between: [bogie1, carbody], at: [[0, 0, 0], [0, 0, 0]], direction: y}
""", "vehicle.elements.0", "give stiffness"),
    ("""
    - {name: extra, between: [bogie1, carbody], at: [[0, 0, 0], [0, 0, 0]], direction: y, stiffness: 1 MN/m,
       series_stiffness: 5 MN/m}
""", "vehicle.elements.0", "damping only"),
    ("""
    - {name: extra, between: [bogie1, wheelset1], at: [[0, 0, 0], [0.1 m, 0, 0]], direction: y, damping: 20 kN*s/m}
""", "vehicle.elements", "on its axle"),
    ("""
    - {name: extra, between: [wheelset1, bogie1], at: [[0, 0, 0], [0, 0, 0]], direction: y, damping: 20 kN*s/m}
""", "vehicle.elements", "put the wheelset second"),
]


@pytest.mark.parametrize("elements, key, words", BAD)
def test_a_bad_element_is_one_line_naming_the_file_and_key(elements, key, words, write, capsys):
    path = described(write, elements, "bad.yaml")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert f"{path}:" in err and f": {key}: " in err and words in err, err


def test_a_unit_takes_no_described_elements(write, capsys):
    path = write("unit.yaml", EXTRA.format(base=VEHICLES / "irico_dmu_two_car.yaml", elements="""
    - {name: extra, between: [bogie1, car1_carbody], at: [[0, 0, 0], [0, 0, 0]], direction: y, damping: 1 kN*s/m}
"""))
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and ": vehicle.elements: " in err and "one car only" in err
