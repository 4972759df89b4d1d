# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Fuel against the required arrival (issue #20): the planner against an independent reference.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/rta_benchmark.py [--hmax-ft 20]
        [--sea hamilton|ushant|both]     # Ushant: python examples/make_forecast_files.py first
        [--no-reference]                 # the planner alone: fuel plan / time plan ratios
        [--cache DIR]                    # keep the reference's results (keyed on every input)

Hamilton's storm sea (SPEC §5; static, no land, 4800 n mi) and the example
ship ``examples/ship_kcs.yaml`` (STAWAVE-2 with Tp = 10 s, KCS-like hull,
30 MW).  The time-optimal plan at the MCR gives the fastest arrival T0; then
the planner's fuel-optimal plan (``objective: fuel``) for RTAs of T0·(1, 1.05,
1.1, 1.2, 1.3), each against a reference written for this benchmark that
shares nothing with ``ship_routing.solve``:

1. a dynamic programme over position (stages along the chord every
   ``--stage-nm``, lateral offsets every ``--offset-nm`` within
   ``--width-nm``, steps of up to 3 offsets a stage) and ``--levels`` speed
   levels per edge, minimising fuel + λ·time (the sea is static: time is
   not a state of the optimum, λ prices it), λ bisected so that the arrival
   meets the RTA (the early side of the levels' jump);
2. a polish of that path: SLSQP on every interior offset and every leg's
   speed through water, minimising fuel subject to arrival ≤ RTA, the power
   within [SFOC curve's least load, MCR] at every node.

Where even the DP's fastest levels cannot meet the RTA (at T0: a leg at a
level is slower than at full power) the reference starts instead from its
own fastest route (:func:`fastest_reference`): an earliest-arrival
programme over the same stations with every edge at its greatest speed
within the MCR (:func:`fastest_programme`, :func:`greatest_speeds`), then
L-BFGS-B on the offsets of ``--fast-stage-nm`` stages minimising the time
at those speeds (:func:`fastest_polish`), then its speeds and route for the
RTA (:func:`timed_reference`, the static sea behind :class:`StaticLegs`);
its earliest arrival is printed against T0.

Both are priced by the reference's own legs (``--nodes`` Gauss–Legendre
points per straight leg, the heading holds the leg's course, power by
``ShipPerformance.power_kw``): the planner's route and speeds are priced
again there.  The table gives both fuels and their difference, the
arrivals against the RTA, and the planner's wall time for each against a
time-optimal plan's planned just before it (the machine is shared: the
medians of ``--repeat`` such pairs).

Ushant–New York (``examples/ushant_new_york.yaml`` with the forecast files
of ``examples/make_forecast_files.py``: a storm crossing the ocean, a
Gulf-Stream-like jet, the shipped coastline, a Lambert chart) with the same
ship: T0 from the time-optimal plan at the MCR, then RTAs of T0·``--u-factors``
against a reference that prices legs in a sea changing in time
(:class:`TimedPricing`: waves, currents, the chart's scale, land):

1. a dynamic programme over position (stages every ``--u-stage-nm`` along
   the chord, offsets every ``--u-offset-nm`` within ``--u-width-nm``),
   *time* (buckets of ``--bucket-h``, each keeping its least-fuel label and
   that label's exact time; edges priced leaving every ``--sample-h`` and
   interpolated between) and ``--levels`` speed levels, least fuel arriving
   by the RTA (one programme serves every RTA);
2. a second programme of the same kind in a band around that path (its
   offsets interpolated along the chord): stages every ``--u2-stage-nm``,
   offsets every ``--u2-offset-nm`` within ``--u2-width-nm`` of it,
   ``--u2-levels`` speed levels, buckets of ``--u2-bucket-h``, edges priced
   leaving every ``--u2-sample-h`` (``--u2-stage-nm 0``: none);
3. a polish that alternates (:func:`timed_reference`) the least-fuel
   speeds of its route for the RTA (:func:`speed_schedule`: equal marginal
   fuel per time on every leg, each leg's speed a 1-D minimum at the price
   of time λ plus what a later start costs the later legs, λ by Brent's
   method to the RTA) with L-BFGS-B on every offset and speed at that λ
   (:func:`route_polish`: fuel + λ·time, every leg started at the sum of
   the earlier legs' times, the gradient by central differences of every
   leg at its own start chained through the start times), until the fuel
   stops falling; legs are priced in the forecast's own peak period (the
   planner's schedule takes it), ``TP_S`` where the field has none;
4. where the DP cannot meet the RTA, the reference's own fastest route as
   on Hamilton's sea (an earliest-arrival programme at the greatest speeds
   over the first stations, again in the band, then on 20 n mi stages within
   10 n mi of it (``--u-fast-stage-nm``; 0: the band's stages, which reach
   T0 only 116 s late), then L-BFGS-B on the offsets).

``--cache DIR`` keeps the first DP's table, the fastest route and every
row's reference on disk, keyed on every input that makes them (the files
priced, the arguments, T0 and the RTA, this script and ship_routing outside
``solve/`` and ``ros/``, :class:`Cache`): a rerun plans and prints, a
changed input recomputes.  Each fuel plan's ``ratio`` is against a
time-optimal plan planned just before it.
"""

import argparse
import hashlib
import importlib.metadata
import json
import math
import os
import time

import numpy as np
from scipy.optimize import brentq, minimize

from ship_routing.files.ship_file import load_ship
from ship_routing.sea import hamilton_sea
from ship_routing.solve import pipeline
from ship_routing.solve.objective import Voyage

NM = 1852.0
KN = NM / 3600.0
TP_S = 10.0
HERE = os.path.dirname(os.path.abspath(__file__))
SHIP = os.path.join(HERE, '..', 'examples', 'ship_kcs.yaml')


class Pricing:
    """Time and fuel of straight legs at water speeds V (the reference's own, static sea)."""

    def __init__(self, perf, waves, nodes=5):
        self.perf = perf
        self.waves = waves
        z, w = np.polynomial.legendre.leggauss(nodes)
        self.frac, self.w = 0.5 * (z + 1.0), 0.5 * w
        self.p_lo = perf.sfoc.min_load * perf.mcr_kw

    def sea(self, x0, y0, x1, y1):
        """Return (length, hs, rel-from-bow) at the nodes of legs (arrays (..., nodes))."""
        dx, dy = x1 - x0, y1 - y0
        length = np.hypot(dx, dy)
        x = x0[..., None] + self.frac * dx[..., None]
        y = y0[..., None] + self.frac * dy[..., None]
        s = self.waves.sample(x, y, 0.0)
        heading = np.arctan2(dy, dx)[..., None]
        rel = np.arctan2(-np.asarray(s.dir_y), -np.asarray(s.dir_x)) - heading
        return length, np.asarray(s.hs, dtype=float), rel

    def price(self, length, hs, rel, v):
        """Return (time s, fuel kg, max power, min power) of legs at water speed v (...)."""
        vv = np.broadcast_to(v[..., None], hs.shape)
        p = np.asarray(self.perf.power_kw(vv, hs, rel, TP_S), dtype=float)
        load = np.clip(p, self.p_lo, self.perf.mcr_kw)
        rate = np.asarray(self.perf.fuel_rate_kg_per_s(load), dtype=float)
        dt = length[..., None] * self.w / vv
        return dt.sum(-1), (rate * dt).sum(-1), p.max(-1), p.min(-1)


class Frame:
    """Stations on the chord: ξ every stage, η lateral (+ to port)."""

    def __init__(self, start, goal, n_stages):
        self.start = np.asarray(start, dtype=float)
        d = np.asarray(goal, dtype=float) - self.start
        self.length = float(np.hypot(*d))
        self.along = d / self.length
        self.normal = np.array([-self.along[1], self.along[0]])
        self.xi = np.linspace(0.0, self.length, n_stages + 1)

    def xy(self, xi, eta):
        """Return chart (x, y) of (ξ, η)."""
        return (self.start[0] + xi * self.along[0] + eta * self.normal[0],
                self.start[1] + xi * self.along[1] + eta * self.normal[1])


def dynamic_programme(pricing, frame, offsets, speeds, required_s):
    """
    Return (eta per stage, speed per leg, met): the DP's least fuel + λ·time path for the RTA.

    ``met`` False where even its fastest levels arrive after the RTA (then that path).
    """
    n = frame.xi.size - 1
    m = offsets.size
    steps = np.arange(-3, 4)
    # Edge tables (n, m, 7, K): time and fuel from offset j to j + step at each speed level.
    j = np.arange(m)[:, None]
    k = j + steps[None, :]
    valid = (k >= 0) & (k < m)
    k = np.clip(k, 0, m - 1)
    times = np.full((n, m, steps.size, speeds.size), np.inf)
    fuels = np.full_like(times, np.inf)
    for i in range(n):
        x0, y0 = frame.xy(frame.xi[i], offsets[j] + 0.0 * k)
        x1, y1 = frame.xy(frame.xi[i + 1], offsets[k])
        length, hs, rel = pricing.sea(np.broadcast_to(x0, k.shape), np.broadcast_to(y0, k.shape),
                                      x1, y1)
        for q, v in enumerate(speeds):
            t, f, pmax, pmin = pricing.price(length, hs, rel, np.full(k.shape, v))
            ok = valid & np.isfinite(hs).all(-1) & (pmax <= pricing.perf.mcr_kw) & \
                (pmin >= pricing.p_lo)
            times[i, :, :, q] = np.where(ok, t, np.inf)
            fuels[i, :, :, q] = np.where(ok, f, np.inf)
    middle = m // 2

    def solve(lam):
        cost = fuels + lam * times
        level = np.argmin(np.where(np.isfinite(cost), cost, np.inf), axis=3)
        best = np.take_along_axis(cost, level[..., None], 3)[..., 0]
        value = np.full(m, np.inf)
        value[middle] = 0.0
        choice = np.zeros((n, m), dtype=int)
        for i in range(n):
            total = value[:, None] + best[i]              # (from j, step)
            new = np.full(m, np.inf)
            arg = np.zeros(m, dtype=int)
            for s_i, s in enumerate(steps):
                to = np.arange(m) + s
                keep = (to >= 0) & (to < m)
                cand = total[keep, s_i]
                better = cand < new[to[keep]]
                idx = to[keep][better]
                new[idx] = cand[better]
                arg[idx] = np.arange(m)[keep][better]
            value, choice[i] = new, arg
        path = [middle]
        for i in range(n - 1, -1, -1):
            path.append(choice[i][path[-1]])
        path = path[::-1]
        lv = [level[i, path[i], path[i + 1] - path[i] + 3] for i in range(n)]
        t = sum(times[i, path[i], path[i + 1] - path[i] + 3, lv[i]] for i in range(n))
        return t, offsets[path], speeds[lv]

    lo, hi = 0.0, 1.0
    t_hi, eta, v = solve(hi)
    while t_hi > required_s and hi < 1e4:
        lo, hi = hi, 2.0 * hi
        t_hi, eta, v = solve(hi)
    if t_hi > required_s:               # the levels cannot meet it: the fastest
        return eta, v, False
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        t_mid, e_mid, v_mid = solve(mid)
        if t_mid <= required_s:
            hi, eta, v = mid, e_mid, v_mid
        else:
            lo = mid
    return eta, v, True


def polish(pricing, frame, eta0, v0, required_s, fd_eta_m=50.0, fd_v_ms=1e-5):
    """
    Return (eta, v, fuel, time): SLSQP on the interior offsets and the legs' speeds.

    Leg k depends on V_k, η_k and η_k+1 only: the Jacobians of every leg's
    time, fuel and power extremes come from four evaluations (the point, all
    speeds moved, the even and the odd offsets moved: forward differences).
    """
    n = v0.size
    perf = pricing.perf
    scale_eta, scale_v = 100.0 * NM, KN

    def unpack(z):
        eta = np.concatenate(([0.0], z[:n - 1] * scale_eta, [0.0]))
        return eta, z[n - 1:] * scale_v

    def legs(eta, v):
        x, y = frame.xy(frame.xi, eta)
        length, hs, rel = pricing.sea(x[:-1], y[:-1], x[1:], y[1:])
        return np.array(pricing.price(length, hs, rel, v))          # (4, n)

    memo = {}

    def evaluate(z):
        key = z.tobytes()
        if key not in memo:
            eta, v = unpack(z)
            base = legs(eta, v)
            jac = np.zeros((4, n, z.size))
            h = np.where(v + fd_v_ms > perf.max_speed_ms, -fd_v_ms, fd_v_ms)   # (backward)
            dv = (legs(eta, v + h) - base) / h
            jac[:, np.arange(n), n - 1 + np.arange(n)] = dv * scale_v
            for colour in (1, 2):
                moved = eta.copy()
                moved[colour:n:2] += fd_eta_m
                d = (legs(moved, v) - base) / fd_eta_m * scale_eta
                for i in range(colour, n, 2):          # η_i: legs i − 1 and i
                    jac[:, i - 1, i - 1] = d[:, i - 1]
                    jac[:, i, i - 1] = d[:, i]
            memo.clear()
            memo[key] = (base, jac)
        return memo[key]

    z0 = np.concatenate((eta0[1:-1] / scale_eta, v0 / scale_v))
    fuel0 = legs(*unpack(z0))[1].sum()
    cons = [{'type': 'ineq', 'fun': lambda z: (required_s - evaluate(z)[0][0].sum()) / 3600.0,
             'jac': lambda z: -evaluate(z)[1][0].sum(axis=0) / 3600.0},
            {'type': 'ineq', 'fun': lambda z: (perf.mcr_kw - evaluate(z)[0][2]) / 1000.0,
             'jac': lambda z: -evaluate(z)[1][2] / 1000.0},
            {'type': 'ineq', 'fun': lambda z: (evaluate(z)[0][3] - pricing.p_lo) / 1000.0,
             'jac': lambda z: evaluate(z)[1][3] / 1000.0}]
    bounds = [(None, None)] * (n - 1) + [(perf.min_speed_ms / scale_v,
                                          perf.max_speed_ms / scale_v)] * n
    res = minimize(lambda z: evaluate(z)[0][1].sum() / fuel0, z0,
                   jac=lambda z: evaluate(z)[1][1].sum(axis=0) / fuel0, method='SLSQP',
                   bounds=bounds, constraints=cons, options={'maxiter': 400, 'ftol': 1e-13})
    eta, v = unpack(res.x)
    t, f, _, _ = legs(eta, v)
    if t.sum() > required_s:            # on the early side: the speeds scaled to meet it
        v = v * (t.sum() / required_s)
        t, f, _, _ = legs(eta, np.minimum(v, perf.max_speed_ms))
    return eta, v, float(f.sum()), float(t.sum())


class TimedPricing:
    """
    Time and fuel of straight legs in a sea that changes in time (the reference's own).

    Waves (Hs, direction, the field's peak period where it has one, else
    ``TP_S``: as the planner's schedule takes it), currents (the heading
    crabs: sin(α − θ) = −c⊥/V, G = √(V² − c⊥²) + c∥) and the chart's
    scale k (true length = chart
    length / k) sampled at ``nodes`` Gauss–Legendre points per leg, at the
    times the leg reaches them (one correction pass); fields held outside
    their times; land and missing data make a leg infeasible.
    """

    def __init__(self, perf, waves, currents, scale, land, nodes=5):
        self.perf, self.waves, self.currents, self.scale, self.land = \
            perf, waves, currents, scale, land
        z, w = np.polynomial.legendre.leggauss(nodes)
        self.frac, self.w = 0.5 * (z + 1.0), 0.5 * w
        self.p_lo = perf.sfoc.min_load * perf.mcr_kw

    def _field(self, field, x, y, t):
        inside = np.asarray(field.contains(x, y), dtype=bool) if hasattr(field, 'contains') \
            else np.ones(x.shape, dtype=bool)
        xs, ys = np.where(inside, x, x[inside].flat[0] if inside.any() else 0.0), \
            np.where(inside, y, y[inside].flat[0] if inside.any() else 0.0)
        return field.sample(xs, ys, t, hold_time=True), inside

    def _nodes(self, x0, y0, x1, y1, v, when):
        """Return (dt, power, ok) at the nodes (..., nodes) for node times ``when``."""
        dx, dy = x1 - x0, y1 - y0
        length = np.hypot(dx, dy)[..., None]
        theta = np.arctan2(dy, dx)[..., None]
        x = x0[..., None] + self.frac * dx[..., None]
        y = y0[..., None] + self.frac * dy[..., None]
        x, y, when = np.broadcast_arrays(x, y, when)
        w, ok = self._field(self.waves, x, y, when)
        hs = np.asarray(w.hs, dtype=float)
        ok = ok & np.isfinite(hs)
        hs = np.where(ok, hs, 0.0)
        wx, wy = np.asarray(w.dir_x, dtype=float), np.asarray(w.dir_y, dtype=float)
        tp = np.broadcast_to(np.asarray(w.tp if getattr(w, 'tp', None) is not None
                                        else np.nan, dtype=float), hs.shape)
        tp = np.where(np.isfinite(tp), tp, TP_S)
        defined = np.hypot(wx, wy) >= 1e-6
        c, inside = self._field(self.currents, x, y, when)
        u, vv = np.asarray(c.u, dtype=float), np.asarray(c.v, dtype=float)
        ok &= inside & np.isfinite(u) & np.isfinite(vv)
        u, vv = np.where(ok, u, 0.0), np.where(ok, vv, 0.0)
        c_par = u * np.cos(theta) + vv * np.sin(theta)
        c_perp = -u * np.sin(theta) + vv * np.cos(theta)
        speed = np.broadcast_to(v[..., None], hs.shape)
        ok &= np.abs(c_perp) < speed
        with np.errstate(invalid='ignore'):
            ground = np.sqrt(np.maximum(speed ** 2 - c_perp ** 2, 0.0)) + c_par
            alpha = theta + np.arcsin(np.clip(-c_perp / speed, -1.0, 1.0))
        ok &= ground > 0.0
        rel = np.where(defined, np.arctan2(-wy, -wx) - alpha, 0.0)
        k = np.asarray(self.scale.sample(x, y), dtype=float)
        p = np.asarray(self.perf.power_kw(speed, hs, rel, tp), dtype=float)
        with np.errstate(divide='ignore', invalid='ignore'):
            dt = length * self.w / (k * ground)
        return np.where(ok, dt, np.inf), p, ok

    def price(self, x0, y0, x1, y1, v, t0):
        """Return (time, fuel, max power, min power, ok) of legs leaving at t0 (arrays (...))."""
        v = np.asarray(v, dtype=float)
        t0 = np.asarray(t0, dtype=float)
        late = ~np.isfinite(t0)                 # after an infeasible leg
        t0 = np.where(late, 0.0, t0)
        first = np.hypot(x1 - x0, y1 - y0) / v
        when = t0[..., None] + self.frac * first[..., None]
        dt, p, ok = self._nodes(x0, y0, x1, y1, v, when)
        total = dt.sum(-1)
        when = t0[..., None] + self.frac * np.where(np.isfinite(total), total, first)[..., None]
        dt, p, ok = self._nodes(x0, y0, x1, y1, v, when)
        load = np.clip(p, self.p_lo, self.perf.mcr_kw)
        rate = np.asarray(self.perf.fuel_rate_kg_per_s(load), dtype=float)
        fine = ok.all(-1) & ~late
        if self.land is not None:
            fine &= ~self.land.segments_hit(x0, y0, x1, y1).reshape(fine.shape)
        time_s = np.where(fine, dt.sum(-1), np.inf)
        fuel = np.where(fine, (rate * np.where(ok, dt, 0.0)).sum(-1), np.inf)
        return time_s, fuel, p.max(-1), p.min(-1), fine

    def voyage(self, x, y, v, departure):
        """Return (time, fuel, max power, min power, ok) of polylines (..., n+1) sailed in turn."""
        t = np.full(np.shape(x)[:-1], float(departure))
        out = []
        for k in range(np.shape(x)[-1] - 1):
            leg = self.price(x[..., k], y[..., k], x[..., k + 1], y[..., k + 1], v[..., k], t)
            t = t + leg[0]
            out.append(leg)
        return tuple(np.stack([o[i] for o in out], -1) for i in range(5))


def timed_voyage(pricing, xy, v, departure, start=None, tol_s=1e-4, iterations=60):
    """
    Return (time, fuel, max power, min power, ok, start) per leg of one polyline sailed in turn.

    The same answer as :meth:`TimedPricing.voyage` (every leg leaves at the
    sum of the earlier legs' times), found by a fixed point on all the start
    times at once — one batched pricing per pass, from ``start`` (an earlier
    answer) or the legs at their water speeds — until no start time moves by
    ``tol_s``: a leg's time changes with its start by ∂τ/∂t ~ 1e-3 here, so
    a few passes, where the leg-by-leg sweep prices one leg per call.
    """
    xy = np.asarray(xy, dtype=float)
    x0, y0, x1, y1 = xy[:-1, 0], xy[:-1, 1], xy[1:, 0], xy[1:, 1]
    if start is None:
        start = departure + np.concatenate(([0.0], np.cumsum(np.hypot(x1 - x0, y1 - y0) /
                                                             v)[:-1]))
    for _ in range(iterations):
        q = pricing.price(x0, y0, x1, y1, v, start)
        new = departure + np.concatenate(([0.0], np.cumsum(q[0])[:-1]))
        with np.errstate(invalid='ignore'):
            moved = np.abs(new - start)
        start = new
        if not np.all(np.isfinite(new)) or np.max(moved) < tol_s:
            break
    q = pricing.price(x0, y0, x1, y1, v, start)
    return q + (start,)


def timed_dynamic_programme(pricing, frame, offsets, speeds, departure, horizon_s,
                            bucket_s, sample_s, center=None):
    """
    Return a function RTA → (eta per stage, speed per leg, met): :func:`timed_table`'s paths.

    ``met`` False where no label arrives by the RTA: the earliest label's path.
    """
    table = timed_table(pricing, frame, offsets, speeds, departure, horizon_s, bucket_s,
                        sample_s, center)
    return lambda required_s: timed_best(table, required_s, departure)


def timed_table(pricing, frame, offsets, speeds, departure, horizon_s, bucket_s, sample_s,
                center=None):
    """
    Return (fuel, time, parents, eta, speeds): the DP's last stage and its back pointers.

    Least fuel over position, time and speed levels: fuel and time (n_b,) of
    the goal's labels, parents (stages, offsets, n_b, 3) (source label,
    step, level), the stations' offsets (stages + 1, offsets) and the speed
    levels, as :func:`timed_best` reads them (and ``--cache`` keeps them).

    ``center`` (per stage, 0 at both ends; default 0) moves every stage's
    offsets laterally: a band around an earlier path.
    States: stage, lateral offset, arrival time in buckets of ``bucket_s``
    (each keeps its least-fuel label and that label's exact time); an edge
    (offset step of up to 3, a speed level) is priced leaving at times every
    ``sample_s`` and interpolated linearly between.  The least fuel
    arriving by the RTA is then the best bucket at or before it.
    """
    n = frame.xi.size - 1
    m = offsets.size
    steps = np.arange(-3, 4)
    n_t = int(math.ceil(horizon_s / sample_s)) + 1
    starts = departure + sample_s * np.arange(n_t)
    j = np.arange(m)[:, None]
    kk = j + steps[None, :]
    valid = (kk >= 0) & (kk < m)
    kk = np.clip(kk, 0, m - 1)
    n_b = int(math.ceil(horizon_s / bucket_s)) + 1
    middle = m // 2
    center = np.zeros(n + 1) if center is None else np.asarray(center, dtype=float)
    fuel = np.full((m, n_b), np.inf)
    when = np.full((m, n_b), np.inf)
    fuel[middle, 0], when[middle, 0] = 0.0, departure
    parents = []
    for i in range(n):
        x0, y0 = frame.xy(frame.xi[i], center[i] + offsets[j] + 0.0 * kk)
        x1, y1 = frame.xy(frame.xi[i + 1], center[i + 1] + offsets[kk])
        shape = (n_t, m, steps.size, speeds.size)
        args = [np.broadcast_to(a[None, :, :, None], shape) for a in
                (np.broadcast_to(x0, kk.shape), np.broadcast_to(y0, kk.shape), x1, y1)]
        v = np.broadcast_to(speeds[None, None, None, :], shape)
        t0 = np.broadcast_to(starts[:, None, None, None], shape)
        t_e, f_e, pmax, pmin, fine = pricing.price(*args, v, t0)
        ok = fine & valid[None, :, :, None] & (pmax <= pricing.perf.mcr_kw) & \
            (pmin >= pricing.p_lo)
        t_e = np.where(ok, t_e, np.inf)
        f_e = np.where(ok, f_e, np.inf)
        src_j, src_b = np.nonzero(np.isfinite(fuel))
        tl = when[src_j, src_b]
        pos = np.clip((tl - departure) / sample_s, 0.0, n_t - 1.0 - 1e-9)
        a = pos.astype(int)
        wgt = (pos - a)[:, None, None]
        dt = _between(t_e[a, src_j], t_e[a + 1, src_j], wgt)             # (labels, 7, K)
        df = _between(f_e[a, src_j], f_e[a + 1, src_j], wgt)
        arrive = tl[:, None, None] + dt
        total = fuel[src_j, src_b][:, None, None] + df
        to_j = np.broadcast_to(kk[src_j][:, :, None], arrive.shape)
        bucket = np.floor((arrive - departure) / bucket_s)
        keep = np.isfinite(total) & (bucket < n_b)
        lab = np.broadcast_to(np.arange(src_j.size)[:, None, None], arrive.shape)[keep]
        st = np.broadcast_to(np.arange(steps.size)[None, :, None], arrive.shape)[keep]
        lv = np.broadcast_to(np.arange(speeds.size)[None, None, :], arrive.shape)[keep]
        target = to_j[keep] * n_b + bucket[keep].astype(int)
        order = np.lexsort((total[keep], target))
        first = np.r_[True, target[order][1:] != target[order][:-1]]
        pick = order[first]
        fuel = np.full((m, n_b), np.inf)
        when = np.full((m, n_b), np.inf)
        fuel.flat[target[pick]] = total[keep][pick]
        when.flat[target[pick]] = arrive[keep][pick]
        parent = np.full((m, n_b, 3), -1, dtype=np.int64)
        parent.reshape(-1, 3)[target[pick]] = np.column_stack(
            (src_j[lab[pick]] * n_b + src_b[lab[pick]], st[pick], lv[pick]))
        parents.append(parent)

    return (fuel[middle], when[middle], np.stack(parents).astype(np.int32),
            center[:, None] + offsets[None, :], np.asarray(speeds, dtype=float))


def _between(lower, upper, wgt):
    """
    Return ``(1 - wgt)·lower + wgt·upper``, a leg's price between two sample times.

    A leg infeasible at either sample (``inf``) is infeasible between them, but
    at a weight of 0 the price is the lower sample's alone: ``0·inf`` would
    make it NaN and drop a leg feasible at that very time.
    """
    with np.errstate(invalid='ignore'):
        mixed = (1.0 - wgt) * lower + wgt * upper
    return np.where(wgt == 0.0, lower, mixed)


def timed_best(table, required_s, departure):
    """Return (eta per stage, speed per leg, met): the least-fuel path of a table by the RTA."""
    fuel, when, parents, stations, speeds = table
    n, m, n_b = parents.shape[:3]
    last = np.where(when <= departure + required_s, fuel, np.inf)
    b = int(np.argmin(last))
    met = bool(np.isfinite(last[b]))
    if not met:
        b = int(np.argmin(when))                    # cannot be met: the earliest
    middle = m // 2
    path, levels = [middle], []
    state = middle * n_b + b
    for i in range(n - 1, -1, -1):
        src, _, lv = parents[i].reshape(-1, 3)[state]
        levels.append(lv)
        state = int(src)
        path.append(state // n_b)
    path = np.array(path[::-1])
    return stations[np.arange(n + 1), path], speeds[np.array(levels[::-1])], met


def refine(pricing, frame, eta, required_s, departure, start, goal, perf, args, horizon_s):
    """
    Return (frame, eta, v, met): a second DP in a band around the first one's path, finer.

    Stages every ``--u2-stage-nm``, offsets every ``--u2-offset-nm`` within
    ``--u2-width-nm`` of the first path (interpolated along the chord),
    ``--u2-levels`` speed levels, time buckets of ``--u2-bucket-h`` and edges
    priced leaving every ``--u2-sample-h``; least fuel arriving by the RTA.
    """
    fine = Frame(start, goal, int(round(frame.length / (args.u2_stage_nm * NM))))
    center = np.interp(fine.xi, frame.xi, eta)
    offsets = np.arange(-args.u2_width_nm, args.u2_width_nm + 1e-9, args.u2_offset_nm) * NM
    speeds = np.linspace(perf.min_speed_ms, perf.max_speed_ms, args.u2_levels)
    best = timed_dynamic_programme(pricing, fine, offsets, speeds, departure, horizon_s,
                                   args.u2_bucket_h * 3600.0, args.u2_sample_h * 3600.0,
                                   center=center)
    eta2, v2, met = best(required_s)
    return fine, eta2, v2, met


def golden_minimum(fun, lo, hi, iterations=44):
    """
    Return the minimisers of unimodal ``fun`` on [lo, hi], elementwise (golden section).

    ``fun`` maps an array of trial points (one per element) to their values;
    each iteration keeps the sub-interval holding the lower of its two
    interior points, shrinking it by 0.618 (44 iterations: 6e-10 of it).
    """
    g = 0.5 * (math.sqrt(5.0) - 1.0)
    a, b = np.array(lo, dtype=float), np.array(hi, dtype=float)
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = fun(c), fun(d)
    for _ in range(iterations):
        left = fc <= fd                               # the minimum lies in [a, d]
        a, b = np.where(left, a, c), np.where(left, d, b)
        c, d = np.where(left, b - g * (b - a), d), np.where(left, c, a + g * (b - a))
        f_new = fun(np.where(left, c, d))
        fc, fd = np.where(left, f_new, fd), np.where(left, fc, f_new)
    return 0.5 * (a + b)


def speed_schedule(pricing, xy, required_s, departure, sweeps=12, tol_ms=1e-5,
                   fd_t_s=60.0, weight=1e3, lam0=None, v0=None):
    """
    Return (speeds, fuel, time, λ): the least-fuel water speeds of a fixed route for the RTA.

    Equal marginal fuel per time: every leg's speed minimises its
    F_k(V) + μ_k·τ_k(V) (golden section on the ship's speed range, the node
    powers held within [least load, MCR] by an exact penalty of ``weight`` +
    |μ_k|·τ_k/MCR kg per kW outside: the minimum sits on the limit where it
    binds, however large the price of time), where
    μ_k = λ + A_{k+1} and A_k = ∂(F_k + λτ_k)/∂t_k + A_{k+1}·(1 + ∂τ_k/∂t_k)
    (A_n = 0) is what a later arrival at leg k's start costs downstream in a
    sea changing in time (∂/∂t by forward differences of ``fd_t_s``); in a
    static sea μ_k = λ, the condition dF_k/dτ_k = −λ on every leg.  Legs
    leave at the earlier legs' times, the sweep repeated until no speed moves
    by ``tol_ms``; λ ≥ 0 by Brent's method (on log λ) so that the arrival
    meets the RTA, the early side kept, bracketed from ``lam0`` and ``v0``
    (a nearby route's answer) by steps of 10 % when given, else from
    2F/T (F ∝ T⁻²) by factors of 4.  An RTA that even the greatest
    speeds cannot meet gets them (the time then exceeds it).
    """
    xy = np.asarray(xy, dtype=float)
    x0, y0, x1, y1 = xy[:-1, 0], xy[:-1, 1], xy[1:, 0], xy[1:, 1]
    n = x0.size
    perf = pricing.perf
    lo = np.full(n, perf.min_speed_ms)
    hi = np.full(n, perf.max_speed_ms)

    state = {'start': None}

    def voyage(v):
        q = timed_voyage(pricing, xy, v, departure, state['start'])
        if np.all(np.isfinite(q[-1])):
            state['start'] = q[-1]
        return q[0], q[1], q[-1]

    def solve(lam, v):
        for _ in range(sweeps):
            _, _, start = voyage(v)
            q0 = pricing.price(x0, y0, x1, y1, v, start)
            q1 = pricing.price(x0, y0, x1, y1, v, start + fd_t_s)
            with np.errstate(invalid='ignore'):       # a leg not sailable: no slope
                dtau = np.nan_to_num((q1[0] - q0[0]) / fd_t_s, nan=0.0, posinf=0.0,
                                     neginf=0.0)
                dcost = np.nan_to_num((q1[1] - q0[1]) / fd_t_s, nan=0.0, posinf=0.0,
                                      neginf=0.0) + lam * dtau
            downstream = np.zeros(n + 1)
            for k in range(n - 1, -1, -1):
                downstream[k] = dcost[k] + downstream[k + 1] * (1.0 + dtau[k])
            mu = lam + downstream[1:]

            def cost(s):
                t, f, pmax, pmin = pricing.price(x0, y0, x1, y1, s, start)[:4]
                with np.errstate(invalid='ignore'):
                    value = f + mu * t
                outside = np.maximum(pmax - perf.mcr_kw, 0.0) + \
                    np.maximum(pricing.p_lo - pmin, 0.0)
                # μτ falls by ~μτ/V per m/s, P rises by ~3P/V: beyond μτ/(3·MCR)
                # kg per kW the penalty holds at any price of time.
                with np.errstate(invalid='ignore'):
                    w = weight + np.abs(mu) * np.where(np.isfinite(t), t, 0.0) / perf.mcr_kw
                return np.where(np.isfinite(value), value + w * outside, np.inf)

            new = golden_minimum(cost, lo, hi)
            moved = np.max(np.abs(new - v))
            v = new
            if moved < tol_ms:
                break
        tau, fuel, _ = voyage(v)
        return v, float(tau.sum()), float(fuel.sum())

    if lam0 is None or not lam0 > 0.0:
        v, t, f = solve(0.0, np.full(n, pricing.perf.min_speed_ms))
        if t <= required_s:
            return v, f, t, 0.0
        lam, factor = 2.0 * f / t, 4.0          # F ∝ T⁻²: −dF/dT = 2F/T
    else:
        lam, factor, v = lam0, 1.1, np.asarray(v0, dtype=float)
    bracket = [None, None]              # (log λ late, log λ early)
    best = None
    while bracket[0] is None or bracket[1] is None:
        v, t, f = solve(lam, v)
        if t <= required_s:
            best = (v, f, t, lam)
            bracket[1] = math.log(lam)
            lam /= factor
        else:
            bracket[0] = math.log(lam)
            lam *= factor
        if lam > 1e6:
            return v, f, t, lam         # not attainable: the greatest speeds
    state.update(v=v, best=best)

    def excess(log_lam):
        lam = math.exp(log_lam)
        w, t, f = solve(lam, state['v'])
        state['v'] = w
        if t <= required_s and f < state['best'][1]:
            state['best'] = (w, f, t, lam)
        return t - required_s

    if bracket[0] < bracket[1]:
        try:
            brentq(excess, bracket[0], bracket[1], xtol=1e-6, rtol=1e-12, maxiter=60,
                   disp=False)
        except ValueError:      # an end re-solved from other speeds crossed the RTA
            pass                # (the sweeps' 1e-5 m/s): that end is on the root
    return state['best']


def voyage_gradients(pricing, frame, eta, v, departure, fd_eta_m=50.0, fd_v_ms=1e-5,
                     fd_t_s=60.0, start=None):
    """
    Return ((T, F), pmax, pmin) and their derivatives by z = (interior η, every V).

    Every leg leaves at the sum of the earlier legs' times (the sea changes).
    One batched pricing of every leg at its own start: the point, then its
    start offset, end offset, speed and start time moved each way
    (central differences), assembled by the chain rule through the start times
    (t_{k+1} = t_k + τ_k, so dt_{k+1}/dz = dt_k/dz + ∂τ_k/∂z + ∂τ_k/∂t · dt_k/dz):
    the cost of two voyages, not one per variable.  Derivatives (T, F: (2,
    nvar); pmax, pmin: (n, nvar)) are per metre of offset and per m/s.
    """
    n = v.size
    perf = pricing.perf
    nvar = 2 * n - 1
    rows = np.arange(n)
    x, y = frame.xy(frame.xi, eta)
    tau, fuel, pmax, pmin, _, start = timed_voyage(pricing, np.column_stack((x, y)), v,
                                                   departure, start)
    # Central differences (a forward one's bias, h/2 of the curvature, holds a
    # straightened route ~h off its line): the point, then ± start offset, ± end
    # offset, ± speed (one-sided at the range's ends) and ± start time.
    v_up = np.minimum(v + fd_v_ms, perf.max_speed_ms)      # one-sided at a bound
    v_down = np.maximum(v - fd_v_ms, perf.min_speed_ms)
    e0 = np.tile(eta[:-1], (9, 1))
    e1 = np.tile(eta[1:], (9, 1))
    e0[1] += fd_eta_m
    e0[2] -= fd_eta_m
    e1[3] += fd_eta_m
    e1[4] -= fd_eta_m
    vv = np.tile(v, (9, 1))
    vv[5] = v_up
    vv[6] = v_down
    t0 = np.tile(start, (9, 1))
    t0[7] += fd_t_s
    t0[8] -= fd_t_s
    x0, y0 = frame.xy(frame.xi[:-1], e0)
    x1, y1 = frame.xy(frame.xi[1:], e1)
    priced = pricing.price(x0, y0, x1, y1, vv, t0)
    q = np.array(priced[:4])                                        # (4, 9, n)
    fine = np.asarray(priced[4], dtype=bool)                        # (9, n)
    up = np.stack([np.full(n, fd_eta_m), np.full(n, fd_eta_m), v_up - v, np.full(n, fd_t_s)])
    down = np.stack([np.full(n, fd_eta_m), np.full(n, fd_eta_m), v - v_down,
                     np.full(n, fd_t_s)])
    # A side that puts the leg on land or outside the fields (a route pressed
    # against a coast) leaves the one-sided difference of the other: a zero
    # there would give the station only its other leg's slope, of either sign.
    f_up, f_down = fine[1::2] & fine[0], fine[2::2] & fine[0]
    with np.errstate(invalid='ignore', divide='ignore'):
        central = (q[:, 1::2] - q[:, 2::2]) / (up + down)[None]
        forward = (q[:, 1::2] - q[:, :1]) / up[None]
        backward = (q[:, :1] - q[:, 2::2]) / down[None]
        d = np.where(f_up & f_down, central,
                     np.where(f_up, forward, np.where(f_down, backward, 0.0)))
    d = np.nan_to_num(d, nan=0.0, posinf=0.0, neginf=0.0)
    jac = np.zeros((4, n, nvar))            # by z: start offset z_{k-1}, end z_k, V_k
    jac[:, rows[1:], rows[1:] - 1] = d[:, 0, 1:]
    jac[:, rows[:-1], rows[:-1]] = d[:, 1, :-1]
    jac[:, rows, n - 1 + rows] = d[:, 2]
    dt = np.zeros(nvar)                     # d(start time)/dz
    for k in range(n):
        jac[:, k] += d[:, 3, k][:, None] * dt[None, :]
        dt = dt + jac[0, k]
    return ((np.array([tau.sum(), fuel.sum()]), pmax, pmin),
            (np.stack([jac[0].sum(axis=0), jac[1].sum(axis=0)]), jac[2], jac[3]), start)


def sailable_moves(pricing, frame, eta, v, departure, reach_m, halvings=8):
    """
    Return (down, up) per interior station: how far its offset alone may move each way.

    The largest of ``reach_m`` halved down to 1/2^``halvings`` of it (16 n mi:
    116 m) for which both legs at the station stay sailable (on no land, in
    the fields: the reference's pricing at their present start times), 0
    where even the least does not.
    """
    x, y = frame.xy(frame.xi, eta)
    start = timed_voyage(pricing, np.column_stack((x, y)), v, departure)[-1]
    out = []
    for sign in (-1.0, 1.0):
        allowed = np.zeros(eta.size - 2)
        for step in reach_m / 2.0 ** np.arange(halvings, -1, -1):
            moved = eta.copy()
            moved[1:-1] += sign * step
            e0, e1 = np.stack((eta[:-1], moved[:-1])), np.stack((moved[1:], eta[1:]))
            x0, y0 = frame.xy(frame.xi[:-1], e0)
            x1, y1 = frame.xy(frame.xi[1:], e1)
            fine = pricing.price(x0, y0, x1, y1, np.broadcast_to(v, e0.shape),
                                 np.broadcast_to(start, e0.shape))[4]
            # Interior station i + 1's legs: i (its end moved, row 0) and i + 1 (its
            # start moved, row 1).
            ok = fine[0, :-1] & fine[1, 1:]
            allowed = np.where(ok & (allowed == step / 2.0) |
                               ok & (step == reach_m / 2.0 ** halvings), step, allowed)
        out.append(allowed)
    return out[0], out[1]


def route_polish(pricing, frame, eta0, v0, lam, departure, maxiter=200, weight=1e3,
                 reach_m=16.0 * NM, restarts=8, rtol=1e-9):
    """
    Return (eta, v): L-BFGS-B on the offsets and speeds minimising fuel + λ·time.

    The RTA enters only through its price λ (from :func:`speed_schedule`);
    the speeds are bounded by the ship's range, the node powers held within
    [least load, MCR] by a quadratic penalty (``weight`` per (ΔP/MCR)²,
    relative to the starting fuel) — the speeds of the polished route are
    then scheduled again exactly.  Each offset is bounded to the moves that
    keep its legs sailable (:func:`sailable_moves`, within ``reach_m``): a
    route pressed against a coast would otherwise end L-BFGS-B's first line
    search on land; a leg on land or outside the fields still makes the
    objective large (its line search steps back).  L-BFGS-B is restarted
    from the best point so far, its bounds found again there, up to
    ``restarts`` times, until it lowers the objective by less than ``rtol``
    (relative).
    """
    n = v0.size
    perf = pricing.perf
    scale_eta, scale_v = 100.0 * NM, KN
    x, y = frame.xy(frame.xi, eta0)
    tau, fuel = timed_voyage(pricing, np.column_stack((x, y)), v0, departure)[:2]
    norm = float(fuel.sum() + lam * tau.sum())
    scale = np.concatenate((np.full(n - 1, scale_eta), np.full(n, scale_v)))

    def unpack(z):
        return np.concatenate(([0.0], z[:n - 1] * scale_eta, [0.0])), z[n - 1:] * scale_v

    near = {'start': None}
    best = {'value': np.inf, 'z': None}

    def objective(z):
        eta, v = unpack(z)
        (tf, pmax, pmin), (dtf, dpmax, dpmin), start = voyage_gradients(
            pricing, frame, eta, v, departure, start=near['start'])
        if not np.all(np.isfinite(tf)):
            return 1e3, np.zeros(z.size)
        near['start'] = start
        over = np.maximum(pmax - perf.mcr_kw, 0.0) / perf.mcr_kw
        under = np.maximum(pricing.p_lo - pmin, 0.0) / perf.mcr_kw
        value = (tf[1] + lam * tf[0]) / norm + weight * (over @ over + under @ under)
        grad = (dtf[1] + lam * dtf[0]) / norm + 2.0 * weight / perf.mcr_kw * (
            over @ dpmax - under @ dpmin)
        if value < best['value']:
            best.update(value=value, z=z.copy())
        return value, grad * scale

    objective(np.concatenate((eta0[1:-1] / scale_eta, v0 / scale_v)))
    if best['z'] is None:                   # not sailable as given: nothing to polish
        return eta0, v0
    for _ in range(restarts):
        # The best point evaluated, not L-BFGS-B's last: a line search that
        # ends on land (1e3) or fails on a kink still leaves what it found.
        before = best['value']
        eta, v = unpack(best['z'])
        low, high = sailable_moves(pricing, frame, eta, v, departure, reach_m)
        bounds = [((eta[i + 1] - low[i]) / scale_eta, (eta[i + 1] + high[i]) / scale_eta)
                  for i in range(n - 1)] + [(perf.min_speed_ms / scale_v,
                                             perf.max_speed_ms / scale_v)] * n
        minimize(objective, best['z'], jac=True, method='L-BFGS-B', bounds=bounds,
                 options={'maxiter': maxiter, 'ftol': 1e-14, 'gtol': 1e-10})
        if before - best['value'] < rtol:
            break
    return unpack(best['z'])


def timed_reference(pricing, frame, eta, required_s, departure, rounds=4, tol=1e-6,
                    maxiter=200):
    """
    Return (eta, v, fuel, time): the reference's polish of a DP path for the RTA.

    Alternately: the speeds of the route (:func:`speed_schedule`, exact for
    the RTA, giving its price λ), then the route and speeds at that λ
    (:func:`route_polish`), until the fuel moves by less than ``tol``
    (relative) or ``rounds`` are done; the last speeds are scheduled.
    """
    x, y = frame.xy(frame.xi, eta)
    v, fuel, t, lam = speed_schedule(pricing, np.column_stack((x, y)), required_s, departure)
    for _ in range(rounds):
        eta_new, v_new = route_polish(pricing, frame, eta, v, lam, departure, maxiter)
        x, y = frame.xy(frame.xi, eta_new)
        v_new, fuel_new, t_new, lam_new = speed_schedule(
            pricing, np.column_stack((x, y)), required_s, departure,
            lam0=lam if t <= required_s else None, v0=v_new)
        better = t_new < t if t > required_s else (t_new <= required_s and fuel_new < fuel)
        if not better:
            break
        done = fuel - fuel_new < tol * fuel
        eta, v, fuel, t, lam = eta_new, v_new, fuel_new, t_new, lam_new
        if done:
            break
    x, y = frame.xy(frame.xi, eta)              # priced leg by leg, as the planner's route
    tau, fuel = pricing.voyage(x[None, :], y[None, :], v[None, :], departure)[:2]
    return eta, v, float(fuel.sum()), float(tau.sum())


class StaticLegs:
    """
    A static :class:`Pricing` behind :class:`TimedPricing`'s interface (the start time unused).

    So that the reference's fastest route, speed schedule and polish for an
    RTA (:func:`fastest_reference`) serve Hamilton's static sea too.
    """

    land = None

    def __init__(self, pricing):
        self.pricing, self.perf, self.p_lo = pricing, pricing.perf, pricing.p_lo

    def price(self, x0, y0, x1, y1, v, t0):
        """Return (time, fuel, max power, min power, ok) of legs (arrays (...)), t0 unused."""
        x0, y0, x1, y1, v, t0 = (np.asarray(a, dtype=float) for a in
                                 np.broadcast_arrays(x0, y0, x1, y1, v, t0))
        length, hs, rel = self.pricing.sea(x0, y0, x1, y1)
        fine = np.isfinite(hs).all(-1) & np.isfinite(t0) & np.isfinite(v)
        safe_v = np.where(fine, v, self.perf.min_speed_ms)
        t, f, pmax, pmin = self.pricing.price(length, np.where(np.isfinite(hs), hs, 0.0), rel,
                                              safe_v)
        return np.where(fine, t, np.inf), np.where(fine, f, np.inf), pmax, pmin, fine

    voyage = TimedPricing.voyage


def greatest_speeds(pricing, x0, y0, x1, y1, t0, rtol=1e-11, iterations=80):
    """
    Return each leg's greatest water speed (...): no node above the MCR, within the ship's range.

    The root of g(V) = max node power − MCR of a leg leaving at ``t0`` (the
    power at every node rises with the speed) by regula falsi (Illinois) on
    a bracket whose low end is always within the MCR (returned), until g
    there is within ``rtol`` of the MCR or the bracket within 1e-12 m/s;
    the ship's greatest speed where even it stays within the MCR; NaN where
    no speed in the range is sailable within it (land, outside the fields,
    the MCR at the least speed).
    """
    perf = pricing.perf
    shape = np.broadcast(x0, y0, x1, y1, t0).shape

    def excess(v):
        _, _, pmax, _, fine = pricing.price(x0, y0, x1, y1, v, t0)
        return np.where(np.asarray(fine, dtype=bool), pmax - perf.mcr_kw, np.nan)

    a, b = np.full(shape, perf.min_speed_ms), np.full(shape, perf.max_speed_ms)
    gb = excess(b)
    top = gb <= 0.0
    if top.all():
        return b
    ga = excess(a)
    sailable = ga <= 0.0
    work = sailable & ~top & np.isfinite(gb)
    ga, gb = np.where(work, ga, -1.0), np.where(work, gb, 1.0)
    side = np.zeros(shape, dtype=int)
    for _ in range(iterations):
        done = ~work | (-ga <= rtol * perf.mcr_kw) | (b - a <= 1e-12)
        if done.all():
            break
        c = np.where(done, a, b - gb * (b - a) / (gb - ga))
        c = np.clip(c, a, b)
        gc = excess(c)
        gc = np.where(np.isfinite(gc), gc, 1.0)       # not sailable there: above the root
        low = (gc <= 0.0) & ~done
        high = (gc > 0.0) & ~done
        # Illinois: an end kept twice running has its value halved.
        gb = np.where(low & (side == -1), 0.5 * gb, gb)
        ga = np.where(high & (side == 1), 0.5 * ga, ga)
        a, ga = np.where(low, c, a), np.where(low, gc, ga)
        b, gb = np.where(high, c, b), np.where(high, gc, gb)
        side = np.where(low, -1, np.where(high, 1, side))
    return np.where(top, perf.max_speed_ms, np.where(sailable, a, np.nan))


def fastest_legs(pricing, x0, y0, x1, y1, t0):
    """Return (time, speed) of legs leaving at ``t0`` at their greatest speeds (∞ where none)."""
    v = greatest_speeds(pricing, x0, y0, x1, y1, t0)
    none = np.isnan(v)
    t0 = np.where(none, np.inf, t0)
    tau = pricing.price(x0, y0, x1, y1, np.where(none, pricing.perf.min_speed_ms, v), t0)[0]
    return np.where(none, np.inf, tau), v


def fastest_voyage(pricing, xy, departure, start=None, tol_s=1e-4, iterations=60):
    """
    Return (time per leg, speed per leg, start per leg): a polyline sailed at its greatest speeds.

    Every leg leaves at the sum of the earlier legs' times at its greatest
    speed there (:func:`greatest_speeds`): a fixed point on all the start
    times at once, from ``start`` or the legs at the ship's greatest speed,
    until none moves by ``tol_s``.
    """
    xy = np.asarray(xy, dtype=float)
    x0, y0, x1, y1 = xy[:-1, 0], xy[:-1, 1], xy[1:, 0], xy[1:, 1]
    if start is None:
        start = departure + np.concatenate(
            ([0.0], np.cumsum(np.hypot(x1 - x0, y1 - y0) / pricing.perf.max_speed_ms)[:-1]))
    for _ in range(iterations):
        tau, v = fastest_legs(pricing, x0, y0, x1, y1, start)
        new = departure + np.concatenate(([0.0], np.cumsum(tau)[:-1]))
        with np.errstate(invalid='ignore'):
            moved = np.abs(new - start)
        start = new
        if not np.all(np.isfinite(new)) or np.max(moved) < tol_s:
            break
    tau, v = fastest_legs(pricing, x0, y0, x1, y1, start)
    return tau, v, start


def fastest_programme(pricing, frame, offsets, departure, center=None):
    """
    Return (eta per stage, speed per leg, time): the earliest arrival over position.

    The same stations as :func:`timed_dynamic_programme` (``center`` moves
    them laterally; steps of up to 3 offsets a stage); every edge sailed at
    its greatest speed (:func:`greatest_speeds`) leaving at its start's
    earliest time, which is exact where a later start never arrives earlier
    (first in, first out): each state keeps only its earliest arrival.
    """
    n = frame.xi.size - 1
    m = offsets.size
    steps = np.arange(-3, 4)
    center = np.zeros(n + 1) if center is None else np.asarray(center, dtype=float)
    j = np.arange(m)[:, None]
    kk = j + steps[None, :]
    valid = (kk >= 0) & (kk < m)
    kk = np.clip(kk, 0, m - 1)
    when = np.full(m, np.inf)
    when[m // 2] = departure
    parents, speeds = [], []
    for i in range(n):
        x0, y0 = frame.xy(frame.xi[i], center[i] + offsets[j] + 0.0 * kk)
        x1, y1 = frame.xy(frame.xi[i + 1], center[i + 1] + offsets[kk])
        t0 = np.where(valid, when[:, None], np.inf)
        tau, v = fastest_legs(pricing, x0, y0, x1, y1, t0)
        arrive = np.where(valid & np.isfinite(tau), t0 + tau, np.inf).ravel()
        target = kk.ravel()
        order = np.lexsort((arrive, target))
        first = np.r_[True, target[order][1:] != target[order][:-1]]
        pick = order[first]
        when = np.full(m, np.inf)
        when[target[pick]] = arrive[pick]
        parent = np.full(m, -1)
        parent[target[pick]] = pick // steps.size
        speed = np.full(m, np.nan)
        speed[target[pick]] = v.ravel()[pick]
        parents.append(parent)
        speeds.append(speed)
    path, levels = [m // 2], []
    for i in range(n - 1, -1, -1):
        levels.append(speeds[i][path[-1]])
        path.append(parents[i][path[-1]])
    return (center + offsets[np.array(path[::-1])], np.array(levels[::-1]),
            float(when[m // 2] - departure))


def fastest_gradients(pricing, frame, eta, departure, fd_eta_m=50.0, fd_t_s=60.0, start=None):
    """
    Return (T, dT/dz, speeds, start): the time at the greatest speeds and its gradient.

    z the interior offsets.  As :func:`voyage_gradients`: every leg priced at
    its own start, then with its start offset, end offset and start time
    moved each way (central differences; one-sided where a side is not
    sailable), each at its own greatest speed there, chained through the
    start times.
    """
    n = eta.size - 1
    x, y = frame.xy(frame.xi, eta)
    tau, v, start = fastest_voyage(pricing, np.column_stack((x, y)), departure, start)
    e0 = np.tile(eta[:-1], (7, 1))
    e1 = np.tile(eta[1:], (7, 1))
    e0[1] += fd_eta_m
    e0[2] -= fd_eta_m
    e1[3] += fd_eta_m
    e1[4] -= fd_eta_m
    t0 = np.tile(start, (7, 1))
    t0[5] += fd_t_s
    t0[6] -= fd_t_s
    x0, y0 = frame.xy(frame.xi[:-1], e0)
    x1, y1 = frame.xy(frame.xi[1:], e1)
    q = fastest_legs(pricing, x0, y0, x1, y1, t0)[0]
    fine = np.isfinite(q)
    h = np.array([fd_eta_m, fd_eta_m, fd_t_s])[:, None]
    f_up, f_down = fine[1::2] & fine[0], fine[2::2] & fine[0]
    with np.errstate(invalid='ignore'):
        d = np.where(f_up & f_down, (q[1::2] - q[2::2]) / (2.0 * h),
                     np.where(f_up, (q[1::2] - q[:1]) / h,
                              np.where(f_down, (q[:1] - q[2::2]) / h, 0.0)))
    d = np.nan_to_num(d, nan=0.0, posinf=0.0, neginf=0.0)
    grad = np.zeros(n - 1)
    dt = np.zeros(n - 1)                        # d(start of leg k)/dz
    for k in range(n):
        row = d[2, k] * dt
        if k > 0:
            row[k - 1] += d[0, k]
        if k < n - 1:
            row[k] += d[1, k]
        grad += row
        dt = dt + row
    return float(tau.sum()), grad, v, start


def fastest_polish(pricing, frame, eta0, departure, maxiter=200, reach_m=16.0 * NM,
                   restarts=8, rtol=1e-10):
    """
    Return (eta, v, time): L-BFGS-B on the interior offsets, least time at the greatest speeds.

    The reference's own minimum-time problem (no price, no penalty: every
    leg at its greatest speed, :func:`greatest_speeds`); offsets bounded to
    sailable moves (:func:`sailable_moves`), the best point evaluated kept
    and L-BFGS-B restarted there until it gains < ``rtol`` (relative).
    """
    scale_eta = 100.0 * NM
    near = {'start': None}
    best = {'value': np.inf, 'z': None, 'v': None}
    norm = fastest_gradients(pricing, frame, eta0, departure)[0]

    def unpack(z):
        return np.concatenate(([0.0], z * scale_eta, [0.0]))

    def objective(z):
        t, grad, v, start = fastest_gradients(pricing, frame, unpack(z), departure,
                                              start=near['start'])
        if not math.isfinite(t):
            return 1e3, np.zeros(z.size)
        near['start'] = start
        if t / norm < best['value']:
            best.update(value=t / norm, z=z.copy(), v=v)
        return t / norm, grad * scale_eta / norm

    objective(eta0[1:-1] / scale_eta)
    if best['z'] is None:
        return eta0, None, math.inf
    for _ in range(restarts):
        before = best['value']
        eta = unpack(best['z'])
        low, high = sailable_moves(pricing, frame, eta, best['v'], departure, reach_m)
        bounds = [((eta[i + 1] - low[i]) / scale_eta, (eta[i + 1] + high[i]) / scale_eta)
                  for i in range(eta.size - 2)]
        minimize(objective, best['z'], jac=True, method='L-BFGS-B', bounds=bounds,
                 options={'maxiter': maxiter, 'ftol': 1e-15, 'gtol': 1e-12})
        if before - best['value'] < rtol:
            break
    eta = unpack(best['z'])
    x, y = frame.xy(frame.xi, eta)
    tau, v, _ = fastest_voyage(pricing, np.column_stack((x, y)), departure)
    return eta, v, float(tau.sum())


def fastest_reference(pricing, frame, eta, required_s, departure, slack_rtol=1e-9):
    """
    Return (eta, v, fuel, time): the least fuel for the RTA from the reference's fastest route.

    :func:`timed_reference` started from ``eta`` (the reference's own
    fastest route, :func:`fastest_polish`); the greatest speeds themselves
    (full power on every leg where the MCR binds) where the RTA leaves them
    less than ``slack_rtol`` of it to slow down in, or where the speed
    schedule cannot come within the RTA although they do (λ beyond its
    bracket).
    """
    x, y = frame.xy(frame.xi, eta)
    tau, v, _ = fastest_voyage(pricing, np.column_stack((x, y)), departure)
    t, f = pricing.voyage(x[None, :], y[None, :], v[None, :], departure)[:2]
    fastest = (eta, v, float(f.sum()), float(t.sum()))
    if required_s - fastest[3] < slack_rtol * required_s:
        return fastest                  # no slack to slow down in: full power
    eta_r, v_r, fuel_r, time_r = timed_reference(pricing, frame, eta, required_s, departure)
    if time_r <= required_s or fastest[3] > required_s:
        return eta_r, v_r, fuel_r, time_r
    return fastest


class Cache:
    """
    The reference's results on disk (``--cache DIR``), keyed on every input that makes them.

    A result's key is the SHA-256 of its name, its own inputs (numbers
    exactly, arrays by their bytes, shape and type) and ``inputs`` (the
    files it prices — scenario, forecast files, ship —, this script's
    source and ship_routing's outside ``solve/`` and ``ros/``, the numpy,
    scipy and global-land-mask versions): any change recomputes it.
    ``directory`` None keeps nothing.
    """

    def __init__(self, directory, inputs):
        self.directory = directory
        self.inputs = inputs
        if directory is not None:
            os.makedirs(directory, exist_ok=True)

    def get(self, name, key, compute):
        """Return the tuple ``compute()`` for ``key``, from the disk when it is there."""
        if self.directory is None:
            return compute()
        text = json.dumps({'name': name, 'key': _plain(key), 'inputs': self.inputs},
                          sort_keys=True)
        path = os.path.join(self.directory, '%s-%s.npz'
                            % (name, hashlib.sha256(text.encode()).hexdigest()[:24]))
        if os.path.exists(path):
            with np.load(path) as data:
                return tuple(data['arr_%d' % i] for i in range(len(data.files)))
        out = tuple(np.asarray(a) for a in compute())
        temporary = path + '.%d.tmp.npz' % os.getpid()
        np.savez(temporary, *out)
        os.replace(temporary, path)
        return out


def _plain(value):
    """Return ``value`` as JSON-able text, numbers exact (float.hex), arrays by a digest."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in sorted(value.items())}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        a = np.ascontiguousarray(value)
        return 'array %s %s %s' % (a.dtype.str, a.shape, hashlib.sha256(a.tobytes()).hexdigest())
    if isinstance(value, (bool, np.bool_)) or value is None:
        return value
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value).hex()
    return str(value)


def _digest(path):
    with open(path, 'rb') as f:
        return hashlib.sha256(f.read()).hexdigest()


def cache_inputs(files):
    """Return the digests of ``files``, this script and ship_routing outside solve/ and ros/."""
    import ship_routing
    package = os.path.dirname(os.path.abspath(ship_routing.__file__))
    code = hashlib.sha256()
    for root, dirs, names in sorted(os.walk(package)):
        dirs[:] = sorted(d for d in dirs if root != package or d not in ('solve', 'ros'))
        for name in sorted(names):
            if name.endswith('.py'):
                path = os.path.join(root, name)
                code.update(os.path.relpath(path, package).encode() + _digest(path).encode())
    versions = {}
    for dist in ('numpy', 'scipy', 'global-land-mask'):
        try:
            versions[dist] = importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            versions[dist] = None
    return {'files': {os.path.basename(f): _digest(f) for f in files},
            'script': _digest(os.path.abspath(__file__)), 'ship_routing': code.hexdigest(),
            'versions': versions}


def planner_priced(pricing, route):
    """Return (fuel, time) of the planner's route and speeds by the reference's pricing."""
    xy = np.asarray(route.xy)
    length, hs, rel = pricing.sea(xy[:-1, 0], xy[:-1, 1], xy[1:, 0], xy[1:, 1])
    t, f, _, _ = pricing.price(length, hs, rel, np.asarray(route.water_speed_ms))
    return float(f.sum()), float(t.sum())


def timed_planner_priced(pricing, route, departure):
    """Return (fuel, time) of the planner's route and speeds by the timed reference."""
    xy = np.asarray(route.xy)
    t, f, _, _, _ = pricing.voyage(xy[None, :, 0], xy[None, :, 1],
                                   np.asarray(route.water_speed_ms)[None, :], departure)
    return float(f.sum()), float(t.sum())


def _fastest_warmed(plan, perf, factor):
    """
    Return the time-optimal plan at the MCR and its seconds, ``plan`` warmed first.

    A time plan, then the timed one; then a fuel plan at ``factor``·T0, which
    compiles kernels a time plan does not use (fuel_route's, the schedules'),
    so that no timed fuel plan pays for them on a fresh numba cache.
    """
    plan(Voyage(perf, 'time', wave_period_s=TP_S))            # warm-up (compilation, tables)
    fast, seconds = plan(Voyage(perf, 'time', wave_period_s=TP_S))
    plan(Voyage(perf, 'fuel', required_s=factor * fast.travel_time_s, wave_period_s=TP_S))
    return fast, seconds


def ushant(args, perf, cache_dir=None):
    """Print the Ushant–New York rows (module docstring)."""
    from ship_routing.files.scenario import load_scenario
    path = os.path.join(HERE, '..', 'examples', 'ushant_new_york.yaml')
    sc = load_scenario(path)
    settings = pipeline.Settings(spacing_m=sc.spacing_m, case=sc.case)
    dep = sc.departure_time_s
    forecast = os.path.join(HERE, '..', 'examples', 'forecast')
    cache = Cache(cache_dir, cache_inputs(
        [path, SHIP] + sorted(os.path.join(forecast, f) for f in os.listdir(forecast))))

    def plan(voyage):
        began = time.perf_counter()
        route = pipeline.plan(None, sc.waves, sc.start_xy, sc.goal_xy, settings,
                              currents=sc.currents, land=sc.land, departure_time_s=dep,
                              chart_scale=sc.chart_scale, voyage=voyage).route
        return route, time.perf_counter() - began

    began_all = time.perf_counter()
    fast, time_s = _fastest_warmed(plan, perf, max(args.u_factors))
    t0 = fast.travel_time_s
    pricing = TimedPricing(perf, sc.waves, sc.currents, sc.chart_scale, sc.land, args.nodes)
    start, goal = np.asarray(sc.start_xy), np.asarray(sc.goal_xy)
    coarse = Frame(start, goal, int(round(frame_len(start, goal) / (args.u_stage_nm * NM))))
    offsets = np.arange(-args.u_width_nm, args.u_width_nm + 1e-9, args.u_offset_nm) * NM
    speeds = np.linspace(perf.min_speed_ms, perf.max_speed_ms, args.levels)
    # Whole hours: the one DP serves every RTA up to it, whatever T0's last digits.
    horizon = 3600.0 * math.ceil((1.02 * max(args.u_factors) * t0 + 6 * 3600.0) / 3600.0)
    dp_key = {'nodes': args.nodes, 'stage': args.u_stage_nm, 'offset': args.u_offset_nm,
              'width': args.u_width_nm, 'levels': args.levels, 'bucket': args.bucket_h,
              'sample': args.sample_h, 'horizon': horizon, 'departure': dep}
    band_key = {'stage': args.u2_stage_nm, 'offset': args.u2_offset_nm,
                'width': args.u2_width_nm, 'levels': args.u2_levels,
                'bucket': args.u2_bucket_h, 'sample': args.u2_sample_h}
    seconds = {'dp': 0.0}

    def first_table():
        began = time.perf_counter()
        out = timed_table(pricing, coarse, offsets, speeds, dep, horizon,
                          args.bucket_h * 3600.0, args.sample_h * 3600.0)
        seconds['dp'] = time.perf_counter() - began
        return out

    table = []

    def first_path(required):
        if not table:
            table.append(cache.get('ushant-dp', dp_key, first_table))
        return timed_best(table[0], required, dep)

    def fastest():
        eta, _, _ = fastest_programme(pricing, coarse, offsets, dep)
        frame, eta = coarse, eta
        if args.u2_stage_nm > 0.0:
            frame = Frame(start, goal, int(round(coarse.length / (args.u2_stage_nm * NM))))
            band = np.arange(-args.u2_width_nm, args.u2_width_nm + 1e-9, args.u2_offset_nm) * NM
            eta, _, _ = fastest_programme(pricing, frame, band, dep,
                                          center=np.interp(frame.xi, coarse.xi, eta))
        if args.u_fast_stage_nm > 0.0:     # again, finer, in a band of ±10 n mi around it
            finer = Frame(start, goal, int(round(coarse.length / (args.u_fast_stage_nm * NM))))
            eta, _, _ = fastest_programme(pricing, finer, np.arange(-10.0, 10.1, 2.5) * NM,
                                          dep, center=np.interp(finer.xi, frame.xi, eta))
            frame = finer
        eta, v, t = fastest_polish(pricing, frame, eta, dep)
        return eta, v, t

    began = time.perf_counter()
    eta_f, v_f, t_f = cache.get('ushant-fastest', {'dp': dp_key, 'band': band_key,
                                                   'fast': args.u_fast_stage_nm}, fastest)
    fastest_s = time.perf_counter() - began
    fast_frame = Frame(start, goal, eta_f.size - 1)
    print("Ushant-New York (forecast files, coastline), %s, the forecast's Tp (%g s where "
          'none); time-optimal plan at MCR: T0 %.4f h, %.1f t fuel, %.2f s; the '
          "reference's fastest arrival %.4f h (T0 %+.1f s), %.0f s"
          % (perf.name, TP_S, t0 / 3600.0, fast.fuel_kg / 1000.0, time_s, float(t_f) / 3600.0,
             float(t_f) - t0, fastest_s))
    _header()
    for factor in args.u_factors:
        required = factor * t0
        # Alternately: a time-optimal plan, then the fuel plan (the machine is shared).
        _, time_s = plan(Voyage(perf, 'time', wave_period_s=TP_S))
        route, solve_s = plan(Voyage(perf, 'fuel', required_s=required, wave_period_s=TP_S))
        fuel_p, time_p = timed_planner_priced(pricing, route, dep)

        def band():
            eta, v, met = first_path(required)
            if args.u2_stage_nm > 0.0:
                eta, v, met = refine(pricing, coarse, eta, required, dep, start, goal, perf,
                                     args, horizon)[1:]
            return eta, v, met

        began = time.perf_counter()
        row_key = {'dp': dp_key, 'band': band_key, 'required': required}
        eta, v, met = cache.get('ushant-band', row_key, band)
        if met:
            frame = coarse if args.u2_stage_nm <= 0.0 else \
                Frame(start, goal, int(round(coarse.length / (args.u2_stage_nm * NM))))
            fuel_r, time_r = cache.get('ushant-polish', dict(row_key, eta=eta), lambda: (
                timed_reference(pricing, frame, eta, required, dep)[2:]))
            source = 'DP'
        else:
            # The levels cannot meet the RTA: from the reference's own fastest route.
            fuel_r, time_r = cache.get(
                'ushant-from-fastest', dict(row_key, fastest=eta_f), lambda: (
                    fastest_reference(pricing, fast_frame, eta_f, required, dep)[2:]))
            source = 'fastest'
        ref_s = time.perf_counter() - began
        _row(factor, required, route, fuel_p, time_p, float(fuel_r), float(time_r), solve_s,
             time_s, str(source), ref_s)
    print('reference DP %.0f s (0: from the cache); whole run %.0f s'
          % (seconds['dp'], time.perf_counter() - began_all))
    _footer()


def hamilton(args, perf, cache_dir=None):
    """Print the rows of Hamilton's storm sea (module docstring)."""
    cache = Cache(cache_dir, cache_inputs([SHIP]))
    sea = hamilton_sea.HamiltonSea(hmax_ft=args.hmax_ft)
    settings = pipeline.Settings(spacing_m=args.spacing_nm * NM)
    start, goal = hamilton_sea.START_XY, hamilton_sea.GOAL_XY

    def plan(voyage):
        began = time.perf_counter()
        route = pipeline.plan(None, sea, start, goal, settings, voyage=voyage).route
        return route, time.perf_counter() - began

    began_all = time.perf_counter()
    fast, fast_s = _fastest_warmed(plan, perf, max(args.factors))
    t0 = fast.travel_time_s
    pricing = Pricing(perf, sea, args.nodes)
    legs = StaticLegs(pricing)
    frame = Frame(start, goal, int(round(frame_len(start, goal) / (args.stage_nm * NM))))
    offsets = np.arange(-args.width_nm, args.width_nm + 1e-9, args.offset_nm) * NM
    speeds = np.linspace(perf.min_speed_ms, perf.max_speed_ms, args.levels)
    key = {'hmax': args.hmax_ft, 'nodes': args.nodes, 'stage': args.stage_nm,
           'offset': args.offset_nm, 'width': args.width_nm, 'levels': args.levels}
    fast_frame = Frame(start, goal, int(round(frame.length / (args.fast_stage_nm * NM))))

    def fastest():
        eta, _, _ = fastest_programme(legs, frame, offsets, 0.0)
        return fastest_polish(legs, fast_frame, np.interp(fast_frame.xi, frame.xi, eta), 0.0)

    began = time.perf_counter()
    eta_f, v_f, t_f = cache.get('hamilton-fastest', dict(key, fast=args.fast_stage_nm), fastest)
    fastest_s = time.perf_counter() - began
    print('Hamilton sea hmax %g ft, %s, Tp %g s; time-optimal plan at MCR: T0 %.4f h, %.1f t '
          "fuel, %.2f s; the reference's fastest arrival %.4f h (T0 %+.1f s), %.0f s"
          % (args.hmax_ft, perf.name, TP_S, t0 / 3600.0, fast.fuel_kg / 1000.0, fast_s,
             float(t_f) / 3600.0, float(t_f) - t0, fastest_s))
    _header()
    for factor in args.factors:
        required = factor * t0
        # Alternately, --repeat times: a time-optimal plan, then the fuel plan (the machine
        # is shared: the medians' ratio).
        pairs = []
        for _ in range(args.repeat):
            _, time_s = plan(Voyage(perf, 'time', wave_period_s=TP_S))
            route, solve_s = plan(Voyage(perf, 'fuel', required_s=required,
                                         wave_period_s=TP_S))
            pairs.append((time_s, solve_s))
        time_s, solve_s = np.median(pairs, axis=0)
        fuel_p, time_p = planner_priced(pricing, route)

        began = time.perf_counter()
        row_key = dict(key, required=required)
        eta, v, met = cache.get('hamilton-dp', row_key, lambda: dynamic_programme(
            pricing, frame, offsets, speeds, required))
        if met:
            fuel_r, time_r = cache.get('hamilton-polish', dict(row_key, eta=eta, v=v), lambda: (
                polish(pricing, frame, eta, v, required)[2:]))
            source = 'DP'
        else:
            # The levels cannot meet the RTA: from the reference's own fastest route.
            fuel_r, time_r = cache.get(
                'hamilton-from-fastest', dict(row_key, fastest=eta_f), lambda: (
                    fastest_reference(legs, fast_frame, eta_f, required, 0.0)[2:]))
            source = 'fastest'
        ref_s = time.perf_counter() - began
        _row(factor, required, route, fuel_p, time_p, float(fuel_r), float(time_r), solve_s,
             time_s, str(source), ref_s)
    print('whole run %.0f s' % (time.perf_counter() - began_all))
    _footer()


def _header():
    print('%-7s %9s %10s %10s %10s %8s %9s %9s %8s %6s %8s %7s'
          % ('RTA', 'RTA h', 'plan t', 'plan t*', 'ref t', 'diff %', 'plan h', 'ref h',
             'plan s', 'ratio', 'ref', 'ref s'))


def _row(factor, required, route, fuel_p, time_p, fuel_r, time_r, solve_s, time_s, source,
         ref_s):
    print('%-7s %9.3f %10.3f %10.3f %10.3f %+8.3f %9.4f %9.4f %8.2f %6.2f %8s %7.0f'
          % ('T0x%.2f' % factor, required / 3600.0, route.fuel_kg / 1000.0,
             fuel_p / 1000.0, fuel_r / 1000.0, 100.0 * (fuel_p / fuel_r - 1.0),
             time_p / 3600.0, time_r / 3600.0, solve_s, solve_s / time_s, source, ref_s))


def _footer():
    print("plan t: the planner's fuel; plan t*: its route and speeds priced by the reference; "
          'ref t: the reference (ref: from its DP, or from its own fastest route where the DP '
          'cannot meet the RTA); diff: plan t* against ref t; ratio: plan s / the '
          'time-optimal plan just before it (Hamilton: medians of --repeat pairs); ref s: the '
          'reference (0: from the cache)')


def main(argv=None):
    """Print the table (module docstring)."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--hmax-ft', type=float, default=20.0)
    parser.add_argument('--spacing-nm', type=float, default=60.0)
    parser.add_argument('--stage-nm', type=float, default=120.0)
    parser.add_argument('--offset-nm', type=float, default=40.0)
    parser.add_argument('--width-nm', type=float, default=800.0)
    parser.add_argument('--levels', type=int, default=12)
    parser.add_argument('--nodes', type=int, default=5)
    parser.add_argument('--factors', type=float, nargs='+', default=[1.0, 1.05, 1.1, 1.2, 1.3])
    parser.add_argument('--sea', choices=('hamilton', 'ushant', 'both'), default='both')
    parser.add_argument('--u-factors', type=float, nargs='+',
                        default=[1.0, 1.05, 1.1, 1.2, 1.3])
    parser.add_argument('--u-stage-nm', type=float, default=100.0)
    parser.add_argument('--u-offset-nm', type=float, default=25.0)
    parser.add_argument('--u-width-nm', type=float, default=500.0)
    parser.add_argument('--bucket-h', type=float, default=0.25)
    parser.add_argument('--sample-h', type=float, default=6.0)
    parser.add_argument('--u2-stage-nm', type=float, default=40.0,
                        help='the second DP (0: none)')
    parser.add_argument('--u2-offset-nm', type=float, default=5.0)
    parser.add_argument('--u2-width-nm', type=float, default=40.0)
    parser.add_argument('--u2-levels', type=int, default=12)
    parser.add_argument('--u2-bucket-h', type=float, default=0.2)
    parser.add_argument('--u2-sample-h', type=float, default=6.0)
    parser.add_argument('--fast-stage-nm', type=float, default=30.0,
                        help="the stages of the reference's fastest route (Hamilton)")
    parser.add_argument('--u-fast-stage-nm', type=float, default=20.0,
                        help="Ushant: the reference's fastest route again on stages so long, "
                        "within 10 n mi of the band's (0: the band's stages)")
    parser.add_argument('--repeat', type=int, default=3,
                        help="Hamilton: each row's time and fuel plans, alternately, so often "
                        "(plan s and ratio: the medians')")
    parser.add_argument('--cache', metavar='DIR', default=None,
                        help="keep the reference's results in DIR, keyed on every input")
    parser.add_argument('--no-reference', action='store_true',
                        help="only the planner's time and fuel plans, alternately: the ratios")
    args = parser.parse_args(argv)
    perf = load_ship(SHIP)
    if args.no_reference:
        planner_ratios(args, perf)
        return
    if args.sea in ('ushant', 'both'):
        ushant(args, perf, args.cache)
    if args.sea in ('hamilton', 'both'):
        hamilton(args, perf, args.cache)


def planner_ratios(args, perf):
    """Print each fuel plan's wall time over the time-optimal plan's planned just before it."""
    seas = []
    if args.sea in ('ushant', 'both'):
        from ship_routing.files.scenario import load_scenario
        sc = load_scenario(os.path.join(HERE, '..', 'examples', 'ushant_new_york.yaml'))
        seas.append(('Ushant-New York', args.u_factors, sc.waves, sc.start_xy, sc.goal_xy,
                     pipeline.Settings(spacing_m=sc.spacing_m, case=sc.case),
                     {'currents': sc.currents, 'land': sc.land,
                      'departure_time_s': sc.departure_time_s, 'chart_scale': sc.chart_scale}))
    if args.sea in ('hamilton', 'both'):
        seas.append(('Hamilton sea hmax %g ft' % args.hmax_ft, args.factors,
                     hamilton_sea.HamiltonSea(hmax_ft=args.hmax_ft), hamilton_sea.START_XY,
                     hamilton_sea.GOAL_XY, pipeline.Settings(spacing_m=args.spacing_nm * NM),
                     {}))
    for name, factors, sea, start, goal, settings, extra in seas:
        def plan(voyage):
            began = time.perf_counter()
            route = pipeline.plan(None, sea, start, goal, settings, voyage=voyage,
                                  **extra).route
            return route, time.perf_counter() - began

        # Warm-up: a fuel plan compiles kernels a time plan does not use (fuel_route's,
        # the schedules'); uncached, the first fuel plan timed had paid for them.
        fast, _ = plan(Voyage(perf, 'time', wave_period_s=TP_S))
        t0 = fast.travel_time_s
        plan(Voyage(perf, 'fuel', required_s=max(factors) * t0, wave_period_s=TP_S))
        print('%s, %s; planner only; T0 %.4f h, %.6f t fuel'
              % (name, perf.name, t0 / 3600.0, fast.fuel_kg / 1000.0))
        print('%-8s %9s %12s %10s %8s %8s %7s  %s'
              % ('RTA', 'RTA h', 'plan t', 'plan h', 'time s', 'fuel s', 'ratio', 'route'))
        for factor in factors:
            required = factor * t0
            _, time_s = plan(Voyage(perf, 'time', wave_period_s=TP_S))
            route, solve_s = plan(Voyage(perf, 'fuel', required_s=required,
                                         wave_period_s=TP_S))
            kept = 'joint' if 'jointly' in route.message else \
                'mean power' if 'the fastest at the mean power' in route.message else 'fastest'
            print('%-8s %9.2f %12.6f %10.4f %8.2f %8.2f %7.2f  %s'
                  % ('T0x%.2f' % factor, required / 3600.0, route.fuel_kg / 1000.0,
                     route.travel_time_s / 3600.0, time_s, solve_s, solve_s / time_s, kept))
        print("route: the candidate kept (solve/objective.py); ratio: fuel s / the time plan's "
              'just before it')


def frame_len(start, goal):
    """Return the chord's length (m)."""
    return float(np.hypot(goal[0] - start[0], goal[1] - start[1]))


if __name__ == '__main__':
    main()
