"""Wheel-rail contact: profiles, contact geometry tables, conicity, Hertz, creep laws, force element.

Plain numpy in profiles/geometry/normal/creep/forces; Exudyn only in element.py.
Must not import railsim.config, airspring, track or comfort.
"""

import importlib

# name -> submodule; loaded when first used, so that the schema (which reads the creep-law registry) does not
# load the profiles' scipy and the contact geometry
_WHERE = {
    "equivalent_conicity_from_delta_r": "conicity",
    "fastsim": "creep", "kalker_coefficients": "creep", "linear_forces": "creep", "polach": "creep",
    "shen_hedrick_elkins": "creep",
    "ContactTable": "geometry", "Layout": "geometry", "WheelsetOnTrack": "geometry", "contact_table": "geometry",
    "equivalent_conicity": "geometry", "flange_contact_shift": "geometry",
    "CREEP_LAWS": "laws", "LAWS": "laws", "CreepLaw": "laws",
    "contact_modulus": "normal", "hertz": "normal", "hertz_stiffness": "normal",
    "Profile": "profiles", "ProfileError": "profiles", "builtin": "profiles", "circular_rail": "profiles",
    "conical_wheel": "profiles", "load": "profiles",
}
__all__ = list(_WHERE)


def __getattr__(name):
    if name in _WHERE:
        return getattr(importlib.import_module(f"railsim.wheelrail.{_WHERE[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
