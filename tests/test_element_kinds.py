"""The registry of suspension element kinds (vehicle/elements.py KINDS) is complete on both paths."""

from railsim.airspring import kernel as air
from railsim.vehicle import elements as el
from railsim.vehicle.assembly import CONNECTORS


def test_every_kind_has_a_code_a_state_count_and_a_readable_connector():
    codes = [kind.code for kind in el.KINDS]
    assert codes == list(range(len(el.KINDS)))  # codes are row values: dense, in order
    assert set(CONNECTORS) == set(codes)  # the readable path builds every kind the kernel computes
    assert el.STATES[el.AIR_SPRING] == air.STATES == 7 and el.STATES[el.MAXWELL] == 1
    assert len({kind.name for kind in el.KINDS}) == len(el.KINDS)
