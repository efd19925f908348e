"""Running safety and track loading by EN 14363 (normal measuring method) from simulated Y and Q.

Plain functions on numpy arrays; must not import Exudyn, railsim.config or the physics rooms.
The chain, the limits with their sources and the JSON shape are in docs/safety.md.
"""

from railsim.safety.assessment import (
    LIFT_FRACTION,
    LIFTED_Y_OVER_Q,
    default_wheel_names,
    default_wheelset_names,
    en14363,
    flat_verdicts,
    format_verdicts,
    withhold_verdicts,
)
from railsim.safety.filters import (
    anti_alias_decimate,
    assessment_lowpass,
    bandpass,
    bandpass_gain,
    hunting_band,
    lowpass,
    lowpass_gain,
)
from railsim.safety.limits import (
    Y_OVER_Q_LIMIT,
    instability_limit,
    minimum_section_length,
    track_shift_limit,
    vertical_force_limit,
)
from railsim.safety.processing import hunting_frequency, percentile, sliding_mean, sliding_rms

__all__ = [
    "LIFT_FRACTION", "LIFTED_Y_OVER_Q", "default_wheel_names", "default_wheelset_names", "en14363", "flat_verdicts",
    "format_verdicts", "withhold_verdicts",
    "anti_alias_decimate", "assessment_lowpass", "bandpass", "bandpass_gain", "hunting_band", "lowpass",
    "lowpass_gain",
    "Y_OVER_Q_LIMIT", "instability_limit", "minimum_section_length", "track_shift_limit", "vertical_force_limit",
    "hunting_frequency", "percentile", "sliding_mean", "sliding_rms",
]
