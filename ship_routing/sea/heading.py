# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The heading that holds a track in a current, compiled for Hamilton's continuous model.

SPEC §3: the heading α solves ``V(α)·sin(α − φ) = −c⊥``.  For
``V = k·(c0 − (c1 + c2·cos(β − α))·H)`` (Hamilton 1961 eqs. 11–13, ``k`` knots
to m/s, ``H`` feet, β the direction the waves come from) Newton's method on
``f(δ) = V(φ + δ)·sin δ + c⊥`` with ``∂V/∂α = −k·c2·sin(β − α)·H`` runs per
point in one compiled loop: the same steps as
:func:`ship_routing.sea.motion._newton_heading` (numpy, any model with
``speed_slope``), without an array temporary per step.  A point that leaves
``|δ| < π/2``, meets ``f' <= 0`` or does not settle is marked for the
bisection of :mod:`ship_routing.sea.motion`, as there.

With no current the heading is the track itself and :func:`still_water_speed`
gives eq. 11's V along it in one compiled pass (a numpy ufunc, broadcasting):
``cos(rel) = cos(β − φ)`` from the waves' unit vector and the track's cosine
and sine, no angle taken.
"""

import functools
import math

import numba
import numpy as np

from ship_routing import numba_cache
from ship_routing.sea import speed_models
from ship_routing.units import KN_MS, kn_to_ms


@numba.njit('float64(float64, float64, float64, float64, float64, float64)', cache=True)
def _speed(c0, c1, c2, kn, h, rel):
    """Return eq. 11's V (m/s) at height ``h`` (ft) and ``rel`` (rad), 0 where not finite."""
    v = kn * (c0 - (c1 + c2 * math.cos(rel)) * h)
    return v if math.isfinite(v) else 0.0


#: :func:`newton_point`'s status: the heading settled ...
SETTLED = 0
#: ... it did not (the bisection's) ...
UNSETTLED = 1
#: ... or |c⊥| >= V(φ): no first step (the bisection's; heading and speed not set).
NOT_BRACKETED = 2


@numba.njit(cache=True)
def newton_point(h, from_angle, defined, track, cp, c0, c1, c2, kn, max_steps, heading_tol,
                 residual_tol):
    """
    Return ``(status, heading, V(heading))`` of Newton's method at one point.

    ``h`` wave height (ft), ``cp`` c⊥ (m/s), the rest as :func:`solve`.  From
    ``δ = asin(−c⊥ / V(φ))``, steps ``δ ← δ − f / f'`` until the step is below
    ``heading_tol`` and ``|f|`` below ``residual_tol`` (:data:`SETTLED`).  Each
    step's V and sin δ at the new δ serve the convergence test and the next
    step alike (the same values: computed once).
    """
    v = _speed(c0, c1, c2, kn, h, from_angle - track if defined else 0.0)
    return newton_from(v, h, from_angle, defined, track, cp, c0, c1, c2, kn, max_steps,
                       heading_tol, residual_tol)


@numba.njit(cache=True)
def newton_from(v, h, from_angle, defined, track, cp, c0, c1, c2, kn, max_steps, heading_tol,
                residual_tol):
    """
    Return :func:`newton_point`'s answer given ``v`` = V(track), that function's first value.

    (A caller that has V along the track already, to hold it where there is no cross
    current, does not compute it twice.)
    """
    half_pi = 0.5 * math.pi
    if not v > abs(cp):
        return NOT_BRACKETED, track, v
    delta = math.asin(-cp / v)
    if max_steps <= 0:
        return UNSETTLED, track + delta, v
    rel = from_angle - (track + delta) if defined else 0.0
    v = _speed(c0, c1, c2, kn, h, rel)
    sin_d = math.sin(delta)
    for _ in range(max_steps):
        dv = -kn * c2 * math.sin(rel) * h if defined else 0.0
        if not math.isfinite(dv):           # (a non-finite V is 0 already)
            v, dv = 0.0, 0.0
        cos_d = math.cos(delta)
        f = v * sin_d + cp
        slope = dv * sin_d + v * cos_d
        if not (slope > 0.0 and math.isfinite(f)):
            return UNSETTLED, track + delta, v
        step = f / slope
        new = delta - step
        if not abs(new) < half_pi:
            return UNSETTLED, track + delta, v
        delta = new
        rel = from_angle - (track + delta) if defined else 0.0
        v = _speed(c0, c1, c2, kn, h, rel)
        sin_d = math.sin(delta)
        if abs(step) < heading_tol and abs(v * sin_d + cp) <= residual_tol:
            return SETTLED, track + delta, v
    return UNSETTLED, track + delta, v


@numba.njit('void(float64[::1], float64[::1], boolean[::1], float64[::1], float64[::1], '
            'boolean[::1], float64, float64, float64, float64, int64, float64, float64, '
            'float64[::1], float64[::1], boolean[::1])', cache=True)
def _kernel(h_ft, from_angle, defined, track, c_perp, pending, c0, c1, c2, kn, max_steps,
            heading_tol, residual_tol, heading, speed, fallback):
    """Newton per pending point; ``heading``, ``speed`` in place, ``fallback`` marked."""
    for i in range(track.size):
        if not pending[i]:
            continue
        status, alpha, v = newton_point(h_ft[i], from_angle[i], defined[i], track[i],
                                        c_perp[i], c0, c1, c2, kn, max_steps, heading_tol,
                                        residual_tol)
        if status != NOT_BRACKETED:
            heading[i] = alpha
            speed[i] = v
        if status != SETTLED:
            fallback[i] = True


def solve(model, h_ft, from_angle, defined, track, c_perp, pending, heading, speed, *,
          max_steps, heading_tol, residual_tol):
    """
    Solve the pending points of ``track`` (flat float arrays of one length) in place.

    ``model`` a :class:`~ship_routing.sea.speed_models.ContinuousWaveModel`;
    ``h_ft`` wave height (ft), ``from_angle`` (rad), ``defined`` (bool: False
    where the wave direction is undefined and ``rel`` is 0), ``c_perp`` (m/s),
    ``pending`` (bool) the points to solve.  ``heading``, ``speed`` are
    written at the pending points that settle; return the bool mask of
    points left to the bisection.
    """
    fallback = np.zeros(track.size, dtype=bool)
    _kernel(h_ft, from_angle, defined, track, c_perp, pending, float(model.c0_kn),
            float(model.c1_kn_per_ft), float(model.c2_kn_per_ft), kn_to_ms(1.0),
            int(max_steps), float(heading_tol), float(residual_tol), heading, speed, fallback)
    return fallback


_STILL_WATER_SIGNATURE = ('float64(float64, float64, float64, float64, float64, float64, '
                          'float64, float64)')


def _still_water_point(h_ft, from_x, from_y, cos_track, sin_track, c0, c1, c2
                       ):  # pragma: no cover - compiled; tested against the model
    """Eq. 11's V (m/s) along the track; NaN ``from_x``: no direction (head seas)."""
    cos_rel = 1.0 if from_x != from_x else from_x * cos_track + from_y * sin_track
    v = (c0 - (c1 + c2 * cos_rel) * h_ft) * KN_MS
    return v if math.isfinite(v) else 0.0


@functools.lru_cache(maxsize=None)
def _still_water_speed():
    """
    Return :func:`_still_water_point` as a numpy ufunc, built at its first use.

    numba builds a ufunc's loop wrapper whenever it is made (only the
    element function is cached on disk), and that needs numba's whole
    compiler: a plan with currents never calls it, so it is not made at import.
    """
    numba_cache.compiler_ready()   # the wrapper is built on numba's target directly
    return numba.vectorize(_STILL_WATER_SIGNATURE, cache=True)(_still_water_point)


def still_water_speed(model, hs_m, from_x, from_y, track):
    """
    Return eq. 11's V (m/s) along ``track`` (rad) with no current, broadcasting.

    ``model`` a :class:`~ship_routing.sea.speed_models.ContinuousWaveModel`;
    ``hs_m`` and the unit vector the waves come from, ``(from_x, from_y)``
    (NaN where the direction is undefined: head seas), at the positions;
    ``track`` broadcasting against them (its cosine and sine are taken at its
    own shape: a few directions at many positions take a few).  The same V
    as ``model.speed(hs_m, atan2(from_y, from_x) − track)`` to round-off, a
    negative height refused as the model refuses it; 0 where V is not finite.
    """
    track = np.asarray(track, dtype=float)
    return _still_water_speed()(speed_models._height_ft(hs_m), from_x, from_y,
                                np.cos(track), np.sin(track), float(model.c0_kn),
                                float(model.c1_kn_per_ft), float(model.c2_kn_per_ft))
