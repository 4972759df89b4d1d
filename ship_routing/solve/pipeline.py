# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The one planning pipeline: the node, ``ship-routing plan`` and batch jobs call :func:`plan`.

Fields (from messages, files or formulas) and a ship go in; this module
builds the :class:`~ship_routing.sea.motion.Sea`, applies the hard limits,
checks the end points (the error codes of SPEC §6), adds Fales' estimate of
where to join or cross a current as a first estimate (SPEC §2.2) and calls
the planner (:func:`ship_routing.solve.planner.plan_route`: global search,
then the local optimiser).  A request that cannot be planned raises
:class:`PlanningError` with its code; nothing here imports ROS.
"""

import dataclasses
import math
import time

import numpy as np
from ship_routing.sea import currents as currents_mod
from ship_routing.sea import fields
from ship_routing.sea import hazards as hazard_masks
from ship_routing.sea import motion
from ship_routing.sea import speed_models
from ship_routing.solve import planner
from ship_routing.solve import relaxation
from ship_routing.solve import track as trk
from ship_routing.solve.errors import ErrorCode
from ship_routing.solve.errors import PlanningError
from ship_routing.units import m_to_nm
from ship_routing.units import nm_to_m

#: How a refusal for want of a navigable route begins (once).
NO_ROUTE = 'no navigable route: '
#: Speed models the node offers (parameter ``ship.model``).
SHIP_MODELS = ('continuous', 'james', 'constant') + tuple(speed_models.NAMED_COEFFICIENTS)


def make_ship(model='continuous', continuous=(18.0, 0.30, 0.15),
              james=speed_models.JAMES_HEAD + speed_models.JAMES_BEAM
              + speed_models.JAMES_FOLLOWING,
              james_transition_deg=0.0, calm_speed_kn=18.0):
    """
    Return the speed model named ``model`` (SPEC §2.1).

    'continuous' uses ``continuous`` = (c0 kn, c1 kn/ft, c2 kn/ft); 'james'
    uses ``james`` = (head c0, c1, beam c0, c1, following c0, c1) in kn and
    kn/ft; 'constant' sails at ``calm_speed_kn``; 'eq11' ... 'eq13' are
    Hamilton's named coefficients.
    """
    if model == 'continuous':
        if len(continuous) != 3:
            raise ValueError(f'continuous must be (c0, c1, c2), got {list(continuous)}')
        return speed_models.ContinuousWaveModel(*continuous)
    if model == 'james':
        if len(james) != 6:
            raise ValueError(f'james must be 6 numbers (head, beam, following pairs), '
                             f'got {list(james)}')
        james = [float(c) for c in james]
        return speed_models.JamesSectors(head=tuple(james[0:2]), beam=tuple(james[2:4]),
                                         following=tuple(james[4:6]),
                                         transition_deg=james_transition_deg)
    if model == 'constant':
        return speed_models.ConstantSpeed(calm_speed_kn)
    if model in speed_models.NAMED_COEFFICIENTS:
        return speed_models.ContinuousWaveModel.named(model)
    raise ValueError(f'model must be one of {list(SHIP_MODELS)}, got {model!r}')


def shift_times(field, shift_s):
    """Return ``field`` with its times moved by ``shift_s`` (to a common reference)."""
    if shift_s == 0.0 or len(field.t) == 1:
        return field
    # The same values and splines (fitted in index space, per slab) on the moved clock.
    return field.with_times(field.t + shift_s)


def limit_wave_height(field, max_hs_m):
    """
    Return ``field`` with cells above the hard limit ``max_hs_m`` marked not navigable.

    Such cells get NaN ``hs`` (SPEC §6: no navigable sea state).
    """
    too_high = field.hs > max_hs_m
    if not too_high.any():
        return field
    return fields.WaveField(field.x, field.y, np.where(too_high, np.nan, field.hs),
                            field.dir_x, field.dir_y, tp=field.tp, t=field.t,
                            interpolation=getattr(field, 'interpolation', 'linear'))


@dataclasses.dataclass(frozen=True)
class Settings:
    """Solver settings of a plan (the node's parameters, in SI)."""

    case: int = 2
    spacing_m: float = nm_to_m(60.0)
    tol_m: float = relaxation.DEFAULT_TOL_M
    max_sweeps: int = 2000
    max_hs_m: float = math.inf
    min_speed_ms: float = 0.0
    use_fales: bool = True
    method: str = 'fast'
    #: Most lattice nodes of the global search (its spacing grows to fit them).
    max_graph_nodes: int = planner.DEFAULT_MAX_GRAPH_NODES
    #: Most stations of a route (chord / spacing, and every corridor): beyond, refused (208).
    max_stations: int = planner.DEFAULT_MAX_STATIONS


@dataclasses.dataclass(frozen=True)
class Plan:
    """
    A plan: the route, its great circle, and how it was found.

    ``route`` (a :class:`~ship_routing.solve.route.Route`), ``great_circle`` (the
    :class:`~ship_routing.solve.track.TrackEvaluation` of η = 0), ``start`` (which
    first estimate won: 'great_circle', 'fales' or 'warm_start'), ``fales_time_s`` (the
    Fales start's travel time, NaN without one), ``fales_note`` (why there was
    none), ``solve_s`` (wall time), ``held_forecast`` (the voyage outlasts a
    forecast: its last slab was held).
    """

    route: object
    great_circle: object
    start: str
    fales_time_s: float
    fales_note: str
    solve_s: float
    held_forecast: bool


def chart_scale_for(chart, waves):
    """
    Return the chart's scale factor over the wave field's box, or None on a flat chart.

    With it the solver times legs over true distances (chart length / k); the
    planning frame's metres are chart metres, true only on the standard
    parallels of a Lambert chart.
    """
    if chart is None or waves is None:
        return None
    return chart.scale_field((waves.x[0], waves.x[-1]), (waves.y[0], waves.y[-1]))


class CancellableSea(motion.Sea):
    """
    A :class:`~ship_routing.sea.motion.Sea` that asks ``cancel()`` before every answer.

    True raises :class:`~ship_routing.solve.planner.PlanCancelled`: so every
    solver (the global search, the optimisers, the integrator, the thesis'
    relaxation) stops within one call to the medium of its cancellation,
    whatever its own loops poll.  The answers are the Sea's own.
    """

    def __init__(self, *args, cancel, **kwargs):
        super().__init__(*args, **kwargs)
        if not callable(cancel):
            raise ValueError(f'cancel must be callable, got {cancel!r}')
        self.cancel = cancel

    def _poll(self):
        if self.cancel():
            raise planner.PlanCancelled('the plan was cancelled')

    def made_good(self, x, y, track, t=0.0):
        """Return :meth:`Sea.made_good` unless the plan was cancelled (then raise)."""
        self._poll()
        return super().made_good(x, y, track, t)

    def navigable(self, x, y, t=0.0):
        """Return :meth:`Sea.navigable` unless the plan was cancelled (then raise)."""
        self._poll()
        return super().navigable(x, y, t)

    def navigable_grid(self, xs, ys, t=0.0, before=None):
        """Return :meth:`Sea.navigable_grid`, asking whether the plan was cancelled first."""
        if before is not None or type(self).navigable is not CancellableSea.navigable:
            return None
        return super().navigable_grid(xs, ys, t, before=self._poll)

    def segments_sailable(self, ax, ay, bx, by, t, counts, yaw, before=None):
        """Return :meth:`Sea.segments_sailable`, asking whether the plan was cancelled first."""
        if before is not None or type(self).navigable is not CancellableSea.navigable or \
                (yaw is not None and type(self).made_good is not CancellableSea.made_good):
            return None
        return super().segments_sailable(ax, ay, bx, by, t, counts, yaw, before=self._poll)

    def point_prices(self, x, y, track, before=None):
        """Return :meth:`Sea.point_prices`, asking whether the plan was cancelled first."""
        if type(self).made_good is not CancellableSea.made_good or before is not None:
            return None
        return super().point_prices(x, y, track, before=self._poll)


def build_sea(ship, waves, currents=None, land=None, min_speed_ms=0.0, chart_scale=None,
              cancel=None, penalty=None, wind=None):
    """
    Return the :class:`~ship_routing.sea.motion.Sea` of the fields.

    The Sea itself holds a forecast's first and last slabs outside its times
    (persistence) and treats points outside a field's box as not navigable.
    With ``cancel`` (a callable), a :class:`CancellableSea`; ``penalty`` zones
    crossed at a price (:class:`~ship_routing.sea.zone_penalty.ZonePenalty`); ``wind`` a
    wind field for a ship model that uses it (``uses_wind``), or None.
    """
    kwargs = {'waves': waves, 'currents': currents, 'land': land,
              'min_speed_ms': min_speed_ms, 'outside': 'infeasible', 'chart_scale': chart_scale,
              'penalty': penalty, 'wind': wind}
    if cancel is None:
        return motion.Sea(ship, **kwargs)
    return CancellableSea(ship, cancel=cancel, **kwargs)


def _wave_height(waves, x, y, t):
    """Return ``waves``' ``hs`` at (x, y, t); a wave field's period is not sampled for it."""
    if isinstance(waves, fields.WaveField):
        return waves.sample(x, y, t, period=False).hs
    return waves.sample(x, y, t).hs


def _end_point(name, xy, waves, currents, land, max_hs_m, t, wind=None):
    outside = ErrorCode.START_OUTSIDE_MAP if name == 'start' else ErrorCode.GOAL_OUTSIDE_MAP
    occupied = ErrorCode.START_OCCUPIED if name == 'start' else ErrorCode.GOAL_OCCUPIED
    x, y = xy
    for label, field in (('wave_field', waves), ('current_field', currents),
                         ('wind_field', wind)):
        if field is not None and hasattr(field, 'contains') and not bool(field.contains(x, y)):
            raise PlanningError(outside, f'{name} ({x:.1f}, {y:.1f}) m is outside the '
                                f'{label} [{field.x[0]:.1f}, {field.x[-1]:.1f}] x '
                                f'[{field.y[0]:.1f}, {field.y[-1]:.1f}] m')
    if land is not None and bool(land.is_land(x, y)):
        raise PlanningError(occupied, f'{name} ({x:.1f}, {y:.1f}) m is on land')
    if waves is None:
        return                              # calm water everywhere
    times = getattr(waves, 't', None)
    if times is not None:
        t = float(np.clip(t, times[0], times[-1]))
    hs = float(_wave_height(waves, x, y, t))
    if not math.isfinite(hs):
        raise PlanningError(occupied, f'{name} ({x:.1f}, {y:.1f}) m has no sea-state data '
                            f'(NaN hs: land or outside the forecast)')
    if hs > max_hs_m:
        raise PlanningError(occupied, f'{name} ({x:.1f}, {y:.1f}) m has hs {hs:.2f} m above '
                            f'the limit max_significant_wave_height_m {max_hs_m:.2f}')


#: Candidate points per side of the square of a goal tolerance (2n + 1 by 2n + 1).
TOLERANCE_POINTS = 64


def _navigable_ends(x, y, waves, currents, land, max_hs_m, t, wind=None):
    """Return a mask: True where an end point at (x, y) passes :func:`check_end_points`."""
    ok = np.ones(np.shape(x), dtype=bool)
    for field in (waves, currents, wind):
        if field is not None and hasattr(field, 'contains'):
            ok &= np.asarray(field.contains(x, y), dtype=bool)
    if land is not None:
        ok &= ~np.asarray(land.is_land(x, y), dtype=bool)
    if waves is not None and ok.any():
        times = getattr(waves, 't', None)
        if times is not None:
            t = float(np.clip(t, times[0], times[-1]))
        hs = np.full(np.shape(x), np.nan)
        hs[ok] = _wave_height(waves, x[ok], y[ok], t)
        with np.errstate(invalid='ignore'):
            ok &= np.isfinite(hs) & (hs <= max_hs_m)
    return ok


def nearest_goal(goal_xy, tolerance_m, waves, currents=None, land=None, max_hs_m=math.inf,
                 departure_time_s=0.0, wind=None):
    """
    Return ``(xy, moved_m)``: the goal, or the nearest navigable goal within ``tolerance_m``.

    As Nav2's planners honour GetPlan's ``tolerance``: a goal that is not a
    navigable end point (outside a field's box, on land, without sea-state
    data or above ``max_hs_m``, the codes of :func:`check_end_points`) is
    replaced by the nearest one that is, no farther than ``tolerance_m``:
    the goal clamped into the fields' box, or a point of a square lattice of
    ``(2·TOLERANCE_POINTS + 1)²`` points over the tolerance (a bounded
    search).  Raises the goal's own PlanningError when none is.
    """
    goal = np.asarray(goal_xy, dtype=float)
    try:
        _end_point('goal', goal, waves, currents, land, max_hs_m, departure_time_s, wind)
        return (float(goal[0]), float(goal[1])), 0.0
    except PlanningError as err:
        tolerance_m = float(tolerance_m)
        if not (math.isfinite(tolerance_m) and tolerance_m > 0.0):
            raise
        first = err
    offsets = np.linspace(-tolerance_m, tolerance_m, 2 * TOLERANCE_POINTS + 1)
    gx, gy = np.meshgrid(goal[0] + offsets, goal[1] + offsets)
    cx, cy = [gx.ravel()], [gy.ravel()]
    boxes = [f for f in (waves, currents, wind) if f is not None and hasattr(f, 'x')]
    if boxes:
        # The nearest point of the fields' box (a goal just outside it).
        lo_x, hi_x = max(f.x[0] for f in boxes), min(f.x[-1] for f in boxes)
        lo_y, hi_y = max(f.y[0] for f in boxes), min(f.y[-1] for f in boxes)
        if lo_x <= hi_x and lo_y <= hi_y:
            cx.append([min(max(goal[0], lo_x), hi_x)])
            cy.append([min(max(goal[1], lo_y), hi_y)])
    x, y = np.concatenate(cx), np.concatenate(cy)
    distance = np.hypot(x - goal[0], y - goal[1])
    near = distance <= tolerance_m
    x, y, distance = x[near], y[near], distance[near]
    ok = _navigable_ends(x, y, waves, currents, land, max_hs_m, departure_time_s, wind)
    if not ok.any():
        raise PlanningError(first.code, f'{first}; no navigable goal within the tolerance '
                            f'{tolerance_m:.6g} m') from None
    k = np.flatnonzero(ok)[np.argmin(distance[ok])]
    return (float(x[k]), float(y[k])), float(distance[k])


def check_end_points(start_xy, goal_xy, waves, currents=None, land=None,
                     max_hs_m=math.inf, departure_time_s=0.0, require_waves=True, wind=None):
    """
    Raise PlanningError if the start or goal is outside the fields or not navigable.

    Codes 203/204 (outside a field's grid box) and 205/206 (on land, no
    sea-state data, or above the wave-height limit), SPEC §6; 250 without
    waves when ``require_waves`` (the node's rule; the command line plans
    calm water).
    """
    if waves is None and require_waves:
        raise PlanningError(ErrorCode.NO_WAVE_FIELD, 'no wave_field received yet')
    _end_point('start', start_xy, waves, currents, land, max_hs_m, departure_time_s, wind)
    _end_point('goal', goal_xy, waves, currents, land, max_hs_m, departure_time_s, wind)
    if np.allclose(start_xy, goal_xy, rtol=0.0, atol=1e-6):
        raise PlanningError(ErrorCode.NO_VALID_PATH, f'goal {tuple(goal_xy)} equals the start')


def _along_drift_profile(currents, stations, t):
    """
    Return ``(eta_rows, drift)``: the current along the chord, averaged over the stations.

    Rows are parallel to the chord every D/4, as far as the current field
    reaches and at most half the chord either side; a row counts only if
    every interior station on it is inside the field.
    """
    frame = stations.frame
    corners = [(x, y) for x in (currents.x[0], currents.x[-1])
               for y in (currents.y[0], currents.y[-1])]
    etas = [frame.from_chart(x, y)[1] for x, y in corners]
    reach = 0.5 * frame.length_m
    step = 0.25 * stations.spacing_m
    lo = max(min(etas), -reach)
    hi = min(max(etas), reach)
    rows = np.arange(math.ceil(lo / step), math.floor(hi / step) + 1) * step
    xi = stations.xi[1:-1]
    gx, gy = frame.to_chart(xi[None, :], rows[:, None])
    inside = np.asarray(currents.contains(gx, gy), dtype=bool).all(axis=1)
    rows, gx, gy = rows[inside], gx[inside], gy[inside]
    if rows.size == 0:
        return rows, rows
    sample = currents.sample(gx, gy, t)
    drift = sample.u * frame.along[0] + sample.v * frame.along[1]
    return rows, drift.mean(axis=1)


def fales_initial(stations, currents, speed_ms, departure_time_s=0.0):
    """
    Return ``(eta, note)``: a first track from Fales' optimiser (SPEC §2.2), or ``(None, why)``.

    The dominant current is the row parallel to the chord where the water
    sets fastest along it (:func:`_along_drift_profile`).  Fales' answer for
    the half route (P the start, a = the row's offset, y = half the chord,
    the measured profile between as bands; foul when the chord's own water
    sets against the ship) gives the joining distance x; the track crosses
    straight to the row by ξ = x, follows it and leaves it symmetrically.
    """
    rows, drift = _along_drift_profile(currents, stations, departure_time_s)
    if rows.size == 0:
        return None, 'no row of the current field spans the route'
    length = stations.frame.length_m
    k0 = int(np.argmin(np.abs(rows)))
    best = int(np.argmax(drift))
    a = abs(float(rows[best]))
    if a < 0.5 * stations.spacing_m or drift[best] <= drift[k0] + 1e-3 * speed_ms:
        return None, 'the great circle already lies in the fastest water'
    between = slice(min(k0, best), max(k0, best) + 1)
    profile = drift[between] if best > k0 else drift[between][::-1]
    widths = np.abs(np.diff(rows[between]))
    bands = [(float(d1 + d2), float(w)) for d1, d2, w in zip(profile[:-1], profile[1:], widths)]
    scale = a / sum(w for _, w in bands)
    bands = [(d, w * scale) for d, w in bands]
    try:
        if drift[k0] < 0.0:
            foul_drift = float(min(np.min(profile), -1e-6))
            answer = currents_mod.fales_course(speed_ms, a, 0.5 * length, foul_drift, bands,
                                               foul=True,
                                               counter_drift_ms=max(float(drift[best]), 0.0))
        else:
            answer = currents_mod.fales_course(speed_ms, a, 0.5 * length, float(drift[best]),
                                               bands)
    except ValueError as err:
        return None, f'Fales optimiser declined: {err}'
    if not answer.joins_axis:
        return None, answer.message
    x = answer.join_distance_m
    xi = stations.xi
    shape = np.clip(np.minimum(xi, length - xi) / x, 0.0, 1.0)
    eta = math.copysign(a, rows[best]) * shape
    return eta, (f'join the current {m_to_nm(a):.0f} n mi to '
                 f'{"port" if rows[best] > 0 else "starboard"} {m_to_nm(x):.0f} n mi '
                 f'from the start')


def check_hazard_end_points(start_xy, goal_xy, hazards):
    """Raise PlanningError (205/206) naming the zone or shallow water a start or goal is in."""
    mask = hazard_masks.combine(None, hazards)
    for name, xy, code in (('start', start_xy, ErrorCode.START_OCCUPIED),
                           ('goal', goal_xy, ErrorCode.GOAL_OCCUPIED)):
        names = hazard_masks.hazards_at(mask, *xy)
        if names:
            raise PlanningError(code, f'{name} ({xy[0]:.1f}, {xy[1]:.1f}) m is inside '
                                f'{", ".join(names)}')


def prepare_kernels():
    """
    Build now what a process's first plan would otherwise build in its solve.

    heading's still-water speed is a numba ufunc whose loop wrapper is made
    in each process (:func:`ship_routing.sea.heading._still_water_speed`,
    numba's compiler: 0.3-1 s), inside a solve whose deadline does not see it:
    a node builds it when it is configured instead.
    """
    from ship_routing.sea import heading
    heading._still_water_speed()


def plan(ship, waves, start_xy, goal_xy, settings, currents=None, land=None,
         departure_time_s=0.0, chart_scale=None, cancel=None, require_waves=True,
         initial_xy=None, global_search=True, hazards=None, penalty=None, voyage=None,
         medium=None, wind=None):
    """
    Plan a route: check the end points, apply the limits, search and polish, keep the best.

    ``waves``/``currents`` are fields (or analytic seas) on a common time
    reference and ``departure_time_s`` is the departure on it; ``land`` a
    :class:`~ship_routing.sea.fields.LandMask` or None; ``chart_scale`` the
    frame's scale factor (:func:`chart_scale_for`), or None to time chart
    lengths as they are; ``cancel`` a callable that stops the solve
    (:class:`~ship_routing.solve.planner.PlanCancelled`) when it returns
    True; ``require_waves`` refuses a plan without waves (code 250, the
    node's rule).  ``initial_xy`` (a polyline from start to goal, e.g. the
    rest of the route being sailed, :mod:`ship_routing.solve.underway`)
    warm-starts the 'fast' planner in place of Fales' estimate;
    ``global_search`` False skips its global search.  ``hazards`` a mask (or
    masks) kept out of as land is (:mod:`ship_routing.sea.hazards`: keep-out
    zones, shallow water), a start or goal inside one refused with its name;
    ``penalty`` zones crossed at a price per distance inside
    (:class:`~ship_routing.sea.zone_penalty.ZonePenalty`: the 'fast' method
    minimises travel time plus penalty; the route's ``options['zone_penalty_s']``).
    ``voyage`` (a :class:`~ship_routing.solve.objective.Voyage`: a ship's
    speed–power–fuel model and the objective) plans the route and the speed
    on every leg for its objective (:func:`ship_routing.solve.objective.plan_voyage`,
    within its ETA window: :mod:`ship_routing.solve.arrival_window`;
    ``ship`` is then ignored; penalty zones choose among its candidate routes,
    the speeds are scheduled for fuel and time alone).  ``medium`` (a
    callable of the built :class:`~ship_routing.sea.motion.Sea`) replaces the
    medium every solver prices, e.g. :class:`~ship_routing.solve.fuel_route.PricedSea`
    (fuel + λ·time at the best speed).  ``wind`` a wind field (on the same
    clock) for a ship model that uses it (``uses_wind``: a ship file's power
    setting with a wind model); any other ship with wind is refused.
    Raises :class:`PlanningError` with the code of SPEC §6 when the request
    cannot be planned; returns a :class:`Plan` whose route may still be
    unconverged (the caller warns).
    """
    if voyage is not None:
        from ship_routing.solve import arrival_window
        return arrival_window.plan(
            voyage, waves, start_xy, goal_xy, settings, currents=currents, land=land,
            departure_time_s=departure_time_s, chart_scale=chart_scale, cancel=cancel,
            require_waves=require_waves, initial_xy=initial_xy, global_search=global_search,
            hazards=hazards, penalty=penalty, wind=wind)
    began = time.perf_counter()
    if hazards is not None:
        check_hazard_end_points(start_xy, goal_xy, hazards)
        land = hazard_masks.combine(land, hazards)
    # The end points are judged on the sea as given, so that a height over the limit
    # is reported as such (not as the missing data the limit turns it into).
    check_end_points(start_xy, goal_xy, waves, currents, land, settings.max_hs_m,
                     departure_time_s, require_waves, wind)
    if math.isfinite(settings.max_hs_m) and isinstance(waves, fields.WaveField):
        waves = limit_wave_height(waves, settings.max_hs_m)
    if penalty is not None and settings.method != 'fast':
        raise PlanningError(ErrorCode.NO_VALID_PATH, 'penalty zones are priced by solver '
                            f"method 'fast' only, got method {settings.method!r}")
    try:
        sea = build_sea(ship, waves, currents, land, settings.min_speed_ms, chart_scale, cancel,
                        penalty, wind)
    except ValueError as err:
        raise PlanningError(ErrorCode.NO_VALID_PATH, f'sea refused: {err}') from None
    if medium is not None:
        sea = medium(sea)
    kwargs = {'case': settings.case, 'spacing_m': settings.spacing_m,
              'tol_m': settings.tol_m, 'max_sweeps': settings.max_sweeps,
              'departure_time_s': departure_time_s}
    chord = float(np.hypot(goal_xy[0] - start_xy[0], goal_xy[1] - start_xy[1]))
    if chord > settings.max_stations * settings.spacing_m:
        raise PlanningError(ErrorCode.NO_VALID_PATH, f'the route of {m_to_nm(chord):.6g} n mi '
                            f'needs more than solver.max_stations {settings.max_stations} '
                            f'stations at the station spacing {m_to_nm(settings.spacing_m):.6g}'
                            ' n mi: raise the spacing or the cap')
    stations = trk.make_stations(start_xy, goal_xy, spacing_m=settings.spacing_m)
    great_circle = trk.evaluate_track(sea, stations, np.zeros(stations.n_legs + 1),
                                      settings.case, departure_time_s)
    try:
        start, fales_time, eta0 = 'great_circle', math.nan, None
        note = ('no current' if currents is None
                else 'Fales start disabled (solver.use_fales is false)')
        if initial_xy is not None and settings.method == 'fast':
            eta0, note = np.asarray(initial_xy, dtype=float), 'warm start from the given route'
        elif currents is not None and settings.use_fales and not hasattr(currents, 'x'):
            note = 'Fales start needs a gridded current field'
        elif currents is not None and settings.use_fales:
            water = great_circle.water_speed_ms[great_circle.water_speed_ms > 0.0]
            speed = float(np.median(water)) if water.size else float(ship.calm_speed_ms)
            eta0, note = fales_initial(stations, sea.currents, speed, departure_time_s)
        if settings.method in ('fast', 'newton'):
            # The planner keeps the best of all its starts itself.
            extra = {'cancel': cancel, 'global_search': bool(global_search),
                     'max_stations': settings.max_stations,
                     'graph_options': {**planner.DEFAULT_GRAPH,
                                       'max_nodes': settings.max_graph_nodes}} \
                if settings.method == 'fast' else {}
            route = planner.plan_route(sea, start_xy, goal_xy, method=settings.method,
                                       initial=eta0, **kwargs, **extra)
            start = route.best_start or route.options.get('best_start', start)
            if start == 'initial':
                start = 'warm_start' if initial_xy is not None and settings.method == 'fast' \
                    else 'fales'
            fales_time = math.nan if initial_xy is not None and settings.method == 'fast' \
                else route.starts.get('initial', math.nan)
        else:
            route = relaxation.relax(sea, start_xy, goal_xy, **kwargs)
            if eta0 is not None:
                other = relaxation.relax(sea, start_xy, goal_xy, initial=eta0, **kwargs)
                fales_time = other.travel_time_s
                if other.feasible and other.travel_time_s < route.travel_time_s:
                    route, start = other, 'fales'
    except ValueError as err:
        raise PlanningError(ErrorCode.NO_VALID_PATH, f'solver refused the request: {err}') \
            from None
    if not route.feasible or not math.isfinite(route.travel_time_s):
        why = route.message
        if not why.startswith(NO_ROUTE):
            why = NO_ROUTE + why
        raise PlanningError(ErrorCode.NO_VALID_PATH, why, route=route)
    held = any('outlasts' in w for w in route.warnings) or any(
        f is not None and len(getattr(f, 't', ())) > 1
        and departure_time_s + route.travel_time_s > f.t[-1] for f in (waves, currents, wind))
    return Plan(route=route, great_circle=great_circle, start=start, fales_time_s=fales_time,
                fales_note=note, solve_s=time.perf_counter() - began, held_forecast=held)


def great_circle_arrays(evaluation):
    """Return ``(xy, eta_s, heading)`` of a great-circle evaluation for a Path (last repeats)."""
    heading = np.append(evaluation.heading, evaluation.heading[-1])
    eta = evaluation.eta_s
    if not np.all(np.isfinite(eta)):
        eta = np.zeros_like(eta)
    return evaluation.xy, eta, heading
