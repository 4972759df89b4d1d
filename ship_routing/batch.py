# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Beyond one route: departure sweeps, ensembles and fleets, as Dask tasks (issue #10).

Each is many independent plans over the same fields.  :func:`run` plans a
list of :class:`Job` through the one planning pipeline
(:func:`ship_routing.solve.pipeline.plan`), serially or on a
``dask.distributed`` cluster: the seas (fields) are scattered to every
worker once, each task sends only its small job, and the results come back
in job order, bitwise the same as a serial run (the same function on the
same float arrays).  Without a client a ``LocalCluster`` on 127.0.0.1 is
started for the call (workers = cores, one thread each, no dashboard) and
stopped after it, its workers' malloc tuned as a plain process's
(:func:`tune_malloc`).

* :func:`sweep` — one route per departure time; the best departure is the
  least travel time (the earliest of equals).
* :func:`ensemble` — one route per member (and the deterministic forecast),
  each route then sailed through every member: mean, P90 and worst travel
  time, and the route that minimises the chosen statistic; for a ship
  file's ``fuel`` or ``cost`` objective each route's schedule for its RTA
  made again in every member, and the plan as published (its speed on every
  leg held) sailed through every member: the fuel and the lateness.
* :func:`fleet` — a list of voyages against the same forecast.
"""

import contextlib
import ctypes
import dataclasses
import math
import os

import numpy as np

from ship_routing.solve import pipeline
from ship_routing.solve import voyage
from ship_routing.solve.errors import PlanningError

#: Statistics a robust route can minimise.
OBJECTIVES = ('mean', 'p90', 'worst')
#: Environment of every worker process (BLAS threads and the graph's pricing threads would
#: fight over the cores: one plan a core).
WORKER_ENV = {'OPENBLAS_NUM_THREADS': '1', 'OMP_NUM_THREADS': '1', 'MKL_NUM_THREADS': '1',
              'SHIP_ROUTING_PRICING_THREADS': '1'}
#: glibc ``mallopt`` parameters and the values :func:`tune_malloc` sets: the largest the
#: dynamic thresholds of a plain process reach (mmap above 32 MiB, trim the heap top past 64 MiB).
WORKER_MALLOC = ((-3, 32 * 2 ** 20), (-1, 64 * 2 ** 20))   # M_MMAP_THRESHOLD, M_TRIM_THRESHOLD


@dataclasses.dataclass(frozen=True)
class SeaFields:
    """
    The fields one plan needs: waves, currents, land, chart scale, penalty and wind.

    Each may be None; ``penalty`` holds the scenario's penalty zones
    (:class:`~ship_routing.sea.zone_penalty.ZonePenalty`); ``wind`` a wind
    field for a ship that takes it.

    Scattered to the workers once; a :class:`Job` names it by key.
    """

    waves: object = None
    currents: object = None
    land: object = None
    chart_scale: object = None
    penalty: object = None
    wind: object = None

    def sea(self, ship, settings):
        """Return the :class:`~ship_routing.sea.motion.Sea` of these fields (as the pipeline)."""
        return pipeline.build_sea(ship, self.waves, self.currents, self.land,
                                  settings.min_speed_ms, self.chart_scale, penalty=self.penalty,
                                  wind=self.wind)


@dataclasses.dataclass(frozen=True)
class Job:
    """One plan: name, ship, start and goal (chart m), settings, departure (s), sea key."""

    name: str
    ship: object
    start_xy: tuple
    goal_xy: tuple
    settings: pipeline.Settings
    departure_time_s: float = 0.0
    sea: str = 'forecast'
    #: A :class:`~ship_routing.solve.objective.Voyage` (ship file and objective), or None.
    voyage: object = None


@dataclasses.dataclass(frozen=True)
class Outcome:
    """
    What one job gave: ``route`` (a :class:`~ship_routing.solve.route.Route`) or ``error``.

    ``error_code`` is the :class:`~ship_routing.solve.errors.ErrorCode` value
    (0 when planned); ``max_hs_m`` the largest significant wave height met at
    the waypoints at their ETAs (NaN without waves); ``solve_s`` the plan's
    wall time in the worker.
    """

    name: str
    departure_time_s: float
    route: object
    error: str
    error_code: int
    max_hs_m: float
    solve_s: float


def plan_job(fields, job):
    """Plan one :class:`Job` through the pipeline; refusals become an :class:`Outcome` too."""
    try:
        result = pipeline.plan(job.ship, fields.waves, job.start_xy, job.goal_xy, job.settings,
                               currents=fields.currents, land=fields.land,
                               departure_time_s=job.departure_time_s,
                               chart_scale=fields.chart_scale, require_waves=False,
                               penalty=fields.penalty, voyage=job.voyage,
                               wind=fields.wind)
    except PlanningError as err:
        return Outcome(job.name, job.departure_time_s, None, str(err), int(err.code),
                       math.nan, 0.0)
    route = result.route
    return Outcome(job.name, job.departure_time_s, route, '', 0,
                   _max_height(fields.waves, route, job.departure_time_s), result.solve_s)


def _max_height(waves, route, departure_time_s):
    """Return the largest hs (m) at the route's waypoints at their ETAs (NaN without waves)."""
    if waves is None:
        return math.nan
    t = departure_time_s + np.asarray(route.eta_s, dtype=float)
    times = getattr(waves, 't', None)
    if times is not None:
        t = np.clip(t, times[0], times[-1])
    hs = np.asarray(waves.sample(route.xy[:, 0], route.xy[:, 1], t).hs, dtype=float)
    return float(np.nanmax(hs)) if np.isfinite(hs).any() else math.nan


def sail_through(fields_by_name, ship, settings, xy, departure_time_s):
    """Return the travel time (s) of the waypoints ``xy`` sailed through each named sea."""
    out = {}
    for name, fields in fields_by_name.items():
        sailed = voyage.sail(fields.sea(ship, settings), xy, departure_time_s=departure_time_s,
                             case=settings.case, chord_bearing=math.atan2(
                                 xy[-1, 1] - xy[0, 1], xy[-1, 0] - xy[0, 0]))
        out[name] = float(sailed.travel_time_s) if np.all(sailed.feasible) else math.inf
    return out


def schedule_through(fields_by_name, ship, settings, voyage, xy, departure_time_s):
    """
    Return {member: (travel s, fuel kg, late s, value)}: the route's schedule in each sea.

    The waypoints ``xy`` scheduled for ``voyage``'s objective and required
    arrival in each named sea (:func:`ship_routing.solve.objective.schedule_route`:
    the speed through water on every leg least fuel arriving by the RTA, or
    least cost), as a ship that holds its RTA sails the route it chose
    through the sea it meets; within an ETA window a schedule that would
    arrive before the earliest is slowed to it as the plan's own
    (:func:`ship_routing.solve.arrival_window.to_the_earliest`).  ``value``
    is the objective's (kg or USD).  A route the sea does not let the ship
    sail is (inf, inf, inf, inf).
    """
    route = _Waypoints(np.asarray(xy, dtype=float), float(departure_time_s))
    return {name: _rescheduled(voyage, fields.sea(ship, settings), route)[:4]
            for name, fields in fields_by_name.items()}


@dataclasses.dataclass(frozen=True)
class Crossing:
    """
    One planned route sailed through one member for its voyage's RTA (SI; inf: cannot be).

    Its schedule made again in that member (:func:`schedule_through`):
    ``travel_time_s``, ``fuel_kg``, ``late_s``, ``value`` (the objective's,
    kg or USD) and ``wait_s`` (for an ETA window's earliest; 0 without one).
    The plan as published, its speed through water on every leg held
    (:func:`ship_routing.solve.held_speeds.hold`): ``held_travel_time_s``,
    ``held_fuel_kg``, ``held_late_s``, ``held_wait_s`` and ``not_held``
    (legs the member's sea did not let it sail at the planned speed).
    """

    travel_time_s: float
    fuel_kg: float
    late_s: float
    value: float
    wait_s: float
    held_travel_time_s: float
    held_fuel_kg: float
    held_late_s: float
    held_wait_s: float
    not_held: int


def plan_through(fields_by_name, ship, settings, voyage, route):
    """
    Return {member: :class:`Crossing`}: a planned ``route`` sailed through each named sea.

    ``route`` its ``xy``, ``water_speed_ms`` (per leg, as planned) and
    ``departure_time_s``; ``voyage`` the
    :class:`~ship_routing.solve.objective.Voyage` it was planned for.
    """
    out = {}
    for name, fields in fields_by_name.items():
        sea = fields.sea(ship, settings)
        out[name] = Crossing(*_rescheduled(voyage, sea, route), *_held(voyage, sea, route))
    return out


def _rescheduled(voyage, sea, route):
    """Return (travel s, fuel kg, late s, value, wait s) of the route scheduled again in sea."""
    from ship_routing.solve import arrival_window
    from ship_routing.solve import objective
    try:
        sched = objective.schedule_route(voyage, sea, route)
    except ValueError:
        sched = None
    if sched is None or not sched.feasible:
        return (math.inf,) * 4 + (math.nan,)
    late, wait = float(sched.late_s), 0.0
    if voyage.window_s > 0.0:
        slowed, wait, _ = arrival_window.to_the_earliest(voyage, sea, route, sched)
        if slowed is not None:
            sched, late = slowed, 0.0       # by the earliest, so by the latest
    return (float(sched.travel_time_s), float(sched.fuel_kg_total), late,
            float(voyage.value(sched)), float(wait))


def _held(voyage, sea, route):
    """Return (travel s, fuel kg, late s, wait s, legs not held) of the plan's speeds held."""
    from ship_routing.solve import arrival_window
    from ship_routing.solve import held_speeds
    try:
        held = held_speeds.hold(voyage, sea, route)
    except ValueError:
        return math.inf, math.inf, math.inf, math.nan, 0
    sched = held.schedule
    if not sched.feasible:
        return math.inf, math.inf, math.inf, math.nan, held.not_held
    return (float(sched.travel_time_s), float(sched.fuel_kg_total), float(sched.late_s),
            float(arrival_window.wait_s(voyage, sched.travel_time_s)), held.not_held)


@dataclasses.dataclass(frozen=True)
class _Waypoints:
    """A route's waypoints (chart m), departure (s) and planned speeds: what a schedule reads."""

    xy: np.ndarray
    departure_time_s: float
    water_speed_ms: np.ndarray = None


def tune_malloc():
    """
    Give this process's glibc malloc the thresholds of a plain process; return True if set.

    Dask's nanny starts every worker with ``MALLOC_TRIM_THRESHOLD_=65536``
    (``distributed.nanny.pre-spawn-environ``, and leaked into the parent's
    environment for later clusters), which turns glibc's dynamic mmap
    threshold off: every numpy temporary above 128 KiB is then mapped afresh
    and its pages faulted in (measured per plan of batch_benchmark: 330 000
    minor faults and 0.84 s system time in a worker against 18 000 and
    0.06 s in the parent; the plan about 1.5-2x slower).  This sets the
    thresholds to ``WORKER_MALLOC``; without glibc's ``mallopt`` it does
    nothing and returns False.  Workers of a cluster of your own run it when
    started with ``dask worker ... --preload ship_routing.batch``
    (:func:`dask_setup`).
    """
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    done = [mallopt(param, value) == 1 for param, value in WORKER_MALLOC]    # both, always
    return all(done)


def dask_setup(worker):
    """Dask's preload hook (``--preload ship_routing.batch``): :func:`tune_malloc` at start."""
    tune_malloc()


@contextlib.contextmanager
def client(given=None, scheduler=None, n_workers=None):
    """
    Yield a Dask client: ``given``, one connected to ``scheduler``, or a LocalCluster's.

    The LocalCluster (``n_workers``, default the cores; one thread each, on
    127.0.0.1, no dashboard nor profiler, the scheduler's HTTP routes on a
    free port, ``WORKER_ENV``, this module
    preloaded so that every worker runs :func:`tune_malloc`) and a
    connection made here are closed when the block ends; a given client is
    left open.
    """
    if given is not None:
        yield given
        return
    import dask
    from dask.distributed import Client, LocalCluster
    if scheduler is not None:
        with Client(scheduler) as connected:
            yield connected
        return
    n = n_workers or os.cpu_count() or 1
    # No dashboard, so no one reads the workers' statistical profile (3 % of their CPU).
    # The scheduler serves its HTTP routes (health, metrics) even so, by default on the
    # dashboard's port 8787 (a warning when another cluster holds it): a free port instead.
    with dask.config.set({'distributed.worker.profile.enabled': False}), _environment_kept():
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               host='127.0.0.1', dashboard_address=None, env=dict(WORKER_ENV),
                               scheduler_kwargs={'dashboard_address': '127.0.0.1:0'},
                               preload=[__name__])
    with cluster, Client(cluster) as local:
        yield local


@contextlib.contextmanager
def _environment_kept():
    """
    Undo the block's changes to ``os.environ``.

    Dask's nanny writes its ``pre-spawn-environ`` (``MALLOC_TRIM_THRESHOLD_``,
    ``PYTHONHASHSEED``, BLAS threads) into this process's environment to
    spawn a worker and leaves it there, for every process started later.
    """
    before = dict(os.environ)
    try:
        yield
    finally:
        for key in set(os.environ) | set(before):
            if key not in before:
                del os.environ[key]
            elif os.environ.get(key) != before[key]:
                os.environ[key] = before[key]


def run(jobs, seas, *, serial=False, client=None, scheduler=None, n_workers=None,
        progress=False):
    """
    Plan every :class:`Job` of ``jobs`` through ``seas`` (key -> :class:`SeaFields`).

    ``serial`` runs in this process without Dask; otherwise ``client`` (a
    ``dask.distributed.Client``), a cluster at ``scheduler`` (an address), or
    a LocalCluster on loopback with ``n_workers`` (default: cores).  The seas
    are scattered once (broadcast); ``progress`` draws Dask's progress bar.
    Return the :class:`Outcome` list in job order.
    """
    jobs = list(jobs)
    missing = sorted({job.sea for job in jobs} - set(seas))
    if missing:
        raise ValueError(f'jobs name seas that were not given: {missing}')
    if serial:
        return [plan_job(seas[job.sea], job) for job in jobs]
    with batch_client(client, scheduler, n_workers) as dask_client:
        return _gathered(dask_client, plan_job, jobs, seas, progress)


def _gathered(dask_client, function, jobs, seas, progress):
    """Submit ``function(seas[job.sea], job)`` per job with the seas scattered once."""
    scattered = dask_client.scatter(dict(seas), broadcast=True)
    futures = [dask_client.submit(function, scattered[job.sea], job, pure=False)
               for job in jobs]
    if progress:
        from dask.distributed import progress as bar
        bar(futures)
    return dask_client.gather(futures)


# --- departure sweep -------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Sweep:
    """The outcomes of a departure sweep, in departure order, and the ``best`` index (or None)."""

    outcomes: list
    best: int

    def rows(self):
        """Return one dict per departure (SI: seconds, metres) for tables and JSON."""
        out = []
        for k, o in enumerate(self.outcomes):
            r = o.route
            out.append({
                'departure_time_s': o.departure_time_s,
                'arrival_time_s': None if r is None else o.departure_time_s + r.travel_time_s,
                'travel_time_s': None if r is None else r.travel_time_s,
                'time_saved_s': None if r is None else r.great_circle_time_s - r.travel_time_s,
                'max_hs_m': None if not math.isfinite(o.max_hs_m) else o.max_hs_m,
                'converged': None if r is None else bool(r.converged),
                'best': k == self.best, 'error': o.error or None,
                'fuel_kg': None if r is None or not math.isfinite(r.fuel_kg) else r.fuel_kg,
                'late_s': None if r is None or not math.isfinite(r.late_s) else r.late_s})
        return out


def sweep(ship, fields, start_xy, goal_xy, settings, departures_s, voyage=None,
          arrive_by_s=None, **run_options):
    """
    Plan one route per departure (s on the fields' clock); return a :class:`Sweep`.

    The best departure is the least travel time among the planned ones (the
    earliest of equal times); with a ``voyage`` (a ship file's
    :class:`~ship_routing.solve.objective.Voyage`) the least of its objective,
    on time first (:func:`~ship_routing.solve.objective.route_value`), each
    departure allowed the time to ``arrive_by_s`` (s on the fields' clock; a
    departure at or after it is refused); ``run_options`` go to :func:`run`.
    """
    from ship_routing.solve import objective
    departures = [float(t) for t in departures_s]
    if not departures:
        raise ValueError('departures_s must name at least one departure, got []')
    if arrive_by_s is not None and max(departures) >= arrive_by_s:
        raise ValueError('every departure must be before arrive_by, got a departure %.6g s '
                         'after it' % (max(departures) - arrive_by_s))
    jobs = [Job(f'departure {k}', ship, tuple(start_xy), tuple(goal_xy), settings, t,
                voyage=objective.at_departure(voyage, arrive_by_s, t))
            for k, t in enumerate(departures)]
    outcomes = run(jobs, {'forecast': fields}, **run_options)
    planned = [k for k, o in enumerate(outcomes) if o.route is not None]
    best = min(planned, key=lambda k: (objective.route_value(outcomes[k].route), k)) \
        if planned else None
    return Sweep(outcomes, best)


# --- ensembles -------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Ensemble:
    """
    Member routes, each sailed through every member, and the robust choice.

    ``outcomes`` name -> :class:`Outcome` (a route per member, and
    'deterministic' when given); ``times_s`` name -> {member -> travel time s
    of that route sailed through that member}; ``stats`` name -> {'mean',
    'p90', 'worst'}; ``objective`` and ``recommended`` (the route name).
    With a ship file's ``fuel`` or ``cost`` objective the route is sailed
    on its schedule for the RTA (:func:`schedule_through`): ``times_s`` its
    arrival, ``fuel_kg`` and ``late_s`` name -> {member -> fuel kg, late s},
    ``fuel_stats`` and ``late_stats`` their mean, P90 and worst, ``wait_s``
    name -> {member -> wait s for an ETA window's earliest} (None without a
    window); and the plan as published, its speed on every leg held
    (:class:`Crossing`): ``held_times_s``, ``held_fuel_kg``, ``held_late_s``,
    ``held_wait_s`` (None without a window) and ``not_held`` name -> {member
    -> ...}, ``held_fuel_stats`` and ``held_late_stats`` (all None
    otherwise).  ``voyage_objective`` the ship file's objective ('time',
    'fuel' or 'cost'; None without a ship file).
    """

    outcomes: dict
    times_s: dict
    stats: dict
    objective: str
    recommended: str
    fuel_kg: dict = None
    late_s: dict = None
    fuel_stats: dict = None
    late_stats: dict = None
    wait_s: dict = None
    held_times_s: dict = None
    held_fuel_kg: dict = None
    held_late_s: dict = None
    held_wait_s: dict = None
    not_held: dict = None
    held_fuel_stats: dict = None
    held_late_stats: dict = None
    voyage_objective: str = None

    @property
    def criterion(self):
        """Return what the recommended route is least in, in words (:func:`criterion`)."""
        return criterion(self.objective, self.voyage_objective)


def criterion(statistic, voyage_objective=None):
    """
    Return what an ensemble's recommended route is least in, in words.

    ``statistic`` 'mean', 'p90' or 'worst'; ``voyage_objective`` a ship
    file's objective: for 'fuel' or 'cost' the statistic of the lateness,
    then of the fuel (t) or the cost (USD); otherwise of the travel time
    (:func:`ensemble`).
    """
    if voyage_objective in ('fuel', 'cost'):
        then = 'fuel (t)' if voyage_objective == 'fuel' else 'cost (USD)'
        return '%s lateness, then %s %s' % (statistic, statistic, then)
    return '%s travel time' % statistic


def _cross_job(fields_by_name, job_xy):
    """Dask task: one route sailed (scheduled and held, with a voyage) through every member."""
    ship, settings, xy, departure, voyage, speeds = job_xy
    if voyage is not None:
        return plan_through(fields_by_name, ship, settings, voyage,
                            _Waypoints(np.asarray(xy, dtype=float), departure, speeds))
    return sail_through(fields_by_name, ship, settings, xy, departure)


def ensemble(ship, members, start_xy, goal_xy, settings, departure_time_s=0.0,
             deterministic=None, objective='mean', voyage=None, **run_options):
    """
    Plan a route per member (name -> :class:`SeaFields`) and recommend a robust one.

    Each member route (and the ``deterministic`` forecast's, when given) is
    sailed through every member; the statistic ``objective`` ('mean', 'p90'
    or 'worst') of its travel times picks the recommended route (ties: the
    earlier name in member order, the deterministic route last).  With a
    ``voyage`` (a ship file's :class:`~ship_routing.solve.objective.Voyage`)
    each route is planned for its objective in its own member (its fuel and
    CO₂ there); for 'time' the cross-sailing times are at ``ship`` (the
    power limit); for 'fuel' and 'cost' each route is scheduled for the
    voyage's RTA in every member (:func:`schedule_through`: its fuel,
    lateness and arrival there), and the recommended route is the least
    statistic of the lateness, then of the objective's value (fuel, or
    charter × time + price × fuel); each is also sailed as planned, its
    speed on every leg held (:func:`plan_through`), for the fuel and
    lateness of the plan as published.
    """
    if objective not in OBJECTIVES:
        raise ValueError(f'objective must be one of {OBJECTIVES}, got {objective!r}')
    members = dict(members)
    if not members:
        raise ValueError('members must hold at least one forecast, got none')
    seas = dict(members)
    if deterministic is not None:
        seas['deterministic'] = deterministic
    jobs = [Job(name, ship, tuple(start_xy), tuple(goal_xy), settings, float(departure_time_s),
                sea=name, voyage=voyage) for name in seas]
    serial = bool(run_options.get('serial'))
    options = {'given': run_options.get('client'), 'scheduler': run_options.get('scheduler'),
               'n_workers': run_options.get('n_workers')}
    # One client for both phases: the plans, then every route sailed through every member.
    with contextlib.nullcontext() if serial else batch_client(**options) as dask_client:
        if serial:
            planned = run(jobs, seas, serial=True)
        else:
            planned = run(jobs, seas, client=dask_client,
                          progress=run_options.get('progress', False))
        outcomes = dict(zip(seas, planned))
        routes = {name: o.route for name, o in outcomes.items() if o.route is not None}
        if not routes:
            raise PlanningError(outcomes[next(iter(outcomes))].error_code or 208,
                                'no member could be planned: ' +
                                '; '.join(f'{n}: {o.error}' for n, o in outcomes.items()))
        scheduled = voyage if voyage is not None and voyage.objective != 'time' else None
        cross = [(ship, settings, r.xy, float(departure_time_s), scheduled,
                  None if scheduled is None else r.water_speed_ms) for r in routes.values()]
        if serial:
            sailed = [_cross_job(members, c) for c in cross]
        else:
            scattered = dask_client.scatter(members, broadcast=True)
            futures = [dask_client.submit(_cross_job, scattered, c, pure=False) for c in cross]
            sailed = dask_client.gather(futures)
    kind = None if voyage is None else voyage.objective
    if scheduled is None:
        times = dict(zip(routes, sailed))
        stats = {name: _statistics(list(t.values())) for name, t in times.items()}
        recommended = min(stats, key=lambda name: (stats[name][objective],
                                                   list(stats).index(name)))
        return Ensemble(outcomes, times, stats, objective, recommended, voyage_objective=kind)
    crossed = dict(zip(routes, sailed))

    def per_member(key):
        return {name: {m: getattr(c, key) for m, c in got.items()}
                for name, got in crossed.items()}

    def statistics(key):
        return {name: _statistics(list(got.values())) for name, got in per_member(key).items()}

    late_stats, value_stats = statistics('late_s'), statistics('value')
    order = list(crossed)
    recommended = min(order, key=lambda name: (late_stats[name][objective],
                                               value_stats[name][objective],
                                               order.index(name)))
    windowed = voyage.window_s > 0.0
    return Ensemble(outcomes, per_member('travel_time_s'), statistics('travel_time_s'),
                    objective, recommended, per_member('fuel_kg'), per_member('late_s'),
                    statistics('fuel_kg'), late_stats,
                    wait_s=per_member('wait_s') if windowed else None,
                    held_times_s=per_member('held_travel_time_s'),
                    held_fuel_kg=per_member('held_fuel_kg'),
                    held_late_s=per_member('held_late_s'),
                    held_wait_s=per_member('held_wait_s') if windowed else None,
                    not_held=per_member('not_held'),
                    held_fuel_stats=statistics('held_fuel_kg'),
                    held_late_stats=statistics('held_late_s'), voyage_objective=kind)


def _statistics(times):
    """Return mean, P90 and worst of travel times (inf where a route cannot be sailed)."""
    arr = np.asarray(times, dtype=float)
    if not np.all(np.isfinite(arr)):
        return {'mean': math.inf, 'p90': math.inf, 'worst': math.inf}
    return {'mean': float(arr.mean()), 'p90': float(np.percentile(arr, 90.0)),
            'worst': float(arr.max())}


# --- fleets ----------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Voyage:
    """One voyage of a fleet: name, start and goal (chart m), departure (s), ship."""

    name: str
    start_xy: tuple
    goal_xy: tuple
    departure_time_s: float
    ship: object
    #: A :class:`~ship_routing.solve.objective.Voyage` (ship file and objective), or None.
    voyage: object = None


def fleet(voyages, fields, settings, **run_options):
    """Plan every :class:`Voyage` against the same fields; return the outcomes in order."""
    voyages = list(voyages)
    names = [v.name for v in voyages]
    if len(set(names)) != len(names):
        raise ValueError(f'voyage names must be unique, got {names}')
    jobs = [Job(v.name, v.ship, tuple(v.start_xy), tuple(v.goal_xy), settings,
                float(v.departure_time_s), voyage=v.voyage) for v in voyages]
    return run(jobs, {'forecast': fields}, **run_options)


#: :func:`client` under the name the functions of this module use (their argument is ``client``).
batch_client = client

__all__ = ['client', 'criterion', 'Crossing', 'Ensemble', 'ensemble', 'fleet', 'Job', 'OBJECTIVES',
           'Outcome', 'plan_job', 'plan_through', 'run', 'sail_through', 'schedule_through',
           'SeaFields', 'Sweep', 'sweep', 'tune_malloc', 'Voyage']
