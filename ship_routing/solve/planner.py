# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The route planner: the best of every start, solved fast and coarse to fine (issue #4).

:func:`plan_route` is a drop-in for :func:`ship_routing.solve.relaxation.relax`
(same leading arguments, the same keyword names where they overlap, the same
:class:`~ship_routing.solve.route.Route`).  With ``method='fast'`` (the default)
each first estimate is solved by Newton's method on the discrete equations of
eq. 8 / eq. 10 (:mod:`ship_routing.solve.newton`), coarse to fine; with
``method='relaxation'`` by the thesis' relaxation (the reference).

Starts: the great circle; ``initial`` when given (e.g. a Fales-based track);
the global lattice estimate (:mod:`ship_routing.solve.lattice`, ``global_search``);
and, with ``restarts``, the best track so far displaced to both sides,
``η* ± A·sin(πξ/L)`` (``A = restart_amplitude_m``, default
``max(|η*|max/2, L/50)``, as the relaxation restarts).  Every start is
polished and priced by :func:`ship_routing.solve.track.evaluate_track`; the least
travel time wins (ties keep the earlier start).  With ``method='fast'`` a
winner that did not converge is polished further (``POLISH_ITER_FACTOR·max_iter``
Newton iterations on the final stations); when that converges it replaces the
start's record and the least time is chosen again, so the route returned is
converged whenever one of its starts can be.  ``Route.starts`` maps every
start to its travel time, ``Route.best_start`` (and
``Route.options['best_start']``) names the winner and ``Route.message`` says
how far behind the others finished.
"""

import numpy as np

from ship_routing.solve import lattice as lat
from ship_routing.solve import newton
from ship_routing.solve import relaxation as rlx
from ship_routing.solve import track as trk
from ship_routing.solve.route import Route
from ship_routing.validation import count, positive

#: The solver methods.
METHODS = ('fast', 'relaxation')
#: A winner that did not converge gets this many times ``max_iter`` more iterations.
POLISH_ITER_FACTOR = 2


class _Solved:
    """One start after polishing: track, evaluation and the solver's record."""

    def __init__(self, eta, evaluation, iterations, converged, residuals, message):
        self.eta = eta
        self.evaluation = evaluation
        self.iterations = iterations
        self.converged = converged
        self.residuals = np.asarray(residuals, dtype=float)
        self.message = message

    @property
    def time(self):
        return self.evaluation.travel_time_s


def _route(stations, solved, best_name, great_circle, case, method, departure_time_s,
           options, extra_message=''):
    """Assemble the :class:`Route` of the winning start (as relaxation.relax does)."""
    best = solved[best_name]
    evaluation = best.evaluation
    eta = best.eta
    feasible = bool(np.all(evaluation.feasible))
    others = ', '.join('%s %+.6g s (%+.3g %%)' % (name, s.time - best.time,
                                                  100.0 * (s.time - best.time) / best.time
                                                  if np.isfinite(best.time) and best.time > 0
                                                  else float('nan'))
                       for name, s in solved.items() if name != best_name)
    message = 'best start: %s (%s); %s' % (
        best_name, best.message, 'others: ' + others if others else 'no other start')
    message += extra_message
    bad = np.flatnonzero(~evaluation.feasible)
    if bad.size:
        message += '; infeasible leg from station %d (and %d more legs)' % (
            int(bad[0]), bad.size - 1)
    imax = int(np.argmax(np.abs(eta)))
    opts = dict(options)
    opts['best_start'] = best_name
    return Route(
        xy=evaluation.xy, along_m=stations.xi.copy(), offset_m=eta.copy(),
        eta_s=evaluation.eta_s.copy(),
        heading=np.append(evaluation.heading, evaluation.heading[-1]),
        course=np.append(evaluation.course, evaluation.course[-1]),
        ground_speed_ms=evaluation.ground_speed_ms, travel_time_s=evaluation.travel_time_s,
        great_circle_time_s=great_circle.travel_time_s, max_displacement_m=float(eta[imax]),
        distance_m=float(np.sum(evaluation.length_m)),
        sweeps=int(sum(s.iterations for s in solved.values())),
        converged=bool(best.converged), feasible=feasible,
        success=bool(best.converged) and feasible, message=message,
        residuals=best.residuals, case=case, method=method,
        starts={name: float(s.time) for name, s in solved.items()},
        start_sweeps={name: int(s.iterations) for name, s in solved.items()},
        departure_time_s=departure_time_s, spacing_m=float(stations.spacing_m),
        n_legs=int(stations.n_legs), options=opts, best_start=best_name)


def plan_route(sea, start_xy, goal_xy, *, case=2, method='fast', spacing_m=None, n_legs=None,
               tol_m=rlx.DEFAULT_TOL_M, max_iter=newton.DEFAULT_MAX_ITER,
               max_sweeps=None, initial=None, restarts=True,
               global_search=True, departure_time_s=0.0, fd_step=trk.DEFAULT_FD_STEP,
               fd_slope_step=trk.DEFAULT_FD_SLOPE_STEP,
               restart_amplitude_m=None, coarse_to_fine=True, lattice_options=None,
               time_slack=newton.DEFAULT_TIME_SLACK, **relax_options):
    """
    Return the minimum-time :class:`~ship_routing.solve.route.Route`, the best of every start.

    Arguments as :func:`ship_routing.solve.relaxation.relax` (``sea``, ``start_xy``,
    ``goal_xy`` chart metres, ``case``, ``spacing_m`` / ``n_legs``,
    ``tol_m``, ``initial``, ``restarts``, ``departure_time_s``, ``fd_step``,
    ``fd_slope_step``,
    ``restart_amplitude_m``; ``max_sweeps`` and ``relax_options`` such as
    ``ordering``, ``omega``, ``guards`` go to the relaxation), plus:
    ``method`` 'fast' (Newton, :mod:`ship_routing.solve.newton`) or 'relaxation';
    ``max_iter`` Newton iterations per level; ``global_search`` adds the
    lattice start (``lattice_options``: keywords of
    :func:`ship_routing.solve.lattice.search`); ``coarse_to_fine`` solves each
    start on coarser stations first; ``time_slack`` the Newton merit slack.

    ``Route.sweeps`` counts Newton iterations (or relaxation sweeps) over
    every start and level; ``Route.starts`` / ``start_sweeps`` per start;
    ``Route.best_start`` (and ``Route.options['best_start']``) the winner.
    """
    case = trk.check_case(case)
    if method not in METHODS:
        raise ValueError('method must be one of %s, got %r' % (METHODS, method))
    tol_m = positive('tol_m', tol_m)
    max_iter = count('max_iter', max_iter)
    if max_sweeps is not None:
        max_sweeps = count('max_sweeps', max_sweeps)
    departure_time_s = float(departure_time_s)
    if not np.isfinite(departure_time_s):
        raise ValueError('departure_time_s must be finite, got %r' % departure_time_s)
    if restart_amplitude_m is not None:
        restart_amplitude_m = positive('restart_amplitude_m', restart_amplitude_m)
    lattice_options = dict(lattice_options or {})
    stations = trk.make_stations(start_xy, goal_xy, spacing_m=spacing_m, n_legs=n_legs)
    # Validates fd_step and fd_slope_step (ValueError names them).
    trk.FiniteDifferenceSteps.for_spacing(stations.spacing_m, fd_step, fd_slope_step)
    first = [('great_circle', np.zeros(stations.n_legs + 1))]
    if initial is not None:
        first.append(('initial', trk.initial_estimate(initial, stations)))
    extra = ''
    if global_search:
        try:
            path = lat.search(sea, start_xy, goal_xy, case=case,
                              departure_time_s=departure_time_s, **lattice_options)
        except ValueError as exc:
            if any(key in str(exc) for key in ('n_stages', 'n_offsets', 'width_frac',
                                               'max_slope')):
                raise
            extra = '; lattice start skipped: %s' % exc
        else:
            if np.isfinite(path.travel_time_s):
                first.append(('lattice', path.at(stations)))
            else:
                extra = '; lattice start skipped: no feasible lattice path'

    def evaluate(eta):
        return trk.evaluate_track(sea, stations, eta, case, departure_time_s)

    if method == 'fast':
        def polish(eta0):
            def on_level(st):
                out = np.interp(st.xi, stations.xi, eta0)
                out[0] = out[-1] = 0.0
                return out
            result, log = newton.solve_levels(
                sea, stations, on_level, case=case, tol_m=tol_m, max_iter=max_iter,
                departure_time_s=departure_time_s, fd_step=fd_step,
                fd_slope_step=fd_slope_step, time_slack=time_slack,
                coarse_to_fine=coarse_to_fine)
            levels = ' -> '.join('%d legs: %d it' % (n, it) for n, it, _ in log)
            return _Solved(result.eta, evaluate(result.eta), sum(it for _, it, _ in log),
                           result.converged, result.residuals,
                           '%s; levels %s' % (result.message, levels))

        def polish_more(start):
            # More Newton iterations on the final stations from a start that did not
            # converge (e.g. one of two near-tied minima, reached last from afar).
            result = newton.solve(sea, stations, start.eta, case=case,
                                  steps=trk.FiniteDifferenceSteps.for_spacing(
                                      stations.spacing_m, fd_step, fd_slope_step),
                                  tol_m=tol_m, max_iter=POLISH_ITER_FACTOR * max_iter,
                                  departure_time_s=departure_time_s, time_slack=time_slack)
            return _Solved(result.eta, evaluate(result.eta),
                           start.iterations + result.iterations, result.converged,
                           result.residuals, '%s; polished: %s' % (start.message,
                                                                   result.message))
        method_name = 'fast/newton'
    else:
        def polish(eta0):
            route = rlx.relax(sea, start_xy, goal_xy, case=case, spacing_m=spacing_m,
                              n_legs=n_legs, tol_m=tol_m, max_sweeps=max_sweeps, initial=eta0,
                              restarts=False, departure_time_s=departure_time_s,
                              fd_step=fd_step, fd_slope_step=fd_slope_step, **relax_options)
            return _Solved(route.offset_m, evaluate(route.offset_m), route.sweeps,
                           route.converged, route.residuals, route.message)
        method_name = 'relaxation/%s' % relax_options.get('ordering', 'red-black')

    solved = {}
    for name, eta0 in first:
        solved[name] = polish(eta0)
    if restarts:
        best_name = min(solved, key=lambda name: solved[name].time)
        best_eta = solved[best_name].eta
        bump = trk.restart_bump(stations, best_eta, restart_amplitude_m)
        solved['port'] = polish(best_eta + bump)
        solved['starboard'] = polish(best_eta - bump)
    best_name = min(solved, key=lambda name: solved[name].time)
    if method == 'fast':
        # A winner that did not converge is polished further; if that converges it
        # replaces the start's record, and the least travel time is chosen again.
        polished = set()
        while not solved[best_name].converged and best_name not in polished:
            polished.add(best_name)
            again = polish_more(solved[best_name])
            if again.converged:
                solved[best_name] = again
            best_name = min(solved, key=lambda name: solved[name].time)
    great_circle = evaluate(np.zeros(stations.n_legs + 1))
    options = {'tol_m': tol_m, 'max_iter': max_iter, 'max_sweeps': max_sweeps,
               'fd_step': float(fd_step), 'fd_slope_step': float(fd_slope_step),
               'restarts': bool(restarts),
               'global_search': bool(global_search), 'coarse_to_fine': bool(coarse_to_fine),
               'time_slack': float(time_slack), 'lattice_options': lattice_options}
    return _route(stations, solved, best_name, great_circle, case, method_name,
                  departure_time_s, options, extra)
