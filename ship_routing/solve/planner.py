# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The route planner: a global search over the sea, then a local optimiser on its corridor.

:func:`plan_route` with ``method='fast'`` (the default, issue #7):

1. **Global search** (:mod:`ship_routing.solve.graph`): a time-dependent
   shortest path over a regular lattice of the sea in two dimensions, every
   edge priced by the speed made good and checked for land and missing data
   along its length; routes need not be monotone along the chord.
2. **Local optimiser** (:mod:`ship_routing.solve.corridor`,
   :mod:`ship_routing.solve.polish`): stations along the global route's own
   corridor (a curved route frame with offsets normal to it); Newton on the
   discrete travel time with its exact (adjoint) gradient, so a station's
   move changes every later ETA in a changing forecast; no leg may touch
   land.  The great circle (and ``initial``, e.g. Fales' estimate) are
   polished too when navigable; the least travel time wins.
3. **ETAs the ship will see** (:mod:`ship_routing.solve.voyage`): the
   published legs sailed at constant course, integrated along each leg
   through the changing sea; ``Route.model_travel_time_s`` keeps the
   optimiser's own price.

A trial never raises for leaving a field or the forecast (SPEC §3.1); a plan
fails only when no navigable route exists (``Route.feasible`` False).

``method='newton'`` is issue #4's planner on the straight chord frame
(Newton on the discrete equations of Hamilton's eq. 8 / eq. 10 from the
great circle, a lattice over lateral offsets and restarts on both sides;
a winner that did not converge is polished further, ``POLISH_ITER_FACTOR``
times ``max_iter``), and ``method='relaxation'`` the thesis' relaxation
from the same starts.  ``Route.starts`` maps every start to its travel
time, ``Route.best_start`` names the winner.
"""

import numpy as np

from ship_routing.solve import corridor
from ship_routing.solve import graph
from ship_routing.solve import lattice as lat
from ship_routing.solve import legs
from ship_routing.solve import newton
from ship_routing.solve import polish
from ship_routing.solve import relaxation as rlx
from ship_routing.solve import track as trk
from ship_routing.solve import voyage
from ship_routing.solve.route import Route
from ship_routing.validation import count, positive

#: The solver methods.
METHODS = ('fast', 'newton', 'relaxation')
#: Default Gauss-Legendre points per leg of the local optimiser's price (1: midpoint rule).
DEFAULT_QUADRATURE = 3
#: The corridor optimiser's options: a first phase with finite differences a tenth of a
#: leg wide, as the relaxation's, sees a kink of the sea (the edge of a calm or of a
#: storm) as a curvature and slides along it in a few steps instead of dozens; a last
#: polish with 8 Gauss-Legendre points per leg where legs span several grid cells (near
#: a storm's eye the 3-point price is off by up to 1e-4 of T, 8 points by about 1e-5: on
#: the realistic seas the 3-point optimum was up to 0.013 % slower as sailed).
DEFAULT_POLISH = {'smooth_rel': 0.1, 'final_quadrature': 8,
                  'gain_rtol': polish.EXACT_GAIN_RTOL}
#: The global search's options: a fan of 32 headings (coprime steps up to 3 cells); with
#: 16 the lattice's angular error (up to 13° off a heading) hid the better basin of one
#: random storm sea in twenty (0.75 % slower than the reference).
DEFAULT_GRAPH = {'neighbours': 32}
#: Default most lattice nodes of the global search (``graph.search``'s ``max_nodes``).
DEFAULT_MAX_GRAPH_NODES = 40000
#: Default most stations of a corridor: a start that would need more is skipped (a
#: bound on the optimiser's memory; 4800 n mi at 1 n mi legs fit).
DEFAULT_MAX_STATIONS = 5000
#: The great circle's time is sailed in at most this many equal legs.
GREAT_CIRCLE_LEGS = 128
#: A first estimate this fraction slower than the fastest one is not polished.
START_MARGIN = 0.05


class PlanCancelled(RuntimeError):
    """A plan stopped because its ``cancel()`` said so (a newer request made it stale)."""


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
               time_slack=newton.DEFAULT_TIME_SLACK, graph_options=None,
               polish_options=None, quadrature=DEFAULT_QUADRATURE, cancel=None,
               max_stations=DEFAULT_MAX_STATIONS, **relax_options):
    """
    Return the minimum-time :class:`~ship_routing.solve.route.Route`, the best of every start.

    ``method='fast'``: global search then the corridor optimiser (module
    docstring); ``graph_options`` are keywords of
    :func:`ship_routing.solve.graph.search` (``neighbours``, ``spacing_m``,
    ``box``, ...; default ``DEFAULT_GRAPH``), ``polish_options`` of
    :func:`ship_routing.solve.polish.optimise` (default ``DEFAULT_POLISH``),
    ``quadrature`` the Gauss-Legendre points of a leg's price,
    ``global_search`` False polishes only the great circle and ``initial``
    (η at the stations, or with ``method='fast'`` a polyline (M+1, 2) from
    start to goal: a warm start such as the rest of the route being sailed);
    ``tol_m``, ``max_iter`` the optimiser's.  ``cancel`` (a callable) stops
    the plan with :class:`PlanCancelled` when it returns True (checked
    between phases and iterations, in the global search and while sailing).
    ``max_stations`` bounds a corridor's stations: a start that would need
    more is skipped (its note says so).  The other options are those of
    ``method='newton'`` / ``'relaxation'``:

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
    if method != 'fast' and getattr(sea, 'penalty', None) is not None:
        raise ValueError('penalty zones are priced by method=%r only (the global search '
                         'and the corridor optimiser), got method=%r' % ('fast', method))
    stations = trk.make_stations(start_xy, goal_xy, spacing_m=spacing_m, n_legs=n_legs)
    if initial is not None and np.ndim(initial) == 2 and method != 'fast':
        raise ValueError("initial as a polyline needs method='fast', got method=%r" % method)
    if method == 'fast':
        return _plan_on_corridors(
            sea, stations, case=case, spacing_m=spacing_m, n_legs=n_legs, tol_m=tol_m,
            max_iter=max_iter, initial=initial, global_search=global_search,
            departure_time_s=departure_time_s,
            graph_options={**DEFAULT_GRAPH, **(graph_options or {})},
            polish_options={**DEFAULT_POLISH, **(polish_options or {})},
            quadrature=count('quadrature', quadrature), cancel=cancel,
            max_stations=count('max_stations', max_stations))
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

    if method == 'newton':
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
        method_name = 'newton'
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
    if method == 'newton':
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


def resample_route(sea, xy, leg_m, t=0.0):
    """
    Return the polyline ``xy`` resampled at about ``leg_m`` along its length, still navigable.

    The global route's vertices are a lattice's (every few miles, zig-zag);
    the optimiser wants legs of the station spacing that follow its shape.
    Points are taken at equal arc length (no leg longer than ``leg_m``);
    where the straight leg between two of them is not navigable (it cuts a
    cape the route goes round), the route's own vertices between them are
    kept, so every leg is navigable as the route's own segments are; so they
    are where the straight leg pays more zone penalty (``sea.penalty``) than
    the route's own segments (it cuts the corner of a penalty zone the route
    goes round).  Unlike string pulling, the shape (a detour round a storm)
    is kept.
    """
    xy = np.asarray(xy, dtype=float)
    seg = np.hypot(*np.diff(xy, axis=0).T)
    keep = np.concatenate(([True], seg > 0.0))
    xy, arc = xy[keep], np.concatenate(([0.0], np.cumsum(seg[seg > 0.0])))
    if xy.shape[0] < 3:
        return xy
    n = max(1, int(np.ceil(arc[-1] / float(leg_m) * (1.0 - 1e-12))))
    at = np.linspace(0.0, arc[-1], n + 1)
    pts = np.column_stack((np.interp(at, arc, xy[:, 0]), np.interp(at, arc, xy[:, 1])))
    ok = legs.segments_sailable(sea, pts[:-1, 0], pts[:-1, 1], pts[1:, 0], pts[1:, 1], t)
    ok &= ~_dearer_than_route(sea, xy, arc, at, pts)
    out = [pts[0]]
    for k in range(n):
        if not ok[k]:
            inside = (arc > at[k]) & (arc < at[k + 1])
            out.extend(xy[inside])
        out.append(pts[k + 1])
    return np.asarray(out)


def _dearer_than_route(sea, xy, arc, at, pts):
    """Return True for resampled legs paying more zone penalty than the route between them."""
    penalty = getattr(sea, 'penalty', None)
    out = np.zeros(pts.shape[0] - 1, dtype=bool)
    if penalty is None:
        return out
    scale = getattr(sea, 'chart_scale', None)
    paid = penalty.leg_seconds(pts[:-1, 0], pts[:-1, 1], pts[1:, 0], pts[1:, 1], scale)
    for k in np.flatnonzero(paid > 0.0):
        own = np.vstack((pts[k], xy[(arc > at[k]) & (arc < at[k + 1])], pts[k + 1]))
        route = float(np.sum(penalty.leg_seconds(own[:-1, 0], own[:-1, 1], own[1:, 0],
                                                 own[1:, 1], scale)))
        out[k] = paid[k] > route * (1.0 + 1e-9) + 1e-9
    return out


def _initial_polyline(initial, start, goal):
    """Return ``initial`` as an (M+1, 2) polyline from start to goal (ValueError if not)."""
    xy = np.array(initial, dtype=float)
    if xy.ndim != 2 or xy.shape[1] != 2 or xy.shape[0] < 2 or not np.all(np.isfinite(xy)):
        raise ValueError('initial as a polyline must be finite with shape (M+1, 2), M >= 1, '
                         'got shape %r' % (xy.shape,))
    tol = 1e-6 * max(float(np.hypot(*(np.asarray(goal) - np.asarray(start)))), 1.0)
    for name, end, want in (('first', xy[0], start), ('last', xy[-1], goal)):
        if float(np.hypot(*(end - np.asarray(want)))) > tol:
            raise ValueError('initial polyline: its %s point %r must be the %s %r'
                             % (name, tuple(end), 'start' if name == 'first' else 'goal',
                                tuple(want)))
    xy[0], xy[-1] = start, goal
    return xy


def _sail(sea, xy, cancel=None, **options):
    """Return :func:`voyage.sail` of ``xy``; its cancellation raises :class:`PlanCancelled`."""
    try:
        return voyage.sail(sea, xy, cancel=cancel, **options)
    except voyage.SailCancelled:
        raise PlanCancelled('the plan was cancelled while sailing the route') from None


def _checked(cancel):
    """Raise :class:`PlanCancelled` when ``cancel()`` says so."""
    if cancel is not None and cancel():
        raise PlanCancelled('the plan was cancelled')


def _plan_on_corridors(sea, stations, *, case, spacing_m, n_legs, tol_m, max_iter, initial,
                       global_search, departure_time_s, graph_options, polish_options,
                       quadrature, cancel, max_stations=DEFAULT_MAX_STATIONS):
    """Global search, corridor optimiser and sailed ETAs (``method='fast'``, issue #7)."""
    frame0 = stations.frame
    start, goal = frame0.start, frame0.goal
    chord_xy = np.column_stack(frame0.to_chart(stations.xi, np.zeros(stations.n_legs + 1)))
    leg_m = stations.spacing_m if spacing_m is None else float(spacing_m)
    notes = []
    firsts = []
    if bool(legs.segments_navigable(sea, start[0], start[1], goal[0], goal[1],
                                    departure_time_s)[0]):
        firsts.append(('great_circle', np.array([start, goal]), None))
    else:
        notes.append('the great circle crosses land or leaves the fields')
    if initial is not None:
        shape0 = None
        if np.ndim(initial) == 2:
            # A polyline (a warm start: the remaining part of the route being sailed).
            shape0 = _initial_polyline(initial, start, goal)
            xy0 = resample_route(sea, shape0, leg_m, departure_time_s)
        else:
            eta0 = trk.initial_estimate(initial, stations)
            xy0 = np.column_stack(frame0.to_chart(stations.xi, eta0))
        if legs.segments_navigable(sea, xy0[:-1, 0], xy0[:-1, 1], xy0[1:, 0], xy0[1:, 1],
                                   departure_time_s).all():
            firsts.append(('initial', xy0, shape0))
        else:
            notes.append('initial estimate skipped: a leg crosses land or leaves the fields')
    found = None
    if global_search:
        _checked(cancel)
        try:
            found = graph.search(sea, start, goal, case=case, departure_time_s=departure_time_s,
                                 cancel=cancel, **graph_options)
        except graph.SearchCancelled:
            raise PlanCancelled('the plan was cancelled during the global search') from None
        if found.feasible and np.isfinite(found.travel_time_s):
            graph_leg = leg_m
            if n_legs is not None:
                # N legs asked for: the graph route in N pieces of its own length (the
                # chord's spacing would give more pieces than N on a longer route).
                graph_leg = float(np.sum(np.hypot(*np.diff(found.xy, axis=0).T))) / n_legs
            firsts.append(('graph', resample_route(sea, found.xy, graph_leg, departure_time_s),
                           found.xy))
        else:
            notes.append('global search: %s' % found.message)
    # The great circle is one straight chart line at one course: its time is the same
    # sailed in N legs or in fewer (at most GREAT_CIRCLE_LEGS: 1 n mi legs would make
    # 4000 of them; one leg would be split serially, pass after pass, by the integrator).
    k = min(stations.n_legs, GREAT_CIRCLE_LEGS)
    # A sea that provably does not change is sailed without the integrator's time probe.
    static = True if polish.is_static(sea) else None
    gc_xy = np.column_stack([np.linspace(start[i], goal[i], k + 1) for i in (0, 1)])
    # (Its legs are checked densely by the integrator: +inf if one is not navigable.)
    _checked(cancel)
    great_circle = _sail(sea, gc_xy, departure_time_s=departure_time_s, case=case,
                         chord_bearing=frame0.bearing, static=static, cancel=cancel)
    gc_time = float(great_circle.travel_time_s)
    gc_cost = gc_time + _zone_penalty_s(sea, gc_xy)
    # The great circle's sailed time is its first estimate's (one chart line at one
    # course): when it is START_MARGIN slower than another start's, its corridor is not
    # built at all.
    prepared = []
    order = [name for name, _, _ in firsts]
    for name, xy, shape in sorted(firsts, key=lambda f: f[0] == 'great_circle'):
        _checked(cancel)
        if name == 'great_circle':
            fastest = min((p[4] for p in prepared), default=np.inf)
            if np.isfinite(fastest) and gc_cost > fastest * (1.0 + START_MARGIN):
                notes.append('great_circle start not polished: first estimate %+.1f %% on '
                             'the best' % (100.0 * (gc_cost / fastest - 1.0)))
                continue
            if n_legs is not None:
                xy = chord_xy
        try:
            # The frame is a smoothed curve (σ a few % of the route): the graph's own
            # polyline gives it as well as the resampled one, at a fraction of the points
            # (1 n mi legs: 4000 vertices); the stations are then put on the resampled one.
            spacing = None if n_legs is not None else leg_m
            try:
                frame = corridor.CurvedFrame(xy if shape is None else shape)
                s, eta = corridor.corridor_stations(frame, xy, n_legs=n_legs,
                                                    spacing_m=spacing)
            except ValueError:
                if shape is None:
                    raise
                frame = corridor.CurvedFrame(xy)
                s, eta = corridor.corridor_stations(frame, xy, n_legs=n_legs,
                                                    spacing_m=spacing)
        except ValueError as err:          # a route too sharp for its own corridor
            notes.append('%s start skipped: %s' % (name, err))
            continue
        if s.size - 1 > max_stations:
            notes.append('%s start skipped: its corridor needs %d stations, more than '
                         'max_stations %d' % (name, s.size - 1, max_stations))
            continue
        _checked(cancel)
        first_s = polish.travel_time(sea, frame, s, eta, case=case,
                                     departure_time_s=departure_time_s,
                                     quadrature=quadrature)[0]
        prepared.append((name, frame, s, eta, float(first_s)))
    prepared.sort(key=lambda p: order.index(p[0]))
    # Starts far slower than the best first estimate are not polished: the global
    # search's route is within its lattice's discretisation of the optimum, and a start
    # START_MARGIN slower lies in a worse basin (their first times stay in the message).
    fastest = min((p[4] for p in prepared), default=np.inf)
    # With safety rules (issue #21) the last polish with more quadrature points runs only
    # where that price disagrees with the 3-point one (polish.FINAL_AGREE_RTOL): on the
    # rules' walls and speed caps it crawled along the kink for a few 1e-5 of T at most
    # (benchmarks/safety_benchmark.py); without rules the plans stay as they were.  Not
    # with penalty zones: there that polish goes on along the zone's edge (0.2 % of T on
    # test_safety_params' route round a zone at 1.5 p*).
    rules_options = {'final_agree_rtol': polish.FINAL_AGREE_RTOL} \
        if polish.has_rules(sea) and getattr(sea, 'penalty', None) is None else {}
    solved = {}
    for name, frame, s, eta, first_s in prepared:
        if np.isfinite(fastest) and first_s > fastest * (1.0 + START_MARGIN):
            notes.append('%s start not polished: first estimate %+.1f %% on the best' % (
                name, 100.0 * (first_s / fastest - 1.0)))
            continue
        try:
            solved[name] = polish.optimise_levels(
                sea, frame, s, eta, case=case, departure_time_s=departure_time_s,
                quadrature=quadrature, tol_m=tol_m, max_iter=max_iter, cancel=cancel,
                **{**rules_options, **polish_options})
        except polish.PolishCancelled:
            raise PlanCancelled('the plan was cancelled while polishing') from None
    if not solved:
        return _no_route(stations, case, departure_time_s, gc_time,
                         '; '.join(notes) or 'no navigable first estimate')
    feasible_names = [n for n in solved if solved[n].feasible] or list(solved)
    # The least objective: the travel time plus any zone penalty paid (Sea.penalty).
    best_name = min(feasible_names, key=lambda n: solved[n].objective_s)
    best = solved[best_name]
    # The legs are checked densely below (sailable: navigable and the course held).
    _checked(cancel)
    sailed = _sail(sea, best.xy, departure_time_s=departure_time_s, case=case,
                   chord_bearing=frame0.bearing, static=static, dense_check=False,
                   cancel=cancel)
    _checked(cancel)
    xy = np.asarray(best.xy, dtype=float)
    along, offset = frame0.from_chart(xy[:, 0], xy[:, 1])
    imax = int(np.argmax(np.abs(offset)))
    sailable = legs.segments_sailable(sea, xy[:-1, 0], xy[:-1, 1], xy[1:, 0], xy[1:, 1],
                                      departure_time_s + sailed.eta_s[:-1],
                                      track=frame0.bearing if case == 1 else None)
    eta_s = np.array(sailed.eta_s, dtype=float)
    if not sailable.all():
        eta_s[np.flatnonzero(~sailable)[0] + 1:] = np.inf     # as the integrator marks them
    ok = bool(np.all(sailed.feasible)) and bool(best.feasible) and bool(sailable.all())
    warnings = []
    if sailed.capped:
        warnings.append('the ETAs are integrated to within %.3g s only: the sea is too rough '
                        'for %d intervals (voyage.DEFAULT_MAX_INTERVALS)' % (
                            sailed.max_abs_error_estimate_s, voyage.DEFAULT_MAX_INTERVALS))
    held = getattr(sea, 'held_outside', None)
    if callable(held) and np.all(np.isfinite(eta_s)) and \
            held(departure_time_s + eta_s):
        warnings.append('the voyage outlasts a forecast: its last slab was held')
    others = ', '.join('%s %+.6g s' % (n, solved[n].objective_s - best.objective_s)
                       for n in solved if n != best_name)
    message = 'best start: %s (%s)%s%s' % (
        best_name, best.message, '; others: ' + others if others else '',
        ('; ' + '; '.join(notes)) if notes else '')
    iterations = {n: int(solved[n].iterations) for n in solved}
    options = {'tol_m': tol_m, 'max_iter': max_iter, 'quadrature': quadrature,
               'global_search': bool(global_search), 'graph_options': graph_options,
               'best_start': best_name, 'zone_penalty_s': float(best.penalty_s),
               'graph_spacing_m': None if found is None else float(found.spacing_m)}
    n = xy.shape[0] - 1
    return Route(
        xy=xy, along_m=np.asarray(along, dtype=float), offset_m=np.asarray(offset, dtype=float),
        eta_s=eta_s,
        heading=np.append(sailed.heading, sailed.heading[-1]),
        course=np.append(sailed.course, sailed.course[-1]),
        ground_speed_ms=np.asarray(sailed.ground_speed_ms, dtype=float),
        travel_time_s=float(sailed.travel_time_s) if ok else float('inf'),
        great_circle_time_s=gc_time, max_displacement_m=float(offset[imax]),
        distance_m=float(np.sum(sailed.length_m)), sweeps=int(sum(iterations.values())),
        converged=bool(best.converged), feasible=ok, success=bool(best.converged) and ok,
        message=message, residuals=np.asarray(getattr(best, 'steps_m', ()), dtype=float),
        case=case, method='fast/graph+corridor',
        starts={k: float(v.travel_time_s) for k, v in solved.items()},
        start_sweeps=iterations, departure_time_s=departure_time_s,
        spacing_m=float(np.max(sailed.length_m)) if n else float('nan'), n_legs=n,
        options=options, best_start=best_name,
        model_travel_time_s=float(best.travel_time_s), warnings=tuple(warnings))


def _zone_penalty_s(sea, xy):
    """Return the zone penalty (s) of the polyline ``xy`` in ``sea`` (0 without zones)."""
    penalty = getattr(sea, 'penalty', None)
    if penalty is None:
        return 0.0
    xy = np.asarray(xy, dtype=float)
    return float(np.sum(penalty.leg_seconds(xy[:-1, 0], xy[:-1, 1], xy[1:, 0], xy[1:, 1],
                                            getattr(sea, 'chart_scale', None))))


def _no_route(stations, case, departure_time_s, gc_time, message):
    """Return the infeasible :class:`Route` of a sea with no navigable route found."""
    xy = np.column_stack(stations.frame.to_chart(stations.xi, np.zeros(stations.n_legs + 1)))
    n = stations.n_legs
    return Route(
        xy=xy, along_m=stations.xi.copy(), offset_m=np.zeros(n + 1),
        eta_s=np.full(n + 1, np.inf), heading=np.full(n + 1, stations.frame.bearing),
        course=np.full(n + 1, stations.frame.bearing), ground_speed_ms=np.zeros(n),
        travel_time_s=float('inf'), great_circle_time_s=gc_time, max_displacement_m=0.0,
        distance_m=float(stations.frame.length_m), sweeps=0, converged=False, feasible=False,
        success=False, message='no navigable route: ' + message, residuals=np.zeros(0),
        case=case, method='fast/graph+corridor', departure_time_s=departure_time_s,
        spacing_m=float(stations.spacing_m), n_legs=n, model_travel_time_s=float('inf'))
