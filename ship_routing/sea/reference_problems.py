# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The reference problems of SPEC §4 as media with their closed-form answers.

The problems are dimensionless; here lengths are metres, speeds m/s and
times seconds (``k`` in 1/s, the shear ``s`` in 1/s), so pass the solver a
tolerance ``tol_m`` on that scale.  Every medium offers the solver contract
``made_good(x, y, track, t=0.0) -> motion.SpeedMadeGood`` and is a Zermelo
medium: still-water speed ``V(x, y)`` plus a current ``c(x, y)``, so that
(SPEC §3) ``c⊥ = c·(−sin φ, cos φ)``, the heading to steer is
``α = φ + arcsin(−c⊥/V)`` and ``G = (V² − c⊥²)^½ + c∥``; infeasible where
``V <= 0``, ``|c⊥| >= V`` or ``G <= 0``.  :class:`HeadingSpeedMedium` is the
other kind: no current, a speed ``V(x, y, φ)`` that depends on the heading
(Hamilton's Case 2); problem 6's closed form, the support function of the
convex hull of a speed polar, is :func:`polar_hull_speed`.

:func:`problem` returns a :class:`ReferenceProblem` (medium, ends, case and
the exact answer) for benchmarks and tests.
"""

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq
from scipy.spatial import ConvexHull

from ship_routing.sea.motion import SpeedMadeGood


class ZermeloMedium:
    """
    Still-water speed ``speed(x, y)`` (m/s) and current ``current(x, y) -> (u, v)``.

    Both callables broadcast over numpy arrays; ``current=None`` is still
    water.  Time-independent.
    """

    def __init__(self, speed, current=None):
        self._speed = speed
        self._current = current

    def made_good(self, x, y, track, t=0.0):
        """Return the :class:`SpeedMadeGood` along ``track`` (chart yaw) at (x, y)."""
        x, y, track, _ = np.broadcast_arrays(*(np.asarray(a, dtype=float)
                                               for a in (x, y, track, t)))
        vel = np.broadcast_to(np.asarray(self._speed(x, y), dtype=float), x.shape)
        cos_t, sin_t = np.cos(track), np.sin(track)
        if self._current is None:
            c_par = c_perp = np.zeros(x.shape)
        else:
            u, v = (np.broadcast_to(np.asarray(c, dtype=float), x.shape)
                    for c in self._current(x, y))
            c_par = u * cos_t + v * sin_t
            c_perp = -u * sin_t + v * cos_t
        ok = np.isfinite(vel) & (vel > 0.0) & (np.abs(c_perp) < vel)
        safe_v = np.where(ok, vel, 1.0)
        ratio = np.where(ok, -c_perp / safe_v, 0.0)
        ground = safe_v * np.sqrt(1.0 - ratio * ratio) + c_par
        ok &= ground > 0.0
        return SpeedMadeGood(ground_speed=np.where(ok, ground, 0.0),
                             heading=np.where(ok, track + np.arcsin(ratio), track),
                             water_speed=np.where(np.isfinite(vel), vel, 0.0), feasible=ok)


class HeadingSpeedMedium:
    """
    No current and a speed ``speed(x, y, heading) -> m/s`` (Hamilton's Case 2, SPEC §2.1).

    The heading to steer is the track itself (α = φ) and ``G = V(x, y, φ)``;
    infeasible where V is not finite or ``V <= 0``.  ``speed`` broadcasts
    over numpy arrays; time-independent.
    """

    def __init__(self, speed):
        self._speed = speed

    def made_good(self, x, y, track, t=0.0):
        """Return the :class:`SpeedMadeGood` along ``track`` (chart yaw) at (x, y)."""
        x, y, track, _ = np.broadcast_arrays(*(np.asarray(a, dtype=float)
                                               for a in (x, y, track, t)))
        vel = np.broadcast_to(np.asarray(self._speed(x, y, track), dtype=float), x.shape)
        ok = np.isfinite(vel) & (vel > 0.0)
        ground = np.where(ok, vel, 0.0)
        return SpeedMadeGood(ground_speed=ground, heading=np.array(track, copy=True),
                             water_speed=ground.copy(), feasible=ok)


def polar_points(medium, n_directions=7200, x=0.0, y=0.0, t=0.0):
    """
    Return ``(directions, points)``: the speed polar of ``medium`` at (x, y, t).

    ``directions`` (n,) chart yaw on [−π, π); ``points`` (n, 2) the ends of
    the ground-velocity vectors ``G(φ)·(cos φ, sin φ)`` (m/s), zero where the
    direction is not feasible.
    """
    n_directions = int(n_directions)
    if n_directions < 8:
        raise ValueError(f'n_directions must be >= 8, got {n_directions!r}')
    phi = np.linspace(-np.pi, np.pi, n_directions, endpoint=False)
    mg = medium.made_good(np.full(phi.shape, float(x)), np.full(phi.shape, float(y)), phi, t)
    g = np.where(mg.feasible, mg.ground_speed, 0.0)
    return phi, np.column_stack((g * np.cos(phi), g * np.sin(phi)))


def polar_support(points, bearing):
    """Return the support function ``max_k p_k·(cos φ, sin φ)`` of the polar points (m/s)."""
    points = np.asarray(points, dtype=float)
    return float(np.max(points @ np.array([np.cos(bearing), np.sin(bearing)])))


def polar_hull_speed(points, bearing):
    """
    Return the best speed made good along ``bearing`` by mixing headings (m/s).

    SPEC §4 problem 6: in a homogeneous sea whose speed depends on heading,
    sailing headings k for fractions λ_k of the time makes good the velocity
    ``Σ λ_k p_k``, any point of the convex hull of the polar.  The least time
    over a displacement d along φ is therefore ``T = d / s`` with
    ``s = max{s : s·(cos φ, sin φ) in the hull}``, the hull's radial function
    (where the polar is not convex along φ the route tacks between the two
    hull vertices whose edge the bearing crosses, in any order).  It equals the
    support function :func:`polar_support` (SPEC §4's wording) only where φ
    is an axis of symmetry of the polar, e.g. straight into a uniform sea.
    ``points`` (n, 2) as :func:`polar_points` gives them; the hull is scipy's
    (Qhull) and must contain the origin.
    """
    points = np.asarray(points, dtype=float)
    hull = ConvexHull(points)
    normal, offset = hull.equations[:, :2], hull.equations[:, 2]   # n·p + b <= 0 inside
    if np.any(offset > 0.0):
        raise ValueError('points must surround the origin (a ship that can make way '
                         'in every direction by mixing headings), got a hull without it')
    rate = normal @ np.array([np.cos(bearing), np.sin(bearing)])
    ahead = rate > 0.0
    return float(np.min(-offset[ahead] / rate[ahead]))


def homogeneous_polar_time(medium, distance_m, bearing, n_directions=7200):
    """Return problem 6's least time ``d / s(φ)`` (s) in the homogeneous ``medium``."""
    _, points = polar_points(medium, n_directions)
    return float(distance_m) / polar_hull_speed(points, bearing)


def uniform_medium(speed_ms):
    """Return problem 1's medium: speed ``speed_ms`` everywhere, no current."""
    return ZermeloMedium(lambda x, y: np.full(np.shape(x), float(speed_ms)))


def linear_speed_medium(k):
    """Return problem 2's medium: ``V = k·y`` (m/s) above the line y = 0, not navigable below."""
    return ZermeloMedium(lambda x, y: float(k) * np.asarray(y, dtype=float))


def linear_speed_time(k, start_xy, goal_xy):
    """Return problem 2's least time ``(1/k)·arccosh(1 + d²/(2·h1·h2))`` (s)."""
    (x1, h1), (x2, h2) = start_xy, goal_xy
    d2 = (x2 - x1) ** 2 + (h2 - h1) ** 2
    return float(np.arccosh(1.0 + d2 / (2.0 * h1 * h2)) / k)


def linear_speed_arc(start_xy, goal_xy):
    """Return ``(x_centre, radius)`` of problem 2's track: the circle centred on y = 0."""
    (x1, h1), (x2, h2) = start_xy, goal_xy
    xc = 0.5 * (x1 + x2) + 0.5 * (h2 * h2 - h1 * h1) / (x2 - x1)
    return float(xc), float(np.hypot(x1 - xc, h1))


def uniform_current_medium(speed_ms, current_uv):
    """Return problem 3's medium: speed ``speed_ms`` in the uniform current ``(u, v)``."""
    u, v = (float(c) for c in current_uv)
    return ZermeloMedium(lambda x, y: np.full(np.shape(x), float(speed_ms)),
                         lambda x, y: (np.full(np.shape(x), u), np.full(np.shape(x), v)))


def uniform_current_time(speed_ms, current_uv, displacement_xy):
    """Return the positive root T of ``(V² − |w|²)T² + 2(d·w)T − |d|² = 0`` (s)."""
    w = np.asarray(current_uv, dtype=float)
    d = np.asarray(displacement_xy, dtype=float)
    a = speed_ms ** 2 - w @ w
    b = 2.0 * (d @ w)
    c = -(d @ d)
    return float((-b + np.sqrt(b * b - 4.0 * a * c)) / (2.0 * a))


def shear_current_medium(speed_ms, shear_per_s):
    """Return problem 4's medium: speed ``speed_ms`` in the current ``u = s·y`` along x."""
    s = float(shear_per_s)
    return ZermeloMedium(lambda x, y: np.full(np.shape(x), float(speed_ms)),
                         lambda x, y: (s * np.asarray(y, dtype=float), np.zeros(np.shape(x))))


def shear_current_time(speed_ms, shear_per_s, distance_m):
    """
    Return problem 4's least time (s) from (0, 0) to (d, 0) in ``u = s·y``.

    Zermelo: ``tan θ = tan θ0 − s·t`` and ``V·sec θ + s·y`` constant; the
    track is symmetric (θ from θ0 to −θ0, ``T = 2·tan θ0 / s``) and its
    length along x is ``(V/s)·[arsinh τ + τ·(1 + τ²)^½]`` with ``τ = tan θ0``.
    """
    target = shear_per_s * distance_m / speed_ms
    tau = brentq(lambda q: np.arcsinh(q) + q * np.hypot(1.0, q) - target, 0.0, target + 1.0,
                 xtol=1e-15, rtol=1e-15)
    return float(2.0 * tau / shear_per_s)


def refraction_band_medium(v1, v2, half_width_m):
    """
    Return problem 5's medium: speed ``v1``, rising smoothly to ``v2`` on the axis y = 0.

    ``V = v1 + (v2 − v1)·cos²(π·y / (2·half_width_m))`` for ``|y| < half_width_m``
    (continuous with its slope), ``v1`` elsewhere: a narrow band of fast water
    standing in for the axis of a fair current.
    """
    v1, v2, w = float(v1), float(v2), float(half_width_m)

    def speed(x, y):
        y = np.asarray(y, dtype=float)
        bump = np.where(np.abs(y) < w, np.cos(0.5 * np.pi * np.clip(y / w, -1.0, 1.0)) ** 2, 0.0)
        return v1 + (v2 - v1) * bump

    return ZermeloMedium(speed)


def refraction_join(a_m, v1, v2):
    """Return Fales' join distance ``x = a·V1/(V2² − V1²)^½`` (SPEC §2.2, §4 problem 5)."""
    return float(a_m * v1 / np.sqrt(v2 * v2 - v1 * v1))


def refraction_time(a_m, along_m, v1, v2):
    """Return ``(a² + x²)^½/V1 + (y − x)/V2`` with the optimal x (SPEC §2.2), s."""
    x = refraction_join(a_m, v1, v2)
    return float(np.hypot(a_m, x) / v1 + (along_m - x) / v2)


@dataclass(frozen=True)
class ReferenceProblem:
    """A SPEC §4 problem: medium, end points (m), case and the exact least time (s)."""

    name: str
    medium: object
    start_xy: tuple
    goal_xy: tuple
    case: int
    exact_time_s: float
    extra: dict = field(default_factory=dict)


def problem(number):
    """
    Return SPEC §4 reference problem ``number`` (1–6) with the spec's numbers.

    1: V = 1 from (0, 0) to (3, 4), T = 5.  2: V = y (k = 1) from (0, 1) to
    (4, 1), T = 2.88727.  3: V = 1 in w = (0.3, 0.4) from (0, 0) to (4, 0).
    4: V = 1, u = 0.5·y from (0, 0) to (4, 0), T = 3.57067.  5: V1 = 1 off
    and V2 = 2 on the axis y = 0 (band half-width 0.1), from P = (0, 1)
    (a = 1) to A = (3, 0), join point x = 1/√3.  6: heading-dependent
    ``V(φ) = 1 − 0.75·cos φ`` (the limaçon of Hamilton's continuous model at
    an extreme height; slowest heading +x, not convex there) from (0, 0) to
    (4, 0): ``T = 4 / s(0)`` with ``s(0) = max_θ V(θ)·cos θ = 1/3`` at
    ``cos θ = 2/3``, T = 12 (the straight line takes 16); Case 2.
    """
    if number == 1:
        return ReferenceProblem('uniform', uniform_medium(1.0), (0.0, 0.0), (3.0, 4.0), 1, 5.0)
    if number == 2:
        start, goal = (0.0, 1.0), (4.0, 1.0)
        xc, radius = linear_speed_arc(start, goal)
        return ReferenceProblem('linear speed', linear_speed_medium(1.0), start, goal, 1,
                                linear_speed_time(1.0, start, goal),
                                {'k': 1.0, 'centre_x': xc, 'radius': radius})
    if number == 3:
        w = (0.3, 0.4)
        return ReferenceProblem('uniform current', uniform_current_medium(1.0, w), (0.0, 0.0),
                                (4.0, 0.0), 2, uniform_current_time(1.0, w, (4.0, 0.0)),
                                {'current': w, 'speed': 1.0})
    if number == 4:
        return ReferenceProblem('linear shear', shear_current_medium(1.0, 0.5), (0.0, 0.0),
                                (4.0, 0.0), 2, shear_current_time(1.0, 0.5, 4.0),
                                {'speed': 1.0, 'shear': 0.5})
    if number == 5:
        a, along, v1, v2, w = 1.0, 3.0, 1.0, 2.0, 0.1
        return ReferenceProblem('refraction', refraction_band_medium(v1, v2, w), (0.0, a),
                                (along, 0.0), 1, refraction_time(a, along, v1, v2),
                                {'a': a, 'v1': v1, 'v2': v2, 'half_width': w,
                                 'join_x': refraction_join(a, v1, v2)})
    if number == 6:
        medium = HeadingSpeedMedium(lambda x, y, heading: 1.0 - 0.75 * np.cos(heading))
        return ReferenceProblem('homogeneous polar', medium, (0.0, 0.0), (4.0, 0.0), 2,
                                12.0,
                                {'support_speed': 1.0 / 3.0, 'tack_angle': np.arccos(2.0 / 3.0),
                                 'straight_time': 16.0})
    raise ValueError('number must be one of 1, 2, 3, 4, 5, 6, got %r' % (number,))
