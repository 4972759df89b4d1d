# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Newton's method on Hamilton's discrete Euler–Lagrange equations (SPEC §2.1, issue #4).

The relaxation (:mod:`ship_routing.relaxation`) converges to the track where
every station update of eq. 8 (Case 1) or eq. 10 (Case 2) is zero,
``r_i(η) = target_i(η_{i−1}, η_i, η_{i+1}) − η_i = 0`` (``i = 1 … N−1``, end
points fixed).  This module solves the SAME system by Newton's method: the
residual is :func:`ship_routing.relaxation.update_correction` on
:func:`ship_routing.track.psi_derivatives` (no second copy of eq. 8 / 10),
and since ``r_i`` depends on three neighbours only, its Jacobian is
tridiagonal.  It is found by forward differences with three colours: the
stations ``i ≡ c (mod 3)`` are perturbed together (c = 0, 1, 2), so that the
base residual and the three perturbed ones come from ONE vectorised
``made_good`` call (4 × 15 points per station in Case 2, 4 × 5 in Case 1).
The step solves ``J δ = −r`` with :func:`scipy.linalg.solve_banded`.

**Line search** (backtracking: Newton's step halved up to ``NEWTON_HALVINGS``
times, then Levenberg–Marquardt damping ``(J − μI) δ = −r``, μ growing, up to
``MAX_HALVINGS`` trials in all).  Halving keeps Newton's direction, which
moves the smooth low-frequency modes of the track (J's smallest eigenvalues
are ≈ π²/2N², the discrete Laplacian's) as far as the others; a damping μ
larger than those eigenvalues would shrink them to nothing and make the
iteration linear (tens of iterations on the Hamilton sea).  The merit is the discrete travel time ``T`` (midpoint rule,
:func:`ship_routing.track.frozen_leg_times`, one call of N points).  A step
is accepted when

1. ``T`` does not increase, or
2. the largest residual ``max|r|`` falls (by ``1e-4·λ`` relative) and ``T``
   stays within ``time_slack`` (relative, default 1e-7) of the least ``T``
   seen in this solve.

Rule 2 is the fall-back near convergence: the midpoint-rule travel time and
the station equations are two second-order discretisations of the same
problem, so their minimisers differ by O(D²) and the travel time at the
relaxation's fixed point can exceed the discrete minimum by a second-order
small amount.  **Guarantee**: every accepted iterate has
``T <= (1 + time_slack)·T_min_seen <= (1 + time_slack)·T(first estimate)``;
the returned track is never worse than that bound (static media: ``T`` is the
exact discrete travel time of :func:`ship_routing.track.evaluate_track`).
Stations whose stencil is infeasible (or whose Case-2 denominator is not
positive: ``relaxation.residual``'s ``ok``) are frozen for the step (an
identity row), as the relaxation keeps such a station's value; a step into
infeasible water has ``T = inf`` and is halved.

**Convergence**: the largest Newton step and the largest residual both below
``tol_m`` (the relaxation stops on the largest change of a sweep; Newton's
step is the error estimate itself, and quadratic convergence makes the error
left far smaller).  Time-dependent media are asked at departure + the
station ETAs of the current iterate (frozen within an iteration, as the
relaxation freezes them within a sweep); the merit then uses the same frozen
times.

**Coarse to fine** (:func:`solve_levels`): solve on ``N_0 < N_1 < … < N``
legs, interpolating each level's track to the next with a cubic spline, so
that the fine levels start within the discretisation error and take one or
two Newton steps: about linear time in N.
"""

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.linalg import solve_banded

from ship_routing import relaxation as rlx
from ship_routing import track as trk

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
#: Smallest Levenberg–Marquardt damping tried after a rejected Newton step.
MU_MIN = 0.05
#: Forward-difference step of the Jacobian, relative to D.
JACOBIAN_STEP = 1e-5
#: Default ratio between the leg counts of successive levels, and the coarsest level.
LEVEL_RATIO = 6
COARSEST_LEGS = 12


@dataclass
class NewtonResult:
    """
    The outcome of one Newton solve on one set of stations.

    ``eta`` (N+1,), ``iterations``, ``converged``, ``residuals`` (largest
    |r| before each iteration and at the end, m), ``steps`` (largest |δ|
    accepted per iteration, m), ``frozen`` (station indices frozen in the
    last iteration: infeasible stencil), ``travel_time_s`` (merit of the
    returned track), ``message``.
    """

    eta: np.ndarray
    iterations: int
    converged: bool
    residuals: list
    steps: list
    frozen: np.ndarray
    travel_time_s: float
    message: str


def batched_residual(sea, stations, etas, case, steps, t_station):
    """
    Return ``(r, ok)`` of eq. 8 / eq. 10 for several tracks at once, shapes (m, N−1).

    ``etas`` (m, N+1); ``t_station`` (N+1,) the time each station is judged
    at.  Row by row identical to :func:`ship_routing.relaxation.residual`
    (same :func:`~ship_routing.track.psi_derivatives` and
    :func:`~ship_routing.relaxation.update_correction`), in one medium call.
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


def residual_and_jacobian(sea, stations, eta, case, steps, t_station, h=None):
    """
    Return ``(r, ok, ab)``: the residual and its tridiagonal Jacobian in banded form.

    ``ab`` (3, N−1) is the ``(1, 1)`` banded storage of ``∂r/∂η`` over the
    interior stations (row 0 the super-diagonal, 1 the diagonal, 2 the
    sub-diagonal), by three-colour forward differences with step ``h``
    (default ``JACOBIAN_STEP·D``).
    """
    n = stations.n_legs
    h = JACOBIAN_STEP * stations.spacing_m if h is None else h
    eta = np.asarray(eta, dtype=float)
    colour = np.arange(n + 1) % 3
    interior = np.zeros(n + 1, dtype=bool)
    interior[1:n] = True
    batch = np.empty((4, n + 1))
    batch[0] = eta
    for c in range(3):
        batch[c + 1] = eta + h * ((colour == c) & interior)
    r_all, ok_all = batched_residual(sea, stations, batch, case, steps, t_station)
    r0, ok = r_all[0], ok_all[0]
    ok_jac = ok & np.all(ok_all[1:], axis=0)
    deriv = (r_all[1:] - r0) / h            # deriv[c, j]: d r_{j+1} / d(stations of colour c)
    rows = np.arange(1, n)                  # station index of each residual row
    ab = np.zeros((3, n - 1))
    # Diagonal: the row's own colour; sub: colour of i−1; super: colour of i+1.
    ab[1] = deriv[rows % 3, rows - 1]
    ab[0, 1:] = deriv[rows[1:] % 3, rows[1:] - 2]     # d r_{s−1} / d η_s, s = 2..N−1
    ab[2, :-1] = deriv[rows[:-1] % 3, rows[:-1]]      # d r_{s+1} / d η_s, s = 1..N−2
    # Frozen stations (infeasible stencil or perturbation): identity row, r = 0.
    frozen = ~ok_jac
    if frozen.any():
        ab[1, frozen] = -1.0
        ab[0, 1:][frozen[:-1]] = 0.0
        ab[2, :-1][frozen[1:]] = 0.0
        r0 = np.where(frozen, 0.0, r0)
    return r0, ok_jac, ab


def _merit(sea, stations, eta, case, departure_time_s, eta_s):
    """Return ``(T, leg_times)``: the midpoint travel time with frozen ETAs (+inf infeasible)."""
    leg_time, ok = trk.frozen_leg_times(sea, stations, eta, departure_time_s, eta_s, case)
    if not np.all(ok):
        return float('inf'), leg_time
    return float(np.sum(leg_time)), leg_time


def solve(sea, stations, eta0, *, case=2, steps=None, tol_m=rlx.DEFAULT_TOL_M,
          max_iter=DEFAULT_MAX_ITER, departure_time_s=0.0, time_slack=DEFAULT_TIME_SLACK,
          max_step_m=None, polish_frac=DEFAULT_POLISH_FRAC):
    """
    Solve the discrete equations of eq. 8 / eq. 10 on ``stations`` by Newton's method.

    ``eta0`` (N+1,) first estimate (its ends are set to 0).  ``max_step_m``
    caps the largest station move of one step (default a tenth of the chord);
    ``polish_frac`` sets the polishing threshold ``polish_frac·D`` (rule 3).
    See the module doc for the damping, the acceptance rules, their
    guarantee and the convergence test.  Return a :class:`NewtonResult`.
    """
    steps = trk.FiniteDifferenceSteps.for_spacing(stations.spacing_m) if steps is None else steps
    n = stations.n_legs
    max_step_m = 0.1 * stations.frame.length_m if max_step_m is None else float(max_step_m)
    polish_m = polish_frac * stations.spacing_m
    eta = np.array(eta0, dtype=float)
    eta[0] = eta[-1] = 0.0
    etas = None
    t_merit, leg_time = _merit(sea, stations, eta, case, departure_time_s, None)
    if np.isfinite(t_merit):
        etas = trk.station_etas(leg_time)
        t_merit, leg_time = _merit(sea, stations, eta, case, departure_time_s, etas)
    best_t = t_merit
    residuals, taken = [], []
    converged = False
    message = ''
    frozen = np.zeros(0, dtype=int)
    iteration = 0
    for iteration in range(1, max_iter + 1):
        t_station = departure_time_s + (np.zeros(n + 1) if etas is None else etas)
        r, ok, ab = residual_and_jacobian(sea, stations, eta, case, steps, t_station)
        frozen = np.flatnonzero(~ok) + 1
        r_max = float(np.max(np.abs(r))) if r.size else 0.0
        residuals.append(r_max)
        if taken and taken[-1] < tol_m and r_max < tol_m and frozen.size == 0:
            converged = True
            iteration -= 1
            break
        accepted = False
        newton_dir = _damped_step(ab, r, 0.0)
        lam, mu = 1.0, 0.0
        for attempt in range(MAX_HALVINGS):
            # Backtrack along Newton's direction first; Levenberg–Marquardt after that.
            delta = lam * newton_dir if attempt < NEWTON_HALVINGS else _damped_step(ab, r, mu)
            size = float(np.max(np.abs(delta))) if delta.size else 0.0
            if size > max_step_m:
                delta *= max_step_m / size
                size = max_step_m
            trial = eta.copy()
            trial[1:n] += delta
            t_trial, trial_legs = _merit(sea, stations, trial, case, departure_time_s, etas)
            if t_trial <= t_merit:
                accepted = True
            elif np.isfinite(t_trial) and (r_max < polish_m
                                           or t_trial <= best_t * (1.0 + time_slack)):
                r_trial, _ = batched_residual(sea, stations, trial[None, :], case, steps,
                                              t_station)
                accepted = bool(np.max(np.abs(r_trial)) < r_max * (1.0 - 1e-4))
            if accepted:
                break
            lam *= 0.5
            if attempt >= NEWTON_HALVINGS - 1:
                mu = max(4.0 * mu, MU_MIN)
        if not accepted:
            message = 'the damped step failed %d times (no step lowers the travel time or ' \
                      'the residual)' % MAX_HALVINGS
            taken.append(0.0)
            break
        full_newton = attempt == 0
        eta = trial
        t_merit, leg_time = t_trial, trial_legs
        best_t = min(best_t, t_merit)
        taken.append(size)
        if np.isfinite(t_merit):
            etas = trk.station_etas(leg_time)
        if full_newton and size < tol_m and r_max < tol_m and frozen.size == 0:
            # A full Newton step below the tolerance from a residual below it: the error
            # left is O(step²), far inside tol_m, so no further evaluation is needed.
            converged = True
            break
    else:
        if not converged:
            message = 'did not converge in max_iter=%d Newton iterations' % max_iter
    if converged:
        message = 'converged in %d Newton iterations (largest step %.3g m, largest residual ' \
                  '%.3g m < tol_m %.3g m)' % (iteration, taken[-1] if taken else 0.0,
                                              residuals[-1], tol_m)
    return NewtonResult(eta=eta, iterations=iteration, converged=converged,
                        residuals=residuals, steps=taken, frozen=frozen,
                        travel_time_s=t_merit, message=message)


def _damped_step(ab, r, mu):
    """
    Return δ solving ``(J − μ·I) δ = −r`` (Levenberg–Marquardt damping of Newton).

    ``J ≈ −I`` plus the coupling, so ``μ → ∞`` turns δ into ``r/μ``: the
    relaxation's (Jacobi) direction, a descent direction of the travel time.
    A singular system falls back to that direction.
    """
    ab_mu = ab.copy()
    ab_mu[1] -= mu
    try:
        delta = solve_banded((1, 1), ab_mu, -r, check_finite=False)
    except (np.linalg.LinAlgError, ValueError):
        delta = None
    if delta is None or not np.all(np.isfinite(delta)):
        delta = r / (1.0 + mu)
    return delta


def level_legs(n_legs, ratio=LEVEL_RATIO, coarsest=COARSEST_LEGS):
    """Return the leg counts of the coarse-to-fine levels ending at ``n_legs`` (increasing)."""
    levels = [int(n_legs)]
    while levels[-1] > ratio * coarsest:
        levels.append(int(np.ceil(levels[-1] / ratio)))
    if levels[-1] > 2 * coarsest:
        levels.append(coarsest)
    return levels[::-1]


def interpolate(from_stations, eta, to_stations):
    """Return η interpolated from one set of stations to another (cubic spline, zero ends)."""
    eta = np.asarray(eta, dtype=float)
    if from_stations.n_legs >= 3:
        out = CubicSpline(from_stations.xi, eta)(to_stations.xi)
    else:
        out = np.interp(to_stations.xi, from_stations.xi, eta)
    out[0] = out[-1] = 0.0
    return out


def solve_levels(sea, stations, eta0_fn, *, case=2, tol_m=rlx.DEFAULT_TOL_M,
                 max_iter=DEFAULT_MAX_ITER, departure_time_s=0.0, fd_step=trk.DEFAULT_FD_STEP,
                 fd_slope_step=trk.DEFAULT_FD_SLOPE_STEP, time_slack=DEFAULT_TIME_SLACK,
                 coarse_to_fine=True, levels=None):
    """
    Solve coarse to fine, ending on ``stations``; return ``(NewtonResult, log)``.

    ``eta0_fn(stations_k) -> η`` gives the first estimate on the coarsest
    level's stations.  ``levels`` (increasing leg counts ending at N)
    defaults to :func:`level_legs`; ``coarse_to_fine=False`` solves on the
    final stations only.  ``log`` lists ``(n_legs, iterations, converged)``
    per level.  Coarse levels are solved to ``10·tol_m`` (their answer is
    only a first estimate); the last to ``tol_m``.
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
        steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m, fd_step, fd_slope_step)
        result = solve(sea, st, eta0, case=case, steps=steps,
                       tol_m=tol_m if last else 10.0 * tol_m, max_iter=max_iter,
                       departure_time_s=departure_time_s, time_slack=time_slack)
        log.append((legs, result.iterations, result.converged))
        prev_st, prev_eta = st, result.eta
    return result, log
