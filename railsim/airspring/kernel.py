"""The air-spring force law and state rates, compiled by numba, for many springs at once.

law.py's functions (the one source, which model.py and the connector call too), compiled inline on a
packed parameter vector, so that a vehicle's springs are evaluated in one compiled call per solver stage.
Joint quantities as the connector sees them (connector.py): displacement, Tait-Bryan rotation and
velocity of the carbody-side marker in the bogie-side marker frame. Internal states per spring:
[z2_x, z2_y, z2_z, u_x, u_y, w_s, w_s'] (always seven here; unused ones have zero rates).
Plain numpy + numba, no Exudyn; must not import railsim.config.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from railsim.airspring import law
from railsim.airspring.parameters import AirSpringParameters

STATES = law.STATES
(K_EZ, K_VZ, MASS, ORIFICE, BETA, K_EW, K_VW, C_W, K_EWZ, K_H, C_H, ZETA, K_BEND, K_TORS,
 HAS_AIR_MASS, HAS_MAXWELL, HAS_HS, STATIC_FORCE, HEIGHT, SIZE) = range(20)


def pack(p: AirSpringParameters, height: float, static_force: float) -> np.ndarray:
    """The parameter vector of one spring (indices above)."""
    v = np.zeros(SIZE)
    v[K_EZ], v[K_VZ], v[MASS] = p.elastic_stiffness_z, p.volume_stiffness_z, p.air_mass
    v[ORIFICE], v[BETA] = p.orifice_damping, p.orifice_exponent
    v[K_EW], v[K_VW], v[C_W], v[K_EWZ] = (p.elastic_stiffness_h, p.maxwell_stiffness_h, p.maxwell_damping_h,
                                          p.tilt_coupling_h)
    if p.haupt_sedlan is not None:
        v[K_H], v[C_H], v[ZETA], v[HAS_HS] = p.haupt_sedlan.stiffness, p.haupt_sedlan.damping, p.haupt_sedlan.zeta, 1.0
    v[K_BEND], v[K_TORS] = p.bending_stiffness, p.torsional_stiffness
    v[HAS_AIR_MASS], v[HAS_MAXWELL] = float(p.has_air_mass), float(p.has_horizontal_maxwell)
    v[STATIC_FORCE], v[HEIGHT] = static_force, height
    return v


@njit(cache=True)
def joint_force(v, d, rotation, s, out):
    """The 6-D joint force/torque (joint frame, tension-positive along z): law.joint_force, as the connector's."""
    f = law.joint_force(d, rotation, s, v[HEIGHT], v[STATIC_FORCE], v[K_EZ], v[K_VZ], v[HAS_AIR_MASS] > 0, v[K_EW],
                        v[K_EWZ], v[HAS_MAXWELL] > 0, v[K_VW], v[HAS_HS] > 0, v[K_H], v[K_BEND], v[K_TORS])
    out[0], out[1], out[2], out[3], out[4], out[5] = f


@njit(cache=True)
def state_rates(v, d, velocity, s, out):
    """Rates of the seven internal states: law.state_rates, as the connector's."""
    r = law.state_rates(d, velocity, s, v[HEIGHT], v[K_VZ], v[HAS_AIR_MASS] > 0, v[ORIFICE], v[BETA], v[MASS],
                        v[HAS_MAXWELL] > 0, v[K_VW], v[C_W], v[HAS_HS] > 0, v[K_H], v[C_H], v[ZETA])
    out[0], out[1], out[2], out[3], out[4], out[5], out[6] = r
