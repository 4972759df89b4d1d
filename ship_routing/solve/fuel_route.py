# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Speed as a control inside the global search and the corridor optimiser (issue #20 item 2).

For a price of time λ (kg of fuel per second) the least fuel + λ·time
route sails, at every point and along every track direction, the speed
through water V minimising the cost per true metre

    ``c(V) = (F(P(V)) + λ) / G(V)``,  ``G = √(V² − c⊥²) + c∥``

(F the fuel rate, P the brake power in the sea at the heading that holds
the track, SPEC §3 and §11): a pointwise minimum, so that the route's
Lagrangian ∫ c ds is least over routes *and* speeds together (Everett: a
minimiser for some λ is the least fuel among voyages of its own arrival).

:class:`PricedSea` is that medium for the unchanged time-optimal planner
(the 2-D search with time as state and the corridor optimiser): its
``made_good`` returns the pseudo speed ``G' = (F̄ + λ)/c(V*)``, so that the
planner's "travel time" is ``∫ (F + λ)/(F̄ + λ) dt``, the Lagrangian in
seconds of the mean fuel rate F̄ of a first schedule (where the ship burns
F̄ it is the true time, so the search meets a changing sea near the right
time); its heading and water speed are those of V*.  The corridor
optimiser's gradient of ∫ c ds is then, by the envelope theorem, the
partial derivative at the optimal V (V* is a minimum: its own change
costs nothing to first order).  V* is found on ``LEVELS`` speed levels
over the ship's range, feasible where the power is within [the SFOC
curve's least load, the power limit], G > 0, |c⊥| < V and, with IMO avoid
rules, the level is outside every region (:mod:`ship_routing.sea.imo_avoidance`),
then a parabola through the best level and its neighbours.  The power at
the levels is tabulated over Hs and the relative wave direction for the
voyage's wave period (``HS_STEP_M``, ``REL_STEPS``; bilinear, with the fuel
rate).  Where that table cannot hold the sea — every point of a sea with
wind, and a point whose waves have their own period (the forecast's Tp,
not within ``PERIOD_RTOL`` of the voyage's) — the power at each level is
the compiled balance itself
(:func:`~ship_routing.sea.performance_kernel.powers_at`: the calm-water
PCHIP, STAWAVE-2's table spline at the point's Tp and Blendermann's
coefficient of the apparent wind at the level's speed and heading, the
same interpolants as the power setting's) and the fuel rate SFOC(P/MCR)·P
(a level past the SFOC curve's highest load is not feasible there).  So a
sea without wind and without periods (or with the voyage's period
everywhere) is priced as before, to the bit.

:func:`plan_priced` plans such a route; :mod:`ship_routing.solve.objective`
then schedules it exactly (:mod:`ship_routing.solve.speed_schedule`: one
speed per leg, λ by regula falsi to meet the RTA) and keeps it only when it
beats the time-optimal candidates.  Neglected: the pseudo time differs from
the true time where the fuel rate is far from F̄ (the search's clock in a
changing sea), and the speed levels' parabola is not the exact per-point
minimum (the schedule that follows is).
"""

import math

import numba
import numpy as np

from ship_routing import numba_cache  # noqa: F401 - kernels load cached, without the compiler
from ship_routing.sea import motion, performance_kernel
from ship_routing.sea.performance_kernel import CompiledBalance
from ship_routing.solve import speed_schedule
from ship_routing.units import KN_MS

#: Speed levels of the pointwise minimum over the ship's speed range.
LEVELS = 25
#: The power table's step of significant wave height (m).
HS_STEP_M = 0.25
#: The power table's steps of the relative wave direction over [0, π].
REL_STEPS = 37
#: A wave period within this fraction of the voyage's is priced as the voyage's (the table:
#: R_AW moves by about as much; a field's spline of a constant period is off by ~1e-15).
PERIOD_RTOL = 1e-9


class PricedSea(motion.Sea):
    """
    The sea as the Lagrangian of fuel + λ·time at the best speed (module notes).

    ``inner`` the planner's :class:`~ship_routing.sea.motion.Sea` (its ship
    the voyage's speed model at some power: its fields, land, boxes and
    cancellation are used, its speed model is not); ``performance`` the
    :class:`~ship_routing.sea.performance.ShipPerformance`; ``price_kg_per_s``
    λ ≥ 0; ``mean_rate_kg_per_s`` F̄ > 0; ``max_power_kw`` the power limit;
    ``wave_period_s`` the voyage's Tp; ``avoidance`` an
    :class:`~ship_routing.sea.imo_avoidance.Avoidance` or None.
    """

    def __init__(self, inner, performance, price_kg_per_s, mean_rate_kg_per_s, max_power_kw,
                 wave_period_s=None, avoidance=None):
        super().__init__(inner.ship, waves=inner.waves, currents=inner.currents,
                         land=inner.land, min_speed_ms=inner.min_speed_ms,
                         fixed_heading=inner.fixed_heading, outside=inner.outside,
                         chart_scale=inner.chart_scale, penalty=inner.penalty,
                         wind=getattr(inner, 'wind', None))
        lam = float(price_kg_per_s)
        if not (math.isfinite(lam) and lam >= 0.0):
            raise ValueError(f'price_kg_per_s must be finite and >= 0, got {price_kg_per_s!r}')
        rate = float(mean_rate_kg_per_s)
        if not (math.isfinite(rate) and rate > 0.0):
            raise ValueError(f'mean_rate_kg_per_s must be finite and > 0, got '
                             f'{mean_rate_kg_per_s!r}')
        self.inner = inner
        self.perf = performance
        self.lam = lam
        self.reference = rate + lam
        self.max_power_kw = float(max_power_kw)
        self.tp = np.nan if wave_period_s is None else float(wave_period_s)
        self.avoidance = avoidance
        self.p_min = performance.sfoc.min_load * performance.mcr_kw
        self.levels = np.linspace(float(performance.min_speed_ms),
                                  float(performance.max_speed_ms), LEVELS)
        self._table = None
        self._hs_max = -1.0
        self._ship = CompiledBalance.of(performance).packed
        self._levels = performance_kernel.level_basis(self._ship, self.levels)
        sfoc = performance.sfoc
        if sfoc.curve is None:
            self._sfoc = (np.zeros(0), np.zeros(0), float(sfoc.constant), np.inf)
        else:
            pchip = sfoc._pchip
            self._sfoc = (np.ascontiguousarray(pchip.x, dtype=float),
                          np.ascontiguousarray(pchip.c, dtype=float).reshape(-1), 0.0,
                          sfoc.max_load * performance.mcr_kw)

    def _tables(self, hs_max):
        """Return (K, H, R) brake power and fuel rate at the levels over Hs ≤ hs_max and |rel|."""
        if hs_max > self._hs_max:
            top = max(HS_STEP_M, HS_STEP_M * math.ceil(1.25 * hs_max / HS_STEP_M))
            hs = np.arange(0.0, top + 0.5 * HS_STEP_M, HS_STEP_M)
            rel = np.linspace(0.0, math.pi, REL_STEPS)
            v, h, r = np.meshgrid(self.levels, hs, rel, indexing='ij')
            power = np.asarray(self.perf.power_kw(v, h, r, self.tp), dtype=float)
            rate = np.asarray(self.perf.fuel_rate_kg_per_s(
                np.clip(power, self.p_min, self.perf.mcr_kw)), dtype=float)
            self._table = tuple(np.require(a, np.float64, ('C', 'W')) for a in (power, rate))
            self._hs_max = float(hs[-1])
        return self._table

    def _safe(self, flat, defined, tw):
        """Return (n, K): each level outside every region the avoid rules name."""
        hs, wave_from, c_par, c_perp, track = flat
        lv = self.levels
        with np.errstate(invalid='ignore'):
            heading = track[:, None] + np.arcsin(np.clip(-c_perp[:, None] / lv, -1.0, 1.0))
        rel = np.where(defined[:, None], wave_from[:, None] - heading, 0.0)
        kn = np.broadcast_to(lv / KN_MS, rel.shape)
        return np.require(self.avoidance.safe_speed_kn(kn, hs[:, None], rel, tw[:, None]) >= kn,
                          np.bool_, ('C', 'W'))

    def _cancelled(self):
        poll = getattr(self.inner, '_poll', None)
        if poll is not None:
            poll()

    def made_good(self, x, y, track, t=0.0):
        """Return the pseudo speed made good of the Lagrangian at the best speed (module notes)."""
        self._cancelled()
        x, y, track, t = (np.asarray(a, dtype=float) for a in (x, y, track, t))
        shape = np.broadcast(x, y, track, t).shape
        xb, yb, tb = np.broadcast_arrays(x, y, t)
        ok = np.isfinite(xb + yb + tb)
        xs, ys, ts = (np.where(ok, a, 0.0) for a in (xb, yb, tb))
        ok = ok & np.asarray(self.inner.navigable(xs, ys, ts), dtype=bool)
        track_b = np.broadcast_to(track, shape)
        at = speed_schedule.sample_sea(self, xs, ys, ts, track_b, ok)
        hs, defined, tw = at.hs, at.defined, at.tp
        scale = None if self.chart_scale is None else np.broadcast_to(at.scale, shape)
        ok = np.broadcast_to(at.ok, shape) & np.isfinite(track_b)
        flat = [_flat(a, shape, np.float64)
                for a in (hs, np.where(defined, at.wave_from, 0.0), at.c_par, at.c_perp,
                          np.where(np.isfinite(track_b), track_b, 0.0))]
        defined_f = _flat(defined, shape, np.bool_)
        ok_f = _flat(ok, shape, np.bool_)
        power, rate = self._tables(float(np.max(hs, initial=0.0)))
        safe = np.ones((0, LEVELS), dtype=np.bool_)
        if self.avoidance is not None:
            safe = self._safe(flat, defined_f, _flat(tw, shape, np.float64))
        n = ok_f.size
        c_min = np.empty(n)
        alpha = np.empty(n)
        water = np.empty(n)
        # Priced directly (module notes): every point in a wind, else where the waves' own
        # period is not the voyage's; the table elsewhere.
        tp_f = _flat(tw, shape, np.float64)
        if self.wind is not None:
            direct = ok_f.copy()
        else:
            with np.errstate(invalid='ignore'):
                direct = ok_f & (flat[0] > 0.0) & np.isfinite(tp_f) & \
                    ~(np.abs(tp_f - self.tp) <= PERIOD_RTOL * self.tp)
        _lagrangian(*flat, defined_f, ok_f & ~direct, safe, self.levels, power, rate, HS_STEP_M,
                    self.p_min, self.max_power_kw, self.lam, c_min, alpha, water)
        if direct.any():
            self._direct(flat, defined_f, direct, safe, tp_f, at, shape, c_min, alpha, water)
        c_min, alpha, water = (a.reshape(shape) for a in (c_min, alpha, water))
        feasible = np.isfinite(c_min)
        # chart_speed = k·G' must be the chart metres per pseudo second: G' per true metre.
        pseudo = np.where(feasible, self.reference / np.where(feasible, c_min, 1.0), 0.0)
        return motion.SpeedMadeGood(
            ground_speed=pseudo, heading=np.where(feasible, alpha, track_b),
            water_speed=np.where(feasible, water, 0.0), feasible=feasible, chart_scale=scale)

    def _direct(self, flat, defined, direct, safe, tp, at, shape, c_min, alpha, water):
        """Write c(V*), its heading and V* of the points ``direct`` by the compiled balance."""
        hs, wave_from = flat[0], np.where(defined, flat[1], np.nan)
        tp = np.where(np.isfinite(tp), tp, self.tp)
        if self.wind is None:
            u = wind_from = np.zeros(1)
        else:
            u = _flat(at.wind_speed, shape, np.float64)
            wind_from = _flat(at.wind_from, shape, np.float64)
        x, c, const, p_top = self._sfoc
        code, bad = _lagrangian_direct(
            hs, wave_from, flat[2], flat[3], flat[4], tp, u, wind_from, direct, safe,
            self.levels, self._ship, *self._levels, x, c, const, self.perf.mcr_kw, self.p_min,
            min(self.max_power_kw, p_top), self.lam, c_min, alpha, water)
        if code != performance_kernel.OK:
            # The power setting's own refusal, naming the period.
            self.perf._waves.check_period(tp[bad])
            raise AssertionError(f'the compiled balance refused a point the checks pass '
                                 f'(code {code})')


def _flat(a, shape, dtype):
    """Return ``a`` broadcast to ``shape``, flat, C-contiguous and writeable (one signature)."""
    return np.require(np.broadcast_to(a, shape).reshape(-1), dtype, ('C', 'W'))


_F = numba.float64[::1]
_B = numba.boolean[::1]
_T = numba.float64[:, :, ::1]


@numba.njit(cache=True)
def _direction_cell(defined, wave_from, heading, n_r):
    """Return (cell, fraction) of the waves' |direction from the bow| on the table's [0, π]."""
    rel = 0.0
    if defined:
        rel = abs(wave_from - heading) % (2.0 * math.pi)
        if rel > math.pi:
            rel = 2.0 * math.pi - rel
    fr = rel * ((n_r - 1) / math.pi)
    ir = min(int(fr), n_r - 2)
    return ir, fr - ir


@numba.njit(cache=True)
def _vertex(cost, best, levels, step):
    """
    Return (c, V) at the parabola's vertex through the least level ``best`` and its neighbours.

    The level's own cost and speed at the ends of the levels, or where a
    neighbour is not finite or the three do not curve up; the vertex's shift
    held within half a level step.
    """
    c0 = cost[best]
    if 0 < best < levels.size - 1:
        left = cost[best - 1]
        right = cost[best + 1]
        curv = left - 2.0 * c0 + right
        if math.isfinite(left) and math.isfinite(right) and curv > 0.0:
            shift = min(0.5, max(-0.5, 0.5 * (left - right) / curv))
            return c0 - 0.125 * (right - left) ** 2 / curv, levels[best] + shift * step
    return c0, levels[best]


@numba.njit((_F, _F, _F, _F, _F, _B, _B, numba.boolean[:, ::1], _F, _T, _T, numba.float64,
             numba.float64, numba.float64, numba.float64, _F, _F, _F), cache=True)
def _lagrangian(hs, wave_from, c_par, c_perp, track, defined, ok, safe, levels, power, rate,
                hs_step, p_min, p_max, lam, c_min, alpha, water):
    """
    Write the least cost per true metre c(V*), its heading and V* of every point (module notes).

    ``power``, ``rate`` (K, H, R) tables at the levels over Hs (step
    ``hs_step``) and |rel| in [0, π] (bilinear); ``safe`` (n, K) or (0, K)
    for no avoid rules.  Infeasible points get c = inf.
    """
    n_lv = levels.size
    n_h = power.shape[1]
    n_r = power.shape[2]
    step = levels[1] - levels[0]
    cost = np.empty(n_lv)
    head = np.empty(n_lv)
    check = safe.shape[0] > 0
    for i in range(hs.size):
        c_min[i] = np.inf
        alpha[i] = track[i]
        water[i] = 0.0
        if not ok[i]:
            continue
        fh = hs[i] / hs_step
        ih = min(int(fh), n_h - 2)
        a = fh - ih
        best = -1
        # No cross current: every level's heading is the track (asin(±0) = ±0), one direction.
        still = c_perp[i] == 0.0
        ir = 0
        b = 0.0
        if still:
            ir, b = _direction_cell(defined[i], wave_from[i], track[i], n_r)
        for k in range(n_lv):
            cost[k] = np.inf
            v = levels[k]
            ratio = -c_perp[i] / v
            if abs(ratio) >= 1.0:
                continue
            ground = math.sqrt(v * v - c_perp[i] * c_perp[i]) + c_par[i]
            if ground <= 0.0 or (check and not safe[i, k]):
                continue
            h = track[i] if still else track[i] + math.asin(ratio)
            head[k] = h
            if not still:
                ir, b = _direction_cell(defined[i], wave_from[i], h, n_r)
            p = (1.0 - a) * ((1.0 - b) * power[k, ih, ir] + b * power[k, ih, ir + 1]) + \
                a * ((1.0 - b) * power[k, ih + 1, ir] + b * power[k, ih + 1, ir + 1])
            if p > p_max or p < p_min:
                continue
            f = (1.0 - a) * ((1.0 - b) * rate[k, ih, ir] + b * rate[k, ih, ir + 1]) + \
                a * ((1.0 - b) * rate[k, ih + 1, ir] + b * rate[k, ih + 1, ir + 1])
            cost[k] = (f + lam) / ground
            if best < 0 or cost[k] < cost[best]:
                best = k
        if best < 0:
            continue
        alpha[i] = head[best]
        c_min[i], water[i] = _vertex(cost, best, levels, step)


@numba.njit(cache=True)
def _lagrangian_direct(hs, wave_from, c_par, c_perp, track, tp, u, wind_from, todo, safe,
                       levels, ship, calm, span, basis, sfoc_x, sfoc_c, sfoc_const, mcr, p_min,
                       p_max, lam, c_min, alpha, water):
    """
    Write c(V*), its heading and V* of the points ``todo`` at their own period and wind.

    As :func:`_lagrangian` with the power of every level from
    :func:`~ship_routing.sea.performance_kernel.powers_at` (the compiled
    balance: waves at the point's Tp, Blendermann's wind) and the fuel rate
    SFOC(P/MCR)·P (``sfoc_const`` g/kWh, or the PCHIP ``sfoc_x``, ``sfoc_c``
    of load); ``calm``, ``span``, ``basis`` the levels'
    :func:`~ship_routing.sea.performance_kernel.level_basis`.  ``u``,
    ``wind_from`` of one element for no wind.  Return (code, index): ``OK``
    or the balance's refusal at that point.
    """
    n_lv = levels.size
    step = levels[1] - levels[0]
    cost = np.empty(n_lv)
    cos_h = np.empty(n_lv)
    sin_h = np.empty(n_lv)
    power = np.empty(n_lv)
    check = safe.shape[0] > 0
    one = u.size == 1
    for i in range(hs.size):
        if not todo[i]:
            continue
        c_min[i] = np.inf
        alpha[i] = track[i]
        water[i] = 0.0
        ct = math.cos(track[i])
        st = math.sin(track[i])
        for k in range(n_lv):
            # The heading track + a holding the track, sin a = −c⊥/V (NaN: it cannot).
            ratio = -c_perp[i] / levels[k]
            ca = math.sqrt(1.0 - ratio * ratio) if abs(ratio) < 1.0 else np.nan
            cos_h[k] = ct * ca - st * ratio
            sin_h[k] = st * ca + ct * ratio
        code = performance_kernel.powers_at(ship, levels, calm, span, basis, cos_h, sin_h,
                                            hs[i], wave_from[i], tp[i], u[0 if one else i],
                                            wind_from[0 if one else i], power)
        if code != performance_kernel.OK:
            return code, i
        best = -1
        for k in range(n_lv):
            cost[k] = np.inf
            v = levels[k]
            if math.isnan(cos_h[k]):
                continue
            ground = math.sqrt(v * v - c_perp[i] * c_perp[i]) + c_par[i]
            if ground <= 0.0 or (check and not safe[i, k]):
                continue
            p = power[k]
            if not (p_min <= p <= p_max):
                continue
            g = sfoc_const
            if sfoc_x.size:
                load = min(max(p / mcr, sfoc_x[0]), sfoc_x[-1])
                g = performance_kernel.pchip_value(sfoc_x, sfoc_c, load)
            cost[k] = (g * p * (1.0 / 3.6e6) + lam) / ground
            if best < 0 or cost[k] < cost[best]:
                best = k
        if best < 0:
            continue
        alpha[i] = track[i] + math.asin(-c_perp[i] / levels[best])
        c_min[i], water[i] = _vertex(cost, best, levels, step)
    return performance_kernel.OK, -1


def plan_priced(voyage, sched, waves, start_xy, goal_xy, settings, options, avoidance=None):
    """
    Return the :class:`~ship_routing.solve.pipeline.Plan` of least fuel + λ·time (module notes).

    λ and F̄ from ``sched`` (a :class:`~ship_routing.solve.speed_schedule.SpeedSchedule`
    of a first route: its price of time and its mean fuel rate); the
    planner's route times are the pseudo times (the caller schedules it).
    """
    from ship_routing.solve import pipeline
    rate = sched.fuel_kg_total / sched.travel_time_s
    limit = voyage.power_limit_kw

    def medium(sea):
        return PricedSea(sea, voyage.performance, sched.price_kg_per_s, rate, limit,
                         voyage.wave_period_s, avoidance)

    ship = voyage.ship_at(limit)        # (its speed model is not priced: Fales' speed)
    return pipeline.plan(ship, waves, start_xy, goal_xy, settings, medium=medium, **options)
