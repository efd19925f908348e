"""Schema of the flexible-carbody block (proposed under vehicle.carbody.flexible) and its physics object.

Every quantity may carry a unit; a bare number is SI. Turns into railsim.vehicle.flexible.FlexibleCarbody.
"""

from __future__ import annotations

import re
from typing import Annotated

from pydantic import BeforeValidator, Field, model_validator

from railsim.config.validation import Dimensionless, Length, SectionStiffness, Strict
from railsim.units import UnitError, to_si
from railsim.vehicle.flexible import FlexibleCarbody, bending_frequency, torsion_frequency

# A carbody's first bending and torsion modes lie at 5-25 Hz (Zhou, Goodall, Ren and Zhang, Proc. IMechE
# Part F 223 (2009): 8-12 Hz typical first vertical bending). Below 1 Hz a "structural" mode would sit under
# the suspension modes (a unit slip, e.g. rad/s for Hz); above 100 Hz it no longer matters for ride
# (EN 12299's weightings fall off above 20-80 Hz) and only shortens the stable explicit step.
MIN_FREQUENCY, MAX_FREQUENCY = 1.0, 100.0  # Hz
# EI and GJ of the equivalent uniform beam; steel and aluminium carbodies lie near 1e9-1e10 N m^2
MAX_SECTION_STIFFNESS = 1e12  # N m^2


# the units library takes the radian as dimensionless: "62.8 rad/s" and "600 rpm" would both pass as 62.8 Hz
_ANGULAR = re.compile(r"rad|rpm|rev|turn|deg|cycle", re.IGNORECASE)


def _frequency(value):
    if isinstance(value, str) and _ANGULAR.search(value):
        raise ValueError(f"give a frequency in Hz (cycles per second), not an angular rate: got {value!r}")
    try:
        return to_si(value, "Hz")
    except UnitError as error:
        raise ValueError(str(error)) from None


# a frequency in Hz; angular units are refused (see _ANGULAR)
ModeFrequency = Annotated[float, BeforeValidator(_frequency)]


def _exactly_one(model, a: str, b: str):
    if (getattr(model, a) is None) == (getattr(model, b) is None):
        raise ValueError(f"give exactly one of '{a}' (the free-free frequency of the carbody alone) and '{b}'")


class BendingModeInput(Strict):
    """First free-free bending mode: its frequency, or the EI of the equivalent uniform beam, and its damping."""

    frequency: Annotated[ModeFrequency, Field(ge=MIN_FREQUENCY, le=MAX_FREQUENCY)] | None = None
    bending_stiffness: Annotated[SectionStiffness, Field(gt=0, le=MAX_SECTION_STIFFNESS)] | None = None  # EI
    damping_ratio: Annotated[Dimensionless, Field(ge=0, lt=1)]  # modal zeta: 0.02 or "2 %"

    @model_validator(mode="after")
    def _one_stiffness(self):
        _exactly_one(self, "frequency", "bending_stiffness")
        return self


class TorsionModeInput(Strict):
    """First free-free torsion mode: its frequency, or the GJ of the equivalent uniform bar, and its damping."""

    frequency: Annotated[ModeFrequency, Field(ge=MIN_FREQUENCY, le=MAX_FREQUENCY)] | None = None
    torsional_stiffness: Annotated[SectionStiffness, Field(gt=0, le=MAX_SECTION_STIFFNESS)] | None = None  # GJ
    damping_ratio: Annotated[Dimensionless, Field(ge=0, lt=1)]

    @model_validator(mode="after")
    def _one_stiffness(self):
        _exactly_one(self, "frequency", "torsional_stiffness")
        return self


class FlexibleCarbodyInput(Strict):
    """The carbody as a uniform free-free beam of ``length`` centred on its reference point, with up to three modes."""

    source: str = ""
    length: Annotated[Length, Field(gt=1, le=60)]  # body length over the end walls
    vertical_bending: BendingModeInput | None = None
    lateral_bending: BendingModeInput | None = None
    torsion: TorsionModeInput | None = None

    @model_validator(mode="after")
    def _some_mode(self):
        if self.vertical_bending is None and self.lateral_bending is None and self.torsion is None:
            raise ValueError("give at least one of vertical_bending, lateral_bending and torsion "
                             "(or leave 'flexible' out for a rigid carbody)")
        return self

    def carbody(self, mass: float, roll_inertia: float) -> FlexibleCarbody:
        """The physics object: bending modal mass = the carbody's ``mass``, torsion's = its ``roll_inertia`` (I_xx).

        A mode given by EI or GJ gets the frequency of the uniform beam of this mass (Blevins 1979, table 8-1).
        """
        mu, rho_ip = mass / self.length, roll_inertia / self.length

        def bending(mode):
            if mode is None:
                return None
            f = mode.frequency if mode.frequency is not None else bending_frequency(mode.bending_stiffness, mu,
                                                                                   self.length)
            return f, mode.damping_ratio

        torsion = None
        if self.torsion is not None:
            t = self.torsion
            if t.frequency is not None:
                f = t.frequency
            else:
                assert t.torsional_stiffness is not None  # _one_stiffness: the frequency or GJ
                f = torsion_frequency(t.torsional_stiffness, rho_ip, self.length)
            torsion = (f, t.damping_ratio)
        return FlexibleCarbody.from_frequencies(self.length, mass, roll_inertia,
                                                vertical_bending=bending(self.vertical_bending),
                                                lateral_bending=bending(self.lateral_bending), torsion=torsion)

    def covers(self, half_span: float) -> bool:
        """True when a point |x| <= half_span from the centre lies on the body (for the vehicle's cross-check)."""
        return half_span <= 0.5 * self.length
