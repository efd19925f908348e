"""The wheel-rail force law of forces.wheelset_forces for many wheelsets at once, compiled by numba.

The same arithmetic as forces.wheelset_forces (the readable reference, which tests compare this
to), for the creep laws that have a closed form: Kalker linear + Shen-Hedrick-Elkins saturation
('kalker_she') and unsaturated Kalker ('linear'). Inputs are the states of all wheelsets of a
vehicle as arrays, so one call per solver stage serves the whole vehicle. Plain numpy + numba,
no Exudyn; must not import railsim.config.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

LAW_CODES = {"kalker_she": 0, "linear": 1}
DETAILS = ("normal_force", "longitudinal_force", "lateral_force", "Y", "Q", "penetration")  # per wheel


@njit(cache=True)
def rotation_into(v0, v1, v2, r):
    """Rodrigues: write the rotation matrix of rotation vector (v0, v1, v2) into r (3, 3)."""
    angle = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
    if angle < 1e-14:
        for i in range(3):
            for j in range(3):
                r[i, j] = 1.0 if i == j else 0.0
        return
    k0, k1, k2 = v0 / angle, v1 / angle, v2 / angle
    s, c = math.sin(angle), 1.0 - math.cos(angle)
    r[0, 0] = 1.0 - c * (k1 * k1 + k2 * k2)
    r[0, 1] = -s * k2 + c * k0 * k1
    r[0, 2] = s * k1 + c * k0 * k2
    r[1, 0] = s * k2 + c * k0 * k1
    r[1, 1] = 1.0 - c * (k0 * k0 + k2 * k2)
    r[1, 2] = -s * k0 + c * k1 * k2
    r[2, 0] = -s * k1 + c * k0 * k2
    r[2, 1] = s * k0 + c * k1 * k2
    r[2, 2] = 1.0 - c * (k0 * k0 + k1 * k1)


@njit(cache=True)
def rotation_from_vector(v0, v1, v2):
    """Rodrigues: the rotation matrix of rotation vector (v0, v1, v2)."""
    r = np.empty((3, 3))
    rotation_into(v0, v1, v2, r)
    return r


@njit(cache=True)
def _one_wheelset(grid, lift_roll, packed, shear, friction, law, normal_damping, minimum_speed,
                  position, rotation, velocity, omega, rails, force, torque, details):
    lat_l, vert_l, lat_r, vert_r = rails[0], rails[1], rails[2], rails[3]
    rail_centre_y, rail_centre_z = 0.5 * (lat_l + lat_r), 0.5 * (vert_l + vert_r)
    rail_roll = (vert_l - vert_r) / (2 * 0.75)
    # table row at the lateral shift (linear interpolation, clamped as ContactArrays.lookup)
    y = min(max(position[1] - rail_centre_y, grid[0]), grid[-1])
    i = min(np.searchsorted(grid, y) - 1, grid.shape[0] - 2)
    i = max(i, 0)
    w = (y - grid[i]) / (grid[i + 1] - grid[i])
    z_rigid = lift_roll[0, i] * (1 - w) + lift_roll[0, i + 1] * w
    roll_rigid = lift_roll[1, i] * (1 - w) + lift_roll[1, i + 1] * w
    a0, a1, a2 = rotation[0, 1], rotation[1, 1], rotation[2, 1]
    roll_rel = math.atan2(a2, a1) - rail_roll
    z_rel = position[2] - rail_centre_z
    speed = max(abs(velocity[0]), minimum_speed)
    vx, vy, vz = velocity[0], velocity[1], velocity[2]
    wx, wy, wz = omega[0], omega[1], omega[2]
    for s in range(2):
        side = 1.0 if s == 0 else -1.0
        e = packed[s, 0, i] * (1 - w) + packed[s, 0, i + 1] * w
        r = packed[s, 1, i] * (1 - w) + packed[s, 1, i + 1] * w
        delta = packed[s, 2, i] * (1 - w) + packed[s, 2, i + 1] * w
        k = packed[s, 3, i] * (1 - w) + packed[s, 3, i + 1] * w
        sa = packed[s, 4, i] * (1 - w) + packed[s, 4, i + 1] * w
        sb = packed[s, 5, i] * (1 - w) + packed[s, 5, i + 1] * w
        c11 = packed[s, 6, i] * (1 - w) + packed[s, 6, i + 1] * w
        c22 = packed[s, 7, i] * (1 - w) + packed[s, 7, i + 1] * w
        c23 = packed[s, 8, i] * (1 - w) + packed[s, 8, i + 1] * w
        overlap = (z_rigid + side * e * roll_rigid) - (z_rel + side * e * roll_rel)
        sd, cd = math.sin(delta), math.cos(delta)
        penetration = overlap * cd
        ny, nz = -side * sd, cd
        ly, lz = cd, side * sd
        ax, ay, az = side * e * a0, side * e * a1, side * e * a2 - r
        sx, sy, sz = vx + wy * az - wz * ay, vy + wz * ax - wx * az, vz + wx * ay - wy * ax
        n_force = 0.0
        if penetration > 0.0:
            n_force = max(k * penetration**1.5 - normal_damping * (sy * ny + sz * nz), 0.0)
        fx = fy = 0.0
        if n_force > 0.0:
            xi = sx / speed
            eta = (sy * ly + sz * lz) / speed
            spin = (wy * ny + wz * nz) / speed
            cube = n_force ** (1.0 / 3.0)
            a, b = sa * cube, sb * cube
            ab, root = a * b, math.sqrt(a * b)
            fx = -shear * ab * c11 * xi
            fy = -shear * ab * (c22 * eta + root * c23 * spin)
            if law == 0:  # Shen-Hedrick-Elkins saturation (creep.shen_hedrick_elkins)
                resultant = math.hypot(fx, fy)
                bound = friction * n_force
                if resultant > 0.0 and bound > 0.0:
                    u = resultant / bound
                    scale = (bound * (u - u * u / 3 + u**3 / 27) if u <= 3.0 else bound) / resultant
                    fx *= scale
                    fy *= scale
        wheel_y, wheel_z = fy * ly + n_force * ny, fy * lz + n_force * nz
        force[0] += fx
        force[1] += wheel_y
        force[2] += wheel_z
        torque[0] += ay * wheel_z - az * wheel_y
        torque[1] += az * fx - ax * wheel_z
        torque[2] += ax * wheel_y - ay * fx
        details[s, 0], details[s, 1], details[s, 2] = n_force, fx, fy
        details[s, 3], details[s, 4], details[s, 5] = wheel_y, wheel_z, penetration


@njit(cache=True)
def vehicle_forces(grid, lift_roll, packed, shear, friction, law, normal_damping, minimum_speed, height,
                   nominal_spin, reference, q, v, indices, rails):
    """Global contact force and torque on every wheelset, and per-wheel details.

    ``reference``: (n, 3) reference positions of the wheelsets' nodes; ``q``, ``v``: the system's
    ODE2 coordinates and velocities; ``indices``: (n,) first ODE2 index of each wheelset node
    (rotation-vector Lie-group nodes: displacement, rotation vector; velocity, local angular
    velocity). Straight track along global x; ``rails``: (n, 4) rail displacements at each
    wheelset (lateral left, vertical left, lateral right, vertical right).
    Returns forces (n, 3), torques (n, 3), details (n, 2, len(DETAILS)).
    """
    n = indices.shape[0]
    forces = np.zeros((n, 3))
    torques = np.zeros((n, 3))
    details = np.zeros((n, 2, 6))
    position = np.zeros(3)
    velocity = np.zeros(3)
    omega = np.zeros(3)
    rotation = np.empty((3, 3))
    for k in range(n):
        j = indices[k]
        rotation_into(q[j + 3], q[j + 4], q[j + 5], rotation)
        for m in range(3):
            position[m] = reference[k, m] + q[j + m]
            velocity[m] = v[j + m]
        for m in range(3):  # global angular velocity R w_local, plus the nominal spin about the axle
            omega[m] = rotation[m, 0] * v[j + 3] + rotation[m, 1] * v[j + 4] + rotation[m, 2] * v[j + 5]
            omega[m] += nominal_spin * rotation[m, 1]
        position[2] -= height
        _one_wheelset(grid, lift_roll, packed, shear, friction, law, normal_damping, minimum_speed,
                      position, rotation, velocity, omega, rails[k], forces[k], torques[k], details[k])
    return forces, torques, details
