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
``V <= 0``, ``|c⊥| >= V`` or ``G <= 0``.

:func:`problem` returns a :class:`ReferenceProblem` (medium, ends, case and
the exact answer) for benchmarks and tests.
"""

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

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
    Return SPEC §4 reference problem ``number`` (1–5) with the spec's numbers.

    1: V = 1 from (0, 0) to (3, 4), T = 5.  2: V = y (k = 1) from (0, 1) to
    (4, 1), T = 2.88727.  3: V = 1 in w = (0.3, 0.4) from (0, 0) to (4, 0).
    4: V = 1, u = 0.5·y from (0, 0) to (4, 0), T = 3.57067.  5: V1 = 1 off
    and V2 = 2 on the axis y = 0 (band half-width 0.1), from P = (0, 1)
    (a = 1) to A = (3, 0), join point x = 1/√3.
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
    raise ValueError('number must be one of 1, 2, 3, 4, 5, got %r' % (number,))
