# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
An independent reference for the realistic-sea benchmark (issue #7): slow, exhaustive, exact.

Shares nothing with :mod:`ship_routing.solve`; it asks only the medium
(:meth:`ship_routing.sea.motion.Sea.made_good`, its fields and land mask).

1. :func:`dense_dp`: time-dependent Dijkstra (arrival time as the label, first
   in first out) on a dense graph, nodes every ``spacing_m`` (default 8 n mi)
   over the fields' box, 32 neighbours (every step (a, b) with
   max(|a|, |b|) <= 3 and gcd 1), each edge priced at its midpoint at the time
   the ship gets there and refused if any sample along it (<= 1 n mi apart)
   is on land or a midpoint is not navigable.  Label-setting in buckets: all
   labels below ``t_min + Δ`` are final when ``Δ`` is the shortest possible
   edge time (shortest edge / fastest chart speed), so each bucket is priced
   in one vectorised call.
2. :func:`leg_times`: the TRUE time of straight legs sailed through the sea
   (SPEC §3.1 last paragraph): ``dt/ds = 1/chart_speed(x(s), y(s), φ, t(s))``
   integrated by Gauss–Legendre collocation (``nodes`` points) on pieces split
   at every grid line of the fields (and, in a changing sea, at every slab
   time the ship crosses), so that the integrand is smooth on each piece;
   the implicit collocation equations are solved by Picard iteration to
   ``tol_s``.
3. :func:`polish`: L-BFGS-B on every interior waypoint's coordinates of the
   N-leg polyline, minimising that true time plus a land penalty (the squared
   bilinear depth into land, grown until it vanishes); the gradient by
   two-colour central differences of the leg times at fixed departures and
   one backward (adjoint) pass for the departure-time sensitivities.
   Feasibility (no leg touching land at <= 1 n mi samples) is verified at the end.

:func:`reference_route` runs the three and returns a :class:`ReferenceResult`.
A medium without ``ship`` (a formula) may give ``speed_guess_ms``,
``max_speed_ms`` (a true upper bound of the chart speed: the buckets need it)
and ``time_dependent``.  ``python benchmarks/reference_solver.py`` runs
:func:`self_check` against closed forms (SPEC §4 problems 1 in a changing
speed, and 2 at 12 and 48 legs: the polyline's O(N⁻²) excess).
"""

import dataclasses
import math
import time

import numpy as np
from scipy import ndimage
from scipy.optimize import minimize

NM = 1852.0
#: The 32 neighbour steps of the dense graph.
STEPS = np.array([(a, b) for a in range(-3, 4) for b in range(-3, 4)
                  if (a, b) != (0, 0) and math.gcd(abs(a), abs(b)) == 1], dtype=int)
#: Land checks sample legs at most this far apart (m).
LAND_STEP_M = 0.5 * NM
#: Land cells are split this many times each way for the polish's penalty ...
UPSAMPLE = 4
#: ... unless the fine mask would have more cells than this.
MAX_FINE_CELLS = 16_000_000
#: The reference's second start is polished on N / COARSE_DIVISOR legs first.
COARSE_DIVISOR = 6
#: Newton steps at most in a changing sea (each costs ~130 leg-time passes there).
DYNAMIC_NEWTON_STEPS = 4
#: Large finite stand-in for the time of a leg that cannot be sailed (s).
INFEASIBLE_S = 1e12
#: With ``leg_m``, every leg is held within this fraction of it ...
LEG_BAND = 0.10
#: ... by a penalty of this many seconds per n mi² outside the band.
LEG_WEIGHT_S = 1000.0


@dataclasses.dataclass
class ReferenceResult:
    """
    The reference route: ``xy`` (N+1, 2) chart m, ``travel_time_s`` (true, integrated).

    ``eta_s`` (N+1,) seconds after departure, ``dp_xy`` the graph path,
    ``dp_time_s`` its graph (midpoint) time, ``initial_time_s`` the true time
    of the resampled graph path, ``feasible`` (no leg on land, every leg
    navigable), ``legs_on_land``, ``iterations`` of L-BFGS-B, ``wall_s``, ``message``.
    """

    xy: np.ndarray
    travel_time_s: float
    eta_s: np.ndarray
    dp_xy: np.ndarray
    dp_time_s: float
    initial_time_s: float
    feasible: bool
    legs_on_land: int
    iterations: int
    wall_s: float
    message: str


# --- the medium ---------------------------------------------------------------

def _fields(sea):
    return [f for f in (getattr(sea, 'waves', None), getattr(sea, 'currents', None),
                        getattr(sea, 'chart_scale', None)) if f is not None]


def field_box(sea):
    """Return ``(xmin, xmax, ymin, ymax)`` (m) common to every gridded field of the sea."""
    box = [-np.inf, np.inf, -np.inf, np.inf]
    for f in _fields(sea):
        if hasattr(f, 'x') and hasattr(f, 'y'):
            box = [max(box[0], f.x[0]), min(box[1], f.x[-1]),
                   max(box[2], f.y[0]), min(box[3], f.y[-1])]
    return tuple(float(b) for b in box)


def time_window(sea):
    """Return ``(t0, t1)`` (s) of the sea's forecast slabs, or None when it does not change."""
    lo, hi = -np.inf, np.inf
    for f in _fields(sea):
        t = getattr(f, 't', None)
        if t is not None and len(t) > 1:
            lo, hi = max(lo, t[0]), min(hi, t[-1])
    return None if not np.isfinite(lo) else (float(lo), float(hi))


def _slab_times(sea):
    times = [np.asarray(f.t) for f in _fields(sea) if getattr(f, 't', None) is not None
             and len(f.t) > 1]
    return np.unique(np.concatenate(times)) if times else None


def chart_speed(sea, x, y, track, t):
    """Return ``(k·G, feasible)`` at (x, y, t) along ``track``; t held inside the window."""
    window = time_window(sea)
    if window is not None:
        t = np.clip(t, window[0], window[1])
    m = sea.made_good(x, y, track, t)
    return np.asarray(m.chart_speed, dtype=float), np.asarray(m.feasible, dtype=bool)


def _speed_guess(sea):
    """Return a typical speed (m/s) to start the integrator and the graph's estimates from."""
    ship = getattr(sea, 'ship', None)
    if ship is not None:
        return max(float(ship.calm_speed_ms), 1e-9)
    return max(float(getattr(sea, 'speed_guess_ms', 1.0)), 1e-9)


def max_chart_speed(sea):
    """Return an upper bound (m/s) of the chart speed anywhere (calm speed + fastest current)."""
    bound = getattr(sea, 'max_speed_ms', None)
    if bound is not None:
        return float(bound)
    ship = sea.ship
    rel = np.linspace(-math.pi, math.pi, 721)
    v = max(float(ship.calm_speed_ms), float(np.max(ship.speed(np.zeros_like(rel), rel))))
    cur = getattr(sea, 'currents', None)
    if cur is not None and hasattr(cur, 'u'):
        v += float(np.max(np.hypot(cur.u, cur.v)))
    k = getattr(sea, 'chart_scale', None)
    if k is not None and hasattr(k, 'values'):
        v *= max(1.0, float(np.max(k.values)))
    return v


def legs_on_land(sea, xy, step_m=NM):
    """Return a boolean per leg of the polyline ``xy``: some sample (<= step_m apart) on land."""
    land = getattr(sea, 'land', None)
    xy = np.asarray(xy, dtype=float)
    if land is None:
        return np.zeros(len(xy) - 1, dtype=bool)
    a, b = xy[:-1], xy[1:]
    n = int(np.ceil(np.max(np.hypot(*(b - a).T)) / step_m)) + 1
    u = np.linspace(0.0, 1.0, n)
    px = a[:, 0, None] + u * (b - a)[:, 0, None]
    py = a[:, 1, None] + u * (b - a)[:, 1, None]
    return np.asarray(land.is_land(px, py), dtype=bool).any(axis=1)


# --- 1. the dense graph -------------------------------------------------------

def dense_dp(sea, start_xy, goal_xy, *, spacing_m=8.0 * NM, departure_time_s=0.0,
             box=None, margin_m=None):
    """
    Return ``(path_xy (K, 2), time_s)``: the least-time path on the dense graph.

    Nodes on a lattice through ``start_xy`` every ``spacing_m`` inside ``box``
    (default the fields' box shrunk by ``margin_m``, default 1 m); the goal
    is the node nearest ``goal_xy`` (the path's ends are then replaced by the
    true start and goal).  Raises ValueError when the goal cannot be reached.
    """
    sx, sy = map(float, start_xy)
    box = field_box(sea) if box is None else box
    margin = 1.0 if margin_m is None else float(margin_m)
    xmin, xmax, ymin, ymax = box[0] + margin, box[1] - margin, box[2] + margin, box[3] - margin
    if not np.isfinite([xmin, xmax, ymin, ymax]).all():
        span = math.hypot(goal_xy[0] - sx, goal_xy[1] - sy)
        xmin, xmax = min(sx, goal_xy[0]) - 0.3 * span, max(sx, goal_xy[0]) + 0.3 * span
        ymin, ymax = min(sy, goal_xy[1]) - 0.3 * span, max(sy, goal_xy[1]) + 0.3 * span
    ix = np.arange(math.ceil((xmin - sx) / spacing_m), math.floor((xmax - sx) / spacing_m) + 1)
    iy = np.arange(math.ceil((ymin - sy) / spacing_m), math.floor((ymax - sy) / spacing_m) + 1)
    gx = sx + ix * spacing_m
    gy = sy + iy * spacing_m
    nx, ny = gx.size, gy.size
    s0 = int(np.argmin(np.abs(iy))) * nx + int(np.argmin(np.abs(ix)))
    g0 = (int(np.argmin(np.abs(gy - goal_xy[1]))) * nx
          + int(np.argmin(np.abs(gx - goal_xy[0]))))
    n_nodes = nx * ny
    node_x = np.tile(gx, ny)
    node_y = np.repeat(gy, nx)

    # Nodes near land get every edge checked densely; the others have none to check.
    land = getattr(sea, 'land', None)
    near = np.zeros(n_nodes, dtype=bool)
    if land is not None and np.any(land.land):
        cell = min(float(np.min(np.diff(land.x))) if land.x.size > 1 else np.inf,
                   float(np.min(np.diff(land.y))) if land.y.size > 1 else np.inf)
        dist = ndimage.distance_transform_edt(~land.land) * cell
        jx = np.clip(np.searchsorted(land.x, node_x), 0, land.x.size - 1)
        jy = np.clip(np.searchsorted(land.y, node_y), 0, land.y.size - 1)
        reach = math.sqrt(13.0) * spacing_m + 2.0 * cell
        near = dist[jy, jx] <= reach
    step_len = np.hypot(STEPS[:, 0], STEPS[:, 1]) * spacing_m
    step_yaw = np.arctan2(STEPS[:, 1], STEPS[:, 0])
    delta = float(np.min(step_len)) / max_chart_speed(sea)

    g = np.full(n_nodes, np.inf)
    parent = np.full(n_nodes, -1, dtype=np.int64)
    settled = np.zeros(n_nodes, dtype=bool)
    g[s0] = departure_time_s
    tentative = np.zeros(n_nodes, dtype=bool)
    tentative[s0] = True
    n_land = max(2, int(math.ceil(float(np.max(step_len)) / LAND_STEP_M)) + 1)
    u_land = np.linspace(0.0, 1.0, n_land)
    while True:
        front = np.flatnonzero(tentative)
        if front.size == 0:
            raise ValueError(f'goal_xy {tuple(goal_xy)!r} cannot be reached on the dense graph')
        tmin = g[front].min()
        bucket = front[g[front] < tmin + delta]
        settled[bucket] = True
        tentative[bucket] = False
        if settled[g0]:
            break
        bx = bucket % nx
        by = bucket // nx
        tx = bx[:, None] + STEPS[None, :, 0]
        ty = by[:, None] + STEPS[None, :, 1]
        ok = (tx >= 0) & (tx < nx) & (ty >= 0) & (ty < ny)
        target = np.where(ok, ty * nx + tx, 0)
        ok &= ~settled[target]
        if land is not None and near[bucket].any():
            rows = near[bucket][:, None] & ok
            if rows.any():
                bi, di = np.nonzero(rows)
                ax = node_x[bucket[bi]]
                ay = node_y[bucket[bi]]
                ex = node_x[target[bi, di]]
                ey = node_y[target[bi, di]]
                px = ax[:, None] + u_land * (ex - ax)[:, None]
                py = ay[:, None] + u_land * (ey - ay)[:, None]
                wet = ~np.asarray(land.is_land(px, py), dtype=bool).any(axis=1)
                ok[bi, di] &= wet
        bi, di = np.nonzero(ok)
        if bi.size == 0:
            continue
        src = bucket[bi]
        dst = target[bi, di]
        mx = 0.5 * (node_x[src] + node_x[dst])
        my = 0.5 * (node_y[src] + node_y[dst])
        length = step_len[di]
        t_src = g[src]
        # The midpoint price at the time the ship is there (two passes of tau).
        tau = length / _speed_guess(sea)
        for _ in range(2):
            when = t_src + 0.5 * np.where(np.isfinite(tau), tau, length / _speed_guess(sea))
            v, feas = chart_speed(sea, mx, my, step_yaw[di], when)
            tau = np.where(feas & (v > 0.0), length / np.where(v > 0.0, v, 1.0), np.inf)
        arrive = t_src + tau
        better = arrive < g[dst]
        if not better.any():
            continue
        src, dst, arrive = src[better], dst[better], arrive[better]
        order = np.lexsort((arrive, dst))
        dst, src, arrive = dst[order], src[order], arrive[order]
        first = np.ones(dst.size, dtype=bool)
        first[1:] = dst[1:] != dst[:-1]
        dst, src, arrive = dst[first], src[first], arrive[first]
        g[dst] = arrive
        parent[dst] = src
        tentative[dst] = True
    path = [g0]
    while path[-1] != s0:
        path.append(int(parent[path[-1]]))
    path = np.array(path[::-1])
    xy = np.column_stack([node_x[path], node_y[path]])
    xy[0] = start_xy
    xy[-1] = goal_xy
    return xy, float(g[g0] - departure_time_s)


def resample(path_xy, n_legs):
    """Return ``n_legs`` + 1 points equally spaced in arc length along the polyline."""
    path_xy = np.asarray(path_xy, dtype=float)
    s = np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(path_xy, axis=0).T))))
    q = np.linspace(0.0, s[-1], n_legs + 1)
    return np.column_stack([np.interp(q, s, path_xy[:, 0]), np.interp(q, s, path_xy[:, 1])])


# --- 2. the true time of straight legs -----------------------------------------

def _collocation(q):
    """Gauss–Legendre nodes u (0..1), weights w and integration matrix S (q x q)."""
    z, w = np.polynomial.legendre.leggauss(q)
    u = 0.5 * (z + 1.0)
    w = 0.5 * w
    # S[j, k] = ∫_0^{u_j} l_k(u) du for the Lagrange basis l_k on the nodes.
    vander = np.vander(u, q, increasing=True)           # V[j, m] = u_j^m
    powers = np.arange(q)
    integ = u[:, None] ** (powers + 1) / (powers + 1)    # ∫_0^{u_j} u^m du
    s = integ @ np.linalg.inv(vander)
    return u, w, s


_COLLOCATION = {}
#: The last collocation times, a warm start for the next polyline of the same shape.
_WARM = {}
_STATS = {}


def _pieces(sea, xy, extra=None):
    """Fractions (N, P+1) along each leg where it crosses a field's grid line (padded with 1)."""
    a, b = xy[:-1], xy[1:]
    cuts = [np.zeros((len(a), 1)), np.ones((len(a), 1))]
    for f in _fields(sea):
        for axis, k in ((getattr(f, 'x', None), 0), (getattr(f, 'y', None), 1)):
            if axis is None:
                continue
            d = (b - a)[:, k]
            with np.errstate(divide='ignore', invalid='ignore'):
                fr = (np.asarray(axis)[None, :] - a[:, k, None]) / d[:, None]
            lo = np.searchsorted(axis, np.minimum(a[:, k], b[:, k]))
            hi = np.searchsorted(axis, np.maximum(a[:, k], b[:, k]))
            width = int(np.max(hi - lo)) if len(a) else 0
            if width == 0:
                continue
            idx = lo[:, None] + np.arange(width)
            valid = idx < hi[:, None]
            pick = np.take_along_axis(fr, np.minimum(idx, axis.size - 1), axis=1)
            cuts.append(np.where(valid & np.isfinite(pick) & (pick > 0) & (pick < 1), pick, 1.0))
    if extra is not None:
        cuts.append(extra)
    return np.sort(np.concatenate(cuts, axis=1), axis=1)


def _picard(sea, xy, fr, q, departure, departures, tol_s, max_iter):
    """Solve the collocation equations on every piece; return (piece starts, nodes t, f, ok)."""
    if q not in _COLLOCATION:
        _COLLOCATION[q] = _collocation(q)
    u, w, smat = _COLLOCATION[q]
    a, b = xy[:-1], xy[1:]
    d = b - a
    length = np.hypot(d[:, 0], d[:, 1])
    yaw = np.arctan2(d[:, 1], d[:, 0])
    h = (fr[:, 1:] - fr[:, :-1]) * length[:, None]                   # (N, P)
    un = fr[:, :-1, None] + (fr[:, 1:] - fr[:, :-1])[:, :, None] * u  # (N, P, q)
    px = a[:, 0, None, None] + un * d[:, 0, None, None]
    py = a[:, 1, None, None] + un * d[:, 1, None, None]
    track = np.broadcast_to(yaw[:, None, None], px.shape)
    static = time_window(sea) is None and not getattr(sea, 'time_dependent', False)
    v0 = _speed_guess(sea)
    if departures is None:
        base = departure + np.cumsum(np.concatenate(([0.0], length[:-1]))) / v0
    else:
        base = np.asarray(departures, dtype=float)
    t_nodes = base[:, None, None] + un * length[:, None, None] / v0
    key = (t_nodes.shape, departures is None)
    origin = np.full(len(a), float(departure)) if departures is None else base
    warm = _WARM.get(key)
    if warm is not None and not static:
        # The last solution of the same shape (usually a nearby polyline): far fewer sweeps.
        t_nodes = warm[0] + (origin - warm[1])[:, None, None]
    for sweep in range(1 if static else max_iter):
        v, feas = chart_speed(sea, px, py, track, t_nodes)
        ok = feas & (v > 0.0)
        f = np.where(ok, 1.0 / np.where(ok, v, 1.0), 0.0)
        piece = h * (f @ w)                                             # (N, P)
        if departures is None:
            flat = np.cumsum(piece.ravel())
            start = departure + np.concatenate(([0.0], flat[:-1])).reshape(piece.shape)
        else:
            inner = np.cumsum(piece, axis=1)
            start = base[:, None] + np.concatenate(
                (np.zeros((piece.shape[0], 1)), inner[:, :-1]), axis=1)
        new = start[:, :, None] + h[:, :, None] * np.einsum('jk,npk->npj', smat, f)
        change = float(np.max(np.abs(new - t_nodes))) if new.size else 0.0
        t_nodes = new
        if change <= tol_s:
            break
    _STATS['sweeps'] = _STATS.get('sweeps', 0) + sweep + 1
    _STATS['calls'] = _STATS.get('calls', 0) + 1
    if not static:
        if len(_WARM) > 16:
            _WARM.clear()
        _WARM[key] = (t_nodes, origin)
    return start, t_nodes, piece, ok.reshape(len(a), -1).all(axis=1)


def leg_times(sea, xy, departure_time_s=0.0, *, departures=None, nodes=8, tol_s=1e-7,
              max_iter=60, split_slabs=True):
    """
    Return ``(tau (N,), feasible (N,))``: the true time of each straight leg of ``xy``.

    Gauss–Legendre collocation on pieces split at the fields' grid lines and
    the slab times crossed (see the module doc).  ``departures`` (N,) fixes
    each leg's departure time (legs then independent); otherwise the legs
    are sailed one after another from ``departure_time_s``.  Infeasible legs
    get ``INFEASIBLE_S``.  ``split_slabs=False`` skips the second pass that
    splits pieces at slab times (the optimiser's cheaper, still smooth price).
    """
    xy = np.asarray(xy, dtype=float)
    fr = _pieces(sea, xy)
    start, t_nodes, piece, ok = _picard(sea, xy, fr, nodes, departure_time_s, departures,
                                        tol_s, max_iter)
    slabs = _slab_times(sea) if split_slabs else None
    if slabs is not None:
        # Split pieces where the ship crosses a slab time (the interpolant's kink in t).
        end = start + piece
        extra = np.ones((len(xy) - 1, 0))
        cross = []
        for tk in slabs:
            hit = (start < tk) & (end > tk)
            if hit.any():
                u_hit = np.where(hit, (tk - start) / np.where(hit, piece, 1.0), 1.0)
                frac = fr[:, :-1] + u_hit * (fr[:, 1:] - fr[:, :-1])
                cross.append(np.where(hit, frac, 1.0))
        if cross:
            extra = np.concatenate(cross, axis=1)
            fr = np.sort(np.concatenate([fr, extra], axis=1), axis=1)
            start, t_nodes, piece, ok = _picard(sea, xy, fr, nodes, departure_time_s,
                                                departures, tol_s, max_iter)
    tau = piece.sum(axis=1)
    return np.where(ok, tau, INFEASIBLE_S), ok


def travel_time(sea, xy, departure_time_s=0.0, **options):
    """Return ``(T, eta_s (N+1,), feasible)`` of the polyline ``xy`` sailed leg after leg."""
    tau, ok = leg_times(sea, xy, departure_time_s, **options)
    eta = np.concatenate(([0.0], np.cumsum(tau)))
    return float(eta[-1]), eta, bool(ok.all())


# --- 3. the polish -----------------------------------------------------------

class _LandPenalty:
    """
    Squared bilinear depth into land (n mi) along each leg, beyond a fifth of a cell.

    On a uniform mask the cells are first split ``UPSAMPLE`` x ``UPSAMPLE``
    (the same nearest-cell land), so that the allowance, and the water the
    penalty gives away beside the coast, is a fifth of a fine cell.
    """

    def __init__(self, land):
        self.land = land
        self.samples = None
        self.active = land is not None and bool(np.any(land.land))
        if not self.active:
            return
        x, y, mask = land.x, land.y, land.land
        dx, dy = np.diff(x), np.diff(y)
        if (x.size > 1 and y.size > 1 and np.allclose(dx, dx[0]) and np.allclose(dy, dy[0])
                and mask.size * UPSAMPLE ** 2 <= MAX_FINE_CELLS):
            f = UPSAMPLE
            offsets = (np.arange(f) - 0.5 * (f - 1)) / f
            x = (x[:, None] + offsets * dx[0]).ravel()
            y = (y[:, None] + offsets * dy[0]).ravel()
            mask = np.repeat(np.repeat(mask, f, axis=0), f, axis=1)
        self.x, self.y = x, y
        cell = min(float(np.min(np.diff(x))), float(np.min(np.diff(y))))
        self.cell = cell
        self.depth = ndimage.distance_transform_edt(mask) * cell / NM
        # Below a quarter cell: a point just inside a land cell at a convex corner
        # (three water neighbours) has a bilinear depth of at least a quarter cell.
        self.allow = 0.2 * cell / NM

    def __call__(self, xy, step_m=LAND_STEP_M):
        """Return the penalty per leg (N,) in n mi² (summed over samples)."""
        if not self.active:
            return np.zeros(len(xy) - 1)
        a, b = xy[:-1], xy[1:]
        if self.samples is None:
            # Fixed once (twice the first longest leg's need): the penalty must not jump
            # when a perturbed leg would change the count.
            longest = float(np.max(np.hypot(*(b - a).T)))
            self.samples = int(np.ceil(2.0 * longest / min(step_m, 0.5 * self.cell))) + 1
        u = np.linspace(0.0, 1.0, self.samples)
        px = a[:, 0, None] + u * (b - a)[:, 0, None]
        py = a[:, 1, None] + u * (b - a)[:, 1, None]
        fx = np.interp(px, self.x, np.arange(self.x.size))
        fy = np.interp(py, self.y, np.arange(self.y.size))
        i0 = np.clip(np.floor(fx).astype(int), 0, self.x.size - 2)
        j0 = np.clip(np.floor(fy).astype(int), 0, self.y.size - 2)
        tx, ty = fx - i0, fy - j0
        d = self.depth
        val = ((1 - tx) * (1 - ty) * d[j0, i0] + tx * (1 - ty) * d[j0, i0 + 1]
               + (1 - tx) * ty * d[j0 + 1, i0] + tx * ty * d[j0 + 1, i0 + 1])
        return (np.maximum(val - self.allow, 0.0) ** 2).sum(axis=1)


def _leg_penalty(leg_m):
    """
    Return ``f(xy) -> (N,)``: squared n mi by which each leg leaves ``leg_m·(1 ± LEG_BAND)``.

    None without ``leg_m`` (the waypoints slide freely along the route).
    """
    if leg_m is None:
        return None
    lo, hi = (1.0 - LEG_BAND) * leg_m, (1.0 + LEG_BAND) * leg_m

    def penalty(xy):
        length = np.hypot(*np.diff(xy, axis=0).T)
        return (np.maximum(length - hi, 0.0) ** 2 + np.maximum(lo - length, 0.0) ** 2) / NM ** 2
    return penalty


def polish(sea, xy0, departure_time_s=0.0, *, fd_step_m=20.0, max_iter=60,
           newton_steps=12, weight_s=100.0, box=None, leg_m=None):
    """
    Return ``(xy, iterations, message)``: L-BFGS-B then Newton on the waypoints of ``xy0``.

    ``leg_m``: the legs are held within ``LEG_BAND`` of it (a penalty of
    ``LEG_WEIGHT_S`` s per n mi² outside), so that the reference solves the
    planner's problem, stations at the requested spacing (SPEC §1: stations
    x_i = x_0 + iD); None lets the waypoints slide along the route freely
    (legs of any length: a richer problem, with N vertices placed where the
    route bends).

    ``max_iter`` L-BFGS-B iterations first, then up to ``newton_steps`` damped
    Newton steps on a block-tridiagonal finite-difference Hessian (the slow
    modes, waypoints sliding along the track, converge there).

    Objective: the true travel time (:func:`travel_time`) plus ``weight_s``
    seconds per n mi² of squared land depth (grown by 100 up to three times
    while a leg is still on land).  Waypoints stay inside ``box`` (default
    the fields' box, shrunk by 1 m).
    """
    xy0 = np.asarray(xy0, dtype=float)
    n = len(xy0) - 1
    land_penalty = _LandPenalty(getattr(sea, 'land', None))
    leg_penalty = _leg_penalty(leg_m)

    def penalty(xy):
        out = land_penalty(xy)
        return out if leg_penalty is None else out + (LEG_WEIGHT_S / weight_now[0]) * \
            leg_penalty(xy)
    box = field_box(sea) if box is None else box
    scale = NM
    dynamic = time_window(sea) is not None or bool(getattr(sea, 'time_dependent', False))
    colours = [np.arange(1, n, 2), np.arange(2, n, 2)]

    def unpack(z):
        xy = xy0.copy()
        xy[1:-1] = xy0[1:-1] + z.reshape(-1, 2) * scale
        return xy

    def fun(z, weight):
        xy = unpack(z)
        tau, ok = leg_times(sea, xy, departure_time_s, split_slabs=False)
        pen = penalty(xy)
        value = float(tau.sum() + weight * pen.sum())
        dep = departure_time_s + np.concatenate(([0.0], np.cumsum(tau)[:-1]))
        # Sensitivity of each leg to its departure time, then the adjoint weights.
        if dynamic and ok.all():
            hi, _ = leg_times(sea, xy, departures=dep + 30.0, split_slabs=False)
            lo, _ = leg_times(sea, xy, departures=dep - 30.0, split_slabs=False)
            a = (hi - lo) / 60.0
        else:
            a = np.zeros(n)
        lam = np.ones(n)                  # dT/d(arrival of leg j)
        for j in range(n - 2, -1, -1):
            lam[j] = lam[j + 1] * (1.0 + a[j + 1])
        grad = np.zeros((n + 1, 2))
        for k in (0, 1):
            for idx in colours:
                if idx.size == 0:
                    continue
                parts = []
                for sign in (1.0, -1.0):
                    xp = xy.copy()
                    xp[idx, k] += sign * fd_step_m
                    tp, _ = leg_times(sea, xp, departures=dep, split_slabs=False) \
                        if dynamic else leg_times(sea, xp, departure_time_s)
                    parts.append(lam * tp + weight * penalty(xp))
                diff = (parts[0] - parts[1]) / (2.0 * fd_step_m)
                grad[idx, k] = diff[idx - 1] + diff[idx]
        if not ok.all():
            value = INFEASIBLE_S
        return value / 3600.0, grad[1:-1].ravel() * scale / 3600.0

    lo_x, hi_x, lo_y, hi_y = box[0] + 1.0, box[1] - 1.0, box[2] + 1.0, box[3] - 1.0
    bounds = []
    for p in xy0[1:-1]:
        bounds.append(((lo_x - p[0]) / scale if np.isfinite(lo_x) else None,
                       (hi_x - p[0]) / scale if np.isfinite(hi_x) else None))
        bounds.append(((lo_y - p[1]) / scale if np.isfinite(lo_y) else None,
                       (hi_y - p[1]) / scale if np.isfinite(hi_y) else None))
    z = np.zeros(2 * (n - 1))
    iterations = 0
    message = ''
    weight = weight_s
    weight_now = [weight]            # the land weight in use (the leg penalty's is fixed)
    lower = np.array([-np.inf if b[0] is None else b[0] for b in bounds])
    upper = np.array([np.inf if b[1] is None else b[1] for b in bounds])
    for _ in range(4):
        res = minimize(fun, z, args=(weight,), jac=True, method='L-BFGS-B', bounds=bounds,
                       options={'maxiter': max_iter, 'ftol': 1e-13, 'gtol': 1e-9,
                                'maxcor': 20})
        z = res.x
        iterations += int(res.nit)
        steps_allowed = min(newton_steps, DYNAMIC_NEWTON_STEPS) if dynamic else newton_steps
        z, steps, message = _newton(lambda zz: fun(zz, weight), z, lower, upper, steps_allowed)
        iterations += steps
        if not legs_on_land(sea, unpack(z), LAND_STEP_M).any():
            break
        weight *= 100.0
        weight_now[0] = weight
    if leg_m is not None:
        length = np.hypot(*np.diff(unpack(z), axis=0).T)
        message += '; legs %.3g-%.3g of leg_m' % (length.min() / leg_m, length.max() / leg_m)
    return unpack(z), iterations, message


def _banded_hessian(grad, z, step):
    """Block-tridiagonal (2 x 2 blocks) Hessian by central differences of ``grad``, 6 colours."""
    m = z.size
    band = np.zeros((4, m))                  # upper form for solveh_banded: band[3 + i - j, j]
    full = np.zeros((m, m))
    for colour in range(6):
        k, coord = divmod(colour, 2)
        cols = np.arange(2 * k + coord, m, 6)
        if cols.size == 0:
            continue
        zp, zm = z.copy(), z.copy()
        zp[cols] += step
        zm[cols] -= step
        diff = (grad(zp) - grad(zm)) / (2.0 * step)
        for c in cols:
            w = c // 2
            rows = np.arange(max(0, 2 * (w - 1)), min(m, 2 * (w + 2)))
            full[rows, c] = diff[rows]
    full = 0.5 * (full + full.T)
    for off in range(4):
        band[3 - off, off:] = np.diagonal(full, off)
    return band


def _newton(fun, z, lower, upper, max_steps, step=0.05, tol=1e-4, rtol=1e-8):
    """Levenberg-damped Newton on a banded finite-difference Hessian, Armijo line search."""
    from scipy.linalg import LinAlgError, solveh_banded
    value, g = fun(z)
    mu = 0.0
    message = 'newton: no step'
    for it in range(max_steps):
        band = _banded_hessian(lambda zz: fun(zz)[1], z, step)
        scale = float(np.max(np.abs(band[3]))) or 1.0
        mu = max(mu * 0.1, 0.0)
        for _ in range(30):
            trial = band.copy()
            trial[3] += mu
            try:
                p = solveh_banded(trial, -g)
                break
            except (LinAlgError, ValueError):
                mu = max(10.0 * mu, 1e-8 * scale)
        else:
            return z, it, 'newton: no positive definite damping'
        predicted = -0.5 * float(g @ p)
        if predicted <= rtol * abs(value):
            return z, it, 'newton: converged (predicted decrease %.2g s)' % (predicted * 3600)
        alpha = 1.0
        while alpha > 1e-6:
            zn = np.clip(z + alpha * p, lower, upper)
            vn, gn = fun(zn)
            if vn <= value + 1e-4 * alpha * float(g @ p):
                break
            alpha *= 0.5
        else:
            return z, it, 'newton: line search failed (converged to noise)'
        moved = float(np.max(np.abs(zn - z)))
        gained = value - vn
        z, value, g = zn, vn, gn
        if moved < tol:
            return z, it + 1, 'newton: converged (step %.2g n mi)' % moved
        if gained <= rtol * abs(value):
            return z, it + 1, 'newton: converged (gained %.2g s)' % (gained * 3600)
        message = 'newton: %d steps, last %.2g n mi' % (it + 1, moved)
    return z, max_steps, message


def reference_route(sea, start_xy, goal_xy, n_legs, *, departure_time_s=0.0,
                    spacing_m=8.0 * NM, box=None, max_iter=60, leg_m=None):
    """
    Return the :class:`ReferenceResult` of ``n_legs`` straight legs: dense DP, then polish.

    Two starts from the graph path, each polished: resampled to ``n_legs``, and
    polished on ``n_legs // COARSE_DIVISOR`` legs first; the best feasible wins
    (``message`` names it).  ``leg_m``: legs held near that length (see
    :func:`polish`; the coarse start's near ``leg_m·n_legs/coarse``).

    ``sea`` a medium with ``made_good`` (and optionally ``waves``,
    ``currents``, ``land``, ``chart_scale``); chart metres, seconds.
    """
    t0 = time.perf_counter()
    dp_xy, dp_time = dense_dp(sea, start_xy, goal_xy, spacing_m=spacing_m,
                              departure_time_s=departure_time_s, box=box)
    n_legs = int(n_legs)
    xy0 = resample(dp_xy, n_legs)
    initial, _, _ = travel_time(sea, xy0, departure_time_s)
    best = None
    iterations = 0
    coarse = max(2, n_legs // COARSE_DIVISOR)
    for name in ('dp', 'dp-coarse'):
        if name == 'dp':
            start = xy0
        elif coarse < n_legs:
            # Coarse to fine: the graph path polished on N/6 legs first (a smoother
            # landscape that sometimes leads to a better basin), then subdivided.
            xc, it, _ = polish(sea, resample(dp_xy, coarse), departure_time_s,
                               max_iter=max_iter, box=box,
                               leg_m=None if leg_m is None else leg_m * n_legs / coarse)
            iterations += it
            start = resample(xc, n_legs)
        else:
            continue
        xy, it, message = polish(sea, start, departure_time_s, max_iter=max_iter, box=box,
                                 leg_m=leg_m)
        iterations += it
        total, eta, ok = travel_time(sea, xy, departure_time_s, tol_s=1e-9)
        on_land = legs_on_land(sea, xy, LAND_STEP_M)
        good = bool(ok and not on_land.any())
        key = (not good, total)
        if best is None or key < best[0]:
            best = (key, xy, total, eta, good, on_land, '%s: %s' % (name, message))
    _, xy, total, eta, good, on_land, message = best
    return ReferenceResult(xy=xy, travel_time_s=total, eta_s=eta, dp_xy=dp_xy,
                           dp_time_s=dp_time, initial_time_s=initial, feasible=good,
                           legs_on_land=int(on_land.sum()), iterations=iterations,
                           wall_s=time.perf_counter() - t0, message=message)


# --- self check against closed forms (SPEC §4) --------------------------------

class _Medium:
    """A medium from a formula: ``speed(x, y, t)`` (m/s, isotropic, no current)."""

    def __init__(self, speed, max_speed_ms, time_dependent=False):
        self.speed = speed
        self.max_speed_ms = max_speed_ms
        self.speed_guess_ms = max_speed_ms
        self.time_dependent = time_dependent

    def made_good(self, x, y, track, t=0.0):
        """Return an object with ``chart_speed`` and ``feasible`` at the broadcast points."""
        x, y, track, t = np.broadcast_arrays(*(np.asarray(a, dtype=float)
                                               for a in (x, y, track, t)))
        v = np.asarray(self.speed(x, y, t), dtype=float) * np.ones(x.shape)
        ok = v > 0.0
        return _Made(np.where(ok, v, 0.0), ok)


@dataclasses.dataclass
class _Made:
    chart_speed: np.ndarray
    feasible: np.ndarray


def self_check():
    """Return ``[(name, computed, exact, relative error)]`` for three closed forms."""
    out = []
    # SPEC §4 problem 1 in a speed that grows in time, V = V0(1 + a·t): the straight
    # line, V0(T + a·T²/2) = L.
    v0, a, length = 10.0, 1e-5, 4e5
    clock = _Medium(lambda x, y, t: v0 * (1.0 + a * t), v0 * 10.0, time_dependent=True)
    xy = np.column_stack([np.linspace(0.0, length, 11), np.zeros(11)])
    got, _, _ = travel_time(clock, xy, tol_s=1e-10)
    exact = (-1.0 + math.sqrt(1.0 + 2.0 * a * length / v0)) / a
    out.append(('time-dependent straight leg', got, exact, abs(got - exact) / exact))
    # SPEC §4 problem 2, V = k·y: circular arcs, T = (1/k)·arccosh(1 + d²/(2·h1·h2)).
    k, h = 1e-4, 1e5
    arcs = _Medium(lambda x, y, t: k * y, k * 3.2e5)
    res = reference_route(arcs, (0.0, h), (4.0 * h, h), 48, spacing_m=4e3,
                          box=(-1e5, 5e5, 2e3, 3.2e5))
    exact = math.acosh(1.0 + 16.0 / 2.0) / k
    out.append(('linear speed, 48 legs (O(N^-2) above)', res.travel_time_s, exact,
                (res.travel_time_s - exact) / exact))
    # The same problem, 12 legs: the polyline error (N^-2) sixteen times as large.
    res16 = reference_route(arcs, (0.0, h), (4.0 * h, h), 12, spacing_m=4e3,
                            box=(-1e5, 5e5, 2e3, 3.2e5))
    out.append(('linear speed, 12 legs', res16.travel_time_s, exact,
                (res16.travel_time_s - exact) / exact))
    return out


if __name__ == '__main__':
    for name, got, exact, err in self_check():
        print('%-40s %.10g  exact %.10g  error %+.3g' % (name, got, exact, err))
