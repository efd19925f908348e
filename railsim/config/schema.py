"""Schemas of railsim's YAML files and their conversion into the physics rooms' parameter objects.

Every quantity may carry a unit ("40 L"); a bare number is SI. Keys not listed are errors.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import pydantic
from pydantic import Field, model_validator

from railsim.airspring import AirSpringParameters, HauptSedlan, PhysicalAirSpring
from railsim.airspring import air_density, lumped_from_physical, pipe_area_from_diameter
from railsim.airspring.rig import RigSettings
from railsim.config.validation import Quantity, Strict
from railsim.units import UnitError, to_si

# ---------------------------------------------------------------- air spring


class LumpedVertical(Strict):
    """Vertical lumped parameters of paper eq. 3."""

    air_mass: Quantity("kg", ge=0)  # M
    elastic_stiffness: Quantity("N/m", gt=0)  # K_ez
    volume_stiffness: Quantity("N/m", ge=0)  # K_vz
    orifice_exponent: float = Field(1.8, ge=1.0, le=3.0)  # beta (declared before the damping it sets the unit of)
    orifice_damping: float = Field(ge=0)  # C_z,beta in N (s/m)^beta

    @pydantic.field_validator("orifice_damping", mode="before")
    @classmethod
    def _damping_in_units_of_beta(cls, value, info):
        beta = info.data.get("orifice_exponent", 1.8)
        try:
            return to_si(value, f"N*s**{beta:g}/m**{beta:g}")
        except UnitError as error:
            raise ValueError(str(error)) from None


class PhysicalVertical(Strict):
    """Physical data turned into the vertical lumped parameters by paper eq. 6."""

    reservoir_volume: Quantity("m**3", ge=0)  # V_r0
    bellows_volume: Quantity("m**3", gt=0)  # V_b0
    pipe_length: Quantity("m", gt=0)  # l_s
    pipe_diameter: Quantity("m", gt=0) | None = None  # d, A_s = pi d^2/4
    pipe_area: Quantity("m**2", gt=0) | None = None  # A_s
    effective_area: Quantity("m**2", gt=0)  # A_e
    effective_area_slope: Quantity("m") = 0.0  # dA_e/dz (m^2 per m), either sign
    absolute_pressure: Quantity("Pa", gt=0)  # p0
    atmospheric_pressure: Quantity("Pa", gt=0) = 101325.0  # p_a
    air_density: Quantity("kg/m**3", gt=0) | None = None  # rho at p0
    air_temperature: Quantity("K", gt=0) | None = None  # rho = p0/(R T) when no density is given
    polytropic_index: float = Field(gt=0.99, le=1.41)  # n
    loss_coefficient: float = Field(ge=0)  # k_t
    auxiliary_stiffness: Quantity("N/m", gt=0)  # K_aux
    orifice_exponent: float = Field(1.8, ge=1.0, le=3.0)  # beta of the force law
    damping_formula_exponent: float = Field(2.0, ge=1.0, le=3.0)  # beta in eq. 6's damping line (printed: 2)

    @model_validator(mode="after")
    def _one_of_each(self):
        if (self.pipe_diameter is None) == (self.pipe_area is None):
            raise ValueError("give exactly one of pipe_diameter and pipe_area")
        if (self.air_density is None) == (self.air_temperature is None):
            raise ValueError("give exactly one of air_density and air_temperature")
        if self.absolute_pressure <= self.atmospheric_pressure:
            raise ValueError("absolute_pressure must exceed atmospheric_pressure")
        return self

    def physical(self) -> PhysicalAirSpring:
        area = self.pipe_area if self.pipe_area is not None else pipe_area_from_diameter(self.pipe_diameter)
        density = (self.air_density if self.air_density is not None
                   else air_density(self.absolute_pressure, self.air_temperature))
        return PhysicalAirSpring(
            reservoir_volume=self.reservoir_volume, bellows_volume=self.bellows_volume,
            pipe_length=self.pipe_length, pipe_area=area, effective_area=self.effective_area,
            effective_area_slope=self.effective_area_slope, absolute_pressure=self.absolute_pressure,
            atmospheric_pressure=self.atmospheric_pressure, air_density=density,
            polytropic_index=self.polytropic_index, loss_coefficient=self.loss_coefficient,
            auxiliary_stiffness=self.auxiliary_stiffness, orifice_exponent=self.orifice_exponent,
            damping_formula_exponent=self.damping_formula_exponent)


class Vertical(Strict):
    """Exactly one of the two routes to the vertical parameters."""

    lumped: LumpedVertical | None = None
    physical: PhysicalVertical | None = None

    @model_validator(mode="after")
    def _exactly_one(self):
        if (self.lumped is None) == (self.physical is None):
            raise ValueError("give exactly one of 'lumped' and 'physical'")
        return self


class Horizontal(Strict):
    """Lateral and longitudinal parameters of paper eq. 4-5 (the same in x and y)."""

    elastic_stiffness: Quantity("N/m", gt=0)  # K_ew
    maxwell_stiffness: Quantity("N/m", ge=0) = 0.0  # K_vw
    maxwell_damping: Quantity("N*s/m", ge=0) = 0.0  # C_w
    tilt_coupling: Quantity("N/rad") = 0.0  # K_ewz


class HauptSedlanInput(Strict):
    enabled: bool = True
    stiffness: Quantity("N/m", gt=0)  # k_h
    damping: Quantity("N", gt=0)  # c_h
    zeta: Quantity("m/s", gt=0)  # zeta


class Rotational(Strict):
    bending_stiffness: Quantity("N*m/rad", ge=0) = 0.0  # about x and y
    torsional_stiffness: Quantity("N*m/rad", ge=0) = 0.0  # about z


class AirSpringInput(Strict):
    source: str = ""
    vertical: Vertical
    horizontal: Horizontal
    haupt_sedlan: HauptSedlanInput | None = None
    rotational: Rotational = Rotational()

    def parameters(self) -> AirSpringParameters:
        """Lumped parameters, by eq. 6 where the vertical data are physical."""
        v = self.vertical
        if v.lumped is not None:
            vertical = {"air_mass": v.lumped.air_mass, "elastic_stiffness_z": v.lumped.elastic_stiffness,
                        "volume_stiffness_z": v.lumped.volume_stiffness,
                        "orifice_damping": v.lumped.orifice_damping, "orifice_exponent": v.lumped.orifice_exponent}
        else:
            vertical = lumped_from_physical(v.physical.physical())
        hs = self.haupt_sedlan
        return AirSpringParameters(
            **vertical,
            elastic_stiffness_h=self.horizontal.elastic_stiffness,
            maxwell_stiffness_h=self.horizontal.maxwell_stiffness,
            maxwell_damping_h=self.horizontal.maxwell_damping,
            tilt_coupling_h=self.horizontal.tilt_coupling,
            haupt_sedlan=HauptSedlan(hs.stiffness, hs.damping, hs.zeta) if hs is not None and hs.enabled else None,
            bending_stiffness=self.rotational.bending_stiffness,
            torsional_stiffness=self.rotational.torsional_stiffness,
            source=self.source)


# ---------------------------------------------------------------- rig specification


class FrequencyRange(Strict):
    start: Quantity("Hz", gt=0)
    stop: Quantity("Hz", gt=0)
    step: Quantity("Hz", gt=0)

    @model_validator(mode="after")
    def _ordered(self):
        if self.stop < self.start:
            raise ValueError("stop must be >= start")
        return self

    def values(self) -> list[float]:
        count = int(round((self.stop - self.start) / self.step)) + 1
        return [round(float(f), 9) for f in self.start + self.step * np.arange(count) if f <= self.stop + 1e-9]


class HysteresisTest(Strict):
    """One force-displacement loop to plot (paper Fig. 15)."""

    direction: Literal["vertical", "lateral", "longitudinal"] = "lateral"
    amplitude: Quantity("m", gt=0)
    frequency: Quantity("Hz", gt=0)


class RigInput(Strict):
    direction: Literal["vertical", "lateral", "longitudinal"] = "vertical"
    preload: Quantity("N", ge=0) = 0.0
    amplitude: Quantity("m", gt=0)
    frequencies: FrequencyRange | list[Quantity("Hz", gt=0)]
    settle_cycles: int = Field(6, ge=1, le=1000)
    settle_time: Quantity("s", ge=0) = 1.0
    measure_cycles: int = Field(4, ge=1, le=1000)
    steps_per_cycle: int = Field(100, ge=20, le=100000)

    def frequency_list(self) -> list[float]:
        if isinstance(self.frequencies, FrequencyRange):
            return self.frequencies.values()
        return [float(f) for f in self.frequencies]

    def settings(self) -> RigSettings:
        return RigSettings(amplitude=self.amplitude, preload=self.preload, direction=self.direction,
                           settle_cycles=self.settle_cycles, settle_time=self.settle_time,
                           measure_cycles=self.measure_cycles,
                           steps_per_cycle=self.steps_per_cycle)


class RigSpec(Strict):
    """One variant of a rig specification file (``railsim rig SPEC.yaml``), its variants expanded."""

    description: str = ""
    rig: RigInput
    air_spring: AirSpringInput
    hysteresis: list[HysteresisTest] = Field(default_factory=list)


# ---------------------------------------------------------------- track


class SegmentInput(Strict):
    """One segment of the design geometry; a transition ramps between its neighbours."""

    type: Literal["tangent", "transition", "curve"]
    length: Quantity("m", gt=0)
    radius: Quantity("m", gt=0) | None = None  # curves only
    cant: Quantity("m", ge=0, le=0.2) | None = None  # curves only; 0.2 m is beyond any line's limit
    direction: Literal["left", "right"] | None = None  # curves only

    @model_validator(mode="after")
    def _curve_fields(self):
        if self.type == "curve":
            if self.radius is None or self.direction is None:
                raise ValueError("a curve needs radius and direction (left or right)")
        elif self.radius is not None or self.cant is not None or self.direction is not None:
            raise ValueError(f"a {self.type} takes only a length (it ramps between its neighbours)"
                             if self.type == "transition" else "a tangent takes only a length")
        return self


class SpectrumInput(Strict):
    spectrum: Literal["fra", "ore_low", "ore_high"]
    track_class: int | None = Field(None, ge=1, le=6)  # FRA class 1 (worst) .. 6 (best)

    @model_validator(mode="after")
    def _class_for_fra(self):
        if (self.spectrum == "fra") != (self.track_class is not None):
            raise ValueError("give track_class (1..6) for spectrum fra, and only for it")
        return self


class WavelengthBand(Strict):
    shortest: Quantity("m", gt=0)
    longest: Quantity("m", gt=0)

    @model_validator(mode="after")
    def _ordered(self):
        if self.longest <= self.shortest:
            raise ValueError("longest must exceed shortest")
        return self


class MeasuredInput(Strict):
    file: str  # CSV, relative to the YAML file that names it
    columns: Literal["channels", "rails"] = "channels"


class IrregularityInput(Strict):
    seed: int | None = None
    step: Quantity("m", gt=0, le=5) = 0.25
    wavelength_band: WavelengthBand = WavelengthBand(shortest=1.0, longest=120.0)
    fade_in: Quantity("m", ge=0) = 50.0
    vertical: SpectrumInput | None = None
    alignment: SpectrumInput | None = None
    cross_level: SpectrumInput | None = None
    gauge: SpectrumInput | None = None
    measured: MeasuredInput | None = None

    @model_validator(mode="after")
    def _one_source(self):
        spectra = [self.vertical, self.alignment, self.cross_level, self.gauge]
        if self.measured is not None and any(x is not None for x in spectra):
            raise ValueError("give either measured or spectra, not both")
        if self.measured is None and all(x is None for x in spectra):
            raise ValueError("give measured: or at least one of vertical, alignment, cross_level, gauge")
        if self.measured is None and self.seed is None:
            raise ValueError("synthesised irregularities need a seed (recorded with the results)")
        return self


class TrackInput(Strict):
    description: str = ""
    length: Quantity("m", gt=0) | None = None  # for a plain tangent without segments
    gauge: Quantity("m", gt=0.5, lt=2.0) = 1.435
    cant_reference_width: Quantity("m", gt=0.5, lt=2.5) = 1.5
    segments: list[SegmentInput] | None = None
    irregularities: IrregularityInput | None = None

    @model_validator(mode="after")
    def _layout(self):
        if (self.length is None) == (self.segments is None):
            raise ValueError("give either length (a tangent) or segments")
        if self.segments:
            if self.segments[0].type == "transition" or self.segments[-1].type == "transition":
                raise ValueError("segments: a transition needs a segment before and after it")
            if any(a.type == b.type == "transition" for a, b in zip(self.segments, self.segments[1:])):
                raise ValueError("segments: two transitions in a row")
        return self

    @property
    def total_length(self) -> float:
        return self.length if self.segments is None else sum(seg.length for seg in self.segments)


class TrackSpec(Strict):
    """A track file: ``track:`` with its geometry and irregularities."""

    track: TrackInput


# ---------------------------------------------------------------- vehicle


class MassInput(Strict):
    mass: Quantity("kg", gt=0)
    inertia: list[Quantity("kg*m**2", gt=0)] = Field(min_length=3, max_length=3)  # Ixx, Iyy, Izz


class SpringDamper3(Strict):
    stiffness: list[Quantity("N/m", ge=0)] = Field(min_length=3, max_length=3)  # x, y, z
    damping: list[Quantity("N*s/m", ge=0)] = Field(min_length=3, max_length=3)


class LinearSecondary(Strict):
    stiffness: list[Quantity("N/m", ge=0)] = Field(min_length=3, max_length=3)
    damping: list[Quantity("N*s/m", ge=0)] = Field(min_length=3, max_length=3)
    bending_stiffness: Quantity("N*m/rad", ge=0) = 0.0


class BumpStop(Strict):
    """Lateral bump stop between bogie and carbody: force (N) against lateral displacement (m), symmetric."""

    displacement: list[Quantity("m", ge=0)]
    force: list[Quantity("N", ge=0)]

    @model_validator(mode="after")
    def _curve(self):
        if len(self.displacement) != len(self.force) or len(self.force) < 2:
            raise ValueError("displacement and force need the same number (>= 2) of points")
        if any(b <= a for a, b in zip(self.displacement, self.displacement[1:])):
            raise ValueError("displacement must increase")
        return self


class YawDamper(Strict):
    damping: Quantity("N*s/m", ge=0)
    lateral_semi_spacing: Quantity("m", gt=0)
    series_stiffness: Quantity("N/m", gt=0) | None = None  # the damper's end stiffness (rubber bushes)


class SecondaryInput(Strict):
    air_spring: AirSpringInput | None = None
    linear: LinearSecondary | None = None
    lateral_damper: Quantity("N*s/m", ge=0) = 0.0  # per bogie
    yaw_damper: YawDamper | None = None  # per bogie side
    anti_roll_bar: Quantity("N*m/rad", ge=0) = 0.0  # per bogie
    traction_link: Quantity("N/m", ge=0) = 0.0  # per bogie, longitudinal
    bump_stop: BumpStop | None = None

    @model_validator(mode="after")
    def _one_kind(self):
        if (self.air_spring is None) == (self.linear is None):
            raise ValueError("give exactly one of air_spring and linear")
        return self


class VehicleGeometry(Strict):
    wheel_radius: Quantity("m", gt=0.2, lt=0.7)
    semi_wheelbase: Quantity("m", gt=0)
    semi_bogie_distance: Quantity("m", gt=0)
    primary_lateral_semi_spacing: Quantity("m", gt=0)
    secondary_lateral_semi_spacing: Quantity("m", gt=0)
    carbody_cg_height: Quantity("m", gt=0)
    bogie_cg_height: Quantity("m", gt=0)
    secondary_height: Quantity("m", gt=0)  # height of the secondary suspension's top over the rail


class ContactInput(Strict):
    wheel_profile: str = "S1002"
    rail_profile: str = "UIC60"
    rail_inclination: float = Field(0.025, ge=0, le=0.06)  # as a slope: 1/40 = 0.025
    gauge: Quantity("m", gt=1.0, lt=1.8) = 1.435
    flange_back: Quantity("m", gt=1.0, lt=1.7) = 1.360
    friction: float = Field(0.3, gt=0, le=1.0)
    creep_law: Literal["kalker_she", "fastsim", "polach", "linear"] = "kalker_she"
    # 'profiles': the tabulated contact of the profile pair; 'conical': conical wheels of the given
    # conicity on knife-edge rails, with the pair's Hertz and Kalker data at the centre (linear theory)
    model: Literal["profiles", "conical"] = "profiles"
    conicity: float | None = Field(None, gt=0, le=1.0)

    @model_validator(mode="after")
    def _conicity_for_cones(self):
        if (self.model == "conical") != (self.conicity is not None):
            raise ValueError("give conicity for model conical, and only for it")
        return self


class VehicleInput(Strict):
    name: str = ""
    source: str = ""
    geometry: VehicleGeometry
    carbody: MassInput
    bogie: MassInput
    wheelset: MassInput
    primary: SpringDamper3  # per axlebox
    secondary: SecondaryInput
    contact: ContactInput = ContactInput()


class VehicleSpec(Strict):
    vehicle: VehicleInput


class SolverInput(Strict):
    integrator: Literal["RK44", "GeneralizedAlpha"] = "RK44"
    step: Quantity("s", gt=0, le=0.01) = 1e-3


class OutputInput(Strict):
    sample_rate: Quantity("Hz", gt=0) = 200.0
    channels: list[str] = Field(default_factory=lambda: ["*"])  # glob patterns of the channels to write


class ScenarioInput(Strict):
    vehicle: VehicleInput
    track: TrackInput
    speed: Quantity("m/s", gt=0)
    duration: Quantity("s", gt=0) | None = None
    distance: Quantity("m", gt=0) | None = None
    solver: SolverInput = SolverInput()
    output: OutputInput = OutputInput()
    comfort_points_lateral_offset: Quantity("m", ge=0) = 1.0  # EN 12299 floor points 1 m off the centreline

    @model_validator(mode="after")
    def _how_long(self):
        if (self.duration is None) == (self.distance is None):
            raise ValueError("give exactly one of duration and distance")
        return self

    @property
    def run_time(self) -> float:
        return self.duration if self.duration is not None else self.distance / self.speed


class ScenarioSpec(Strict):
    scenario: ScenarioInput
