"""The air-spring force law and state rates of model.py, compiled by numba, for many springs at once.

The same equations as model.py (the readable reference; tests compare the two) on a packed
parameter vector, so that a vehicle's springs are evaluated in one compiled call per solver stage.
Joint quantities as the connector sees them (connector.py): displacement, Tait-Bryan rotation and
velocity of the carbody-side marker in the bogie-side marker frame. Internal states per spring:
[z2_x, z2_y, z2_z, u_x, u_y, w_s, w_s'] (always seven here; unused ones have zero rates).
Plain numpy + numba, no Exudyn; must not import railsim.config.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from railsim.airspring.parameters import AirSpringParameters

STATES = 7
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
def _horizontal(v, w, u, w2, tilt):
    force = v[K_EW] * w + v[K_EWZ] * tilt
    if v[HAS_MAXWELL] > 0:
        force += v[K_VW] * (w - u)
    if v[HAS_HS] > 0:
        force += v[K_H] * (w - w2)
    return force


@njit(cache=True)
def joint_force(v, d, rotation, s, out):
    """The 6-D joint force/torque (joint frame, tension-positive along z) as connector.spring_force."""
    z = v[HEIGHT] - d[2]
    w_s = s[5] if v[HAS_AIR_MASS] > 0 else 0.0
    f_z = v[STATIC_FORCE] + v[K_EZ] * z + v[K_VZ] * (z - w_s)
    if v[HAS_HS] > 0:
        f_z += v[K_H] * (z - s[2])
    roll, pitch = rotation[0], rotation[1]
    out[0] = _horizontal(v, d[0], s[3], s[0], pitch)
    out[1] = _horizontal(v, d[1], s[4], s[1], -roll)
    out[2] = -f_z
    out[3] = v[K_BEND] * roll - v[K_EWZ] * d[1]
    out[4] = v[K_BEND] * pitch + v[K_EWZ] * d[0]
    out[5] = v[K_TORS] * rotation[2]


@njit(cache=True)
def state_rates(v, d, velocity, s, out):
    """Rates of the seven internal states, as connector.first_order_rates."""
    x, y, z = d[0], d[1], v[HEIGHT] - d[2]
    out[:] = 0.0
    if v[HAS_HS] > 0:
        gain = v[K_H] / v[C_H]
        out[0] = gain * (x - s[0]) * (abs(velocity[0]) + v[ZETA])
        out[1] = gain * (y - s[1]) * (abs(velocity[1]) + v[ZETA])
        out[2] = gain * (z - s[2]) * (abs(velocity[2]) + v[ZETA])
    if v[HAS_MAXWELL] > 0:
        out[3] = v[K_VW] * (x - s[3]) / v[C_W]
        out[4] = v[K_VW] * (y - s[4]) / v[C_W]
    if v[HAS_AIR_MASS] > 0:
        rate = s[6]
        out[5] = rate
        out[6] = (v[K_VZ] * (z - s[5]) - v[ORIFICE] * rate * abs(rate) ** (v[BETA] - 1.0)) / v[MASS]
