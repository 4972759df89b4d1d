# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The discretised track of Hamilton's relaxation (SPEC §2.1) in its route frame.

The route frame has ξ along the chord from start to goal and η to its left
(port side of the direction of travel); stations ``ξ_i = i·D``, ``i = 0..N``
carry the track ``η_i`` (``η = 0`` is the great circle, a straight chart line).
With ``p = dη/dξ`` the track direction on the chart is
``chord bearing + atan(p)`` and the time is ``T = ∫ ψ(ξ, η, p) (1 + p²)^½ dξ``
with ``ψ = 1/G`` (s/m), ``G`` the medium's speed made good along the track.

This module evaluates the medium on the track: ψ and its central finite
differences at stations (one vectorised ``made_good`` call for every stencil
point of every station asked for), and the travel time, ETAs, headings and
ground speeds of a discretised track.  Solvers (the relaxation, a Newton
solver of the same discrete equations) build on these functions.
"""

from dataclasses import dataclass

import numpy as np

from ship_routing import units

#: Default legs no longer than this (Hamilton's D = 60 n mi, SPEC §5) ...
DEFAULT_SPACING_M = units.nm_to_m(60.0)
#: ... and at least this many legs when neither spacing nor count is given.
DEFAULT_MIN_LEGS = 8
#: Default finite-difference step in position, relative to D.
DEFAULT_FD_STEP = 0.1
#: Default finite-difference step in the slope p = dη/dξ.
DEFAULT_FD_SLOPE_STEP = 1e-3


def _finite_point(name, value):
    """Return ``value`` as a finite float array of shape (2,) or raise ValueError."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError('%s must be a pair of finite numbers, got %r' % (name, value))
    if arr.shape != (2,) or not np.all(np.isfinite(arr)):
        raise ValueError('%s must be a pair of finite numbers, got %r' % (name, value))
    return arr


class RouteFrame:
    """
    Route frame of a chord: ξ along start→goal, η to its left (SPEC §2.1 chart).

    ``bearing`` is the chord's chart yaw (rad), ``length_m`` its length.
    """

    def __init__(self, start_xy, goal_xy):
        self.start = _finite_point('start_xy', start_xy)
        self.goal = _finite_point('goal_xy', goal_xy)
        chord = self.goal - self.start
        self.length_m = float(np.hypot(chord[0], chord[1]))
        if not self.length_m > 0.0:
            raise ValueError('goal_xy must differ from start_xy, got %r for both'
                             % (tuple(self.start),))
        self.bearing = float(np.arctan2(chord[1], chord[0]))
        self.along = chord / self.length_m
        self.left = np.array([-self.along[1], self.along[0]])

    def to_chart(self, xi, eta):
        """Return chart (x, y) in metres of route-frame (ξ, η), broadcasting."""
        xi = np.asarray(xi, dtype=float)
        eta = np.asarray(eta, dtype=float)
        x = self.start[0] + xi * self.along[0] + eta * self.left[0]
        y = self.start[1] + xi * self.along[1] + eta * self.left[1]
        return x, y

    def from_chart(self, x, y):
        """Return route-frame (ξ, η) of chart (x, y) in metres, broadcasting."""
        dx = np.asarray(x, dtype=float) - self.start[0]
        dy = np.asarray(y, dtype=float) - self.start[1]
        return dx * self.along[0] + dy * self.along[1], dx * self.left[0] + dy * self.left[1]

    def track_yaw(self, p):
        """Return the chart yaw (rad, in [−π, π)) of a track of slope ``p = dη/dξ``."""
        if not np.ndim(p):
            return units.wrap_pi(self.bearing + np.arctan(float(p)))
        yaw = self.bearing + np.arctan(np.asarray(p, dtype=float))
        # Within π/2 of the bearing, so at most one turn off [−π, π): a comparison
        # instead of wrap_pi's float modulo (a fifth of a large medium call).
        if yaw.size and (yaw.min() < -np.pi or yaw.max() >= np.pi):
            yaw = np.where(yaw >= np.pi, yaw - 2.0 * np.pi,
                           np.where(yaw < -np.pi, yaw + 2.0 * np.pi, yaw))
        return yaw


@dataclass(frozen=True)
class Stations:
    """Stations ``ξ_i = i·D`` (``i = 0..n_legs``) of a route frame."""

    frame: RouteFrame
    xi: np.ndarray
    spacing_m: float
    n_legs: int


def make_stations(start_xy, goal_xy, spacing_m=None, n_legs=None):
    """
    Return the equally spaced stations from ``start_xy`` to ``goal_xy`` (chart m).

    ``n_legs`` fixes the number of legs N (>= 2).  Otherwise ``spacing_m`` is
    the longest leg allowed: ``N = max(2, ceil(L / spacing_m))`` and
    ``D = L / N`` so that the last station is the goal.  Without either, legs
    are at most 60 n mi (Hamilton's D) and there are at least 8 of them.
    Giving both requires them to agree (``N·spacing_m == L`` to 1e-9).
    """
    frame = RouteFrame(start_xy, goal_xy)
    length = frame.length_m
    if spacing_m is not None:
        spacing_m = float(spacing_m)
        if not (np.isfinite(spacing_m) and spacing_m > 0.0):
            raise ValueError('spacing_m must be a finite number > 0, got %r' % spacing_m)
    if n_legs is not None:
        if isinstance(n_legs, bool) or int(n_legs) != n_legs or n_legs < 2:
            raise ValueError('n_legs must be an integer >= 2, got %r' % (n_legs,))
        n_legs = int(n_legs)
        if spacing_m is not None and abs(n_legs * spacing_m - length) > 1e-9 * length:
            raise ValueError('spacing_m=%r and n_legs=%r disagree with the chord of %r m'
                             % (spacing_m, n_legs, length))
    elif spacing_m is not None:
        n_legs = max(2, int(np.ceil(length / spacing_m * (1.0 - 1e-12))))
    else:
        n_legs = max(DEFAULT_MIN_LEGS, int(np.ceil(length / DEFAULT_SPACING_M)))
    spacing = length / n_legs
    xi = np.arange(n_legs + 1) * spacing
    xi[-1] = length
    return Stations(frame=frame, xi=xi, spacing_m=spacing, n_legs=n_legs)


def psi(sea, frame, xi, eta, p=None, t=0.0):
    """
    Return ``(ψ, feasible)``: ψ = 1/(k·G) (s per chart metre) at route-frame points.

    k is the medium's chart scale (1 when it has none, see
    :class:`~ship_routing.sea.motion.SpeedMadeGood`), so ψ times a chart length
    is the time to sail it.

    The medium is asked along the track direction ``bearing + atan(p)``; with
    ``p=None`` along the chord bearing (Case 1: the medium judged for the
    great-circle course, SPEC §5).  Where ``made_good`` says infeasible (or
    G <= 0) ψ is +inf, never NaN.
    """
    return _psi_made_good(sea, frame, xi, eta, p, t)[:2]


def _psi_made_good(sea, frame, xi, eta, p=None, t=0.0):
    """Return ``(ψ, feasible, made_good)``: :func:`psi` and the medium's answer."""
    x, y = frame.to_chart(xi, eta)
    yaw = frame.bearing if p is None else frame.track_yaw(p)
    shape = np.broadcast(x, y, yaw, t).shape
    # Not broadcast here: a Sea samples its fields once per position (x, y, t).
    mg = sea.made_good(x, y, yaw, t)
    return psi_from(mg, shape) + (mg,)


def psi_from(mg, shape):
    """
    Return ``(ψ, feasible)`` of shape ``shape`` from a ``made_good`` answer ``mg``.

    ψ = 1/(k·G) (s per chart metre; ``chart_speed`` k·G where the answer has
    it, else ``ground_speed``), +inf where the answer is infeasible, G is not
    finite or G <= 0; the one place every solver turns the medium's speed
    into time.
    """
    speed = _shaped(np.asarray(getattr(mg, 'chart_speed', mg.ground_speed), dtype=float),
                    shape)
    ok = _shaped(np.asarray(mg.feasible, dtype=bool), shape) & np.isfinite(speed) \
        & (speed > 0.0)
    if ok.all():
        return 1.0 / speed, ok
    return np.where(ok, 1.0 / np.where(ok, speed, 1.0), np.inf), ok


def _shaped(arr, shape):
    """Return ``arr`` broadcast to ``shape`` (itself when it has that shape already)."""
    return arr if arr.shape == shape else np.broadcast_to(arr, shape)


@dataclass(frozen=True)
class FiniteDifferenceSteps:
    """
    Central finite-difference steps for the derivatives of ψ.

    ``dxi`` and ``deta`` (m) are ``rel·D`` (default D/10): small against the
    station spacing D, on which the discrete equations resolve the medium
    anyway, so the truncation error O(rel²) is below the discretisation's;
    large against features narrower than a station's possible jump
    (``ψ_y D²/2ψ``: nautical miles at D = 60 n mi), so that a kink or a
    narrow band of the sea (the edge of the Hamilton sea's wave wedge, its
    2 n mi transition band) is seen as a smooth slope the track can settle
    on instead of a step it jumps back and forth over.  ``dp`` is the step in
    the slope p = dη/dξ (dimensionless, default 1e-3: speeds are smooth in
    heading, and O(dp²) truncation, round-off ~1e-16/dp² are negligible).
    """

    dxi: float
    deta: float
    dp: float

    @classmethod
    def for_spacing(cls, spacing_m, rel=DEFAULT_FD_STEP, dp=DEFAULT_FD_SLOPE_STEP):
        """Return the steps ``(rel·D, rel·D, dp)`` for a station spacing D."""
        rel = float(rel)
        if not (np.isfinite(rel) and 0.0 < rel < 1.0):
            raise ValueError('fd_step must be a number in (0, 1), got %r' % rel)
        dp = float(dp)
        if not (np.isfinite(dp) and 0.0 < dp < 1.0):
            raise ValueError('fd_slope_step must be a number in (0, 1), got %r' % dp)
        return cls(dxi=rel * spacing_m, deta=rel * spacing_m, dp=dp)


@dataclass(frozen=True)
class PsiDerivatives:
    """
    ψ and its central finite differences at stations (SPEC §2.1, eq. 8 and 10).

    Subscripts: x = ξ (along the chord), y = η (across it), p = slope dη/dξ.
    ``psi_yy`` (from the same stencil, free) is not in eq. 8 / 10; the
    relaxation uses it to damp stiff updates.  Case 1 fills only ``psi``,
    ``psi_x``, ``psi_y``, ``psi_yy`` (the others are zero).
    ``feasible`` is False where any stencil point was infeasible; there the
    values are meaningless (finite, never NaN: set to zero or +inf for ψ).
    ``centre_feasible`` is the feasibility of the station itself.
    """

    psi: np.ndarray
    psi_x: np.ndarray
    psi_y: np.ndarray
    psi_p: np.ndarray
    psi_px: np.ndarray
    psi_py: np.ndarray
    psi_pp: np.ndarray
    psi_yy: np.ndarray
    feasible: np.ndarray
    centre_feasible: np.ndarray


# Stencil offsets (in units of the steps): the positions (ξ, η) of both cases and, in
# Case 2, the slopes p at every position (5 positions × 3 slopes = 15 points).
_POSITIONS = np.array([(0, 0), (1, 0), (-1, 0), (0, 1), (0, -1)], dtype=float)
_SLOPES = np.array([0.0, 1.0, -1.0])


def psi_derivatives(sea, frame, xi, eta, p, t, case, steps, extra=None):
    """
    Return :class:`PsiDerivatives` at stations (ξ, η, p) in ONE ``made_good`` call.

    Central differences: ψ_x = (ψ(ξ+h) − ψ(ξ−h))/2h, likewise ψ_y and ψ_p;
    ψ_pp = (ψ(p+k) − 2ψ + ψ(p−k))/k² (ψ_yy likewise); the mixed ψ_px, ψ_py by
    the four-point cross ``(ψ(+,+) − ψ(+,−) − ψ(−,+) + ψ(−,−))/(4hk)``.  Case 1
    evaluates ψ along the chord bearing (speed by position only, p ignored);
    Case 2 along ``bearing + atan(p)``: the 15 points are 5 positions × 3
    slopes, passed to the medium as positions (5·M) and directions (3, 5·M)
    so that a :class:`ship_routing.sea.motion.Sea` samples its fields once per
    position.  ``t`` (s, scalar or per station) is the time the medium is
    asked at.

    ``extra = (xi, eta, p, t)`` (1-D arrays; p ignored in Case 1) adds points
    priced in the same call; then the return is ``(derivatives, (ψ, ok))``.
    """
    xi = np.asarray(xi, dtype=float)
    eta = np.asarray(eta, dtype=float)
    p = np.asarray(p, dtype=float)
    m = xi.size
    n_pos = len(_POSITIONS)
    n_stencil = n_pos * m
    if extra is not None:
        ex, ey, ep, et = (np.atleast_1d(np.asarray(a, dtype=float)) for a in extra)
        n_extra = ex.size
    else:
        n_extra = 0
    # The points are written into arrays of their final size (no broadcast views, no
    # concatenation): the same values as stacking the stencil and the extra points.
    total = n_stencil + n_extra
    sx, sy, st = np.empty(total), np.empty(total), np.empty(total)
    sx[:n_stencil].reshape(n_pos, m)[...] = xi[None, :] + _POSITIONS[:, 0:1] * steps.dxi
    sy[:n_stencil].reshape(n_pos, m)[...] = eta[None, :] + _POSITIONS[:, 1:2] * steps.deta
    st[:n_stencil].reshape(n_pos, m)[...] = np.asarray(t, dtype=float)
    sp = None
    if case != 1:
        # (3, 5·M [+ extra]): every slope at every position (rows: p, p + k, p − k).
        sp = np.empty((len(_SLOPES), total))
        sp[:, :n_stencil].reshape(len(_SLOPES), n_pos, m)[...] = \
            (p[None, :] + _SLOPES[:, None] * steps.dp)[:, None, :]
    if n_extra:
        sx[n_stencil:] = ex
        sy[n_stencil:] = ey
        st[n_stencil:] = et
        if sp is not None:
            # The extra points' own slope in every row (the rows past the first unused).
            sp[:, n_stencil:] = ep
    values, oks = psi(sea, frame, sx, sy, sp, st)
    if case == 1:
        val = values[:n_stencil].reshape(1, n_pos, m)
        ok = oks[:n_stencil].reshape(1, n_pos, m)
        priced = (values[n_stencil:], oks[n_stencil:])
    else:
        val = values[:, :n_stencil].reshape(len(_SLOPES), n_pos, m)
        ok = oks[:, :n_stencil].reshape(len(_SLOPES), n_pos, m)
        priced = (values[0, n_stencil:], oks[0, n_stencil:])
    feasible = ok.all(axis=(0, 1))
    centre_ok = ok[0, 0]
    all_feasible = bool(feasible.all())
    if not all_feasible:
        val = np.where(feasible[None, None, :], val, 0.0)
    hx, hy, hp = steps.dxi, steps.deta, steps.dp
    v0 = val[0]                             # slope p: positions 0 centre, 1/2 ±ξ, 3/4 ±η
    psi_x = (v0[1] - v0[2]) / (2.0 * hx)
    psi_y = (v0[3] - v0[4]) / (2.0 * hy)
    psi_yy = (v0[3] - 2.0 * v0[0] + v0[4]) / (hy * hy)
    if case == 1:
        psi_p = psi_px = psi_py = psi_pp = np.zeros_like(xi)
    else:
        vp, vm = val[1], val[2]             # slopes p + k, p − k
        psi_p = (vp[0] - vm[0]) / (2.0 * hp)
        psi_pp = (vp[0] - 2.0 * v0[0] + vm[0]) / (hp * hp)
        psi_px = (vp[1] - vm[1] - vp[2] + vm[2]) / (4.0 * hx * hp)
        psi_py = (vp[3] - vm[3] - vp[4] + vm[4]) / (4.0 * hy * hp)
    centre = v0[0].copy() if all_feasible else np.where(feasible, v0[0], np.inf)
    der = PsiDerivatives(psi=centre, psi_x=psi_x, psi_y=psi_y, psi_p=psi_p, psi_px=psi_px,
                         psi_py=psi_py, psi_pp=psi_pp, psi_yy=psi_yy, feasible=feasible,
                         centre_feasible=centre_ok)
    if extra is None:
        return der
    return der, priced


@dataclass(frozen=True)
class TrackEvaluation:
    """
    A discretised track evaluated leg by leg (midpoint rule).

    Per leg k (from station k to k+1), arrays of shape (N,): ``length_m``
    (the true length sailed: chart length / k, see :func:`psi`),
    ``course`` (chart yaw of the leg, the course made good), ``ground_speed_ms``
    (0 where infeasible), ``heading`` (heading to steer, chart yaw),
    ``water_speed_ms``, ``feasible``, ``time_s`` (+inf where infeasible).
    Per station, shape (N+1,): ``xy`` (N+1, 2) chart metres and ``eta_s``
    (ETA after departure).  ``travel_time_s`` is ``eta_s[-1]``.
    """

    xy: np.ndarray
    length_m: np.ndarray
    course: np.ndarray
    ground_speed_ms: np.ndarray
    heading: np.ndarray
    water_speed_ms: np.ndarray
    feasible: np.ndarray
    time_s: np.ndarray
    eta_s: np.ndarray
    travel_time_s: float


def leg_geometry(stations, eta):
    """Return ``(mid_xi, mid_eta, slope, length_m)`` of every leg of the track η."""
    eta = np.asarray(eta, dtype=float)
    xi = stations.xi
    d_xi = xi[1:] - xi[:-1]                 # np.diff, without its checks
    slope = (eta[1:] - eta[:-1]) / d_xi
    return 0.5 * (xi[1:] + xi[:-1]), 0.5 * (eta[1:] + eta[:-1]), slope, d_xi * np.hypot(1.0, slope)


def leg_times(sea, stations, eta, t, case=2):
    """
    Return ``(time_s, feasible)`` per leg: leg length / G at the leg midpoint.

    G is asked along the leg direction (Case 2) or along the chord bearing
    (Case 1, the speed the Case-1 relaxation minimises with); ``t`` is the
    time (s) each leg is judged at, scalar or per leg.  Infeasible legs take
    +inf.  One vectorised ``made_good`` call.
    """
    mid_xi, mid_eta, slope, length = leg_geometry(stations, eta)
    val, ok = psi(sea, stations.frame, mid_xi, mid_eta, None if case == 1 else slope,
                  np.broadcast_to(np.asarray(t, dtype=float), mid_xi.shape))
    return np.where(ok, length * val, np.inf), ok


def leg_points(stations, eta, t, case=2, geometry=None):
    """
    Return ``(xi, eta, p, t)`` of the leg midpoints, as :func:`leg_times` prices them.

    ``geometry`` is the track's :func:`leg_geometry` when already computed.
    """
    mid_xi, mid_eta, slope, _ = leg_geometry(stations, eta) if geometry is None else geometry
    return mid_xi, mid_eta, (np.zeros_like(slope) if case == 1 else slope), \
        np.broadcast_to(np.asarray(t, dtype=float), mid_xi.shape)


def station_etas(leg_time_s):
    """Return the ETA at every station (N+1,) from the leg times (N,), starting at 0."""
    return np.concatenate(([0.0], np.cumsum(leg_time_s)))


def frozen_leg_times(sea, stations, eta, departure_time_s, eta_s, case=2):
    """
    Return ``(time_s, feasible)`` with each leg judged at the time of its midpoint.

    The midpoint times come from the station ETAs ``eta_s`` of a previous
    estimate (frozen), so that one call prices every leg.
    """
    if eta_s is None or not np.all(np.isfinite(eta_s)):
        t_mid = departure_time_s
    else:
        t_mid = departure_time_s + 0.5 * (eta_s[1:] + eta_s[:-1])
    return leg_times(sea, stations, eta, t_mid, case)


def evaluate_track(sea, stations, eta, case=2, departure_time_s=0.0, max_passes=None,
                   time_tol_s=1e-3):
    """
    Return the :class:`TrackEvaluation` of the track η (midpoint rule, second order).

    Time-dependent media: each leg is judged at departure + the ETA of its
    midpoint; the ETAs are found by repeating the vectorised pricing with the
    previous pass's ETAs until they change by less than ``time_tol_s`` (leg k
    is exact after k passes, so at most N + 1 passes; static media stop after
    two).  Heading to steer, water speed and course are those of the actual
    leg direction at the leg midpoint; the leg times use the speed of the case
    (Case 1: judged along the chord bearing, see :func:`leg_times`).
    """
    eta = np.asarray(eta, dtype=float)
    frame = stations.frame
    max_passes = stations.n_legs + 1 if max_passes is None else max_passes
    mid_xi, mid_eta, slope, length = leg_geometry(stations, eta)

    def priced(t_legs):
        # A pass of frozen_leg_times, keeping the medium's answer (Case 2 prices the
        # legs along their own course, as the final call below does).
        t_legs = np.broadcast_to(np.asarray(t_legs, dtype=float), mid_xi.shape)
        val, leg_ok, answer = _psi_made_good(sea, frame, mid_xi, mid_eta,
                                             None if case == 1 else slope, t_legs)
        return np.where(leg_ok, length * val, np.inf), leg_ok, (t_legs, answer)

    time_s, ok, last = priced(departure_time_s)
    etas = station_etas(time_s)
    for _ in range(max_passes - 1):
        if not np.all(ok):
            break
        new_time, ok, last = priced(departure_time_s + 0.5 * (etas[1:] + etas[:-1]))
        new_etas = station_etas(new_time)
        change = np.max(np.abs(new_etas - etas)) if np.all(ok) else 0.0
        time_s, etas = new_time, new_etas
        if change < time_tol_s:
            break
    course = frame.track_yaw(slope)
    t_mid = departure_time_s + (0.5 * (etas[1:] + etas[:-1]) if np.all(ok)
                                else np.zeros_like(mid_xi))
    if case != 1 and np.array_equal(last[0], t_mid):
        mg = last[1]                        # the same question was asked last pass
    else:
        mx, my = frame.to_chart(mid_xi, mid_eta)
        mg = sea.made_good(mx, my, course, t_mid)
    feasible_dir = np.asarray(mg.feasible, dtype=bool)
    heading = np.where(feasible_dir, np.asarray(mg.heading, dtype=float), course)
    water = np.where(feasible_dir, np.asarray(mg.water_speed, dtype=float), 0.0)
    scale = getattr(mg, 'chart_scale', None)
    if scale is not None:
        length = length / np.asarray(scale, dtype=float)
    ground = np.where(ok, length / np.where(ok, time_s, 1.0), 0.0)
    x, y = frame.to_chart(stations.xi, eta)
    travel = float(etas[-1]) if np.all(ok) else float('inf')
    return TrackEvaluation(xy=np.column_stack((x, y)), length_m=length, course=course,
                           ground_speed_ms=ground, heading=heading, water_speed_ms=water,
                           feasible=ok, time_s=time_s,
                           eta_s=np.where(np.isfinite(etas), etas, np.inf),
                           travel_time_s=travel)


def check_case(case):
    """Return Hamilton's case (1: speed by position, 2: by position and heading) as an int."""
    if isinstance(case, bool) or case not in (1, 2):
        raise ValueError('case must be 1 or 2, got %r' % (case,))
    return int(case)


def initial_estimate(initial, stations):
    """
    Return a first estimate as η at every station (N+1,), with zero ends.

    ``initial`` None is the great circle (η = 0); an (N−1,) array gives the
    interior stations; ValueError names a wrong shape, a non-finite value or
    non-zero ends.
    """
    if initial is None:
        return np.zeros(stations.n_legs + 1)
    arr = np.array(initial, dtype=float)  # a copy: the caller's array is not touched
    n = stations.n_legs
    if arr.shape == (n - 1,):
        arr = np.concatenate(([0.0], arr, [0.0]))
    elif arr.shape != (n + 1,):
        raise ValueError('initial must have shape (%d,) or (%d,), got %r'
                         % (n + 1, n - 1, arr.shape))
    if not np.all(np.isfinite(arr)):
        raise ValueError('initial must be finite, got %r' % (arr,))
    if max(abs(arr[0]), abs(arr[-1])) > 1e-9 * stations.frame.length_m:
        raise ValueError('initial must be 0 at both ends (fixed end points), got %r and %r'
                         % (float(arr[0]), float(arr[-1])))
    arr[0] = arr[-1] = 0.0
    return arr


def restart_bump(stations, eta, amplitude_m=None):
    """
    Return the bump ``A·sin(πξ/L)`` the restarts add to and take from a track η.

    The thesis restarts from estimates on both sides of the answer (SPEC
    §2.1); ``amplitude_m`` A defaults to half the track's largest
    displacement, at least a fiftieth of the chord.  Zero at both ends.
    """
    if amplitude_m is None:
        amplitude_m = max(0.5 * float(np.max(np.abs(eta))), stations.frame.length_m / 50.0)
    bump = np.sin(np.pi * stations.xi / stations.frame.length_m)
    bump[0] = bump[-1] = 0.0
    return amplitude_m * bump
