# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The dense check of straight legs through a forecast's sea in one compiled pass (issue 17).

:func:`ship_routing.solve.legs.segments_sailable` (and ``segments_navigable``)
judge a leg by its dense samples: every sample navigable
(:meth:`Sea.navigable <ship_routing.sea.motion.Sea.navigable>`), on a
sailable leg the course held there too (``made_good`` feasible), and no land
cell crossed (``segments_on_land``).  Asked of numpy, a call is a few dozen
array operations, three kernel calls and the samples' arrays, whatever the
number of legs: the corridor optimiser asks a few legs at a time, hundreds
of times a plan, and that work was most of its dense checks.  Here one
kernel walks the legs sample by sample with the same per-point functions as
:mod:`.motion_kernel`'s (:func:`~.motion_kernel._navigable_point`,
:func:`~.motion_kernel._made_good_point`: the same numbers, so the same
verdicts), stops at a leg's first failing sample (the verdict is made) and
asks the land masks' cell walk of the legs whose samples all passed.

The samples are the numpy path's, bit for bit: fraction ``k/(n − 1)`` of
the leg, ``x = ax + frac·(bx − ax)``, ``n`` from
:func:`~ship_routing.solve.legs.sample_count`.  A sample whose heading
needs the bisection sends the call back to the numpy path (None), as
:func:`~.motion_kernel.made_good` does.
"""

import math

import numba
import numpy as np

from ship_routing import numba_cache  # noqa: F401 - kernels load cached, without the compiler
from ship_routing.sea import fields
from ship_routing.sea import motion_kernel
from ship_routing.units import FT_M, KN_MS


def segments_sailable(sea, ax, ay, bx, by, t, counts, yaw, limits):
    """
    Return per leg whether all its dense samples pass and it crosses no land cell, or None.

    ``ax, ay, bx, by`` (M,) finite chart metres, ``t`` (M,) the leg's time,
    ``counts`` (M,) samples per leg (ends included, at least 2), ``yaw``
    (M,) the course judged at the samples (chart rad) or None to judge
    navigability alone; ``limits`` the heading iteration's ``(steps,
    heading tolerance, residual tolerance)``.  None when the sea is not
    the kernels' kind (:func:`~.motion_kernel.packed`, or under the
    circular's ``avoid``) or a sample needs the heading's bisection.
    """
    pack = motion_kernel.packed(sea)
    if pack is None or (yaw is not None and pack.avoid is not None):
        return None
    flat = motion_kernel._frozen_view
    course = yaw is not None
    out = np.empty(ax.size, dtype=bool)
    ship = sea.ship
    if course:
        c0, c1, c2 = float(ship.c0_kn), float(ship.c1_kn_per_ft), float(ship.c2_kn_per_ft)
    else:
        c0 = c1 = c2 = 0.0
    done = _sailable_kernel(flat(ax), flat(ay), flat(bx), flat(by), flat(t),
                            flat(counts, np.int64), flat(yaw if course else ax), course,
                            pack.waves, pack.has_currents, pack.currents, pack.has_scale,
                            pack.scale, pack.land, c0, c1, c2, float(sea.min_speed_ms),
                            int(limits[0]), float(limits[1]), float(limits[2]), out)
    return out if done else None


@numba.njit(cache=True)
def _sailable_kernel(ax, ay, bx, by, t, counts, yaw, course, waves, has_currents, currents,
                     has_scale, scale_grid, land, c0, c1, c2, min_speed, max_steps,
                     heading_tol, residual_tol, out):
    """
    Fill ``out`` per leg (:func:`segments_sailable`); return False if a sample needs the bisection.

    A leg's samples in order: navigable (:func:`~.motion_kernel._navigable_kernel`'s
    test), then (``course``) ``made_good`` feasible along ``yaw``
    (:func:`~.motion_kernel._made_good_kernel`'s steps, land known not to be
    there); the first that fails decides the leg.  Then the land cells
    crossed by the legs still passing (:func:`~.motion_kernel._segments_hit_parts`).
    """
    wx, wxi, wy, wyi, wt, wcoef, wnan = waves
    cx, cxi, cy, cyi, ct, ccoef, cnan = currents
    kx, ky, kval = scale_grid
    with_land = land[1].size > 1
    buf = np.empty((3, 1))
    passed = np.empty(ax.size, dtype=np.int64)
    n_passed = 0
    for s in range(ax.size):
        a0, a1 = ax[s], ay[s]
        ex, ey = bx[s] - a0, by[s] - a1
        tp = t[s]
        n = counts[s]
        raw = yaw[s]
        ok = math.isfinite(tp)
        trk = raw if math.isfinite(raw) else 0.0
        if course and not math.isfinite(raw):
            ok = False                      # (no course: no sample is feasible)
        cos_t, sin_t = math.cos(trk), math.sin(trk)
        # A leg whose sea surely lets the course be held needs its samples navigable only.
        held = course and ok and _surely_held(
            min(a0, bx[s]), max(a0, bx[s]), min(a1, by[s]), max(a1, by[s]), tp, waves,
            has_currents, currents, c0, c1, c2, min_speed)
        k = 0
        while ok and k < n:
            frac = k / (n - 1.0)
            xp = a0 + frac * ex
            yp = a1 + frac * ey
            k += 1
            # Navigable: inside every field's box, wave data, not land.
            ok = math.isfinite(xp) and math.isfinite(yp) and \
                motion_kernel._contains(wx, wy, xp, yp) and \
                (not has_currents or motion_kernel._contains(cx, cy, xp, yp)) and \
                (not has_scale or motion_kernel._contains(kx, ky, xp, yp)) and \
                motion_kernel._has_data(wx, wy, wt, wnan, xp, yp, tp) and \
                not (with_land and motion_kernel._on_land(land, xp, yp))
            if not (ok and course) or held:
                continue
            # The course held there: made_good's steps (finite, not land: known).
            c_par = c_perp = 0.0
            if has_currents:
                u = v = 0.0
                if fields._cubic_point(xp, yp, tp, cx, cxi, cy, cyi, ct, True, ccoef, 2, cnan,
                                       False, 0, fields.UNDEFINED_DIRECTION, buf, 0):
                    u, v = buf[0, 0], buf[1, 0]
                else:
                    ok = False
                c_par = u * cos_t + v * sin_t
                c_perp = -u * sin_t + v * cos_t
                if not (math.isfinite(c_par) and math.isfinite(c_perp)):
                    ok = False
                    c_par = c_perp = 0.0
            hs = dx = dy = 0.0
            if fields._cubic_point(xp, yp, tp, wx, wxi, wy, wyi, wt, True, wcoef, 3, wnan, True,
                                   0, fields.UNDEFINED_DIRECTION, buf, 0):
                hs, dx, dy = buf[0, 0], buf[1, 0], buf[2, 0]
                if not (math.isfinite(hs) and math.isfinite(dx) and math.isfinite(dy)):
                    ok = False
                    hs = dx = dy = 0.0
            else:
                ok = False
            settled, ok, _, _, _ = motion_kernel._steer(
                ok, hs, dx, dy, trk, cos_t, sin_t, c_par, c_perp, has_currents, c0, c1, c2,
                min_speed, max_steps, heading_tol, residual_tol)
            if not settled:
                return False
            if has_scale:
                ok = ok and motion_kernel._scale_at(kx, ky, kval, xp, yp)[1]
        out[s] = ok
        if ok:
            passed[n_passed] = s
            n_passed += 1
    if n_passed and with_land:
        keep = passed[:n_passed]
        hit = np.zeros(n_passed, dtype=np.bool_)
        motion_kernel._segments_hit_parts(ax[keep], ay[keep], bx[keep], by[keep], land, hit)
        for q in range(n_passed):
            if hit[q]:
                out[keep[q]] = False
    return True


#: Relative margin on the bounds of :func:`_surely_held` (round-off is ~1e-16 of them).
BOUND_RTOL = 1e-9
#: ... and on the least speed, relative and absolute (m/s).
SPEED_MARGIN = 1e-6
#: A current at most this fraction of the least speed through the water surely lets any
#: course be held (|sin δ| <= 1/2: G >= V·cos 30° − c > 0).
CURRENT_FRACTION = 0.5


@numba.njit(cache=True)
def _surely_held(x0, x1, y0, y1, t, waves, has_currents, currents, c0, c1, c2, min_speed):
    """
    Return True when every point of the box [x0, x1]×[y0, y1] at t, navigable, is feasible.

    :func:`~.motion_kernel._made_good_kernel`'s verdict there is then True
    along any course, so the samples need not ask it.  A cubic B-spline is a
    convex combination of its 16 coefficients (weights ≥ 0 summing to 1;
    the time blend likewise), so the wave height is at most ``H``, the
    largest coefficient of the cells the box meets (:func:`_largest`), and
    the current at most ``C`` in norm.  Eq. 11 gives ``V ≥ V_lo =
    KN_MS·(c0 − max(0, (c1 + |c2|)·H))`` along any heading; with ``V_lo`` above
    the least speed and ``C ≤ V_lo/2`` every heading that holds the course
    (Newton's, or the bisection's when Newton does not settle: a root exists
    since ``|c⊥| < V``) has ``|sin δ| ≤ 1/2`` and ``G = V·cos δ + c∥ > 0``.
    A cell with a no-data corner or a coefficient that is not finite gives
    False (the samples are asked, as ever).
    """
    wx, wxi, wy, wyi, wt, wcoef, wnan = waves
    h = _largest(wcoef, 1, wnan, wx, wxi, wy, wyi, wt, x0, x1, y0, y1, t)
    h = h * (1.0 + BOUND_RTOL)
    v_lo = KN_MS * (c0 - max(0.0, (c1 + abs(c2)) * h / FT_M)) * (1.0 - BOUND_RTOL)
    if not (v_lo > 0.0 and v_lo > min_speed * (1.0 + SPEED_MARGIN) + SPEED_MARGIN):
        return False
    if not has_currents:
        return True
    cx, cxi, cy, cyi, ct, ccoef, cnan = currents
    c = _largest(ccoef, 2, cnan, cx, cxi, cy, cyi, ct, x0, x1, y0, y1, t)
    return c * (1.0 + BOUND_RTOL) <= CURRENT_FRACTION * v_lo


@numba.njit(cache=True)
def _largest(coef, nv, nan_mask, xa, x_inv, ya, y_inv, ta, x0, x1, y0, y1, t):
    """
    Return the largest norm of the first ``nv`` spline coefficients the box's points use at t.

    The cells of :func:`fields._cubic_point` at the box's corners, one more
    on every side (round-off in a sample's position), their 4×4 stencils, at
    the slabs of time t (both when blended); +inf when a cell has a no-data
    corner (the NaN rule) or a coefficient is not finite.
    """
    nx, ny, nt = xa.size, ya.size, ta.size
    i0 = fields._find(xa, x_inv, min(max(x0, xa[0]), xa[-1]))[0]
    i1 = fields._find(xa, x_inv, min(max(x1, xa[0]), xa[-1]))[0]
    j0 = fields._find(ya, y_inv, min(max(y0, ya[0]), ya[-1]))[0]
    j1 = fields._find(ya, y_inv, min(max(y1, ya[0]), ya[-1]))[0]
    i0, i1 = max(i0 - 1, 0), min(i1 + 1, nx - 2)
    j0, j1 = max(j0 - 1, 0), min(j1 + 1, ny - 2)
    k = 0
    if nt > 1:
        k = fields._find(ta, 0.0, min(max(t, ta[0]), ta[-1]))[0]
    top = 0.0
    for s in range(k, min(k + 1, nt - 1) + 1):
        for jj in range(j0, j1 + 4):
            for ii in range(i0, i1 + 4):
                sq = 0.0
                for v in range(nv):
                    sq += coef[v, s, jj, ii] * coef[v, s, jj, ii]
                if not sq <= top:
                    if not math.isfinite(sq):
                        return math.inf
                    top = sq
        if nan_mask.size > 0:
            for jj in range(j0, j1 + 2):
                for ii in range(i0, i1 + 2):
                    if nan_mask[s, jj, ii]:
                        return math.inf
    return math.sqrt(top)
