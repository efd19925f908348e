"""Wheel-rail forces of one wheelset from its pose and velocity: table lookup, Hertz, creep.

Plain numpy and math, no Exudyn (the glue is element.py). Must not import railsim.config.

Model (per wheel, left = +1, right = -1):
* The contact table (geometry.contact_table) gives, against the lateral shift of the wheelset
  relative to the rails, the rigid-contact height and roll of the wheelset, and per side the
  contact's lateral offset from the wheelset centre, rolling radius, contact angle and Hertz
  curvatures. Tables are precomputed into arrays once (ContactArrays) with the Hertz constants
  and Kalker coefficients of every row, so a force evaluation is an interpolation plus arithmetic.
* Normal force: the penetration of a wheel is how far its contact point sits below where rigid
  contact would put it (from the table's height and roll for the actual lateral shift), along
  the contact normal; N = k_H delta^1.5 (Hertz) plus a small damping, never pulling.
* Tangential force: creepages from the velocity of the wheel's material point at the contact,
  projected on the contact frame, over the forward speed; a creep law gives the forces.
* Rails: each rail may be displaced (irregularities) laterally and vertically at the wheelset's x.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from railsim.wheelrail import creep
from railsim.wheelrail.geometry import ContactTable
from railsim.wheelrail.normal import contact_modulus, hertz


@dataclass
class ContactArrays:
    """A contact table flattened for fast lookup (primary contact of each side)."""

    y: np.ndarray  # lateral shift grid, m
    z: np.ndarray  # rigid-contact lift of the wheelset centre, m
    roll: np.ndarray  # rigid-contact roll, rad
    offset: np.ndarray  # (2, n): contact lateral offset from the wheelset centre, |Y_c - y|, m
    radius: np.ndarray  # (2, n): rolling radius, m
    angle: np.ndarray  # (2, n): contact angle, rad
    hertz_k: np.ndarray  # (2, n): N = k delta^1.5
    a1: np.ndarray  # (2, n): semi-axis a at N = 1 N (a = a1 N^(1/3))
    b1: np.ndarray  # (2, n)
    c11: np.ndarray  # (2, n)
    c22: np.ndarray
    c23: np.ndarray
    c33: np.ndarray
    modulus: float
    shear_modulus: float
    nu: float

    @classmethod
    def from_table(cls, table: ContactTable, young: float = 210e9, nu: float = 0.28) -> "ContactArrays":
        keep = np.concatenate([[True], np.diff(table.y) > 1e-9])  # drop inserted duplicates of a y
        modulus = contact_modulus(young, nu)
        shear = young / (2 * (1 + nu))
        sides = (table.left, table.right)
        n = int(np.count_nonzero(keep))
        shape = (2, n)
        arrays = {name: np.empty(shape) for name in ("offset", "radius", "angle", "hertz_k", "a1", "b1",
                                                     "c11", "c22", "c23", "c33")}
        for s, rows in enumerate(sides):
            kept = [row for row, k in zip(rows, keep) if k]
            ys = table.y[keep]
            for i, row in enumerate(kept):
                contact = row[0]
                arrays["offset"][s, i] = abs(contact.track_y - ys[i])
                arrays["radius"][s, i] = contact.rolling_radius
                arrays["angle"][s, i] = contact.contact_angle
                curvature_b = max(contact.curvature_b, 1e-3)  # conformal contact: keep Hertz finite
                unit = hertz(1.0, contact.curvature_a, curvature_b, modulus)
                arrays["hertz_k"][s, i] = unit.penetration ** -1.5
                arrays["a1"][s, i], arrays["b1"][s, i] = unit.a, unit.b
                coefficients = creep.kalker_coefficients(unit.a, unit.b, nu)
                for name, value in zip(("c11", "c22", "c23", "c33"), coefficients):
                    arrays[name][s, i] = value
        return cls(table.y[keep], table.z[keep], table.roll[keep], modulus=modulus, shear_modulus=shear, nu=nu,
                   **arrays)

    @classmethod
    def conical(cls, base: "ContactArrays", conicity: float, radius: float | None = None,
                half_distance: float | None = None) -> "ContactArrays":
        """Conical wheels on knife-edge rails with the Hertz and Kalker data of ``base`` at its centre.

        The linearised contact of Wickens' and Kalker's linear theory: rolling radii r0 +- conicity*y
        (left grows as the wheelset shifts left), the contact points stay on the rails at +-b
        (``half_distance``, default the base table's centred value; r0 = ``radius``, default its
        centred rolling radius), contact angle zero, and the
        wheelset rolls by conicity*y/b. Every column is linear in y, so a two-row table is exact.
        """
        i, w = base.lookup(0.0)
        centre = {name: (1 - w) * getattr(base, name)[:, i] + w * getattr(base, name)[:, i + 1]
                  for name in cls.PACKED}
        b = float(np.mean(centre["offset"])) if half_distance is None else half_distance
        r0 = float(np.mean(centre["radius"])) if radius is None else radius
        y = np.array([-0.02, 0.02])
        side = np.array([[1.0], [-1.0]])
        columns = {name: np.repeat(np.mean(centre[name]) * np.ones((2, 1)), 2, axis=1) for name in cls.PACKED}
        columns["offset"] = b - side * y
        columns["radius"] = r0 + side * conicity * y
        columns["angle"] = np.zeros((2, 2))
        return cls(y, np.zeros(2), conicity * y / b, modulus=base.modulus, shear_modulus=base.shear_modulus,
                   nu=base.nu, **columns)

    # columns of `packed`, per side: one interpolation serves all of them
    PACKED = ("offset", "radius", "angle", "hertz_k", "a1", "b1", "c11", "c22", "c23", "c33")

    def __post_init__(self):
        self.packed = np.stack([getattr(self, name) for name in self.PACKED], axis=1)  # (2, columns, n)
        self.lift_roll = np.stack([self.z, self.roll])  # (2, n)

    def row(self, y: float):
        """Interpolated (lift, roll) and per-side columns (PACKED order) at shift y, as Python floats."""
        i, w = self.lookup(y)
        lift, roll = (self.lift_roll[:, i] * (1 - w) + self.lift_roll[:, i + 1] * w).tolist()
        sides = (self.packed[:, :, i] * (1 - w) + self.packed[:, :, i + 1] * w).tolist()
        return lift, roll, sides

    def lookup(self, y: float):
        """Index and weight for linear interpolation at shift y (clamped to the table)."""
        grid = self.y
        y = min(max(y, grid[0]), grid[-1])
        i = min(int(np.searchsorted(grid, y)) - 1, len(grid) - 2)
        i = max(i, 0)
        w = (y - grid[i]) / (grid[i + 1] - grid[i])
        return i, w


@dataclass(frozen=True)
class ContactParameters:
    friction: float = 0.3
    creep_law: str = "kalker_she"  # 'kalker_she', 'fastsim', 'polach' or 'linear'
    normal_damping: float = 1e5  # N s/m along the normal, for numerical stability (small)
    minimum_speed: float = 0.5  # m/s: creepages are referred to max(|V|, this)


def wheelset_forces(arrays: ContactArrays, params: ContactParameters, position, rotation, velocity,
                    angular_velocity, rails=(0.0, 0.0, 0.0, 0.0)):
    """Total force and torque (about the centre, global frame) of both wheels, and per-wheel details.

    ``position``: wheelset centre (global, m) with x along the straight track, y left, z up
    (z measured from the wheelset centre's height over the rail tops in the nominal position);
    ``rotation``: 3x3 rotation matrix of the wheelset (body y along the axle);
    ``velocity``, ``angular_velocity``: global; ``rails``: (lateral left, vertical left,
    lateral right, vertical right) displacement of the rails at the wheelset's x.
    """
    lat_l, vert_l, lat_r, vert_r = rails
    rail_centre_y, rail_centre_z = 0.5 * (lat_l + lat_r), 0.5 * (vert_l + vert_r)
    rail_roll = (vert_l - vert_r) / (2 * 0.75)
    z_rigid, roll_rigid, sides = arrays.row(position[1] - rail_centre_y)
    # actual lift and roll of the wheelset relative to the rails (roll: the axle's tilt about x)
    axle = (rotation[0][1], rotation[1][1], rotation[2][1])  # body y axis in global
    roll_rel = math.atan2(axle[2], axle[1]) - rail_roll
    z_rel = position[2] - rail_centre_z
    speed = max(abs(velocity[0]), params.minimum_speed)
    vx, vy, vz = velocity
    wx, wy, wz = angular_velocity
    fx_total = fy_total = fz_total = 0.0
    tx = ty = tz = 0.0
    details = []
    for side, (e, r, delta, k, a1, b1, c11, c22, c23, c33) in zip((1.0, -1.0), sides):
        # vertical overlap at this wheel's contact: rigid position minus actual (roll lifts the left)
        overlap = (z_rigid + side * e * roll_rigid) - (z_rel + side * e * roll_rel)
        sd, cd = math.sin(delta), math.cos(delta)
        penetration = overlap * cd
        ny, nz = -side * sd, cd  # normal from the rail into the wheel
        ly, lz = cd, side * sd  # lateral direction in the contact plane
        # contact point relative to the centre: along the axle by +-e, down by r
        ax, ay, az = side * e * axle[0], side * e * axle[1], side * e * axle[2] - r
        sx, sy, sz = vx + wy * az - wz * ay, vy + wz * ax - wx * az, vz + wx * ay - wy * ax
        n_force = 0.0
        if penetration > 0.0:
            n_force = max(k * penetration**1.5 - params.normal_damping * (sy * ny + sz * nz), 0.0)
        fx = fy = xi = eta = spin = 0.0
        if n_force > 0.0:
            xi = sx / speed
            eta = (sy * ly + sz * lz) / speed
            spin = (wy * ny + wz * nz) / speed
            cube = n_force ** (1.0 / 3.0)
            fx, fy = creep_forces(params, xi, eta, spin, a1 * cube, b1 * cube, n_force, arrays.shear_modulus,
                                  (c11, c22, c23, c33))
        wheel_y, wheel_z = fy * ly + n_force * ny, fy * lz + n_force * nz
        fx_total += fx
        fy_total += wheel_y
        fz_total += wheel_z
        tx += ay * wheel_z - az * wheel_y
        ty += az * fx - ax * wheel_z
        tz += ax * wheel_y - ay * fx
        details.append({"normal_force": n_force, "longitudinal_force": fx, "lateral_force": fy,
                        "penetration": penetration, "xi": xi, "eta": eta, "spin": spin, "contact_angle": delta,
                        "rolling_radius": r, "Y": wheel_y, "Q": wheel_z})
    return [fx_total, fy_total, fz_total], [tx, ty, tz], details


def creep_forces(params: ContactParameters, xi, eta, spin, a, b, normal_force, shear_modulus, coefficients):
    law = params.creep_law
    if law == "linear":  # Kalker's linear theory, unsaturated (for linear stability analysis)
        fx, fy, _ = creep.linear_forces(xi, eta, spin, a, b, shear_modulus, coefficients)
        return fx, fy
    if law == "kalker_she":
        fx, fy, _ = creep.linear_forces(xi, eta, spin, a, b, shear_modulus, coefficients)
        return creep.shen_hedrick_elkins(float(fx), float(fy), normal_force, params.friction)
    if law == "fastsim":
        return creep.fastsim(xi, eta, spin, a, b, normal_force, params.friction, shear_modulus, coefficients,
                             strips=12, elements=12)
    if law == "polach":
        return creep.polach(xi, eta, spin, a, b, normal_force, params.friction, shear_modulus, coefficients)
    raise ValueError(f"unknown creep law {law!r}; known: {', '.join(creep.CREEP_LAWS)}")
