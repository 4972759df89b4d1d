# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Newton's method on Hamilton's discrete Euler–Lagrange equations (SPEC §2.1, issue #4).

The relaxation (:mod:`ship_routing.solve.relaxation`) converges to the track where
every station update of eq. 8 (Case 1) or eq. 10 (Case 2) is zero,
``r_i(η) = target_i(η_{i−1}, η_i, η_{i+1}) − η_i = 0`` (``i = 1 … N−1``, end
points fixed).  This module solves the SAME system by Newton's method: the
residual is :func:`ship_routing.solve.relaxation.update_correction` on
:func:`ship_routing.solve.track.psi_derivatives` (no second copy of eq. 8 / 10),
and since ``r_i`` depends on three neighbours only, its Jacobian is
tridiagonal: ``r_i = avg_i + corr(ξ_i, η_i, p̂_i) − η_i`` with
``p̂_i = (η_{i+1} − η_{i−1})/2D``, so ``∂r_i/∂η_i = −1 + ∂corr/∂η`` and
``∂r_i/∂η_{i±1} = ½ ± (∂corr/∂p)/2D``.  Two forward differences per station
(its own offset, its own slope) price every station at once in ONE
vectorised ``made_good`` call (2 × 15 points per station in Case 2, 2 × 5 in
Case 1; a :class:`~ship_routing.sea.motion.Sea` samples its fields once per
position).  The step solves ``J δ = −r`` with LAPACK's tridiagonal solver
``gtsv`` (what :func:`scipy.linalg.solve_banded` calls, without its checks).

**Globalisation.**  A root of ``r`` may be a minimum of the travel time, or
a saddle or maximum (a track through the middle of a storm), which the
relaxation is repelled from.  The relaxation converges where ``−J`` is
positive definite, so every iteration finds the smallest eigenvalue of
``−J`` (similar to a symmetric tridiagonal matrix; LAPACK ``stebz``):

* ``−J`` positive definite: Newton's step, halved (up to ``NEWTON_HALVINGS``
  times) until ``|r|₂`` falls (Armijo, ``1e-4·λ``).  Once the trial's largest
  residual is inside ``tol_m`` a full step is compared with the largest of the
  last ``NONMONOTONE`` norms instead (non-monotone: a step that brings the
  smooth modes home may leave a few stations just across a kink of the sea,
  which the next step settles).  Halving keeps Newton's direction, which moves
  the smooth low-frequency modes of the track (J's smallest eigenvalues are
  ≈ π²/2N², the discrete Laplacian's) as far as the others.
* otherwise: the shifted step ``(J − μI) δ = −r`` with ``−(J − μI)``
  positive definite (μ from the eigenvalue), a descent direction of the
  travel time, accepted when the travel time ``T`` (midpoint rule, priced in
  the same call) falls.

After ``NEWTON_HALVINGS`` failures Levenberg–Marquardt damping (μ growing
from ``MU_MIN``) is tried, accepted on a lower ``T`` or residual, up to
``MAX_HALVINGS`` trials in all.  The residual, not ``T``, decides near the
answer: the midpoint travel time and the station equations are two
second-order discretisations whose minimisers differ by O(D²), and Newton
must end on the relaxation's fixed point (the planner compares the starts by
:func:`ship_routing.solve.track.evaluate_track`).  Stations whose stencil is
infeasible (or whose Case-2 denominator is not positive:
``relaxation.residual``'s ``ok``) are frozen for the step (an identity row),
as the relaxation keeps such a station's value; a step into infeasible water
is halved.

**Convergence**: the largest Newton step and the largest residual both below
``tol_m`` (the relaxation stops on the largest change of a sweep; Newton's
step is the error estimate itself, and quadratic convergence makes the error
left far smaller).  An iteration whose Newton step is already below
``tol_m`` (residual inside it, ``−J`` definite, nothing frozen) takes that
step and stops: the stencil is not priced again, only the legs (for the
travel time and the ETAs).  Time-dependent media are asked at departure + the
station ETAs of the track the step starts from (frozen within an iteration,
as the relaxation freezes them within a sweep); a finer level starts at the
coarser level's ETAs, interpolated.

**Coarse to fine** (:func:`solve_levels`): solve on ``N_0 < N_1 < … < N``
legs, interpolating each level's track to the next with a cubic spline, so
that the fine levels start within the discretisation error and take one or
two Newton steps: about linear time in N.
"""

from dataclasses import dataclass
import math

import numpy as np
from scipy.linalg import eigvalsh_tridiagonal, get_lapack_funcs

from ship_routing.solve import relaxation as rlx
from ship_routing.solve import track as trk

#: Default Newton iterations per level.
DEFAULT_MAX_ITER = 40
#: Default relative slack of the travel-time merit near convergence (rule 2).
DEFAULT_TIME_SLACK = 1e-7
#: Polishing threshold on the largest residual, relative to D (rule 3).
DEFAULT_POLISH_FRAC = 1e-2
#: Trials of the line search before the iteration gives up ...
MAX_HALVINGS = 30
#: ... of which the first halve the Newton step (the rest damp it, Levenberg–Marquardt).
NEWTON_HALVINGS = 12
#: Newton steps are accepted when |r|₂ falls below the largest of this many last norms.
NONMONOTONE = 3
#: Up to this many legs every line-search trial also prices the Jacobian (one call).
SPECULATIVE_LEGS = 400
#: Smallest Levenberg–Marquardt damping tried after a rejected Newton step.
MU_MIN = 0.05
#: Forward-difference step of the Jacobian, relative to D.
JACOBIAN_STEP = 1e-5
#: LAPACK's tridiagonal solver and banded Cholesky factorisation (double precision).
_GTSV, _PBTRF = get_lapack_funcs(('gtsv', 'pbtrf'), (np.zeros(1),))
#: Coarse levels stop after this many Newton iterations without a new least |r|₂ ...
#: (their answer is a first estimate only).  The Case-1 Hamilton sea with James' sharp
#: sectors has tracks whose discrete equations have no root: a station whose stencil
#: straddles a sector edge (the intercepts differ, so even calm water has the edges)
#: sees its residual jump by ~0.075·D·Δψ/ψ as it crosses, and Newton circles the jump.
STALL_ITER = 8
#: ... lower than the least before by this fraction.
STALL_FRACTION = 0.01
#: Default ratio between the leg counts of successive levels, and the coarsest level.
LEVEL_RATIO = 6
COARSEST_LEGS = 12
#: Largest ratio of the first step, from a coarsest level a ratio step made, when that
#: brings it to at most COARSEST_LEGS: under an 80-leg level 14 legs sat on the Hamilton
#: sea's kinks (Case 2 H30: 8 iterations, 5 rejected trials; Case 1 H10: 9 iterations,
#: 25 trials), 10 legs do not.  (Under 134 legs, 17 instead of 23 left the Case-2 H30
#: great-circle start without a root on the 134-leg level.)
FIRST_RATIO = 8


@dataclass
class NewtonResult:
    """
    The outcome of one Newton solve on one set of stations.

    ``eta`` (N+1,), ``iterations``, ``converged``, ``residuals`` (largest
    |r| before each iteration and at the end, m), ``steps`` (largest |δ|
    accepted per iteration, m), ``frozen`` (station indices frozen in the
    last iteration: infeasible stencil), ``travel_time_s`` (merit of the
    returned track), ``message``; ``station_times_s`` (N+1,) departure + the
    returned track's ETAs (None where it is not feasible).
    """

    eta: np.ndarray
    iterations: int
    converged: bool
    residuals: list
    steps: list
    frozen: np.ndarray
    travel_time_s: float
    message: str
    station_times_s: np.ndarray = None


def batched_residual(sea, stations, etas, case, steps, t_station):
    """
    Return ``(r, ok)`` of eq. 8 / eq. 10 for several tracks at once, shapes (m, N−1).

    ``etas`` (m, N+1); ``t_station`` (N+1,) the time each station is judged
    at.  Row by row identical to :func:`ship_routing.solve.relaxation.residual`
    (same :func:`~ship_routing.solve.track.psi_derivatives` and
    :func:`~ship_routing.solve.relaxation.update_correction`), in one medium call.
    """
    etas = np.atleast_2d(np.asarray(etas, dtype=float))
    m = etas.shape[0]
    n = stations.n_legs
    spacing = stations.spacing_m
    avg = 0.5 * (etas[:, 2:] + etas[:, :-2])
    p = (etas[:, 2:] - etas[:, :-2]) / (2.0 * spacing)
    xi = np.broadcast_to(stations.xi[1:n], (m, n - 1))
    t = np.broadcast_to(np.asarray(t_station, dtype=float)[1:n], (m, n - 1))
    der = trk.psi_derivatives(sea, stations.frame, xi.ravel(), etas[:, 1:n].ravel(), p.ravel(),
                              t.ravel(), case, steps)
    corr, ok, _ = rlx.update_correction(der, p.ravel(), spacing, case)
    corr = corr.reshape(m, n - 1)
    ok = ok.reshape(m, n - 1)
    return np.where(ok, avg + corr - etas[:, 1:n], 0.0), ok


def _corrections(sea, stations, eta, p, t_station, case, steps, legs=None):
    """
    Return ``(corr, ok[, (ψ, ok) of legs])``: eq. 8 / eq. 10's correction at interior stations.

    ``eta`` (m, N−1) station offsets and ``p`` (m, N−1) their central slopes,
    rows priced together in one medium call (with the leg points ``legs`` of
    :func:`ship_routing.solve.track.leg_points`, when given).
    """
    eta = np.atleast_2d(eta)
    m, n1 = eta.shape
    xi = _rows(stations.xi[1:-1], m)
    t = _rows(np.asarray(t_station, dtype=float)[1:-1], m)
    p = np.atleast_2d(p)
    out = trk.psi_derivatives(sea, stations.frame, xi, eta.ravel(), p.ravel(), t, case, steps,
                              extra=legs)
    der, priced = (out, None) if legs is None else out
    corr, ok, _ = rlx.update_correction(der, p.ravel(), stations.spacing_m, case)
    return corr.reshape(m, n1), ok.reshape(m, n1), priced


def _rows(values, m):
    """Return ``values`` (n,) repeated in ``m`` rows, raveled (m·n,)."""
    if m == 1:
        return values
    out = np.empty((m, values.size))
    out[...] = values
    return out.ravel()


def _slopes(stations, eta):
    """Return ``(avg, p̂)`` of the interior stations: neighbours' mean and central slope."""
    return 0.5 * (eta[2:] + eta[:-2]), (eta[2:] - eta[:-2]) / (2.0 * stations.spacing_m)


def _jacobian(sea, stations, eta, corr0, ok0, case, steps, t_station, h, perturbed=None):
    """
    Return ``(ab, ok)``: the tridiagonal ``∂r/∂η`` in ``(1, 1)`` banded storage.

    ``r_i = avg_i + corr(η_i, p̂_i) − η_i`` with ``p̂_i = (η_{i+1} − η_{i−1})/2D``,
    so ``∂r_i/∂η_i = −1 + ∂corr/∂η`` and ``∂r_i/∂η_{i±1} = ½ ± (∂corr/∂p)/2D``:
    two forward differences per station (η_i + h, p̂_i + h/2D), priced with
    every station at once in one medium call; ``corr0``, ``ok0`` are the
    unperturbed values; ``perturbed`` the perturbed ``(corr, ok)`` (2, N−1)
    when already priced.  Rows whose stencil is infeasible are frozen (an
    identity row).
    """
    spacing = stations.spacing_m
    hp = h / (2.0 * spacing)
    if perturbed is None:
        inner, p = eta[1:-1], _slopes(stations, eta)[1]
        corr, ok, _ = _corrections(sea, stations, np.stack((inner + h, inner)),
                                   np.stack((p, p + hp)), t_station, case, steps)
    else:
        corr, ok = perturbed
    ok = ok0 & ok[0] & ok[1]
    d_eta = (corr[0] - corr0) / h
    d_p = (corr[1] - corr0) / hp / (2.0 * spacing)
    ab = np.zeros((3, corr0.size))
    ab[1] = -1.0 + d_eta
    ab[0, 1:] = (0.5 + d_p)[:-1]            # d r_{s−1} / d η_s: the row above's super
    ab[2, :-1] = (0.5 - d_p)[1:]            # d r_{s+1} / d η_s: the row below's sub
    frozen = ~ok
    if frozen.any():
        ab[1, frozen] = -1.0
        ab[0, 1:][frozen[:-1]] = 0.0
        ab[2, :-1][frozen[1:]] = 0.0
    return ab, ok


def residual_and_jacobian(sea, stations, eta, case, steps, t_station, h=None):
    """
    Return ``(r, ok, ab)``: the residual and its tridiagonal Jacobian in banded form.

    ``ab`` (3, N−1) is the ``(1, 1)`` banded storage of ``∂r/∂η`` over the
    interior stations (row 0 the super-diagonal, 1 the diagonal, 2 the
    sub-diagonal), by forward differences with step ``h`` (default
    ``JACOBIAN_STEP·D``) in each station's own offset and slope
    (:func:`_jacobian`).  Frozen rows (infeasible stencil) have ``r = 0``.
    """
    h = JACOBIAN_STEP * stations.spacing_m if h is None else h
    eta = np.asarray(eta, dtype=float)
    avg, p = _slopes(stations, eta)
    corr0, ok0, _ = _corrections(sea, stations, eta[1:-1], p, t_station, case, steps)
    corr0, ok0 = corr0[0], ok0[0]
    ab, ok = _jacobian(sea, stations, eta, corr0, ok0, case, steps, t_station, h)
    r0 = np.where(ok, avg + corr0 - eta[1:-1], 0.0)
    return r0, ok, ab


def _norms(r):
    """Return ``(max |r|, |r|₂)`` as floats (0 for no stations)."""
    if not r.size:
        return 0.0, 0.0
    return float(np.abs(r).max()), math.sqrt(float((r * r).sum()))


class _Iterate:
    """A track priced in one medium call: its residual, corrections and travel time."""

    def __init__(self, sea, stations, eta, case, steps, departure_time_s, t_station, h=None):
        self.eta = eta
        self.t_station = t_station
        avg, p = _slopes(stations, eta)
        t_legs = 0.5 * (t_station[1:] + t_station[:-1])
        geometry = trk.leg_geometry(stations, eta)
        legs = trk.leg_points(stations, eta, t_legs, case, geometry)
        inner = eta[1:-1]
        if h is None:
            rows_eta, rows_p = inner, p
        else:
            # Also the Jacobian's two perturbations, in the same call (speculative).
            hp = h / (2.0 * stations.spacing_m)
            rows_eta, rows_p = np.empty((3, inner.size)), np.empty((3, inner.size))
            rows_eta[0] = rows_eta[2] = inner
            rows_eta[1] = inner + h
            rows_p[0] = rows_p[1] = p
            rows_p[2] = p + hp
        corr, ok, (leg_psi, leg_ok) = _corrections(sea, stations, rows_eta, rows_p, t_station,
                                                   case, steps, legs)
        self.perturbed = None if h is None else (corr[1:], ok[1:])
        self.corr, self.ok = corr[0], ok[0]
        r = avg + self.corr - eta[1:-1]
        self.r = r if self.ok.all() else np.where(self.ok, r, 0.0)
        self.r_max, self.r_norm = _norms(self.r)
        length = geometry[3]
        self.feasible = bool(leg_ok.all())
        self.leg_time = length * leg_psi if self.feasible else \
            np.where(leg_ok, length * leg_psi, np.inf)
        self.travel_time_s = float(self.leg_time.sum()) if self.feasible else float('inf')

    def next_times(self, departure_time_s):
        """Return the station times of the next iterate: departure + this track's ETAs."""
        if not self.feasible:
            return self.t_station
        return departure_time_s + trk.station_etas(self.leg_time)


def solve(sea, stations, eta0, *, case=2, steps=None, tol_m=rlx.DEFAULT_TOL_M,
          max_iter=DEFAULT_MAX_ITER, departure_time_s=0.0, time_slack=DEFAULT_TIME_SLACK,
          max_step_m=None, polish_frac=DEFAULT_POLISH_FRAC, station_times_s=None,
          stall_iter=None):
    """
    Solve the discrete equations of eq. 8 / eq. 10 on ``stations`` by Newton's method.

    ``eta0`` (N+1,) first estimate (its ends are set to 0).  ``max_step_m``
    caps the largest station move of one step (default a tenth of the chord).
    ``time_slack`` and ``polish_frac`` are accepted for compatibility (the
    line search now works on the residual, see the module doc).
    ``station_times_s`` (N+1,) are the times the first estimate is priced at
    (e.g. a coarser level's ETAs interpolated); by default it is priced at
    departure, then again at its own ETAs.  ``stall_iter`` (default None:
    never) stops, not converged, once that many iterations in a row have not
    lowered the least ``|r|₂`` so far by ``STALL_FRACTION`` (a track whose
    discrete equations have no root nearby, see :data:`STALL_ITER`).  Return
    a :class:`NewtonResult`.
    """
    steps = trk.FiniteDifferenceSteps.for_spacing(stations.spacing_m) if steps is None else steps
    n = stations.n_legs
    h = JACOBIAN_STEP * stations.spacing_m
    max_step_m = 0.1 * stations.frame.length_m if max_step_m is None else float(max_step_m)
    eta = np.array(eta0, dtype=float)
    eta[0] = eta[-1] = 0.0
    # Few stations: a medium call costs about the same for 1 or 3 rows, so every trial
    # also prices the Jacobian's perturbations (used when the trial is accepted).
    h_spec = h if n <= SPECULATIVE_LEGS else None
    t_given = None if station_times_s is None else np.asarray(station_times_s, dtype=float)
    if t_given is not None and t_given.shape == (n + 1,) and np.all(np.isfinite(t_given)):
        cur = _Iterate(sea, stations, eta, case, steps, departure_time_s, t_given, h_spec)
    else:
        t_first = np.full(n + 1, float(departure_time_s))
        cur = _Iterate(sea, stations, eta, case, steps, departure_time_s, t_first)
        if cur.feasible:
            cur = _Iterate(sea, stations, eta, case, steps, departure_time_s,
                           cur.next_times(departure_time_s), h_spec)
    residuals, taken, norms = [], [], []
    converged = False
    message = ''
    frozen = np.zeros(0, dtype=int)
    iteration = 0
    finished = None
    for iteration in range(1, max_iter + 1):
        # Converged on the last accepted step and its residual (priced with the trial):
        # the Jacobian is not needed (it is priced separately above SPECULATIVE_LEGS).
        if taken and taken[-1] < tol_m and cur.r_max < tol_m and cur.ok.all() and \
                (cur.perturbed is None or cur.perturbed[1].all()):
            residuals.append(cur.r_max)
            frozen = np.zeros(0, dtype=int)
            converged = True
            iteration -= 1
            break
        ab, ok = _jacobian(sea, stations, cur.eta, cur.corr, cur.ok, case, steps,
                           cur.t_station, h, cur.perturbed)
        all_ok = bool(ok.all())
        r = cur.r if all_ok else np.where(ok, cur.r, 0.0)
        frozen = np.zeros(0, dtype=int) if all_ok else np.flatnonzero(~ok) + 1
        r_max, r_norm = (cur.r_max, cur.r_norm) if all_ok and cur.ok.all() else _norms(r)
        residuals.append(r_max)
        norms.append(r_norm)
        if stall_iter is not None and len(norms) > stall_iter and \
                min(norms[-stall_iter:]) > (1.0 - STALL_FRACTION) * min(norms[:-stall_iter]):
            message = 'stalled: %d Newton iterations lowered |r|2 by less than %g %% ' \
                      '(largest residual %.3g m)' % (stall_iter, 100.0 * STALL_FRACTION, r_max)
            iteration -= 1
            break
        if taken and taken[-1] < tol_m and r_max < tol_m and frozen.size == 0:
            converged = True
            iteration -= 1
            break
        # The trial is priced at the times of the track it steps from (frozen, as the
        # relaxation freezes them within a sweep); its residual is the next base.
        t_trial = cur.next_times(departure_time_s)
        # Where −J is not positive definite (near a saddle or a maximum of the travel
        # time, which the relaxation is repelled from) shift it until it is, and descend
        # the travel time; elsewhere Newton's step, accepted on the residual.
        shift = _definite_shift(ab, n)
        newton_dir = _damped_step(ab, r, shift)
        size = float(np.abs(newton_dir).max()) if newton_dir.size else 0.0
        if shift == 0.0 and size < tol_m and r_max < tol_m and frozen.size == 0:
            # The iteration's step is already below the tolerance, where Newton's
            # steps are the error estimate: take it and stop (the residual left is
            # O(step²)); only the legs are priced, for the merit and the ETAs.
            eta_end = cur.eta.copy()
            eta_end[1:n] += newton_dir
            finished = _priced_legs(sea, stations, eta_end, case, cur, departure_time_s)
            # A final step that would put a leg in closed water is not taken (the
            # track it starts from is kept): its length is then 0.
            taken.append(size if finished[0] is eta_end else 0.0)
            converged = True
            break
        lam, mu = 1.0, shift
        accepted = False
        for attempt in range(MAX_HALVINGS):
            # Backtrack along the direction first; Levenberg–Marquardt after that.
            newton_phase = attempt < NEWTON_HALVINGS
            delta = lam * newton_dir if newton_phase else _damped_step(ab, r, mu)
            size = float(np.abs(delta).max()) if delta.size else 0.0
            if size > max_step_m:
                delta *= max_step_m / size
                size = max_step_m
            eta_trial = cur.eta.copy()
            eta_trial[1:n] += delta
            trial = _Iterate(sea, stations, eta_trial, case, steps, departure_time_s, t_trial,
                             h_spec)
            if trial.feasible:
                pure = newton_phase and shift == 0.0
                # Sufficient decrease of |r|₂ (Armijo on ½|r|², along Newton's direction) ...
                # Inside the tolerance a full step may raise |r|₂ a little (stations
                # crossing a kink of the sea) against the last few norms (non-monotone).
                ref = max(norms[-NONMONOTONE:]) if pure and trial.r_max < tol_m else r_norm
                falls = trial.r_norm <= (1.0 - 1e-4 * (lam if pure else 0.0)) * ref
                # ... or, shifted towards the relaxation's direction, a lower travel time.
                lower = trial.travel_time_s < cur.travel_time_s
                if pure:
                    accepted = falls
                elif newton_phase:
                    accepted = lower            # the shifted step: descend T
                else:
                    accepted = falls or lower   # Levenberg–Marquardt fall-back
            if accepted:
                break
            lam *= 0.5
            if attempt >= NEWTON_HALVINGS - 1:
                mu = max(4.0 * mu, MU_MIN)
        if not accepted:
            message = 'the damped step failed %d times (no step lowers the residual or ' \
                      'the travel time)' % MAX_HALVINGS
            taken.append(0.0)
            break
        cur = trial
        taken.append(size)
    else:
        if not converged:
            message = 'did not converge in max_iter=%d Newton iterations' % max_iter
    if converged:
        message = 'converged in %d Newton iterations (largest step %.3g m, largest residual ' \
                  '%.3g m < tol_m %.3g m)' % (iteration, taken[-1] if taken else 0.0,
                                              residuals[-1], tol_m)
    if finished is not None:
        eta_end, travel_time_s, times = finished
    else:
        eta_end, travel_time_s = cur.eta, cur.travel_time_s
        times = cur.next_times(departure_time_s) if cur.feasible else None
    return NewtonResult(eta=eta_end, iterations=iteration, converged=converged,
                        residuals=residuals, steps=taken, frozen=frozen,
                        travel_time_s=travel_time_s, message=message, station_times_s=times)


def _priced_legs(sea, stations, eta, case, cur, departure_time_s):
    """Return ``(η, T, station times)`` of a final track, its legs priced at ``cur``'s ETAs."""
    t_station = cur.next_times(departure_time_s)
    time_s, ok = trk.leg_times(sea, stations, eta, 0.5 * (t_station[1:] + t_station[:-1]),
                               case)
    if not np.all(ok):
        return cur.eta, cur.travel_time_s, t_station if cur.feasible else None
    return eta, float(np.sum(time_s)), departure_time_s + trk.station_etas(time_s)


def _definite_shift(ab, n_legs):
    """
    Return μ >= 0 making ``−(J − μI)`` positive definite: 0 where ``−J`` already is.

    ``J`` is tridiagonal; with ``b_k c_k > 0`` it is similar to the symmetric
    matrix with off-diagonal ``sign(b)·(b c)^½``: positive definite when its
    Cholesky factorisation succeeds, else its smallest eigenvalue (LAPACK
    ``stebz``) is that of ``−J``.  A negative one is shifted to the
    discrete Laplacian's ``1 − cos(π/N)`` (the relaxation's slowest mode).
    """
    d = -ab[1]
    if d.size == 0:
        return 0.0
    if d.size == 1:
        low = float(d[0])
    else:
        b, c = ab[0, 1:], ab[2, :-1]
        # Positive definite (the usual case): a Cholesky factorisation succeeds
        # (LAPACK pbtrf, as scipy's cholesky_banded calls it, without its checks).
        # Its pivots need the off-diagonal's squares only, so |e| (the sign of the
        # similar symmetric matrix's e is immaterial here).
        band = np.empty((2, d.size))
        band[0, 0] = 0.0
        np.sqrt(np.maximum(b * c, 0.0), out=band[0, 1:])
        band[1] = d
        _, info = _PBTRF(band, lower=0)
        if info == 0:
            return 0.0
        e = -np.sign(b) * band[0, 1:]
        try:
            low = float(eigvalsh_tridiagonal(d, e, select='i', select_range=(0, 0),
                                             check_finite=False)[0])
        except (np.linalg.LinAlgError, ValueError):
            return MU_MIN
    if not np.isfinite(low):
        return MU_MIN
    return 0.0 if low > 0.0 else (1.0 - np.cos(np.pi / n_legs)) - low


def _damped_step(ab, r, mu):
    """
    Return δ solving ``(J − μ·I) δ = −r`` (Levenberg–Marquardt damping of Newton).

    ``J ≈ −I`` plus the coupling, so ``μ → ∞`` turns δ into ``r/μ``: the
    relaxation's (Jacobi) direction, a descent direction of the travel time.
    A singular system falls back to that direction.
    """
    delta = None
    if r.size == 1:
        with np.errstate(divide='ignore', invalid='ignore'):
            delta = -r / (ab[1] - mu)
    elif r.size:
        # LAPACK gtsv, as scipy's solve_banded calls it for (1, 1) bands, without its
        # checks (a tenth of a millisecond per iteration on small problems).
        _, _, _, delta, info = _GTSV(ab[2, :-1], ab[1] - mu, ab[0, 1:], -r)
        if info != 0:
            delta = None
    if delta is None or not np.all(np.isfinite(delta)):
        delta = r / (1.0 + mu)
    return delta


def level_legs(n_legs, ratio=LEVEL_RATIO, coarsest=COARSEST_LEGS, first_ratio=FIRST_RATIO):
    """
    Return the leg counts of the coarse-to-fine levels ending at ``n_legs`` (increasing).

    Each level has ``ratio`` times fewer legs than the next while it is above
    ``ratio·coarsest``, then ``coarsest`` if still above twice that.  A
    coarsest level made by a ratio step with more than ``coarsest`` legs is
    ``first_ratio`` times coarser than the next instead when that brings it
    to at most ``coarsest`` (see :data:`FIRST_RATIO`).
    """
    levels = [int(n_legs)]
    while levels[-1] > ratio * coarsest:
        levels.append(int(np.ceil(levels[-1] / ratio)))
    if levels[-1] > 2 * coarsest:
        levels.append(coarsest)
    elif len(levels) > 1 and levels[-1] > coarsest:
        first = int(np.ceil(levels[-2] / first_ratio))
        if first <= coarsest:
            levels[-1] = first
    return levels[::-1]


def interpolate(from_stations, eta, to_stations):
    """Return η interpolated from one set of stations to another (cubic spline, zero ends)."""
    eta = np.asarray(eta, dtype=float)
    if from_stations.n_legs >= 3:
        # (Imported here: scipy.interpolate brings scipy.optimize, a tenth of a second of
        # every plan's start-up, for the Newton method's levels only.)
        from scipy.interpolate import CubicSpline
        out = CubicSpline(from_stations.xi, eta)(to_stations.xi)
    else:
        out = np.interp(to_stations.xi, from_stations.xi, eta)
    out[0] = out[-1] = 0.0
    return out


def solve_levels(sea, stations, eta0_fn, *, case=2, tol_m=rlx.DEFAULT_TOL_M,
                 max_iter=DEFAULT_MAX_ITER, departure_time_s=0.0, fd_step=trk.DEFAULT_FD_STEP,
                 fd_slope_step=trk.DEFAULT_FD_SLOPE_STEP, time_slack=DEFAULT_TIME_SLACK,
                 coarse_to_fine=True, levels=None, stall_iter=STALL_ITER):
    """
    Solve coarse to fine, ending on ``stations``; return ``(NewtonResult, log)``.

    ``eta0_fn(stations_k) -> η`` gives the first estimate on the coarsest
    level's stations.  ``levels`` (increasing leg counts ending at N)
    defaults to :func:`level_legs`; ``coarse_to_fine=False`` solves on the
    final stations only.  ``log`` lists ``(n_legs, iterations, converged)``
    per level.  Coarse levels are solved to ``10·tol_m`` (their answer is
    only a first estimate); the last to ``tol_m``.  Every level uses
    finite-difference steps relative to its own spacing.  A finer level's
    first estimate is priced at the coarser level's ETAs (interpolated); the
    coarsest level's (when there are several) at departure, its later steps
    at its own ETAs.  A coarse level stops when it stalls (``stall_iter``
    iterations without progress, see :func:`solve`; None: never); the last
    level never does.
    """
    n = stations.n_legs
    if not coarse_to_fine:
        levels = [n]
    elif levels is None:
        levels = level_legs(n)
    log = []
    prev_st, prev_eta, result = None, None, None
    for k, legs in enumerate(levels):
        if legs == n:
            st = stations
        else:
            st = trk.make_stations(stations.frame.start, stations.frame.goal, n_legs=legs)
        eta0 = eta0_fn(st) if prev_st is None else interpolate(prev_st, prev_eta, st)
        last = k == len(levels) - 1
        # Each level smooths the sea over its own D (the final level's steps on the
        # coarse levels resolve a kink too sharply: on the Case-1 Hamilton sea they led
        # to a fixed point 0.6 % slower than the one found this way).
        steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m, fd_step, fd_slope_step)
        # A finer level starts at the coarser one's ETAs (one medium call fewer); the
        # coarsest, a first estimate only, at departure (its next steps at its ETAs).
        times = None
        if prev_st is None:
            times = np.full(legs + 1, float(departure_time_s)) if len(levels) > 1 else None
        elif result.station_times_s is not None:
            times = np.interp(st.xi, prev_st.xi, result.station_times_s)
        result = solve(sea, st, eta0, case=case, steps=steps,
                       tol_m=tol_m if last else 10.0 * tol_m, max_iter=max_iter,
                       departure_time_s=departure_time_s, time_slack=time_slack,
                       station_times_s=times, stall_iter=None if last else stall_iter)
        log.append((legs, result.iterations, result.converged))
        prev_st, prev_eta = st, result.eta
    return result, log
