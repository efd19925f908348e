"""Contact geometry of a wheelset on a track, tabulated against the wheelset's lateral shift.

Plain numpy. Must not import Exudyn, railsim.config or other physics rooms.

Frames: the track cross-section has Y to the left and Z up, with its origin at the track centre
at top-of-rail level. Each rail is placed so that its gauge point (14 mm below its top) lies at
Y = +-gauge/2. Each wheel is placed so that its tread datum lies at +-(flange_back/2 + datum_from_back)
from the wheelset centre, at radius r0 below the axle. The wheelset shifts laterally by y (to the
left, +Y), lifts by z and rolls by phi (right-handed about the direction of travel, so +phi lifts
the left wheel). For each y, the z and phi at which both wheels touch their rails (rigid, no
penetration) follow from the vertical gap between the profiles (a 2-D method, yaw neglected).

Per side and contact point: lateral position on the rail and on the wheel, rolling radius,
contact angle (positive when the normal pushes the wheel towards the track centre, as on the
flange), and the principal relative curvatures A (rolling direction) and B (lateral) for Hertz.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from railsim.wheelrail.profiles import S1002_DATUM_FROM_BACK, Profile

SECOND_CONTACT_GAP = 2e-5  # m: a second local minimum of the gap this close counts as a second contact


@dataclass(frozen=True)
class Layout:
    """Where wheels and rails sit.

    Attributes
    ----------
    gauge : float
        Between the gauge points 14 mm below the top of rail, m (default 1.435 m).
    flange_back : float
        Between the inner faces of the wheels, m (default 1.360 m).
    wheel_radius : float
        Nominal rolling radius at the tread datum, m (default 0.46 m).
    datum_from_back : float
        Tread datum from the wheel's inner face, m (S1002: 70 mm).
    rail_inclination : float
        rad (default atan(1/40)).
    rail_top_half_spacing : float or None
        Test layouts: place the rail tops at +- this (m) instead of the gauge points at +- gauge / 2.
    """

    gauge: float = 1.435  # m, between the gauge points 14 mm below the top of rail
    flange_back: float = 1.360  # m, between the inner faces of the wheels
    wheel_radius: float = 0.46  # m, nominal rolling radius at the tread datum
    datum_from_back: float = S1002_DATUM_FROM_BACK  # m, tread datum from the wheel's inner face
    rail_inclination: float = math.atan(1 / 40)  # rad
    # test layouts: place the rail tops at +-this instead of the gauge points at +-gauge/2
    rail_top_half_spacing: float | None = None


@dataclass
class Contact:
    """One contact point of one side, SI units.

    Attributes
    ----------
    rail_y : float
        Lateral coordinate on the rail profile, m (field side +).
    wheel_y : float
        Lateral coordinate on the wheel profile, m.
    track_y : float
        Lateral position in the track frame, m (left +).
    rolling_radius : float
        m.
    contact_angle : float
        rad, positive when the normal pushes the wheel towards the track centre (as on the flange).
    curvature_a, curvature_b : float
        Relative curvatures in the rolling direction and across it, 1/m (convex positive), for Hertz.
    gap : float
        The vertical gap there, m (0 at the primary contact).
    """

    rail_y: float  # lateral coordinate on the rail profile (field side +)
    wheel_y: float  # lateral coordinate on the wheel profile
    track_y: float  # lateral position in the track frame, Y (left +)
    rolling_radius: float
    contact_angle: float  # rad, + pushes the wheel towards the track centre
    curvature_a: float  # 1/m, relative curvature in the rolling direction
    curvature_b: float  # 1/m, relative curvature across (convex positive)
    gap: float = 0.0  # m, the vertical gap there (0 at the primary contact)


class WheelsetOnTrack:
    """A wheel profile and a rail profile (left side; the right mirrored) in a layout.

    Parameters
    ----------
    wheel : Profile
        A wheel profile (``kind`` "wheel").
    rail : Profile
        A rail profile (``kind`` "rail"); it is turned to ``layout.rail_inclination``.
    layout : Layout, optional
        Gauge, flange-back spacing, radius and inclination (default: standard gauge, S1002/UIC60 1:40).

    Raises
    ------
    ValueError
        When the profiles are not a wheel and a rail.
    """

    def __init__(self, wheel: Profile, rail: Profile, layout: Layout = Layout()):
        if wheel.kind != "wheel" or rail.kind != "rail":
            raise ValueError("need a wheel profile and a rail profile")
        self.wheel, self.layout = wheel, layout
        self.rail = rail.inclined(layout.rail_inclination - rail.inclination)
        if layout.rail_top_half_spacing is None:
            self.rail_offset = layout.gauge / 2 - self.rail.gauge_point()  # Y of the rail profile origin
        else:
            self.rail_offset = layout.rail_top_half_spacing - self.rail.top[0]
        self.wheel_offset = layout.flange_back / 2 + layout.datum_from_back  # wheelset Y of the wheel datum

    # --- the wheel surface in the track frame -------------------------------------------------
    def _wheel_points(self, side: int, y: float, z: float, phi: float):
        """Track-frame (Y, Z) of the wheel profile of ``side`` (+1 left, -1 right), Y increasing."""
        lateral = side * (self.wheel_offset + self.wheel.y)  # wheelset frame
        vertical = -self.layout.wheel_radius + self.wheel.z
        c, s = math.cos(phi), math.sin(phi)
        big_y = y + c * lateral - s * vertical
        big_z = self.layout.wheel_radius + z + s * lateral + c * vertical
        order = np.argsort(big_y)
        return big_y[order], big_z[order]

    def _rail_points(self, side: int):
        big_y = side * (self.rail_offset + self.rail.y)
        order = np.argsort(big_y)
        return big_y[order], self.rail.z[order]

    def _gap(self, side: int, y: float, z: float, phi: float):
        """Vertical gap wheel - rail on the rail's points where both exist; (Y, gap)."""
        rail_y, rail_z = self._rail_points(side)
        wheel_y, wheel_z = self._wheel_points(side, y, z, phi)
        inside = (rail_y >= wheel_y[0]) & (rail_y <= wheel_y[-1])
        return rail_y[inside], np.interp(rail_y[inside], wheel_y, wheel_z) - rail_z[inside]

    @staticmethod
    def _minimum(big_y, gap):
        """Minimum of a sampled gap refined by a parabola through it and its neighbours: (Y, gap, index)."""
        i = int(np.argmin(gap))
        if 0 < i < len(gap) - 1:
            a, b, c = np.polyfit(big_y[i - 1:i + 2] - big_y[i], gap[i - 1:i + 2], 2)
            if a > 0:
                shift = -b / (2 * a)
                if big_y[i - 1] - big_y[i] <= shift <= big_y[i + 1] - big_y[i]:
                    return float(big_y[i] + shift), float(c - b * b / (4 * a)), i
        return float(big_y[i]), float(gap[i]), i

    def equilibrium(self, y: float, iterations: int = 60, tolerance: float = 1e-10):
        """Lift and roll at which both wheels touch their rails (rigid, no penetration) for a lateral shift.

        Newton on (z, phi): d gap/dz = 1; d gap/dphi = (Y_c - y) - slope (r0 + z), where slope is dZ/dY
        of the surfaces at the contact (rolling moves the wheel surface sideways by about r0 dphi, which
        matters on the steep flange).

        Parameters
        ----------
        y : float
            Lateral shift of the wheelset, m (left +).
        iterations : int, optional
            At most this many Newton steps (default 60).
        tolerance : float, optional
            On both minimum gaps, m (default 1e-10).

        Returns
        -------
        z : float
            Lift of the wheelset centre, m.
        phi : float
            Roll, rad (+ lifts the left wheel).
        """
        z = phi = 0.0
        radius = self.layout.wheel_radius
        for _ in range(iterations):
            yl, gl, _ = self._minimum(*self._gap(+1, y, z, phi))
            yr, gr, _ = self._minimum(*self._gap(-1, y, z, phi))
            if abs(gl) < tolerance and abs(gr) < tolerance:
                break
            slope_left = float(self.rail.slope(yl - self.rail_offset))
            slope_right = -float(self.rail.slope(-yr - self.rail_offset))
            arm_left = (yl - y) - slope_left * (radius + z)
            arm_right = (yr - y) - slope_right * (radius + z)
            determinant = arm_right - arm_left
            dz = -(gl * arm_right - gr * arm_left) / determinant
            dphi = -(gr - gl) / determinant
            z, phi = z + dz, phi + dphi
        return z, phi

    def _contact_at(self, side: int, big_y: float, y: float, z: float, phi: float, gap: float) -> Contact:
        rail_y = side * big_y - self.rail_offset
        # back into the wheelset frame (rotate by -phi about the axle centre)
        c, s = math.cos(phi), math.sin(phi)
        rail_z = float(np.interp(rail_y, self.rail.y, self.rail.z))
        dy, dz = big_y - y, rail_z + gap - (self.layout.wheel_radius + z)
        lateral = c * dy + s * dz
        wheel_y = side * lateral - self.wheel_offset
        wheel_z = float(np.interp(wheel_y, self.wheel.y, self.wheel.z))
        radius = self.layout.wheel_radius - wheel_z
        # the rail profile's own slope towards its field side is the contact angle (rails do not roll);
        # in the frame of the wheel the same angle less the roll seen from that side
        angle = math.atan(float(self.rail.slope(rail_y)))
        rail_convexity = float(self.rail.curvature(rail_y))
        wheel_convexity = -float(self.wheel.curvature(wheel_y))
        return Contact(rail_y, wheel_y, big_y, radius, angle,
                       curvature_a=0.5 * math.cos(angle) / radius,
                       curvature_b=0.5 * (rail_convexity + wheel_convexity), gap=gap)

    def contacts(self, y: float):
        """The contact points of both wheels at a lateral shift.

        A second local minimum of the gap more than 2 mm from the first and within
        :data:`SECOND_CONTACT_GAP` of touching is reported as a second contact.

        Parameters
        ----------
        y : float
            Lateral shift, m.

        Returns
        -------
        z, phi : float
            Lift (m) and roll (rad) of :meth:`equilibrium`.
        contacts : dict
            {+1 (left): [Contact, ...], -1 (right): [Contact, ...]}, the primary point first.
        """
        z, phi = self.equilibrium(y)
        found = {}
        for side in (+1, -1):
            big_y, gap = self._gap(side, y, z, phi)
            yc, gc, index = self._minimum(big_y, gap)
            points = [self._contact_at(side, yc, y, z, phi, 0.0)]
            # a second local minimum of the gap, away from the first by more than 2 mm, nearly touching
            interior = np.nonzero((gap[1:-1] <= gap[:-2]) & (gap[1:-1] <= gap[2:]))[0] + 1
            far = [j for j in interior if abs(big_y[j] - yc) > 0.002 and gap[j] - gc < SECOND_CONTACT_GAP]
            if far:
                j = min(far, key=lambda k: gap[k])
                points.append(self._contact_at(side, float(big_y[j]), y, z, phi, float(gap[j] - gc)))
            found[side] = points
        return z, phi, found


@dataclass
class ContactTable:
    """Contact geometry against lateral shift (left the +1 side, right the -1 side).

    Attributes
    ----------
    y : ndarray
        Lateral shifts, m.
    z, roll : ndarray
        Lift (m) and roll (rad) of the wheelset at each shift.
    left, right : list of list of Contact
        The contact points of each side at each shift.
    layout : Layout
    """

    y: np.ndarray
    z: np.ndarray
    roll: np.ndarray
    left: list  # list of [Contact, ...] per y
    right: list
    layout: Layout

    def column(self, side: str, name: str, which: int = 0) -> np.ndarray:
        """One attribute of one side's contacts over the table.

        Parameters
        ----------
        side : {"left", "right"}
        name : str
            A :class:`Contact` attribute, e.g. "rolling_radius".
        which : int, optional
            0 the primary contact (default), 1 the second.

        Returns
        -------
        ndarray
            NaN where the side has no such contact.
        """
        rows = self.left if side == "left" else self.right
        return np.array([getattr(r[which], name) if len(r) > which else np.nan for r in rows])

    @property
    def delta_r(self) -> np.ndarray:
        """Rolling-radius difference r_left - r_right, m."""
        return self.column("left", "rolling_radius") - self.column("right", "rolling_radius")

    @property
    def two_point(self) -> np.ndarray:
        """True where either side has a second contact point."""
        return np.array([len(a) > 1 or len(b) > 1 for a, b in zip(self.left, self.right)])

    def half_contact_distance(self) -> float:
        """e0: half the lateral distance between the contact points of the centred wheelset, m."""
        i = int(np.argmin(np.abs(self.y)))
        return 0.5 * float(self.left[i][0].track_y - self.right[i][0].track_y)


JUMP = 0.002  # m: a contact point moving this far between neighbouring rows has jumped


def _jump_point(pair: WheelsetOnTrack, side: int, y_low: float, y_high: float, iterations: int = 30):
    """Bisect to the shift where the contact of ``side`` jumps; both contacts there (two-point contact)."""
    key = +1 if side > 0 else -1
    low = pair.contacts(y_low)[2][key][0].track_y
    for _ in range(iterations):
        middle = 0.5 * (y_low + y_high)
        here = pair.contacts(middle)[2][key][0].track_y
        if abs(here - low) < JUMP:
            y_low = middle
        else:
            y_high = middle
    z, phi = pair.equilibrium(y_high)
    before = pair.contacts(y_low)[2][key][0]
    after = pair.contacts(y_high)[2][key][0]
    # at the switch both points touch: report both, the one the wheelset moves onto second
    first = pair._contact_at(key, before.track_y, y_high, z, phi, 0.0)
    second = pair._contact_at(key, after.track_y, y_high, z, phi, 0.0)
    return y_high, z, phi, [first, second]


def contact_table(pair: WheelsetOnTrack, y_max: float = 0.015, step: float = 1e-4) -> ContactTable:
    """Tabulate the contact geometry for lateral shifts -y_max .. y_max.

    Where a contact point jumps (tread to flange), the shift of the jump is found by bisection and a
    row with both contact points (two-point contact) is inserted there.

    Parameters
    ----------
    pair : WheelsetOnTrack
        The profiles in their layout.
    y_max : float, optional
        Largest shift, m (default 15 mm).
    step : float, optional
        Shift step, m (default 0.1 mm).

    Returns
    -------
    ContactTable
    """
    count = int(round(y_max / step))
    rows = []
    for y in np.arange(-count, count + 1) * step:
        z, phi, found = pair.contacts(float(y))
        rows.append((float(y), z, phi, found[+1], found[-1]))
    inserted = []
    for (y0, _, _, left0, right0), (y1, _, _, left1, right1) in zip(rows, rows[1:]):
        for side, a, b in ((+1, left0, left1), (-1, right0, right1)):
            if abs(a[0].track_y - b[0].track_y) > JUMP:
                y_jump, z, phi, both = _jump_point(pair, side, y0, y1)
                other = pair.contacts(y_jump)[2][-side]
                left, right = (both, other) if side > 0 else (other, both)
                inserted.append((y_jump, z, phi, left, right))
    rows = sorted(rows + inserted, key=lambda row: row[0])
    ys, z, roll, left, right = zip(*rows)
    return ContactTable(np.array(ys), np.array(z), np.array(roll), list(left), list(right), pair.layout)


def flange_contact_shift(pair: WheelsetOnTrack, angle: float = 0.6, y_max: float = 0.02, step: float = 5e-4,
                         iterations: int = 20) -> float:
    """The lateral shift of the wheelset at which its left wheel's rigid contact reaches the flange.

    The flangeway clearance of the centred wheelset: the smallest shift to the left at which the touching
    contact of the left wheel has a contact angle of at least ``angle`` (the flange; S1002 tread contacts stay below
    0.2 rad, flange contacts above 0.7 rad), found by a scan of ``step`` and bisection to step / 2**iterations.

    Parameters
    ----------
    pair : WheelsetOnTrack
        The profiles in their layout (symmetric: the right wheel's clearance is the same to the right).
    angle : float, optional
        Contact angle that marks flange contact, rad (default 0.6, as the strip model's flange split).
    y_max : float, optional
        Largest shift searched, m.
    step : float, optional
        Scan step, m.
    iterations : int, optional
        Bisection steps.

    Returns
    -------
    float
        The shift, m; NaN when no shift up to ``y_max`` reaches the flange.
    """

    def on_flange(y: float) -> bool:
        return pair.contacts(y)[2][+1][0].contact_angle >= angle  # the touching contact (a second one has a gap)

    low = 0.0
    if on_flange(low):
        return 0.0
    high = step
    while not on_flange(high):
        low, high = high, high + step
        if high > y_max + 1e-12:
            return float("nan")
    for _ in range(iterations):
        middle = 0.5 * (low + high)
        low, high = (low, middle) if on_flange(middle) else (middle, high)
    return high


def equivalent_conicity(table: ContactTable, amplitudes) -> np.ndarray:
    """EN 15302 equivalent conicity of a contact table's rolling-radius difference.

    Delta r = r_left - r_right is taken as it is, symmetric or not: the kinematic oscillation
    y'' = -Delta r(y) / (2 e0 r0) swings between turning points of equal potential about the point
    where Delta r = 0, the amplitude is half its peak-to-peak excursion, and the equivalent conicity
    is the cone slope with the same Klingel wavelength (e0 and r0 cancel). See
    :func:`railsim.wheelrail.conicity.equivalent_conicity_from_delta_r`.

    Parameters
    ----------
    table : ContactTable
    amplitudes : array_like
        Wheelset amplitudes y-hat, m.

    Returns
    -------
    ndarray
        Equivalent conicity tan(gamma_e) at each amplitude, dimensionless.

    References
    ----------
    .. [1] EN 15302:2008+A1:2010, Railway applications - Method for determining the equivalent
           contact geometry (equivalent conicity).
    """
    from railsim.wheelrail.conicity import equivalent_conicity_from_delta_r

    return equivalent_conicity_from_delta_r(table.y, table.delta_r, amplitudes)
