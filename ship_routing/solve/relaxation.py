# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Hamilton's (1961) minimum-time track by relaxation: Case 1 (eq. 8) and Case 2 (eq. 10).

SPEC §2.1.  In the route frame (:mod:`ship_routing.solve.track`) the track η(ξ) with
fixed ends minimises ``T = ∫ ψ (1 + η'²)^½ dξ``, ψ = 1/G.  On stations
``ξ_i = i·D`` with ``p̂ = (η_{i+1} − η_{i−1})/2D`` the Euler equation becomes
the update

* Case 1, ψ(ξ, η) (eq. 8):
  ``η_i = (η_{i+1} + η_{i−1})/2 + [ψ_x p̂ − ψ_y][1 + p̂²] D²/(2ψ)``
* Case 2, ψ(ξ, η, p) (eq. 10):
  ``η_i = (η_{i+1} + η_{i−1})/2 + (D²/2)·{ψ_x p̂ − ψ_y + [ψ_px + ψ_py p̂](1 + p̂²)}
  / {ψ/(1 + p̂²) + 2ψ_p p̂ + ψ_pp (1 + p̂²)}``

with ψ and its derivatives by central finite differences at (ξ_i, η_i, p̂)
(:func:`ship_routing.solve.track.psi_derivatives`).  :func:`station_targets` and
:func:`residual` expose these discrete equations so that other solvers (a
Newton solver) can solve exactly the same system ``r_i(η) = 0``.

**Relaxation.**  Gauss–Seidel sweeps with successive over-relaxation,
``η_i ← η_i + ω (target_i − η_i)``, end points fixed, first estimate the
great circle η = 0.  ``ordering='lexicographic'`` is the thesis' order
(i = 1 … N−1, each station from the newest η_{i−1} and the old η_{i+1}; one
medium call per station: the faithful reference, slow in Python);
``ordering='red-black'`` (the default) updates the odd stations, then the even
ones, each half-sweep one vectorised medium call; every update still uses the
newest neighbours, and both orderings have the same fixed point.  ``ω = 1`` is
the thesis' plain Gauss–Seidel (convergence factor ≈ 1 − π²/N², thousands of
sweeps at N = 80); the default ``ω = 2/(1 + sin(π/N))`` is the optimal SOR
factor of the linear (Laplacian) part, factor ≈ 1 − 2π/N.  The problem is
nonlinear, so a safeguard halves ``ω − 1`` whenever the geometric mean of
the sweeps' largest changes over a window of ``max(4, N/2)`` sweeps is not
half that of the window before (the window is longer than optimal SOR's
transient growth, ≈ N/2π sweeps, over which linear SOR gains a factor
≈ e^−π; checked again only after two more windows).  Converged when the largest
|Δη| of a sweep is below ``tol_m`` (the error left is then about
``tol_m/(2π/N)`` for SOR, ``tol_m·N²/π²`` for ω = 1).

**Guards** (``guards=True``, the default; they change the path to the fixed
point, never the fixed point).  Where ψ is strongly convex across the track
(ψ_yy > 0: a narrow band of fast water) the explicit update overshoots and,
over-relaxed, diverges; the step is divided by ``1 + κ_i`` with
``κ_i = ψ_yy (D²/2)/denominator`` ≈ −∂correction/∂η_i (a one-point Newton
scaling, so that the linearised sweep is point SOR of a positive definite
system, convergent for 0 < ω < 2), and no step exceeds one spacing D.  Where
ψ_yy <= 0 the step is the thesis' exactly.  Always: an update whose stencil
touches infeasible water, whose Case-2 denominator is not positive, or which
would move the station into infeasible water is not made; the station keeps
its old value and the route's message names it.  A sweep with such a
rejected update cannot count as converged.

**Time.**  Time-dependent media are asked at departure + the station's ETA
from the track as it stood at the start of the previous sweep (frozen during
a sweep; the legs are priced in the sweep's first medium call, so each sweep
costs two calls in red-black order).

**Restarts.**  After converging from the first estimate the solver restarts
from ``η* ± A·sin(πξ/L)`` (A = ``restart_amplitude_m``, default
``max(|η*|max/2, L/50)``) on both sides of the answer and keeps the track of
least travel time (SPEC §2.1: the minimum must not be merely local).
"""

import numpy as np

from ship_routing.solve import track as trk
from ship_routing.solve.route import Route
from ship_routing.validation import count, positive

#: The orderings of a sweep.
ORDERINGS = ('red-black', 'lexicographic')
#: Default limit on sweeps per start: ``max(DEFAULT_MIN_SWEEPS, 10·N)`` (optimal SOR
#: needs ≈ N/2π sweeps per factor e of error).
DEFAULT_MIN_SWEEPS = 500
#: Default tolerance on the largest |Δη| of a sweep: 1e-3 n mi.
DEFAULT_TOL_M = 1.852


def optimal_omega(n_legs):
    """Return the SOR factor ``2/(1 + sin(π/N))`` of the discrete Laplacian on N legs."""
    return 2.0 / (1.0 + np.sin(np.pi / n_legs))


def update_correction(der, p, spacing_m, case):
    """
    Return ``(correction, ok, stiffness)`` of eq. 8 / eq. 10 at stations.

    ``correction`` = target_i − (η_{i+1} + η_{i−1})/2; ``der`` is a
    :class:`ship_routing.solve.track.PsiDerivatives` at the stations, ``p`` the
    central slope p̂.  ``ok`` is False where the stencil is infeasible or the
    denominator (ψ in Case 1) is not positive; there the correction is 0
    (never NaN).  ``stiffness`` ≈ −∂correction/∂η_i, the leading term
    ``ψ_yy·(D²/2)/denominator`` (times (1 + p̂²) in Case 1).
    """
    p = np.asarray(p, dtype=float)
    q = 1.0 + p * p
    feasible = der.feasible
    psi = np.where(feasible, der.psi, 1.0)
    if case == 1:
        num = (der.psi_x * p - der.psi_y) * q
        den = psi
        curvature = der.psi_yy * q
    else:
        num = der.psi_x * p - der.psi_y + (der.psi_px + der.psi_py * p) * q
        den = psi / q + 2.0 * der.psi_p * p + der.psi_pp * q
        curvature = der.psi_yy
    ok = feasible & np.isfinite(num) & np.isfinite(den) & (den > 0.0)
    half_d2 = 0.5 * spacing_m * spacing_m
    safe_den = np.where(ok, den, 1.0)
    corr = np.where(ok, half_d2 * num / safe_den, 0.0)
    stiffness = np.where(ok, half_d2 * curvature / safe_den, 0.0)
    ok &= np.isfinite(corr) & np.isfinite(stiffness)
    return np.where(ok, corr, 0.0), ok, np.where(ok, stiffness, 0.0)


def station_targets(sea, stations, eta, idx, case, steps, t=0.0):
    """
    Return ``(target, ok, p̂, stiffness)`` of eq. 8 / eq. 10 at interior stations ``idx``.

    Neighbours are read from ``eta`` as it stands (one medium call for every
    station in ``idx``).  ``t`` is the time (s) per station of ``idx`` or a
    scalar.
    """
    eta = np.asarray(eta, dtype=float)
    idx = np.asarray(idx, dtype=int)
    spacing = stations.spacing_m
    avg = 0.5 * (eta[idx + 1] + eta[idx - 1])
    p = (eta[idx + 1] - eta[idx - 1]) / (2.0 * spacing)
    der = trk.psi_derivatives(sea, stations.frame, stations.xi[idx], eta[idx], p, t, case, steps)
    corr, ok, stiffness = update_correction(der, p, spacing, case)
    return avg + corr, ok, p, stiffness


def residual(sea, stations, eta, case, steps=None, t=0.0):
    """
    Return ``(r, ok)``: ``r_i = target_i(η) − η_i`` at every interior station (N−1,).

    The discrete Euler–Lagrange equations of eq. 8 / eq. 10 in update form,
    all stations from the same η (Jacobi): the relaxation's converged track
    solves ``r = 0``; a Newton solver of the same discrete system drives this
    function to zero.  ``steps`` default: :meth:`FiniteDifferenceSteps.for_spacing`.
    """
    steps = trk.FiniteDifferenceSteps.for_spacing(stations.spacing_m) if steps is None else steps
    idx = np.arange(1, stations.n_legs)
    t = np.broadcast_to(np.asarray(t, dtype=float), stations.xi.shape)[idx]
    target, ok, _, _ = station_targets(sea, stations, eta, idx, case, steps, t)
    eta = np.asarray(eta, dtype=float)
    return np.where(ok, target - eta[idx], 0.0), ok


class _StartResult:
    """The outcome of relaxing from one first estimate."""

    def __init__(self, eta, sweeps, converged, residuals, rejected, omega):
        self.eta = eta
        self.sweeps = sweeps
        self.converged = converged
        self.residuals = np.asarray(residuals, dtype=float)
        self.rejected = rejected  # station -> reason, from the last sweep
        self.omega = omega


def _half_sweep(sea, stations, eta, idx, case, steps, t_station, omega, rejected, guards,
                last_good, legs=None):
    """
    Update the stations ``idx`` in place from the newest η (one medium call).

    ``legs`` (from :func:`ship_routing.solve.track.leg_points`) are priced in the
    same call.  Return ``(largest |Δη|, (ψ, ok) of the legs or None)``.
    """
    spacing = stations.spacing_m
    avg = 0.5 * (eta[idx + 1] + eta[idx - 1])
    p = (eta[idx + 1] - eta[idx - 1]) / (2.0 * spacing)
    out = trk.psi_derivatives(sea, stations.frame, stations.xi[idx], eta[idx], p,
                              t_station[idx], case, steps, extra=legs)
    der, priced = (out, None) if legs is None else out
    corr, ok, stiffness = update_correction(der, p, spacing, case)
    step = omega * (avg + corr - eta[idx])
    if guards:
        # Stiff water (ψ_yy > 0, e.g. a narrow fast band): Newton-scale the step so that
        # the station settles instead of overshooting; never longer than one spacing.
        step /= 1.0 + np.maximum(stiffness, 0.0)
        step = np.clip(step, -spacing, spacing)
    step = np.where(ok, step, 0.0)
    # A station whose own position turned out infeasible (the previous update moved it
    # into infeasible water) goes back to its last feasible value.
    centre = der.centre_feasible
    last_good[idx[centre]] = eta[idx[centre]]
    revert = ~centre & np.isfinite(last_good[idx])
    step = np.where(revert, last_good[idx] - eta[idx], step)
    for i, back in zip(idx[~ok], revert[~ok]):
        rejected[int(i)] = ('update into infeasible water, returned to its last feasible value'
                            if back else 'stencil in infeasible water or non-positive '
                            'denominator, kept its value')
    eta[idx] += step
    return (float(np.max(np.abs(step))) if step.size else 0.0), priced


def _log_mean(values):
    """Return the mean of log(values) (zeros count as 1e-300)."""
    return float(np.mean(np.log(np.maximum(values, 1e-300))))


def _relax_from(sea, stations, eta0, case, steps, tol_m, max_sweeps, ordering, omega,
                departure_time_s, guards):
    """Relax from the estimate ``eta0`` (N+1,); return a :class:`_StartResult`."""
    eta = np.array(eta0, dtype=float)
    eta[0] = eta[-1] = 0.0
    n = stations.n_legs
    odd, even = np.arange(1, n, 2), np.arange(2, n, 2)
    residuals, rejected = [], {}
    window, checked_from = max(4, n // 2), 0
    last_good = np.full(n + 1, np.nan)
    etas = np.zeros(n + 1)
    converged = False
    sweep = 0
    for sweep in range(1, max_sweeps + 1):
        t_station = departure_time_s + etas
        rejected = {}
        # The legs of the track as it stands are priced with the first call of the
        # sweep; their ETAs give the times of the next sweep.
        t_legs = departure_time_s + 0.5 * (etas[1:] + etas[:-1])
        legs = trk.leg_points(stations, eta, t_legs, case)
        lengths = trk.leg_geometry(stations, eta)[3]
        if ordering == 'red-black':
            change, priced = _half_sweep(sea, stations, eta, odd, case, steps, t_station, omega,
                                         rejected, guards, last_good, legs)
            change = max(change, _half_sweep(sea, stations, eta, even, case, steps, t_station,
                                             omega, rejected, guards, last_good)[0])
        else:
            change, priced = 0.0, None
            for i in range(1, n):
                delta, got = _half_sweep(sea, stations, eta, np.array([i]), case, steps,
                                         t_station, omega, rejected, guards, last_good,
                                         legs if i == 1 else None)
                change, priced = max(change, delta), (got if i == 1 else priced)
        leg_psi, leg_ok = priced
        if np.all(leg_ok):
            etas = trk.station_etas(lengths * leg_psi)
        residuals.append(change)
        if change < tol_m and not rejected:
            converged = True
            break
        # Safeguard: over a window longer than SOR's transient the change must halve.
        if sweep - checked_from >= 2 * window and omega > 1.0 and \
                _log_mean(residuals[-window:]) > _log_mean(residuals[-2 * window:-window]) \
                + np.log(0.5):
            omega = 1.0 + 0.5 * (omega - 1.0)
            checked_from = sweep
    return _StartResult(eta, sweep, converged, residuals, rejected, omega)


def _describe_rejected(stations, eta, rejected):
    if not rejected:
        return ''
    x, y = stations.frame.to_chart(stations.xi, eta)
    items = sorted(rejected.items())
    text = ', '.join('station %d at (%.6g, %.6g) m: %s' % (i, x[i], y[i], why)
                     for i, why in items[:3])
    more = '' if len(items) <= 3 else ' and %d more' % (len(items) - 3)
    return '; updates kept their old value at %s%s' % (text, more)


def _infeasible_leg_message(evaluation):
    bad = np.flatnonzero(~evaluation.feasible)
    if bad.size == 0:
        return ''
    k = int(bad[0])
    x0, y0 = evaluation.xy[k]
    x1, y1 = evaluation.xy[k + 1]
    return ('; infeasible leg from station %d (%.6g, %.6g) m to station %d (%.6g, %.6g) m%s'
            % (k, x0, y0, k + 1, x1, y1,
               '' if bad.size == 1 else ' and %d more legs' % (bad.size - 1)))


def relax(sea, start_xy, goal_xy, *, case=2, spacing_m=None, n_legs=None, tol_m=DEFAULT_TOL_M,
          max_sweeps=None, initial=None, restarts=True, departure_time_s=0.0,
          ordering='red-black', omega=None, fd_step=trk.DEFAULT_FD_STEP,
          fd_slope_step=trk.DEFAULT_FD_SLOPE_STEP,
          restart_amplitude_m=None, guards=True):
    """
    Return the minimum-time :class:`~ship_routing.solve.route.Route` by Hamilton's relaxation.

    ``sea``: any medium with ``made_good(x, y, track, t)`` (chart metres, yaw
    rad, seconds).  ``start_xy``, ``goal_xy``: chart metres.  ``case``: 1
    (ψ by position, the medium judged along the chord bearing) or 2 (ψ by
    position and heading).  Stations: ``spacing_m`` / ``n_legs`` as in
    :func:`ship_routing.solve.track.make_stations`.  ``tol_m``: convergence on the
    largest |Δη| of a sweep (default 1e-3 n mi); ``max_sweeps``: limit per
    start (default ``max(500, 10·N)``).  ``initial``: first estimate η at
    the stations, (N+1,) with zero ends or (N−1,) interior (default the
    great circle).  ``restarts``:
    restart from both sides of the answer (see module doc), amplitude
    ``restart_amplitude_m``.  ``ordering``: 'red-black' or 'lexicographic';
    ``omega``: SOR factor in (0, 2) (default ``2/(1 + sin(π/N))``; 1 = the
    thesis).  ``fd_step``: finite-difference step in position relative to D,
    ``fd_slope_step``: in the slope p (see
    :class:`ship_routing.solve.track.FiniteDifferenceSteps`).
    ``departure_time_s``: time of the medium at departure.  ``guards``:
    the stiffness scaling and step limit of the module doc (False = the
    thesis' update exactly; the fixed point is the same).

    Raises ValueError naming the parameter for bad input; a medium's own
    ValueError (e.g. a track leaving a field's grid) propagates.
    """
    case = trk.check_case(case)
    tol_m = positive('tol_m', tol_m)
    if max_sweeps is not None:
        max_sweeps = count('max_sweeps', max_sweeps)
    if ordering not in ORDERINGS:
        raise ValueError('ordering must be one of %s, got %r' % (ORDERINGS, ordering))
    departure_time_s = float(departure_time_s)
    if not np.isfinite(departure_time_s):
        raise ValueError('departure_time_s must be finite, got %r' % departure_time_s)
    stations = trk.make_stations(start_xy, goal_xy, spacing_m=spacing_m, n_legs=n_legs)
    if max_sweeps is None:
        max_sweeps = max(DEFAULT_MIN_SWEEPS, 10 * stations.n_legs)
    if omega is None:
        omega = optimal_omega(stations.n_legs)
    else:
        omega = float(omega)
        if not (np.isfinite(omega) and 0.0 < omega < 2.0):
            raise ValueError('omega must be a number in (0, 2), got %r' % omega)
    if restart_amplitude_m is not None:
        restart_amplitude_m = positive('restart_amplitude_m', restart_amplitude_m)
    steps = trk.FiniteDifferenceSteps.for_spacing(stations.spacing_m, fd_step, fd_slope_step)
    eta0 = trk.initial_estimate(initial, stations)

    def solve(estimate):
        result = _relax_from(sea, stations, estimate, case, steps, tol_m, max_sweeps, ordering,
                             omega, departure_time_s, guards)
        return result, trk.evaluate_track(sea, stations, result.eta, case, departure_time_s)

    great_circle = trk.evaluate_track(sea, stations, np.zeros(stations.n_legs + 1), case,
                                      departure_time_s)
    first_name = 'great_circle' if initial is None else 'initial'
    solved = {first_name: solve(eta0)}
    if restarts:
        best_eta = solved[first_name][0].eta
        bump = trk.restart_bump(stations, best_eta, restart_amplitude_m)
        solved['port'] = solve(best_eta + bump)
        solved['starboard'] = solve(best_eta - bump)
    # The least travel time wins; ties keep the earlier start.
    best_name = min(solved, key=lambda name: solved[name][1].travel_time_s)
    result, evaluation = solved[best_name]
    eta = result.eta
    feasible = bool(np.all(evaluation.feasible))
    converged = bool(result.converged)
    if converged:
        message = 'converged in %d sweeps from the %s start (largest |delta eta| %.3g m < ' \
                  'tol_m %.3g m)' % (result.sweeps, best_name, result.residuals[-1], tol_m)
    else:
        last = result.residuals[-1] if result.residuals.size else float('nan')
        message = ('did not converge in max_sweeps=%d sweeps from the %s start (largest '
                   '|delta eta| %.3g m, tol_m %.3g m)' % (max_sweeps, best_name, last, tol_m))
    message += _describe_rejected(stations, eta, result.rejected)
    message += _infeasible_leg_message(evaluation)
    imax = int(np.argmax(np.abs(eta)))
    heading = np.append(evaluation.heading, evaluation.heading[-1])
    course = np.append(evaluation.course, evaluation.course[-1])
    eta_s = evaluation.eta_s.copy()
    return Route(
        xy=evaluation.xy, along_m=stations.xi.copy(), offset_m=eta.copy(), eta_s=eta_s,
        heading=heading, course=course, ground_speed_ms=evaluation.ground_speed_ms,
        travel_time_s=evaluation.travel_time_s,
        great_circle_time_s=great_circle.travel_time_s,
        max_displacement_m=float(eta[imax]), distance_m=float(np.sum(evaluation.length_m)),
        sweeps=int(sum(r.sweeps for r, _ in solved.values())), converged=converged,
        feasible=feasible, success=converged and feasible, message=message,
        residuals=result.residuals, case=case, method='relaxation/%s' % ordering,
        starts={name: float(ev.travel_time_s) for name, (_, ev) in solved.items()},
        start_sweeps={name: int(r.sweeps) for name, (r, _) in solved.items()},
        departure_time_s=departure_time_s, spacing_m=float(stations.spacing_m),
        n_legs=int(stations.n_legs),
        options={'tol_m': tol_m, 'max_sweeps': max_sweeps, 'ordering': ordering,
                 'omega': float(omega), 'final_omega': float(result.omega),
                 'fd_step': float(fd_step), 'fd_slope_step': float(fd_slope_step),
                 'restarts': bool(restarts), 'guards': bool(guards)})
