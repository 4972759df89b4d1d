# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The ETAs the ship will see: a published route sailed leg by leg (SPEC §3.1, issue #7).

Each straight chart leg i is sailed at its constant course made good φ_i,
the heading to steer adjusting to hold it (SPEC §3), and its time is
integrated along the leg through the changing sea::

    dt/ds = ψ(x(s), y(s), φ_i, t(s)),     ψ = 1/(k·G)   (s per chart metre)

(:func:`ship_routing.solve.track.psi`; Case 1 asks the medium along the
chord bearing instead of φ_i).  The optimiser's midpoint price
(:func:`midpoint_times`, SPEC §3.1's formula) is second order only; here each
leg is integrated to ``rtol`` relative.

**Quadrature.**  Every leg starts as one interval; an interval is priced on
the whole and by 5-point Gauss–Legendre on its two halves, and split where
the two differ by more than ``rtol · τ_leg · max(h / S_leg, MIN_SHARE)``
(adaptive composite quadrature; the whole is priced by 5-point Gauss–Lobatto,
whose end nodes see a jump next to an end, and the value kept is the
halves').  In a changing sea the
same nodes are Gauss collocation points of the ODE ``dt/ds = ψ(s, t)``
(implicit Runge–Kutta of order 10): node times ``t_a + h·Σ A_jk ψ_k``.

**Passes.**  Every interval of every leg is priced in ONE medium call per
pass, at node times from the previous pass (Jacobi over legs).  The start
times then follow from the linearised chain ``t_{j+1} = t_j + I_j +
D_j·(t_j − t_j^eval)``, ``D_j = dI_j/dt_j`` from a time probe asked in the
same call (Newton's method on the lower-bidiagonal chain, solved by
cumulative products), so that a changing sea needs a few passes rather than
one per leg.  An interval is asked again when its node times moved by more
than ``rtol · T``; passes end when no interval moved that far and none
needs splitting.  A medium whose answer does not change at all between the
first two passes' times and the probe's is taken as static (``static``
overrides): then each interval is priced once.
"""

from dataclasses import dataclass

import numpy as np

from ship_routing import validation
from ship_routing.solve import legs as legs_mod
from ship_routing.solve import track as trk

#: Gauss–Legendre points per interval (on the whole and on each half).
GL_POINTS = 5
#: Default relative tolerance of every leg's time.
DEFAULT_RTOL = 1e-6
#: Default largest number of interval halvings (60 n mi / 2**30 ≈ 0.1 mm).
DEFAULT_MAX_DEPTH = 30
#: Default largest number of passes (refinement levels and time iterations).
DEFAULT_MAX_PASSES = 200
#: Smallest share of a leg's tolerance an interval is held to (so that an interval
#: holding a jump of ψ, whose error falls only as h, is accepted at a finite depth).
MIN_SHARE = 2.0 ** -10
#: Node times are asked again when they moved by more than this share of rtol·T.
TIME_TOL_SHARE = 0.1
#: Time probe (s) of an interval: this fraction of its duration, at least PROBE_MIN_S.
PROBE_FRACTION = 1e-2
PROBE_MIN_S = 1.0
#: Bounds on the chain's sensitivity D = dI/dt (first in, first out: 1 + D > 0).
_D_MIN, _D_MAX = -0.5, 1.0


def _collocation(c):
    """Return the collocation matrix ``A_jk = ∫_0^c_j ℓ_k(u) du`` of nodes ``c`` on [0, 1]."""
    powers = np.arange(c.size)
    basis = np.linalg.inv(c[:, None] ** powers[None, :])     # ℓ_k(u) = Σ_p basis[p, k] u^p
    integrals = c[:, None] ** (powers[None, :] + 1) / (powers[None, :] + 1)
    return integrals @ basis


_X, _WX = np.polynomial.legendre.leggauss(GL_POINTS)
#: Gauss–Legendre nodes, weights on [0, 1] and their collocation matrix (Gauss IRK).
_C, _W = 0.5 * (_X + 1.0), 0.5 * _WX
_A = _collocation(_C)
#: Gauss–Lobatto nodes and weights of the whole interval (ends included, so that a
#: jump of ψ next to an end, between the end and the first Gauss node, is seen).
_CL = 0.5 * (1.0 + np.array([-1.0, -np.sqrt(3.0 / 7.0), 0.0, np.sqrt(3.0 / 7.0), 1.0]))
_WL = 0.5 * np.array([1.0 / 10.0, 49.0 / 90.0, 32.0 / 45.0, 49.0 / 90.0, 1.0 / 10.0])
_AL = _collocation(_CL)
# The 3·m nodes of an interval [a, a + h] as fractions of h: whole, left half, right half.
_FRAC = np.concatenate((_CL, 0.5 * _C, 0.5 + 0.5 * _C))
_M = GL_POINTS


@dataclass(frozen=True)
class Sailed:
    """
    A route sailed leg by leg (SPEC §3.1 last paragraph), SI units.

    Per waypoint (N+1,): ``xy`` (chart m), ``eta_s`` (s after departure; +inf
    from the end of the first infeasible leg on).  Per leg (N,):
    ``leg_time_s`` (+inf where infeasible), ``course`` φ (chart yaw, rad),
    ``heading`` α to steer and ``water_speed_ms`` V(α) at the leg's midpoint
    at its sailed midpoint time, ``ground_speed_ms`` (true length / leg time,
    0 where infeasible), ``length_m`` (true length, ∫ ds/k), ``feasible``.
    ``travel_time_s`` is ``eta_s[-1]`` (+inf if any leg is infeasible);
    ``max_abs_error_estimate_s`` bounds the error of any ETA (the sum of every
    interval's |whole − halves| difference); ``evaluations`` counts the
    points the medium was asked at (``calls`` its calls) over ``passes``
    passes; ``converged`` is False when ``max_passes`` stopped the passes or
    an interval reached ``max_depth`` above its tolerance; ``static``
    whether the medium was treated as time-independent.
    """

    xy: np.ndarray
    eta_s: np.ndarray
    leg_time_s: np.ndarray
    travel_time_s: float
    course: np.ndarray
    heading: np.ndarray
    water_speed_ms: np.ndarray
    ground_speed_ms: np.ndarray
    length_m: np.ndarray
    feasible: np.ndarray
    max_abs_error_estimate_s: float
    evaluations: int
    calls: int
    passes: int
    converged: bool
    static: bool
    departure_time_s: float


@dataclass(frozen=True)
class MidpointTimes:
    """
    SPEC §3.1's midpoint-rule times of a route's legs (the optimiser's price).

    ``eta_s`` (N+1,), ``leg_time_s`` (N,) (+inf where the midpoint is
    infeasible), ``travel_time_s``, ``feasible`` (N,), ``evaluations``
    (points asked), ``passes``.
    """

    eta_s: np.ndarray
    leg_time_s: np.ndarray
    travel_time_s: float
    feasible: np.ndarray
    evaluations: int
    passes: int


def _route(xy, case, chord_bearing, departure_time_s, rtol):
    """Validate the common arguments; return (xy, case, yaw per leg asked, course, t0, rtol)."""
    xy = validation.finite_array('xy', xy)
    if xy.ndim != 2 or xy.shape[1] != 2 or xy.shape[0] < 2:
        raise ValueError(f'xy must have shape (N+1, 2) with N >= 1, got {xy.shape!r}')
    case = trk.check_case(case)
    departure_time_s = validation.finite('departure_time_s', departure_time_s)
    rtol = validation.positive('rtol', rtol)
    if rtol >= 1.0:
        raise ValueError(f'rtol must be < 1, got {rtol!r}')
    d = np.diff(xy, axis=0)
    course = np.arctan2(d[:, 1], d[:, 0])
    if case == 1:
        if chord_bearing is None:
            chord = xy[-1] - xy[0]
            chord_bearing = float(np.arctan2(chord[1], chord[0]))
        asked = np.full(course.shape, validation.finite('chord_bearing', chord_bearing))
    else:
        asked = course
    return xy, case, asked, course, departure_time_s, rtol


def _ask(sea, x, y, yaw, t):
    """Return ``(ψ, 1/k, made_good)`` at points (ψ = +inf where infeasible, SPEC §3)."""
    mg = sea.made_good(x, y, yaw, t)
    shape = np.broadcast(x, y, yaw, t).shape
    speed = np.broadcast_to(np.asarray(getattr(mg, 'chart_speed', mg.ground_speed),
                                       dtype=float), shape)
    ok = np.broadcast_to(np.asarray(mg.feasible, dtype=bool), shape) & np.isfinite(speed) \
        & (speed > 0.0)
    psi = np.where(ok, 1.0 / np.where(ok, speed, 1.0), np.inf)
    scale = getattr(mg, 'chart_scale', None)
    inv_k = np.ones(shape) if scale is None else \
        1.0 / np.broadcast_to(np.asarray(scale, dtype=float), shape)
    return psi, inv_k, mg


def _chain(value, slope, t_eval):
    """
    Return interval start times (M+1,) of the chain ``t_{j+1} = t_j + I_j + D_j·(t_j − s_j)``.

    ``t_0 = 0``; with ``g = 1 + D`` and ``c = I − D·s``:
    ``t_j = P_j·Σ_{k<j} c_k / P_{k+1}``, ``P_j = Π_{k<j} g_k`` (vectorised).
    """
    if not slope.any():
        return np.concatenate(([0.0], np.cumsum(value)))
    g = 1.0 + slope
    c = value - slope * t_eval
    prod = np.concatenate(([1.0], np.cumprod(g)))
    return prod * np.concatenate(([0.0], np.cumsum(c / prod[1:])))


def _node_times(t_start, h, psi):
    """Return (M, 3m) collocation node times of intervals starting at ``t_start`` (SPEC §3.1)."""
    half = 0.5 * h[:, None]
    finite = np.where(np.isfinite(psi), psi, 0.0)
    pw, pl, pr = finite[:, :_M], finite[:, _M:2 * _M], finite[:, 2 * _M:]
    whole = h[:, None] * (pw @ _AL.T)
    left = half * (pl @ _A.T)
    right = half * (pl @ _W)[:, None] + half * (pr @ _A.T)
    return t_start[:, None] + np.concatenate((whole, left, right), axis=1)


def sail(sea, xy, *, departure_time_s=0.0, case=2, chord_bearing=None, rtol=DEFAULT_RTOL,
         max_depth=DEFAULT_MAX_DEPTH, max_passes=DEFAULT_MAX_PASSES, static=None,
         check_step_m=None):
    """
    Return the :class:`Sailed` route ``xy`` (N+1, 2) chart metres, SPEC §3.1 last paragraph.

    Each leg is sailed along its chart chord at constant course made good,
    its time integrated through the sea (``sea.made_good(x, y, track, t)``,
    ``t`` = ``departure_time_s`` + time sailed) to ``rtol`` relative by
    adaptive Gauss–Legendre collocation (module docstring); ``case`` 1 asks
    the medium along ``chord_bearing`` (default the bearing of
    ``xy[0] → xy[-1]``), as :func:`ship_routing.solve.track.psi` does with
    ``p=None``.  ``static`` True skips the time iteration, False always
    iterates, None decides from the medium's answers.  A leg meeting
    infeasible sea at any node (or, for a medium with ``navigable``, at any
    dense sample ``check_step_m`` apart, :mod:`ship_routing.solve.legs`)
    takes +inf; the legs after it are timed as if it took no time.
    """
    xy, case, asked, course, t0, rtol = _route(
        xy, case, chord_bearing, departure_time_s, rtol)
    max_depth = validation.count('max_depth', max_depth, minimum=0)
    max_passes = validation.count('max_passes', max_passes, minimum=2)
    if static not in (None, True, False):
        raise ValueError(f'static must be None, True or False, got {static!r}')
    n = course.size
    chord = np.hypot(*np.diff(xy, axis=0).T)

    # Intervals, sorted by (leg, a): start a and length h (chart m along the leg), depth.
    leg = np.arange(n)
    a = np.zeros(n)
    h = chord.copy()
    depth = np.zeros(n, dtype=int)
    psi = np.full((n, 3 * _M), np.nan)        # node ψ of the last evaluation (or a guess)
    inv_k = np.ones((n, 3 * _M))
    t_nodes = np.full((n, 3 * _M), np.nan)    # node times of the last evaluation
    value = np.zeros(n)                       # the halves' GL value at t_eval
    error = np.zeros(n)                       # |whole − halves|
    slope = np.zeros(n)                       # D = dI/dt_start
    t_eval = np.zeros(n)                      # start time of the last evaluation
    fresh = np.ones(n, dtype=bool)            # never evaluated
    is_static = static
    evaluations = calls = passes = 0
    converged = False
    t_start = np.zeros(n)
    first = True
    probed = False
    while passes < max_passes:
        passes += 1
        finite_value = np.where(np.isfinite(value), value, 0.0)
        starts = _chain(finite_value, slope, t_eval)
        t_start = starts[:-1]
        total = float(starts[-1])
        tol_t = TIME_TOL_SHARE * rtol * max(total, 0.0)
        guess = np.where(np.isnan(psi), 0.0, psi)
        new_nodes = _node_times(t_start, h, guess)
        if first:
            need = fresh.copy()
        elif is_static:
            need = fresh
        else:
            moved = np.abs(new_nodes - t_nodes)
            moved = np.where(np.isfinite(moved), moved, 0.0).max(axis=1)
            need = fresh | (moved > tol_t)
        probe = (not first) and (is_static is None or is_static is False)
        if need.any():
            idx = np.flatnonzero(need)
            s = a[idx, None] + h[idx, None] * _FRAC[None, :]
            lg = leg[idx]
            frac = s / np.where(chord[lg] > 0.0, chord[lg], 1.0)[:, None]
            px = xy[lg, 0, None] + frac * (xy[lg + 1, 0] - xy[lg, 0])[:, None]
            py = xy[lg, 1, None] + frac * (xy[lg + 1, 1] - xy[lg, 1])[:, None]
            yaw = np.broadcast_to(asked[lg, None], px.shape)
            tn = new_nodes[idx] if not first else np.zeros_like(px)
            if probe:
                dt = np.maximum(PROBE_MIN_S, PROBE_FRACTION * np.where(
                    np.isfinite(value[idx]), value[idx], 0.0))[:, None] * np.ones_like(px)
                q, ik, _ = _ask(sea, np.stack((px, px)), np.stack((py, py)),
                                np.stack((yaw, yaw)), t0 + np.stack((tn, tn + dt)))
                evaluations += 2 * px.size
                q_now, q_probe, ik = q[0], q[1], ik[0]
            else:
                q_now, ik, _ = _ask(sea, px, py, yaw, t0 + tn)
                evaluations += px.size
            calls += 1
            previous = psi[idx]
            psi[idx] = q_now
            inv_k[idx] = ik
            t_nodes[idx] = tn
            t_eval[idx] = t_start[idx]
            half = 0.5 * h[idx]
            halves = half * (q_now[:, _M:2 * _M] @ _W + q_now[:, 2 * _M:] @ _W)
            whole = h[idx] * (q_now[:, :_M] @ _WL)
            value[idx] = halves
            with np.errstate(invalid='ignore'):
                error[idx] = np.where(np.isfinite(halves), np.abs(whole - halves), np.nan)
            fresh[idx] = False
            if probe:
                if is_static is None and not probed:
                    # Static: the same answer at the first pass's times, these and the probe's.
                    is_static = bool(np.array_equal(q_probe, q_now)
                                     and np.array_equal(previous, q_now))
                probed = True
                if not is_static:
                    with np.errstate(invalid='ignore'):
                        rate = (q_probe - q_now) / dt
                    rate = np.where(np.isfinite(rate), rate, 0.0)
                    d = half * (rate[:, _M:2 * _M] @ _W + rate[:, 2 * _M:] @ _W)
                    slope[idx] = np.clip(d, _D_MIN, _D_MAX)
                else:
                    slope[:] = 0.0
            first = False
            if passes == 1 and static is None:
                continue
        # Split the intervals above their share of the leg's tolerance.
        leg_time = np.bincount(leg, weights=np.where(np.isfinite(value), value, np.inf),
                               minlength=n)
        with np.errstate(invalid='ignore'):
            share = np.maximum(h / np.where(chord[leg] > 0.0, chord[leg], 1.0), MIN_SHARE)
            allowed = rtol * leg_time[leg] * share
            above = np.isfinite(value) & (error > allowed)
        split = above & (depth < max_depth)
        if not split.any():
            if not need.any():
                converged = not above.any()
                break
            continue
        # Each split interval becomes its two halves (children start with the parent's
        # halves' values and node ψ as the first guess of their node times).
        rep = np.where(split, 2, 1)
        pos = np.repeat(np.arange(leg.size), rep)
        child = np.zeros(pos.size, dtype=bool)
        starts_out = np.concatenate(([0], np.cumsum(rep)[:-1]))
        child[starts_out[split] + 1] = True       # the right half of each split interval
        is_split = split[pos]
        new_h = np.where(is_split, 0.5 * h[pos], h[pos])
        new_a = a[pos] + np.where(child, 0.5 * h[pos], 0.0)
        left_half = psi[pos, _M:2 * _M]
        right_half = psi[pos, 2 * _M:]
        half_guess = np.where(child[:, None], right_half, left_half)
        new_psi = np.where(is_split[:, None], np.tile(half_guess, 3), psi[pos])
        half_val = 0.5 * h[pos] * np.where(child, right_half @ _W, left_half @ _W)
        new_value = np.where(is_split, half_val, value[pos])
        new_t_eval = np.where(is_split, t_eval[pos] + np.where(
            child, 0.5 * h[pos] * (left_half @ _W), 0.0), t_eval[pos])
        leg, a, h = leg[pos], new_a, new_h
        depth = depth[pos] + is_split
        psi, inv_k = new_psi, inv_k[pos]
        t_nodes = np.where(is_split[:, None], np.nan, t_nodes[pos])
        value, error = new_value, np.where(is_split, 0.0, error[pos])
        slope = np.where(is_split, 0.5 * slope[pos], slope[pos])
        t_eval = new_t_eval
        fresh = is_split | fresh[pos]

    return _result(sea, xy, case, asked, course, t0, leg, a, h, chord, psi, inv_k, value,
                   error, slope, t_eval, is_static, evaluations, calls, passes, converged,
                   check_step_m)


def _result(sea, xy, case, asked, course, t0, leg, a, h, chord, psi, inv_k, value, error,
            slope, t_eval, is_static, evaluations, calls, passes, converged, check_step_m):
    """Assemble the :class:`Sailed` from the final intervals."""
    n = course.size
    finite = np.isfinite(value)
    starts = _chain(np.where(finite, value, 0.0), slope, t_eval)
    t_start = starts[:-1]
    now = np.where(finite, value + slope * (t_start - t_eval), np.inf)
    leg_time = np.bincount(leg, weights=now, minlength=n)
    feasible = np.isfinite(leg_time)
    # Dense check of navigability (land, boxes, data) for media that offer it.
    if callable(getattr(sea, 'navigable', None)):
        leg_start = np.concatenate(([0.0], np.cumsum(np.where(feasible, leg_time, 0.0))))
        nav = legs_mod.segments_navigable(sea, xy[:-1, 0], xy[:-1, 1], xy[1:, 0], xy[1:, 1],
                                          t0 + leg_start[:-1], step_m=check_step_m)
        feasible &= nav
        leg_time = np.where(feasible, leg_time, np.inf)
    length = np.bincount(leg, weights=0.5 * h * (inv_k[:, _M:2 * _M] @ _W
                                                 + inv_k[:, 2 * _M:] @ _W), minlength=n)
    eta = np.concatenate(([0.0], np.cumsum(leg_time)))
    # Sailed midpoint times: intervals are dyadic, so s = S/2 is an interval boundary
    # unless the leg is one interval (then its left half's share of the time).
    first_of_leg = np.searchsorted(leg, np.arange(n))
    before = np.bincount(leg, weights=np.where(a + h <= 0.5 * chord[leg] * (1 + 1e-12),
                                               now, 0.0), minlength=n)
    whole = h >= chord[leg] * (1 - 1e-12)
    left_share = np.where(whole, 0.5 * h * (np.where(np.isfinite(psi[:, _M:2 * _M]),
                                                     psi[:, _M:2 * _M], 0.0) @ _W), 0.0)
    use = finite & (value > 0.0)
    ratio = np.divide(now, value, out=np.ones_like(value), where=use)
    mid_time = t_start[first_of_leg] + before + np.bincount(
        leg, weights=left_share * ratio, minlength=n)
    mid = 0.5 * (xy[:-1] + xy[1:])
    mg = sea.made_good(mid[:, 0], mid[:, 1], course,
                       t0 + np.where(np.isfinite(mid_time), mid_time, 0.0))
    calls += 1
    evaluations += n
    ok_dir = np.asarray(mg.feasible, dtype=bool)
    heading = np.where(ok_dir, np.asarray(mg.heading, dtype=float), course)
    water = np.where(ok_dir, np.asarray(mg.water_speed, dtype=float), 0.0)
    ground = np.where(feasible, length / np.where(feasible & (leg_time > 0), leg_time, 1.0), 0.0)
    bad = ~feasible
    if bad.any():
        eta[np.flatnonzero(bad)[0] + 1:] = np.inf
    err = float(np.nansum(np.where(np.isfinite(value), error, 0.0)))
    return Sailed(xy=xy, eta_s=eta, leg_time_s=leg_time, travel_time_s=float(eta[-1]),
                  course=course, heading=heading, water_speed_ms=water,
                  ground_speed_ms=ground, length_m=length, feasible=feasible,
                  max_abs_error_estimate_s=err, evaluations=int(evaluations), calls=int(calls),
                  passes=int(passes), converged=bool(converged),
                  static=bool(is_static) if is_static is not None else False,
                  departure_time_s=t0)


def midpoint_times(sea, xy, *, departure_time_s=0.0, case=2, chord_bearing=None, rtol=1e-9,
                   max_passes=None):
    """
    Return SPEC §3.1's :class:`MidpointTimes` of the legs of ``xy`` (N+1, 2) chart m.

    ``τ_i = L_i / G(x_mid, y_mid, φ_i, t_{i−1} + τ_i/2)`` (``L_i`` the true
    length chart / k at the midpoint: ``τ_i = S_i·ψ``), solved for every leg
    at once by Jacobi passes (leg i's start from the previous pass) until
    every ETA changes by less than ``rtol · T`` (at most ``N + 2`` passes by
    default).  Case 1 asks along ``chord_bearing`` as :func:`sail` does.
    """
    xy, case, asked, course, t0, rtol = _route(
        xy, case, chord_bearing, departure_time_s, rtol)
    n = course.size
    max_passes = n + 2 if max_passes is None else validation.count('max_passes', max_passes)
    chord = np.hypot(*np.diff(xy, axis=0).T)
    mid = 0.5 * (xy[:-1] + xy[1:])
    tau = np.zeros(n)
    eta = np.zeros(n + 1)
    evaluations = passes = 0
    ok = np.ones(n, dtype=bool)
    while passes < max_passes:
        passes += 1
        t_mid = eta[:-1] + 0.5 * np.where(np.isfinite(tau), tau, 0.0)
        q, _, _ = _ask(sea, mid[:, 0], mid[:, 1], asked, t0 + t_mid)
        evaluations += n
        new_tau = chord * q
        ok = np.isfinite(new_tau)
        new_eta = np.concatenate(([0.0], np.cumsum(np.where(ok, new_tau, 0.0))))
        change = float(np.max(np.abs(new_eta - eta)))
        tau, eta = new_tau, new_eta
        if passes > 1 and change <= rtol * eta[-1]:
            break
    eta = np.concatenate(([0.0], np.cumsum(tau)))
    if not ok.all():
        eta[np.flatnonzero(~ok)[0] + 1:] = np.inf
    return MidpointTimes(eta_s=eta, leg_time_s=tau, travel_time_s=float(eta[-1]),
                         feasible=ok, evaluations=int(evaluations), passes=int(passes))
