# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The global search over the sea in two dimensions (issue #7 item 1).

A regular lattice of nodes ``(x0 + i·h, y0 + j·h)`` covers a box of the chart;
every node is joined to the nodes of a fan of offsets (8: king moves; 16:
and knight moves; 32: every coprime ``(i, j)`` with ``|i|, |j| <= 3``), the
start and the goal are extra nodes joined to the lattice nodes within
``CONNECT_SPACINGS`` spacings (and to each other when the direct segment is
navigable).  Routes are free to leave the chord's side, round a peninsula
or run back towards the start.

* **Navigability** (a hard constraint): an edge exists only if every dense
  sample along it is navigable (:func:`ship_routing.solve.legs.segments_navigable`:
  not land, inside every field, with sea-state data; samples at most
  ``DENSE_FRACTION`` of the sea's resolution apart), judged at the
  departure time (land is static; what changes in time acts through
  ``made_good``), except that water without data at the departure but with
  data at a later slab (a sea over the hard limit that clears) is judged at
  those slabs too, each edge until it passes: the node prices then tell
  when it may be sailed.  Edges far from every hazard are first cleared by
  a raster of the sea at its resolution (:func:`_clear_of_hazards`), so
  that only the few near land or the fields' edges are sampled densely.
* **Price** (SPEC §3): with ψ = 1/(k·G) from the medium's ``made_good``
  (:func:`ship_routing.solve.track.psi`), an edge of chart length ℓ in the
  direction d takes ``ℓ·(ψ(a, d) + ψ(b, d))/2`` (the trapezoid rule on
  node values: ``made_good`` is asked once per node and direction, in one
  vectorised call).  Case 2 asks along the edge's own direction, Case 1
  along the chord bearing (speed by position only, as ``track.psi`` with
  ``p=None``).  Hard limits (infeasible ``made_good`` at an end) remove the
  edge.  Start and goal edges, and the direct one, are priced the same way
  at points no more than one spacing apart along them.  A sea with penalty
  zones (``Sea.penalty``) adds each edge's exact penalty to its delay
  (:func:`_add_zone_penalty`): the route's ``eta_s`` and ``travel_time_s``
  then include the penalties paid.
* **Time** (SPEC §3.1): in a sea that changes the node prices are evaluated
  at times ``t_0 = departure < t_1 < … < t_{m-1}`` (the forecast's slab
  times within the horizon, or ``DEFAULT_TIME_SAMPLES`` equal steps), the
  edge's arrival time ``A_k = t_k + c_k`` is made first-in-first-out by the
  running minimum over later samples (``A_k ← min(A_k, A_{k+1})``, i.e. a
  ship may linger at a node rather than arrive later by leaving later) and
  interpolated linearly between samples (beyond the last the last holds).
  The later samples are priced in threads (:func:`pricing_threads`) when
  the sea says its ``made_good`` may be asked concurrently
  (``made_good_concurrent``: the compiled kernel's sea, which runs without
  the GIL); each sample's prices are its own, so the graph is the same.
  The time-dependent Dijkstra (label = earliest arrival, edge cost at the
  node's departure time) is then exact for the graph's cost model.
* **Kernel**: one compiled Dijkstra (numba, binary heap with lazy deletion)
  for static (one sample) and time-dependent costs, resumable so that a
  ``cancel`` callable is polled every ``CANCEL_POPS`` pops.  It is compiled
  eagerly for one signature with ``cache=True``: about a second the first
  time, then loaded from numba's cache when this module is imported (no
  typing on the first search).

:func:`pull_string` then removes vertices while the straight segment between
the kept ones stays navigable: an any-angle simplification before the local
optimiser (geometry only: the travel time is not checked).
"""

from concurrent.futures import ThreadPoolExecutor
import dataclasses
import math
import os
import time

import numba
import numpy as np

from ship_routing import numba_cache  # noqa: F401 - kernels load cached, without the compiler
from ship_routing.solve import legs
from ship_routing.solve import track as trk
from ship_routing.validation import count, finite, positive

#: Default lattice spacing: the chord over this many spacings ...
DEFAULT_DIVISIONS = 60
#: ... but not finer than this fraction of the sea's finest grid spacing.
RESOLUTION_FRACTION = 0.5
#: Default box: the chord's bounding box grown by max(MARGIN_FRAC·chord, MARGIN_SPACINGS·h).
MARGIN_FRAC = 0.25
MARGIN_SPACINGS = 4.0
#: The fields' box is used as far as this many chord lengths beyond the chord's box.
BOUNDS_MARGIN_CHORDS = 1.0
#: Start and goal are joined to the lattice nodes within this many spacings.
CONNECT_SPACINGS = 1.5
#: Time samples over the horizon when the sea gives no slab times.
DEFAULT_TIME_SAMPLES = 25
#: Most node prices (time samples x directions x nodes) a search evaluates.
MAX_PRICES = 1_000_000
#: The threads that price the later time samples: this environment variable (1 to 64),
#: else the CPUs this process may run on, at most DEFAULT_PRICING_THREADS.
PRICING_THREADS_ENV = 'SHIP_ROUTING_PRICING_THREADS'
DEFAULT_PRICING_THREADS = 4
MAX_PRICING_THREADS = 64
#: Default horizon: the chord at the slowest feasible speed, times this (detours).
HORIZON_FACTOR = 1.5
#: Most later slab times at which water without data at the departure is looked at again.
MAX_LATER_SLABS = 24
#: The kernel polls ``cancel`` after this many heap pops.
CANCEL_POPS = 4096
#: A sea without a grid (analytic) is checked as if its resolution were this x the spacing.
ANALYTIC_RESOLUTION = 0.5
#: Clear edges far from every hazard by a raster before the dense check (see _clear_of_hazards).
RASTER_PREFILTER = True
#: Sample spacing of the dense check over the sea's resolution (legs' default is 1/2: the
#: raster leaves few edges to check, so they are checked four times as densely).
DENSE_FRACTION = 0.125
#: Raster spacing of that check over the sea's resolution (< 1: a point strictly inside each cell).
RASTER_FRACTION = 0.99
#: Most points of that raster: a sea whose finest grid (a land mask of metre cells, say)
#: would need more over the search box is refused (ValueError), not rasterised.
MAX_RASTER_POINTS = 1 << 24
#: Raster steps (per axis) around a segment's samples that must hold no hazard ...
RASTER_REACH = 1
#: ... with the samples this fraction of a raster step apart (see _clear_of_hazards).
RASTER_SAMPLE_FRACTION = 0.9
#: An unreachable goal is searched again at this factor of the spacing ...
REFINE_FACTOR = 0.5
#: ... while the node budget lets the spacing shrink at least to this fraction of the last.
REFINE_MIN_GAIN = 0.95
#: Neighbour fans offered.
FANS = (8, 16, 32)


class SearchCancelled(Exception):
    """The caller's ``cancel()`` returned True during a :func:`search`."""


@dataclasses.dataclass(frozen=True)
class GraphRoute:
    """
    The least-time route on the graph, from the exact start to the exact goal.

    ``xy`` (K, 2) chart metres; ``eta_s`` (K,) seconds after departure at each
    vertex, the graph's own pricing (in a changing sea it may include lingering
    at a vertex where waiting for a hard limit to clear pays: the FIFO
    repair); ``travel_time_s`` (+inf and ``feasible`` False when the goal is
    unreachable, ``xy`` then the bare chord and ``eta_s`` ``[0, inf]``);
    ``spacing_m`` the lattice spacing; ``n_nodes`` and ``n_edges`` the
    graph's size (edges that exist: navigable, feasible at some time);
    ``message`` says what was done; ``timings_ms`` the wall time (ms) of each
    phase (lattice, navigability, pricing, assembly, kernel).
    """

    xy: np.ndarray
    eta_s: np.ndarray
    travel_time_s: float
    feasible: bool
    spacing_m: float
    n_nodes: int
    n_edges: int
    message: str
    timings_ms: dict = dataclasses.field(default_factory=dict)


@dataclasses.dataclass(frozen=True)
class Lattice:
    """Nodes ``(x0 + i·h, y0 + j·h)``, ``i < nx``, ``j < ny``; node id ``j·nx + i``."""

    x0: float
    y0: float
    spacing_m: float
    nx: int
    ny: int

    @property
    def n(self):
        """Return the number of lattice nodes."""
        return self.nx * self.ny

    def xy(self):
        """Return the (n, 2) chart coordinates (m) of the nodes in id order."""
        gx, gy = np.meshgrid(self.x0 + self.spacing_m * np.arange(self.nx),
                             self.y0 + self.spacing_m * np.arange(self.ny))
        return np.column_stack((gx.ravel(), gy.ravel()))


@dataclasses.dataclass
class Graph:
    """
    The search graph in CSR form (:func:`build`), ready for :func:`shortest`.

    ``node_xy`` (N, 2) chart m (lattice nodes, then start, then goal);
    ``indptr`` (N + 1,), ``heads`` (E,): edges leaving node u are
    ``heads[indptr[u]:indptr[u+1]]``; ``delay`` (m, E) seconds to sail each
    edge when leaving at ``times[k]`` (FIFO-corrected, +inf = not at that
    time); ``times`` (m,) seconds, ``times[0]`` the departure.
    """

    node_xy: np.ndarray
    indptr: np.ndarray
    heads: np.ndarray
    delay: np.ndarray
    times: np.ndarray
    source: int
    target: int
    lattice: Lattice
    time_dependent: bool
    timings_ms: dict
    notes: list


def fan(neighbours):
    """
    Return the (ndir, 2) integer offsets of a fan of ``neighbours`` (8, 16 or 32).

    The first half are the offsets with ``j > 0`` or ``j == 0 < i``; the
    second half their negatives in the same order (``off[d + ndir/2] = −off[d]``).
    """
    if neighbours not in FANS:
        raise ValueError(f'neighbours must be one of {FANS}, got {neighbours!r}')
    reach = {8: 1, 16: 2, 32: 3}[neighbours]
    half = []
    for i in range(-reach, reach + 1):
        for j in range(0, reach + 1):
            if (j == 0 and i <= 0) or math.gcd(i, j) != 1:
                continue
            if neighbours == 16 and abs(i) + abs(j) > 3:
                continue
            half.append((i, j))
    half.sort(key=lambda o: math.atan2(o[1], o[0]))
    half = np.array(half, dtype=np.int64)
    out = np.concatenate((half, -half))
    if len(out) != neighbours:                      # pragma: no cover - by construction
        raise AssertionError(f'fan of {neighbours} has {len(out)} offsets')
    return out


def largest_gap_rad(neighbours):
    """Return the largest angle (rad) between adjacent directions of a fan."""
    off = fan(neighbours)
    ang = np.sort(np.arctan2(off[:, 1], off[:, 0]))
    gaps = np.diff(np.concatenate((ang, [ang[0] + 2.0 * np.pi])))
    return float(gaps.max())


# --- lattice geometry -------------------------------------------------------------

def _box(value):
    """Return ``(xmin, xmax, ymin, ymax)`` floats of a box, refusing an empty one."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f'box must be (xmin, xmax, ymin, ymax) in m, got {value!r}') from None
    if arr.shape != (4,) or not np.all(np.isfinite(arr)) or not (
            arr[0] < arr[1] and arr[2] < arr[3]):
        raise ValueError(f'box must be (xmin, xmax, ymin, ymax) in m with xmin < xmax and '
                         f'ymin < ymax, got {value!r}')
    return tuple(float(v) for v in arr)


def _call(sea, name):
    """Return ``sea.name()`` when the medium has that method, else None."""
    method = getattr(sea, name, None)
    return method() if callable(method) else None


def pricing_threads():
    """Return how many threads price the graph's time samples (:data:`PRICING_THREADS_ENV`)."""
    text = os.environ.get(PRICING_THREADS_ENV, '').strip()
    if not text:
        try:
            cpus = len(os.sched_getaffinity(0))
        except (AttributeError, OSError):       # not Linux
            cpus = os.cpu_count() or 1
        return max(1, min(DEFAULT_PRICING_THREADS, cpus))
    try:
        threads = int(text)
    except ValueError:
        threads = 0
    if not 1 <= threads <= MAX_PRICING_THREADS:
        raise ValueError(f'{PRICING_THREADS_ENV} must be an integer from 1 to '
                         f'{MAX_PRICING_THREADS}, got {text!r}')
    return threads


def _fields_box(sea, frame):
    """
    Return the default box: ``sea.bounds()`` as far as ``BOUNDS_MARGIN_CHORDS`` beyond the chord.

    None (the grown chord box of :func:`make_lattice`) when the sea has no
    bounds.  The clip only matters for fields far larger than the route (an
    ocean forecast and a short passage), whose whole box would force a
    coarse lattice.
    """
    bounds = _call(sea, 'bounds')
    if bounds is None:
        return None
    xmin, xmax, ymin, ymax = (float(v) for v in bounds)
    reach = BOUNDS_MARGIN_CHORDS * frame.length_m
    xs = (frame.start[0], frame.goal[0])
    ys = (frame.start[1], frame.goal[1])
    box = (max(xmin, min(xs) - reach), min(xmax, max(xs) + reach),
           max(ymin, min(ys) - reach), min(ymax, max(ys) + reach))
    # Fields nowhere near the route: the grown chord box (its nodes are not navigable).
    return box if box[0] < box[1] and box[2] < box[3] else None


def make_lattice(frame, spacing_m=None, box=None, max_nodes=40000, resolution_m=None):
    """
    Return the :class:`Lattice` over ``box`` for the chord of ``frame`` (a RouteFrame).

    ``spacing_m`` default: ``chord / DEFAULT_DIVISIONS`` but not finer than
    ``RESOLUTION_FRACTION·resolution_m``; enlarged (by 1 % steps from the
    area bound) until the node count is at most ``max_nodes``.  ``box``
    default: the chord's bounding box grown by
    ``max(MARGIN_FRAC·chord, MARGIN_SPACINGS·h)`` on every side.  The nodes
    are centred in the box.
    """
    chord = frame.length_m
    if spacing_m is None:
        spacing = chord / DEFAULT_DIVISIONS
        if resolution_m is not None:
            spacing = max(spacing, RESOLUTION_FRACTION * float(resolution_m))
    else:
        spacing = positive('spacing_m', spacing_m)
    if box is None:
        margin = max(MARGIN_FRAC * chord, MARGIN_SPACINGS * spacing)
        xs = (frame.start[0], frame.goal[0])
        ys = (frame.start[1], frame.goal[1])
        box = (min(xs) - margin, max(xs) + margin, min(ys) - margin, max(ys) + margin)
    xmin, xmax, ymin, ymax = _box(box)
    width, height = xmax - xmin, ymax - ymin

    def size(h):
        return int(width / h * (1 + 1e-12)) + 1, int(height / h * (1 + 1e-12)) + 1

    nx, ny = size(spacing)
    if nx * ny > max_nodes:
        # (W/h + 1)(H/h + 1) <= max_nodes, solved for h, then nudged up until it fits.
        a = max_nodes - 1.0
        spacing = max(spacing, ((width + height) + math.sqrt((width + height) ** 2
                                                             + 4.0 * a * width * height))
                      / (2.0 * a))
        nx, ny = size(spacing)
        while nx * ny > max_nodes:
            spacing *= 1.01
            nx, ny = size(spacing)
    x0 = xmin + 0.5 * (width - (nx - 1) * spacing)
    y0 = ymin + 0.5 * (height - (ny - 1) * spacing)
    return Lattice(x0=x0, y0=y0, spacing_m=spacing, nx=nx, ny=ny)


# --- time samples -------------------------------------------------------------------

def _slab_times(sea):
    """Return the sorted union of the forecast slab times of the sea's fields (may be empty)."""
    out = []
    for name in ('waves', 'currents'):
        t = getattr(getattr(sea, name, None), 't', None)
        if t is not None and np.size(t) > 1:
            out.append(np.asarray(t, dtype=float).ravel())
    return np.unique(np.concatenate(out)) if out else np.zeros(0)


def _is_time_dependent(sea):
    flag = getattr(sea, 'time_dependent', None)
    if flag is not None:
        return bool(flag)
    return _slab_times(sea).size > 1


def _time_range(sea):
    value = _call(sea, 'time_range')
    if value is not None:
        return float(value[0]), float(value[1])
    slabs = _slab_times(sea)
    return (float(slabs[0]), float(slabs[-1])) if slabs.size > 1 else None


def _sample_times(sea, departure, horizon, budget):
    """
    Return ``(times, sampled_at)``: the time samples (from the departure) and the times asked.

    Slab times strictly inside ``(departure, departure + horizon)`` and the
    horizon's end, or ``DEFAULT_TIME_SAMPLES`` equal steps when the sea
    gives none; at most ``budget`` samples (evenly thinned).  The medium is
    asked at the times clipped to its forecast range (the nearest slab holds).
    """
    end = departure + horizon
    slabs = _slab_times(sea)
    if slabs.size > 1:
        inner = slabs[(slabs > departure) & (slabs < end)]
        times = np.concatenate(([departure], inner, [end]))
    else:
        times = np.linspace(departure, end, DEFAULT_TIME_SAMPLES)
    budget = max(2, int(budget))
    if times.size > budget:
        keep = np.unique(np.round(np.linspace(0, times.size - 1, budget)).astype(int))
        times = times[keep]
    rng = _time_range(sea)
    asked = times if rng is None else np.clip(times, rng[0], rng[1])
    return times, asked


# --- pricing ------------------------------------------------------------------------

def _psi(sea, x, y, yaw, t):
    """Return ψ = 1/(k·G) (s per chart m) broadcast over x, y, yaw, t; +inf where infeasible."""
    mg = sea.made_good(x, y, yaw, t)
    shape = np.broadcast_shapes(np.shape(x), np.shape(y), np.shape(yaw), np.shape(t))
    return trk.psi_from(mg, shape)[0]


def _polyline_cost(sea, case, frame, ax, ay, bx, by, spacing, asked):
    """
    Return ``(m, M)`` seconds to sail segments A→B leaving at each asked time.

    Each segment is cut into pieces no longer than ``spacing`` and priced by
    the trapezoid rule on ψ at the piece ends, all at the leaving time (the
    graph's cost model).  One ``made_good`` call for every point.
    """
    ax, ay, bx, by = (np.asarray(a, dtype=float) for a in (ax, ay, bx, by))
    if ax.size == 0:
        return np.zeros((asked.size, 0))
    length = np.hypot(bx - ax, by - ay)
    pieces = np.maximum(1, np.ceil(length / spacing * (1 - 1e-12)).astype(int))
    counts = pieces + 1
    owner = np.repeat(np.arange(ax.size), counts)
    first = np.concatenate(([0], np.cumsum(counts)[:-1]))
    frac = (np.arange(owner.size) - first[owner]) / pieces[owner]
    px = ax[owner] + frac * (bx - ax)[owner]
    py = ay[owner] + frac * (by - ay)[owner]
    yaw = np.arctan2(by - ay, bx - ax)[owner] if case == 2 else frame.bearing
    psi = _psi(sea, px[np.newaxis], py[np.newaxis], np.broadcast_to(yaw, px.shape)[np.newaxis],
               asked[:, np.newaxis])
    weight = np.ones(owner.size)
    weight[first] = 0.5
    weight[first + counts - 1] = 0.5
    with np.errstate(invalid='ignore'):
        total = np.add.reduceat(psi * weight, first, axis=1) * (length / pieces)
    return np.where(np.isnan(total), np.inf, total)


def _marched_cost(sea, case, frame, a, b, spacing, times, asked):
    """
    Return the time (s) to sail A→B leaving at ``times[0]``, each piece priced when reached.

    ψ at the piece ends is interpolated in time at the moment the ship
    reaches the piece (a long direct edge in a changing sea).
    """
    length = float(np.hypot(b[0] - a[0], b[1] - a[1]))
    pieces = max(1, int(math.ceil(length / spacing * (1 - 1e-12))))
    frac = np.arange(pieces + 1) / pieces
    px = a[0] + frac * (b[0] - a[0])
    py = a[1] + frac * (b[1] - a[1])
    yaw = math.atan2(b[1] - a[1], b[0] - a[0]) if case == 2 else frame.bearing
    psi = _psi(sea, px[np.newaxis], py[np.newaxis], yaw, asked[:, np.newaxis])
    seg = length / pieces
    t = float(times[0])
    for j in range(pieces):
        p0 = np.interp(t, times, psi[:, j])
        p1 = np.interp(t, times, psi[:, j + 1])
        if not (np.isfinite(p0) and np.isfinite(p1)):
            return math.inf
        t += 0.5 * seg * (p0 + p1)
    return t - float(times[0])


def _fifo(cost, times):
    """Return delays whose arrival ``t_k + d_k`` is non-decreasing in k (running minimum)."""
    if times.size == 1:
        return cost
    arrival = times[:, np.newaxis] + cost
    arrival = np.minimum.accumulate(arrival[::-1], axis=0)[::-1]
    return arrival - times[:, np.newaxis]


def _navigable_pairs(sea, lat, offsets, pairs, t, resolution):
    """
    Return the node pairs of each direction whose edge is navigable all along.

    Every edge is judged on the dense samples of
    :func:`ship_routing.solve.legs.segments_navigable` at most
    ``DENSE_FRACTION·resolution`` apart, ends included, but only the
    samples that can meet a hazard are asked: :func:`_clear_of_hazards`
    clears the edges far from every hazard and, for the others, says which
    stretches lie near one (the same verdict as every sample, at a fraction
    of the points; ``RASTER_PREFILTER = False`` asks them all).
    """
    nodes = lat.xy()
    sizes = [len(a) for a, _ in pairs]
    all_a = np.concatenate([a for a, _ in pairs])
    all_b = np.concatenate([b for _, b in pairs])
    dense = DENSE_FRACTION * resolution
    raster = None
    if RASTER_PREFILTER:
        # The raster first: on an open sea (no hazard in it) every pair stands, and the
        # segments' coordinates are never gathered.
        used = np.zeros(lat.n, dtype=bool)
        used[all_a] = True
        used[all_b] = True
        ends = nodes[used]
        raster = _hazard_raster(sea, lat, resolution, t, ends[:, 0], ends[:, 1])
        if not raster[0].any():
            return pairs
    ax, ay, bx, by = nodes[all_a, 0], nodes[all_a, 1], nodes[all_b, 0], nodes[all_b, 1]
    if RASTER_PREFILTER:
        good, (edge, lo, hi) = _clear_of_hazards(sea, lat, resolution, ax, ay, bx, by, t,
                                                 raster)
        if edge.size:
            near = _unique_ints(edge)
            good[near] = _stretches_navigable(sea, ax, ay, bx, by, t, dense, edge, lo, hi) \
                & ~legs.segments_on_land(sea, ax[near], ay[near], bx[near], by[near])
    else:
        good = legs.segments_navigable(sea, ax, ay, bx, by, t, dense)
    splits = np.cumsum(sizes)[:-1]
    return [(a[g], b[g]) for (a, b), g in zip(pairs, np.split(good, splits))]


def _no_data_fixed_in_time(waves):
    """Return True if ``waves``' NaN ``hs`` cells are the same in every slab (3-D ``hs``)."""
    fixed = getattr(waves, 'no_data_fixed_in_time', None)
    if fixed is not None:                   # a WaveField: from its NaN mask, hs left unread
        return fixed()
    hs = getattr(waves, 'hs', None)
    return hs is not None and np.ndim(hs) == 3 and bool((np.isnan(hs) == np.isnan(hs[:1])).all())


def _later_slabs(sea, departure):
    """
    Return the slab times after ``departure`` at which no-data water may have data.

    Empty when the sea's data cannot change in time: a static sea, or waves
    on a grid whose missing cells are the same in every slab (land in the
    model).  At most ``MAX_LATER_SLABS`` (evenly thinned).
    """
    slabs = _slab_times(sea)
    slabs = slabs[slabs > departure]
    if slabs.size == 0:
        return slabs
    waves = getattr(sea, 'waves', None)
    if waves is None or _no_data_fixed_in_time(waves):
        return slabs[:0]
    if slabs.size > MAX_LATER_SLABS:
        keep = np.unique(np.round(np.linspace(0, slabs.size - 1, MAX_LATER_SLABS)).astype(int))
        slabs = slabs[keep]
    return slabs


def _navigable_later(sea, xy, nav, times):
    """Return the mask of points not navigable now (``~nav``) but navigable at some ``times``."""
    late = np.zeros(nav.shape, dtype=bool)
    todo = np.flatnonzero(~nav)
    for t in times:
        if todo.size == 0:
            break
        ok = legs.navigable_points(sea, xy[todo, 0], xy[todo, 1], t)
        late[todo[ok]] = True
        todo = todo[~ok]
    return late


def _navigable_pairs_in_time(sea, lat, offsets, pairs, late, times, resolution):
    """
    Return the pairs navigable all along at some of ``times`` (the departure first).

    Pairs between nodes navigable at the departure are judged then, as
    :func:`_navigable_pairs` does; a pair with a ``late`` end (no data at
    the departure, data later) at each later time until it passes.
    """
    early, pending = [], []
    for a, b in pairs:
        wait = late[a] | late[b]
        early.append((a[~wait], b[~wait]))
        pending.append((a[wait], b[wait]))
    kept = [[p] for p in _navigable_pairs(sea, lat, offsets, early, times[0], resolution)]
    for t in times[1:]:
        if not any(a.size for a, _ in pending):
            break
        passed = _navigable_pairs(sea, lat, offsets, pending, t, resolution)
        for d, ((a, b), (pa, pb)) in enumerate(zip(pending, passed)):
            kept[d].append((pa, pb))
            still = ~np.isin(a, pa)         # one direction's pairs are told by their tail
            pending[d] = (a[still], b[still])
    out = []
    for parts in kept:
        a = np.concatenate([p[0] for p in parts])
        b = np.concatenate([p[1] for p in parts])
        order = np.argsort(a, kind='stable')
        out.append((a[order], b[order]))
    return out


def _unique_ints(values, return_inverse=False):
    """
    Return ``np.unique(values)`` of an integer array (and the inverse), by one sort.

    The same answer as :func:`numpy.unique`, whose hash-based path for integers
    was several times slower here (a million keys of a few thousand edges).
    """
    values = np.asarray(values)
    order = np.argsort(values, kind='stable')
    ordered = values[order]
    first = np.ones(ordered.size, dtype=bool)
    first[1:] = ordered[1:] != ordered[:-1]
    unique = ordered[first]
    if not return_inverse:
        return unique
    inverse = np.empty(values.size, dtype=np.intp)
    inverse[order] = np.cumsum(first) - 1
    return unique, inverse


def _stretches_navigable(sea, ax, ay, bx, by, t, step, edge, lo, hi):
    """
    Return, for each edge in ``np.unique(edge)``, whether its dense samples are navigable.

    The samples are :func:`legs.segments_navigable`'s (``sample_count``
    points at fractions ``k/(n − 1)``), but only those whose fraction lies
    in one of the edge's stretches ``[lo, hi]``; the rest are known clear.
    """
    ids, inverse = _unique_ints(edge, return_inverse=True)
    length = np.hypot(bx[ids] - ax[ids], by[ids] - ay[ids])
    counts = legs.sample_count(length, step)
    last = (counts - 1)[inverse]
    k0 = np.clip(np.floor(lo * last).astype(np.int64), 0, last)
    k1 = np.clip(np.ceil(hi * last).astype(np.int64), 0, last)
    span = k1 - k0 + 1
    owner = np.repeat(inverse, span)
    first = np.concatenate(([0], np.cumsum(span)[:-1]))
    k = np.repeat(k0, span) + (np.arange(owner.size) - np.repeat(first, span))
    key = _unique_ints(owner * (int(counts.max()) + 1) + k)
    owner, k = np.divmod(key, int(counts.max()) + 1)
    e = ids[owner]
    frac = k / (counts[owner] - 1.0)
    x = ax[e] + frac * (bx - ax)[e]
    y = ay[e] + frac * (by - ay)[e]
    ok = legs.navigable_points(sea, x, y, t)
    return np.bincount(owner[~ok], minlength=ids.size) == 0


def _hazard_raster(sea, lat, resolution, t, ends_x, ends_y):
    """
    Return ``(bad, x0, y0, step)``: :func:`_clear_of_hazards`' raster of what is not navigable.

    Spacing ``RASTER_FRACTION·resolution`` over the lattice box grown by a
    resolution, cut to ``sea.bounds()`` when every segment end (``ends_x``,
    ``ends_y``) lies inside it (a rectangle holds its chords, so the outside
    of the fields' box is no hazard to the segments); ``bad`` (ky, kx).
    """
    res = float(resolution)
    step = RASTER_FRACTION * res
    x0, x1 = lat.x0 - res, lat.x0 + (lat.nx - 1) * lat.spacing_m + res
    y0, y1 = lat.y0 - res, lat.y0 + (lat.ny - 1) * lat.spacing_m + res
    bounds = _inside_bounds(sea, ends_x, ends_y, ends_x[:0], ends_y[:0])
    if bounds is not None:
        x0, x1 = max(x0, bounds[0]), min(x1, bounds[1])
        y0, y1 = max(y0, bounds[2]), min(y1, bounds[3])
    kx = int(math.ceil((x1 - x0) / step)) + 1
    ky = int(math.ceil((y1 - y0) / step)) + 1
    if kx * ky > MAX_RASTER_POINTS:
        raise ValueError(f'the finest grid spacing of the sea {res:.6g} m needs {kx} x {ky} '
                         f'raster '
                         f'points over the search box, more than MAX_RASTER_POINTS '
                         f'{MAX_RASTER_POINTS}: coarsen the finest grid (land mask) or shorten '
                         f'the route')
    xs = np.minimum(x0 + step * np.arange(kx), x1)
    ys = np.minimum(y0 + step * np.arange(ky), y1)
    grid = getattr(sea, 'navigable_grid', None)
    nav = grid(xs, ys, t) if callable(grid) else None
    if nav is not None:                 # (one compiled pass, each axis' tests once)
        return ~nav, x0, y0, step
    bad = np.empty((ky, kx), dtype=bool)
    rows = max(1, legs.CHUNK_POINTS // kx)
    for j in range(0, ky, rows):
        gx, gy = np.meshgrid(xs, ys[j:j + rows])
        bad[j:j + rows] = ~legs.navigable_points(sea, gx, gy, t).reshape(gx.shape)
    return bad, x0, y0, step


def _clear_of_hazards(sea, lat, resolution, ax, ay, bx, by, t, raster=None):
    """
    Return True for the segments surely navigable: no hazard near them.

    The sea is asked at a raster of spacing ``d = RASTER_FRACTION·resolution``
    (``resolution`` the finest grid spacing of its fields and land mask)
    over the lattice box grown by a resolution.  What is not navigable in a
    gridded sea is a union of grid cells (land cells, cells with a no-data
    corner, the outside of a field's box), each at least ``resolution > d``
    wide, so a cell met by a segment at p holds a raster point q strictly
    inside it with ``|q − p| < d`` per axis.  First, a segment whose bounding
    box grown by ``resolution + d`` holds no bad raster point is clear
    (summed-area table, O(1) each); the rest are sampled ``g =
    RASTER_SAMPLE_FRACTION·d`` apart and clear when no bad raster point lies
    within ``RASTER_REACH`` raster steps (per axis) of any sample's nearest
    raster point (q is within ``d + g/2 + d/2 < 2d`` of it, i.e. one step).
    Return ``(clear, (edge, lo, hi))``: the others (False) are left to the
    dense check, on the stretches ``[lo, hi]`` (fractions along segment
    ``edge``) within a sample gap of a sample near a hazard: where the
    segment can meet one.  ``raster``: :func:`_hazard_raster`'s answer for
    these segments' ends, if already made.
    """
    res = float(resolution)
    if raster is None:
        # The segments join points inside the fields' box (a rectangle holds its chords),
        # so the outside of the box is no hazard to them: the raster covers the box only
        # (its last point on the box's edge), and an open sea has no hazard at all.
        raster = _hazard_raster(sea, lat, resolution, t, np.concatenate((ax, bx)),
                                np.concatenate((ay, by)))
    bad, x0, y0, step = raster
    ky, kx = bad.shape
    if not bad.any():
        return np.ones(ax.size, dtype=bool), (np.zeros(0, dtype=np.int64), np.zeros(0),
                                              np.zeros(0))
    table = np.zeros((ky + 1, kx + 1), dtype=np.int32)     # counts <= MAX_RASTER_POINTS
    np.cumsum(np.cumsum(bad, axis=0), axis=1, out=table[1:, 1:])
    pad = res + step
    i0 = np.clip(np.floor((np.minimum(ax, bx) - pad - x0) / step).astype(np.int64), 0, kx - 1)
    i1 = np.clip(np.ceil((np.maximum(ax, bx) + pad - x0) / step).astype(np.int64), 0, kx - 1)
    j0 = np.clip(np.floor((np.minimum(ay, by) - pad - y0) / step).astype(np.int64), 0, ky - 1)
    j1 = np.clip(np.ceil((np.maximum(ay, by) + pad - y0) / step).astype(np.int64), 0, ky - 1)
    hits = table[j1 + 1, i1 + 1] - table[j0, i1 + 1] - table[j1 + 1, i0] + table[j0, i0]
    clear = hits == 0
    near = np.flatnonzero(~clear)
    if near.size:
        grown = _dilate(bad, RASTER_REACH)
        sx, sy, ex, ey = ax[near], ay[near], bx[near], by[near]
        gap = RASTER_SAMPLE_FRACTION * step
        counts = np.ceil(np.hypot(ex - sx, ey - sy) / gap).astype(np.int64) + 1
        owner = np.repeat(np.arange(near.size), counts)
        first = np.concatenate(([0], np.cumsum(counts)[:-1]))
        frac = (np.arange(owner.size) - first[owner]) / np.maximum(counts[owner] - 1, 1)
        ci = np.clip(np.rint((sx[owner] + frac * (ex - sx)[owner] - x0) / step).astype(np.int64),
                     0, kx - 1)
        cj = np.clip(np.rint((sy[owner] + frac * (ey - sy)[owner] - y0) / step).astype(np.int64),
                     0, ky - 1)
        hit = grown[cj, ci]
        touched = np.bincount(owner[hit], minlength=near.size)
        clear[near[touched == 0]] = True
        # The stretches a hazard can be met on: a gap either side of each sample near one.
        width = gap / np.maximum(np.hypot(ex - sx, ey - sy), 1e-300)
        edge = near[owner[hit]]
        centre = frac[hit]
        return clear, (edge, np.maximum(centre - width[owner[hit]], 0.0),
                       np.minimum(centre + width[owner[hit]], 1.0))
    return clear, (np.zeros(0, dtype=np.int64), np.zeros(0), np.zeros(0))


def _inside_bounds(sea, ax, ay, bx, by):
    """
    Return ``sea.bounds()`` when every segment's two ends lie inside it, else None.

    Then every segment lies inside the box too, and the raster of
    :func:`_clear_of_hazards` need not look beyond it.
    """
    bounds = _call(sea, 'bounds')
    if bounds is None:
        return None
    xmin, xmax, ymin, ymax = (float(v) for v in bounds)
    if not (xmin < xmax and ymin < ymax):
        return None
    ends_x = np.concatenate((ax, bx))
    ends_y = np.concatenate((ay, by))
    if ends_x.size and (ends_x.min() >= xmin and ends_x.max() <= xmax
                        and ends_y.min() >= ymin and ends_y.max() <= ymax):
        return xmin, xmax, ymin, ymax
    return None


def _dilate(mask, reach):
    """Return ``mask`` grown by ``reach`` cells along each axis (a square max filter)."""
    out = mask.copy()
    for axis in (0, 1):
        grown = out.copy()
        n = out.shape[axis]
        for k in range(1, min(reach, n - 1) + 1):
            lo = [slice(None)] * 2
            hi = [slice(None)] * 2
            lo[axis], hi[axis] = slice(0, n - k), slice(k, n)
            grown[tuple(lo)] |= out[tuple(hi)]
            grown[tuple(hi)] |= out[tuple(lo)]
        out = grown
    return out


# --- the graph -----------------------------------------------------------------------

def _check_cancel(cancel):
    if cancel is not None and cancel():
        raise SearchCancelled('search cancelled')


def build(sea, start_xy, goal_xy, *, case=2, departure_time_s=0.0, spacing_m=None,
          neighbours=16, box=None, max_nodes=40000, horizon_s=None, cancel=None):
    """Return the priced :class:`Graph` of :func:`search` (same arguments)."""
    clock = time.perf_counter()
    timings = {}
    notes = []
    frame = trk.RouteFrame(start_xy, goal_xy)
    if case not in (1, 2):
        raise ValueError(f'case must be 1 or 2, got {case!r}')
    departure = finite('departure_time_s', departure_time_s)
    fan_off = fan(neighbours)
    max_nodes = count('max_nodes', max_nodes, minimum=4)
    if horizon_s is not None:
        horizon_s = positive('horizon_s', horizon_s)
    if cancel is not None and not callable(cancel):
        raise ValueError(f'cancel must be callable or None, got {cancel!r}')
    if box is None:
        box = _fields_box(sea, frame)
    resolution = _call(sea, 'resolution_m')
    lat = make_lattice(frame, spacing_m, box, max_nodes, resolution)
    h = lat.spacing_m
    nodes = lat.xy()
    n = lat.n
    node_xy = np.concatenate((nodes, frame.start[np.newaxis], frame.goal[np.newaxis]))
    source, target = n, n + 1
    # The scale of what is not navigable: the sea's finest grid, or for an analytic sea
    # (no grid) a fraction of the lattice spacing.
    scale = ANALYTIC_RESOLUTION * h if resolution is None else float(resolution)
    step = DENSE_FRACTION * scale

    def lap(name):
        nonlocal clock
        now = time.perf_counter()
        timings[name] = timings.get(name, 0.0) + 1e3 * (now - clock)
        clock = now

    lap('lattice')
    _check_cancel(cancel)

    # Navigability: nodes, then every candidate edge densely (each undirected pair once);
    # water without data at the departure that has data at a later slab joins the graph
    # (a hard limit that clears: its prices say when it may be sailed).
    nav = legs.navigable_points(sea, nodes[:, 0], nodes[:, 1], departure)
    later = _later_slabs(sea, departure)
    late = _navigable_later(sea, nodes, nav, later)
    ndir = len(fan_off)
    half = ndir // 2
    nav2 = (nav | late).reshape(lat.ny, lat.nx)
    pairs = []                          # per half-direction: (tails, heads) navigable
    for d in range(half):
        di, dj = (int(v) for v in fan_off[d])
        # Tails (j, i) and heads (j + dj, i + di) both on the lattice and navigable, in
        # row-major order of the tail.
        i0, i1 = max(0, -di), min(lat.nx, lat.nx - di)
        j0, j1 = max(0, -dj), min(lat.ny, lat.ny - dj)
        both = nav2[j0:j1, i0:i1] & nav2[j0 + dj:j1 + dj, i0 + di:i1 + di]
        rows, cols = np.nonzero(both)
        a = (rows + j0) * lat.nx + (cols + i0)
        pairs.append((a, a + (dj * lat.nx + di)))
    if late.any():
        pairs = _navigable_pairs_in_time(sea, lat, fan_off[:half], pairs, late,
                                         np.concatenate(([departure], later)), scale)
    else:
        pairs = _navigable_pairs(sea, lat, fan_off[:half], pairs, departure, scale)

    # Start and goal connectors and the direct edge.
    radius = CONNECT_SPACINGS * h
    near_s = np.flatnonzero(nav & (np.hypot(*(nodes - frame.start).T) <= radius))
    near_g = np.flatnonzero(nav & (np.hypot(*(nodes - frame.goal).T) <= radius))
    sp_tail = np.concatenate((np.full(near_s.size, source), near_g, [source]))
    sp_head = np.concatenate((near_s, np.full(near_g.size, target), [target]))
    sp_ok = legs.segments_navigable(sea, node_xy[sp_tail, 0], node_xy[sp_tail, 1],
                                    node_xy[sp_head, 0], node_xy[sp_head, 1], departure, step)
    sp_tail, sp_head = sp_tail[sp_ok], sp_head[sp_ok]
    direct = bool(sp_ok[-1])
    lap('navigability')
    _check_cancel(cancel)

    # Node prices at the departure, then (time-dependent) at the later samples.
    idx = np.flatnonzero(nav | late)
    dirs = np.arctan2(fan_off[:, 1], fan_off[:, 0]).astype(float)
    yaw = dirs[:, np.newaxis] if case == 2 else np.array([[frame.bearing]])
    psi0 = _psi(sea, nodes[idx, 0][np.newaxis], nodes[idx, 1][np.newaxis], yaw,
                np.asarray(departure))
    rng = _time_range(sea)
    times = np.array([departure])
    asked = np.array([departure if rng is None else min(max(departure, rng[0]), rng[1])])
    dependent = _is_time_dependent(sea)
    if dependent:
        finite_psi = psi0[np.isfinite(psi0)]
        if horizon_s is None:
            if finite_psi.size == 0:
                horizon_s = 1.0
            else:
                horizon_s = HORIZON_FACTOR * frame.length_m * float(finite_psi.max())
            if rng is not None and rng[1] > departure:
                horizon_s = min(horizon_s, rng[1] - departure)
        if rng is not None and rng[1] <= departure:
            notes.append('forecast ends before the departure: its last slab holds')
        else:
            budget = MAX_PRICES // max(1, yaw.shape[0] * idx.size)
            times, asked = _sample_times(sea, departure, horizon_s, budget)
    m = times.size
    psi = np.full((m, yaw.shape[0], n), np.inf)
    psi[0][:, idx] = psi0
    _price_samples(sea, nodes[idx], idx, yaw, asked, psi)
    lap('pricing')
    _check_cancel(cancel)

    sp_cost = _polyline_cost(sea, case, frame, node_xy[sp_tail, 0], node_xy[sp_tail, 1],
                             node_xy[sp_head, 0], node_xy[sp_head, 1], h, asked)
    if direct and m > 1:
        sp_cost[:, -1] = _marched_cost(sea, case, frame, frame.start, frame.goal, h, times,
                                       asked)
    lap('pricing')

    # Edges in slots (n, ndir + 1): slot d the edge along fan_off[d], slot ndir the edge to
    # the goal; pair (a, b) of half-direction d is the edge a -> b in slot d and b -> a in
    # slot d + half, priced by the trapezoid of its end nodes' ψ.  The kept slots read in
    # row order are the CSR rows of the lattice nodes, written by one compiled pass
    # (_assemble_kernel) into room for every existing slot; the start's edges follow.
    from_start = sp_tail == source
    to_goal = ~from_start
    exists = np.zeros((ndir + 1, n), dtype=np.bool_)
    for d in range(half):
        a, b = pairs[d]
        exists[d, a] = True
        exists[d + half, b] = True
    goal_cost = np.full((m, n), np.inf)
    goal_cost[:, sp_tail[to_goal]] = sp_cost[:, to_goal]
    exists[ndir, sp_tail[to_goal]] = True
    length = np.array([h * math.hypot(*fan_off[d % half]) for d in range(ndir)])
    step_of = np.append(fan_off[:, 1] * lat.nx + fan_off[:, 0], 0).astype(np.int64)
    counts = np.zeros(n + 2, dtype=np.int64)
    start_cost = _fifo(sp_cost[:, from_start], times)
    start_keep = np.isfinite(start_cost).any(axis=0)
    n_start = int(start_keep.sum())
    # Room for every slot that exists; the pass keeps those feasible at some sample.
    room = int(np.count_nonzero(exists)) + n_start
    delay = np.empty((m, room))
    heads = np.empty(room, dtype=np.int64)
    n_lattice = _assemble_kernel(exists, psi, length, step_of, goal_cost, case == 2, times,
                                 target, delay, heads, counts)
    kept = n_lattice + n_start
    delay[:, n_lattice:kept] = start_cost[:, start_keep]
    heads[n_lattice:kept] = sp_head[from_start][start_keep]
    delay, heads = np.ascontiguousarray(delay[:, :kept]), heads[:kept]
    counts[source] = n_start
    indptr = np.zeros(n + 3, dtype=np.int64)
    np.cumsum(counts, out=indptr[1:])
    _add_zone_penalty(sea, node_xy, counts, heads, delay)
    lap('assembly')
    return Graph(node_xy=node_xy, indptr=indptr, heads=heads, delay=delay, times=times,
                 source=source, target=target, lattice=lat, time_dependent=m > 1,
                 timings_ms=timings, notes=notes)


def _price_samples(sea, at, idx, yaw, asked, psi):
    """
    Fill ``psi[k][:, idx]`` with ψ at the nodes ``at`` (K, 2) for the samples k ≥ 1, in place.

    One time sample a call: the medium's temporaries are those of one
    sample's nodes and directions, not of all samples at once (100 MB on the
    Ushant-New York example's 22 samples); each point's answer is its own
    either way, so the samples are priced in :func:`pricing_threads` threads
    when the sea may be asked concurrently, each writing its own rows.
    """
    x, y = at[:, 0][np.newaxis], at[:, 1][np.newaxis]

    def price(k):
        psi[k][:, idx] = _psi(sea, x, y, yaw, asked[k])

    samples = range(1, asked.size)
    threads = min(pricing_threads(), len(samples))
    if threads > 1 and _call(sea, 'made_good_concurrent'):
        with ThreadPoolExecutor(threads, thread_name_prefix='ship_routing-pricing') as pool:
            for _ in pool.map(price, samples):
                pass
        return
    for k in samples:
        price(k)


def _add_zone_penalty(sea, node_xy, counts, heads, delay):
    """
    Add each edge's exact zone penalty (s, ``sea.penalty``) to its delays, in place.

    The penalty is a constant per edge (its true length inside each zone
    times the zone's rate, :mod:`ship_routing.sea.zone_penalty`), so the
    delays stay FIFO.  The labels are then arrival time plus the penalties
    paid: exact as an objective in a static sea; in a changing one the next
    edges are priced as if the ship left later by the penalty (the corridor
    optimiser, which starts from this route, keeps time and penalty apart).
    """
    penalty = getattr(sea, 'penalty', None)
    if penalty is None or heads.size == 0:
        return
    tails = np.repeat(np.arange(counts.size), counts)
    delay += penalty.leg_seconds(node_xy[tails, 0], node_xy[tails, 1], node_xy[heads, 0],
                                 node_xy[heads, 1], getattr(sea, 'chart_scale', None))


# --- the edges -------------------------------------------------------------------------

@numba.njit(cache=True)
def _edge_cost(psi, length, step_of, goal_cost, case2, u, d, k):
    """Return the delay of the edge in slot ``d`` leaving node ``u`` at time sample ``k``."""
    ndir = length.shape[0]
    if d == ndir:
        return goal_cost[k, u]
    col = d if case2 else 0
    return 0.5 * length[d] * (psi[k, col, u] + psi[k, col, u + step_of[d]])


@numba.njit(cache=True)
def _assemble_kernel(exists, psi, length, step_of, goal_cost, case2, times, target, delay,
                     heads, counts):
    """
    Write the kept lattice edges' heads and FIFO delays in CSR order (rows u, then slot).

    An edge is kept when it is feasible at some time sample; its delays are
    made FIFO as :func:`_fifo` does (arrivals a running minimum from the end).
    ``counts[u]`` gets node u's number of kept edges; return their sum.
    """
    slots, n = exists.shape
    m = psi.shape[0]
    ndir = slots - 1
    cost = np.empty(m)
    at = 0
    for u in range(n):
        for d in range(slots):
            if not exists[d, u]:
                continue
            keep = False
            for k in range(m):
                cost[k] = _edge_cost(psi, length, step_of, goal_cost, case2, u, d, k)
                if np.isfinite(cost[k]):
                    keep = True
            if not keep:
                continue
            best = times[m - 1] + cost[m - 1]
            delay[m - 1, at] = best - times[m - 1]
            for k in range(m - 2, -1, -1):
                arrival = times[k] + cost[k]
                if arrival < best:
                    best = arrival
                delay[k, at] = best - times[k]
            heads[at] = target if d == ndir else u + step_of[d]
            counts[u] += 1
            at += 1
    return at


# --- the kernel ----------------------------------------------------------------------

@numba.njit('int64(int64[::1], int64[::1], float64[:, ::1], float64[::1], float64[::1], '
            'int64[::1], boolean[::1], float64[::1], int64[::1], int64[::1], int64, int64)',
            cache=True)
def _dijkstra_kernel(indptr, heads, delay, times, arrival, parent, done, heap_key, heap_node,
                     state, target, budget):
    """
    Pop at most ``budget`` heap entries of a time-dependent Dijkstra; resumable.

    ``state[0]`` the heap's size (in and out).  Return 0 when the heap is
    empty, 1 when ``target`` is settled, 2 when the budget is spent.  The edge
    ``e`` leaving u at time t arrives at ``t + d(t)``, ``d`` interpolated
    linearly in ``delay[:, e]`` over ``times`` (held beyond the ends).
    """
    m = times.shape[0]
    size = state[0]
    pops = 0
    while size > 0:
        if pops >= budget:
            state[0] = size
            return 2
        key = heap_key[0]
        u = heap_node[0]
        size -= 1
        if size > 0:
            lk = heap_key[size]
            ln = heap_node[size]
            i = 0
            while True:
                c = 2 * i + 1
                if c >= size:
                    break
                if c + 1 < size and heap_key[c + 1] < heap_key[c]:
                    c += 1
                if heap_key[c] < lk:
                    heap_key[i] = heap_key[c]
                    heap_node[i] = heap_node[c]
                    i = c
                else:
                    break
            heap_key[i] = lk
            heap_node[i] = ln
        pops += 1
        if done[u]:
            continue
        done[u] = True
        if u == target:
            state[0] = size
            return 1
        k = 0
        f = 0.0
        if m > 1:
            if key >= times[m - 1]:
                k = m - 1
            elif key > times[0]:
                k = np.searchsorted(times, key, side='right') - 1
                f = (key - times[k]) / (times[k + 1] - times[k])
        for e in range(indptr[u], indptr[u + 1]):
            v = heads[e]
            if done[v]:
                continue
            d = delay[k, e]
            if f > 0.0:
                d = (1.0 - f) * d + f * delay[k + 1, e]
            a = key + d
            if a < arrival[v]:
                arrival[v] = a
                parent[v] = u
                i = size
                size += 1
                while i > 0:
                    p = (i - 1) // 2
                    if heap_key[p] <= a:
                        break
                    heap_key[i] = heap_key[p]
                    heap_node[i] = heap_node[p]
                    i = p
                heap_key[i] = a
                heap_node[i] = v
    state[0] = size
    return 0


def shortest(graph, cancel=None, budget=CANCEL_POPS):
    """
    Return ``(arrival, parent)``: earliest arrival time (s) at every node and its parent.

    Runs the compiled kernel from ``graph.source`` at ``graph.times[0]``
    until the target is settled (or nothing is left), polling ``cancel``
    every ``budget`` pops (raises :class:`SearchCancelled`).  ``parent`` is
    −1 where no path was found.
    """
    n_nodes = graph.node_xy.shape[0]
    arrival = np.full(n_nodes, np.inf)
    parent = np.full(n_nodes, -1, dtype=np.int64)
    done = np.zeros(n_nodes, dtype=np.bool_)
    cap = graph.heads.size + 2
    heap_key = np.empty(cap)
    heap_node = np.empty(cap, dtype=np.int64)
    arrival[graph.source] = graph.times[0]
    heap_key[0] = graph.times[0]
    heap_node[0] = graph.source
    state = np.array([1], dtype=np.int64)
    # The kernel is compiled for exactly these types (eagerly, so that a cached build loads
    # at import instead of being typed on the first call).
    indptr = np.ascontiguousarray(graph.indptr, dtype=np.int64)
    heads = np.ascontiguousarray(graph.heads, dtype=np.int64)
    delay = np.ascontiguousarray(graph.delay, dtype=np.float64)
    times = np.ascontiguousarray(graph.times, dtype=np.float64)
    while True:
        status = _dijkstra_kernel(indptr, heads, delay, times, arrival, parent, done, heap_key,
                                  heap_node, state, int(graph.target), int(budget))
        if status != 2:
            break
        _check_cancel(cancel)
    return arrival, parent


def search(sea, start_xy, goal_xy, *, case=2, departure_time_s=0.0, spacing_m=None,
           neighbours=16, box=None, max_nodes=40000, horizon_s=None, cancel=None):
    """
    Return the least-time :class:`GraphRoute` from ``start_xy`` to ``goal_xy`` (chart m).

    ``sea`` the medium (``made_good``; ``navigable``, ``bounds``,
    ``resolution_m``, ``time_range``, ``time_dependent`` used when present);
    ``case`` 1 (priced along the chord bearing) or 2 (along each edge);
    ``departure_time_s`` s; ``spacing_m`` the lattice spacing (default
    :func:`make_lattice`'s); ``neighbours`` 8, 16 or 32; ``box``
    ``(xmin, xmax, ymin, ymax)`` m (default ``sea.bounds()`` as far as
    ``BOUNDS_MARGIN_CHORDS`` chords beyond the chord's box, else the grown
    chord box); ``max_nodes`` bound on lattice nodes (spacing enlarged to
    meet it); ``horizon_s`` time covered by the time samples (default
    ``HORIZON_FACTOR``·chord at the slowest feasible speed, capped by the
    forecast); ``cancel`` a callable polled between phases and during the
    kernel (True raises :class:`SearchCancelled`).  See the module docstring.

    With the default spacing, a goal unreachable although both ends are
    navigable (a channel narrower than the lattice) is searched again on
    lattices ``REFINE_FACTOR`` finer while ``max_nodes`` allows a finer one;
    the message says so and ``timings_ms`` sums every try.
    """
    options = {'case': case, 'departure_time_s': departure_time_s, 'neighbours': neighbours,
               'box': box, 'max_nodes': max_nodes, 'horizon_s': horizon_s, 'cancel': cancel}
    spacing = spacing_m
    timings = {}
    tries = []
    while True:
        route, ends_ok = _search_once(sea, start_xy, goal_xy, spacing, options, timings)
        tries.append(route.spacing_m)
        # Unreachable at the default spacing though both ends are at sea: a strait or a
        # channel narrower than the lattice; refine while the node budget allows.
        if route.feasible or spacing_m is not None or not ends_ok:
            break
        finer = REFINE_FACTOR * route.spacing_m
        lat = make_lattice(trk.RouteFrame(start_xy, goal_xy), finer,
                           _fields_box(sea, trk.RouteFrame(start_xy, goal_xy))
                           if box is None else box, count('max_nodes', max_nodes, 4))
        if lat.spacing_m > REFINE_MIN_GAIN * route.spacing_m:
            break
        spacing = finer
    if len(tries) > 1:
        tried = ', '.join(f'{h:.6g}' for h in tries[:-1])
        route = dataclasses.replace(route, message=route.message
                                    + f'; unreachable at spacing {tried} m, refined')
    return route


def _search_once(sea, start_xy, goal_xy, spacing_m, options, timings):
    """Return ``(GraphRoute, ends navigable)`` of one lattice; ``timings`` accumulates (ms)."""
    graph = build(sea, start_xy, goal_xy, spacing_m=spacing_m, **options)
    cancel = options['cancel']
    clock = time.perf_counter()
    arrival, parent = shortest(graph, cancel)
    for name, value in graph.timings_ms.items():
        timings[name] = timings.get(name, 0.0) + value
    timings['kernel'] = timings.get('kernel', 0.0) + 1e3 * (time.perf_counter() - clock)
    timings = dict(timings)
    n_nodes = graph.node_xy.shape[0]
    n_edges = int(graph.heads.size)
    lat = graph.lattice
    size = f'{lat.nx} x {lat.ny} lattice at {lat.spacing_m:.6g} m, {n_edges} edges'
    if graph.time_dependent:
        size += f', {graph.times.size} time samples'
    notes = ''.join('; ' + note for note in graph.notes)
    departure = graph.times[0]
    if not np.isfinite(arrival[graph.target]):
        ends = legs.navigable_points(sea, graph.node_xy[[graph.source, graph.target], 0],
                                     graph.node_xy[[graph.source, graph.target], 1], departure)
        why = ''.join(f'; the {name} is not navigable'
                      for name, ok in zip(('start', 'goal'), ends) if not ok)
        return GraphRoute(xy=_ends_xy(graph), eta_s=np.array([0.0, np.inf]),
                          travel_time_s=math.inf, feasible=False, spacing_m=lat.spacing_m,
                          n_nodes=n_nodes, n_edges=n_edges,
                          message=f'goal unreachable on the graph ({size}){why}{notes}',
                          timings_ms=timings), bool(np.all(ends))
    path = [graph.target]
    while path[-1] != graph.source:
        path.append(int(parent[path[-1]]))
    path = np.array(path[::-1])
    eta = arrival[path] - departure
    return GraphRoute(xy=graph.node_xy[path].copy(), eta_s=eta, travel_time_s=float(eta[-1]),
                      feasible=True, spacing_m=lat.spacing_m, n_nodes=n_nodes, n_edges=n_edges,
                      message=f'least-time graph route ({size}){notes}',
                      timings_ms=timings), True


def _ends_xy(graph):
    """Return the (2, 2) chart coordinates of the graph's start and goal."""
    return graph.node_xy[[graph.source, graph.target]].copy()


# --- any-angle simplification ----------------------------------------------------------

#: Candidate segments :func:`pull_string` checks per call.
PULL_CHUNK = 16


def pull_string(sea, xy, t=0.0, step_m=None, tolerance_m=None):
    """
    Return ``xy`` with vertices removed while the straight segments stay navigable.

    From each kept vertex the route runs straight to the last vertex before
    the first one whose straight segment is not navigable
    (:func:`ship_routing.solve.legs.segments_navigable` at time ``t``, samples
    at most ``step_m`` apart: default ``DENSE_FRACTION`` of the sea's
    resolution, as the graph's edges, else a quarter of the route's shortest
    leg) or, with ``tolerance_m``, leaves a skipped vertex farther than that
    from it (so that the route keeps its shape in open water and loses only
    the lattice's zigzag, e.g. ``tolerance_m = spacing_m``).  Geometry only:
    the travel time of the simplified route is not checked (without a
    tolerance a straight cut may cross slow water the graph went round, and
    in open water only the two ends remain), so a local optimiser should
    follow.
    """
    xy = np.asarray(xy, dtype=float)
    if xy.ndim != 2 or xy.shape[1] != 2 or xy.shape[0] < 2 or not np.all(np.isfinite(xy)):
        raise ValueError(f'xy must be (K >= 2, 2) finite chart metres, got shape {xy.shape}')
    if step_m is None:
        resolution = _call(sea, 'resolution_m')
        if resolution is not None:
            step_m = DENSE_FRACTION * float(resolution)
        else:
            gaps = np.hypot(*np.diff(xy, axis=0).T)
            gaps = gaps[gaps > 0.0]
            step_m = 0.25 * float(gaps.min()) if gaps.size else 1.0
    else:
        step_m = positive('step_m', step_m)
    if tolerance_m is not None:
        tolerance_m = positive('tolerance_m', tolerance_m)
    last = xy.shape[0] - 1
    keep = [0]
    i = 0
    while i < last:
        best = i + 1
        lo = i + 2
        while lo <= last:
            js = np.arange(lo, min(last, lo + PULL_CHUNK - 1) + 1)
            ok = legs.segments_navigable(sea, xy[i, 0], xy[i, 1], xy[js, 0], xy[js, 1], t,
                                         step_m)
            if tolerance_m is not None:
                ok &= _largest_offset(xy, i, js) <= tolerance_m
            if ok.all():
                best = int(js[-1])
                lo = best + 1
                continue
            first_bad = int(np.argmin(ok))
            if first_bad > 0:
                best = int(js[first_bad - 1])
            break
        keep.append(best)
        i = best
    return xy[keep].copy()


def _largest_offset(xy, i, js):
    """Return, for each j in ``js``, the largest distance of ``xy[i+1:j]`` from segment i→j."""
    pts = xy[i + 1:int(js[-1])]                         # (P, 2) every vertex skipped by some j
    a = xy[i]
    b = xy[js]                                          # (J, 2)
    ab = b - a
    ap = pts[np.newaxis] - a                            # (1, P, 2)
    den = np.maximum(np.einsum('jk,jk->j', ab, ab), 1e-300)[:, np.newaxis]
    f = np.clip(np.einsum('jpk,jk->jp', np.broadcast_to(ap, (len(js),) + ap.shape[1:]), ab)
                / den, 0.0, 1.0)
    dist = np.hypot(*(ap - f[..., np.newaxis] * ab[:, np.newaxis]).transpose(2, 0, 1))
    skipped = np.arange(i + 1, int(js[-1]))[np.newaxis] < js[:, np.newaxis]
    return np.where(skipped, dist, 0.0).max(axis=1, initial=0.0)
