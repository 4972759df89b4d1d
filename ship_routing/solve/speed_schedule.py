# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The speed through water on every leg of a route: least fuel for a required arrival (issue #20).

On a route of N straight chart legs the ship holds one speed through water
V_k on leg k, steering to hold the leg's course (SPEC §3: heading
α = φ + arcsin(−c⊥/V), speed made good G = √(V² − c⊥²) + c∥).  With a price
of time λ (kg of fuel per second) each leg minimises on its own

    ``J_k(V) = fuel_k(V) + λ·time_k(V)``,
    ``time_k = s_k Σ_i w_i / (k_i G_i)``,  ``fuel_k = s_k Σ_i w_i F(P_i(V)) / (k_i G_i)``

(s_k its chart length, Gauss–Legendre nodes i with weights w_i, k the
chart's scale factor, P_i the brake power of
:meth:`~ship_routing.sea.performance.ShipPerformance.power_kw` in the sea at
the node, F = SFOC·P the fuel rate) over the speeds the leg allows: the
ship's [min, max] speed through water, no more than the power limit at any
node, no less than the SFOC curve's least load at any node, and a speed made
good > 0.  The 1-D minimum is found on a grid of ``GRID_POINTS`` speeds,
then in the grid cells either side of the best by Chandrupatla's bracketing
minimisation (``scipy.optimize.elementwise.find_minimum``), or golden-section
search when the best is an end of the grid.

Minimising Σ J_k is the Lagrangian of "least fuel such that Σ time_k = T"
(Everett's theorem: a minimiser for some λ is optimal among schedules of
its own arrival); the arrival falls as λ rises, so λ is found by regula
falsi on log λ (Illinois, ``LAMBDA_STEPS`` at most) such that the arrival
meets the required time, on the early side.  λ = 0 is the least fuel regardless of
time (the ship then arrives early: the RTA does not bind); λ → ∞ is the
fastest schedule (every leg at its greatest speed).  An RTA earlier than the
fastest schedule's arrival cannot be met: the fastest schedule is returned,
and ``late_s`` says by how much.  The arrival is known to a tolerance
(:func:`arrival_tolerance_s`): ``ARRIVAL_RTOL`` of the required time in a
static sea, ``TIME_TOL_S`` in a changing one (the fixed point below resolves
the node times, the arrival among them, to that); a schedule late by no
more is on time (``late_s`` 0), so an RTA at the earliest arrival (e.g. the
time plan's own arrival, whose fixed point took other passes) is met by
the fastest schedule, and one later than it by more is late by the true
amount.  ``objective='cost'`` prices time at the
charter rate in fuel: λ = charter (USD/s) / fuel price (USD/kg).

The exact case (tests): calm water, P ∝ V³, constant SFOC, no current — every
leg has the same J, so V = d/T on every leg and fuel = SFOC·c·d³/T²; with a
uniform current the water speed is |d·t̂/T − c| on every leg.

In a sea that changes with time each leg is priced at the node times of the
previous schedule (a fixed point, at most ``MAX_TIME_PASSES`` passes, until
no node time moves by more than ``TIME_TOL_S``), and a leg's time carries,
beside λ, what its delay costs the later legs in the sea they then meet (the
adjoint μ of the start times, :func:`_adjoint`): a fair tide that turns foul
is worth sailing faster in before it turns.  Neglected: a speed that varies
along one leg.
"""

import dataclasses
import math

import numpy as np

from scipy import optimize
from scipy.optimize import elementwise

from ship_routing.sea.fields import UNDEFINED_DIRECTION
from ship_routing.units import KN_MS
from ship_routing.validation import count, positive

#: Least half-width (m/s) of a warm-started bracket of a leg's 1-D search.
WARM_MIN_MS = 1e-4
#: Speeds of the coarse grid of each leg's 1-D search.
GRID_POINTS = 9
#: Golden-section steps in an end cell of the grid (0.618**44: 6e-10 of two cells).
GOLDEN_STEPS = 44
#: Iteration cap of the bracketed minimisation (Chandrupatla: ~10-20 in practice).
MINIMUM_MAX_ITER = 60
#: Absolute tolerance of a leg's speed (m/s) in its 1-D minimisation: at the minimum its
#: fuel + λ·time is flat, so this costs ~(1e-7)² of it (the arrival is met by λ, exactly).
SPEED_TOL_MS = 1e-6
#: Absolute tolerance (m/s) of a leg's speed limits (the power limit, the SFOC curve's
#: least load), found by Chandrupatla's bracketed root in at most LIMIT_MAX_ITER steps.
LIMIT_TOL_MS = 1e-13
LIMIT_MAX_ITER = 60
#: Most steps of Brent's method on the price of time λ.
LAMBDA_STEPS = 200
#: Most steps to bracket the arrival on log λ: the first of LAMBDA_FIRST_STEP, then secant
#: steps at least doubling, at most LAMBDA_STEP_GROWTH-fold.
LAMBDA_BRACKET_STEPS = 200
LAMBDA_FIRST_STEP = 0.02
#: The first step on log λ without a guess (from the fastest schedule's fuel rate).
LAMBDA_COLD_STEP = 0.5
LAMBDA_STEP_GROWTH = 8.0
#: The arrival is met when it is this fraction of the voyage early or on time.
ARRIVAL_RTOL = 1e-8
#: Passes of the fixed point of the node times in a changing sea.
MAX_TIME_PASSES = 12
#: The time step (s) of the adjoint's forward differences in a changing sea.
TIME_PROBE_S = 60.0
#: The node times of two passes agree when no node moved more than this (s).
TIME_TOL_S = 1.0
#: Most passes of a leg's IMO speed cap (the heading moves with the speed in a current).
SAFE_STEPS = 8
#: Gauss-Legendre nodes per leg.
DEFAULT_QUADRATURE = 3
#: Objectives (``objective``).
OBJECTIVES = ('time', 'fuel', 'cost')
_GOLD = 0.5 * (math.sqrt(5.0) - 1.0)


@dataclasses.dataclass(frozen=True)
class LegSea:
    """
    The sea at the Gauss–Legendre nodes of every leg (arrays (N, q); ``s_m``, ``track`` (N,)).

    ``s_m`` chart length of each leg, ``track`` its chart yaw, ``frac`` (q,)
    the nodes' position along a leg (0..1), ``weights`` (q,) summing to 1;
    ``hs`` (m, 0 in calm water), ``wave_from`` (chart yaw the waves come
    from; NaN where undefined: judged head seas), ``c_par``, ``c_perp``
    (m/s, the current along and across the leg), ``scale`` the chart's k
    (1 without one), ``ok`` False where no data (NaN Hs or current),
    ``tp`` the waves' own period (s; NaN where the field has none: for the
    IMO avoid rules and the power, which takes the voyage's Tp where it is NaN);
    ``wind_speed`` (m/s) and ``wind_from`` (chart yaw the true wind comes from)
    of the sea's wind, None without one.
    """

    s_m: np.ndarray
    track: np.ndarray
    frac: np.ndarray
    weights: np.ndarray
    hs: np.ndarray
    wave_from: np.ndarray
    c_par: np.ndarray
    c_perp: np.ndarray
    scale: np.ndarray
    ok: np.ndarray
    tp: np.ndarray = None
    wind_speed: np.ndarray = None
    wind_from: np.ndarray = None


@dataclasses.dataclass(frozen=True)
class SpeedSchedule:
    """
    The speed through water on every leg and what it costs (SI; module notes).

    Per leg (N,): ``water_speed_ms``, ``power_kw`` (mean over the leg's
    time), ``fuel_kg``, ``time_s``, ``heading`` (chart yaw at the leg's middle
    node), ``ground_speed_ms`` (true length over time); ``eta_s`` (N+1,)
    seconds after departure; totals ``fuel_kg_total``, ``co2_kg``,
    ``travel_time_s``; ``objective``; ``required_s`` the time allowed
    (``arrive_by`` − departure; NaN without); ``earliest_s`` the fastest
    schedule's time; ``late_s`` how late on the required time (0 when met;
    NaN without one); ``price_kg_per_s`` λ; ``feasible`` every leg has a
    speed; ``message``.
    """

    water_speed_ms: np.ndarray
    power_kw: np.ndarray
    fuel_kg: np.ndarray
    time_s: np.ndarray
    heading: np.ndarray
    ground_speed_ms: np.ndarray
    eta_s: np.ndarray
    fuel_kg_total: float
    co2_kg: float
    travel_time_s: float
    objective: str
    required_s: float
    earliest_s: float
    late_s: float
    price_kg_per_s: float
    feasible: bool
    message: str

    @property
    def mean_speed_ms(self):
        """Return the time-weighted mean speed through water (m/s)."""
        return float(np.sum(self.water_speed_ms * self.time_s) / np.sum(self.time_s))

    @property
    def mean_power_kw(self):
        """Return the time-weighted mean brake power (kW)."""
        return float(np.sum(self.power_kw * self.time_s) / np.sum(self.time_s))


def _times(field):
    times = getattr(field, 't', None)
    if times is None or np.ndim(times) != 1 or len(times) < 2:
        return None
    return np.asarray(times, dtype=float)


def _sample(field, x, y, t):
    """Sample a field with times outside its forecast held at the nearest slab."""
    times = _times(field)
    if times is not None:
        t = np.clip(t, times[0], times[-1])
    return field.sample(x, y, t)


@dataclasses.dataclass(frozen=True)
class SeaSample:
    """
    The sea at points, as the speed through water is priced there (SI, chart frame).

    ``hs`` (0 where not ``ok``), ``defined`` where the waves have a
    direction, ``wave_from`` the direction they come from (NaN where not
    defined), ``tp`` the forecast's period (NaN without one), ``c_par`` /
    ``c_perp`` the current along and across the track, ``scale`` the chart's
    scale factor (1 where not ``ok``), ``ok`` where every field has data;
    ``wind_speed`` (m/s) and ``wind_from`` (chart yaw the wind comes from) of
    the sea's wind (0 where not ``ok``), None without one.
    """

    hs: np.ndarray
    defined: np.ndarray
    wave_from: np.ndarray
    tp: np.ndarray
    c_par: np.ndarray
    c_perp: np.ndarray
    scale: np.ndarray
    ok: np.ndarray
    wind_speed: np.ndarray = None
    wind_from: np.ndarray = None


def sample_sea(sea, x, y, t, track, ok):
    """
    Return the :class:`SeaSample` of ``sea``'s waves, currents and chart scale at the points.

    ``x``, ``y``, ``t`` finite, of one shape; ``track`` the chart course there
    (broadcastable to it); ``ok`` (that shape) the points already usable:
    a point without data in any field is no longer.  Times beyond a
    forecast are held at its nearest slab.
    """
    ok = np.array(ok, dtype=bool)
    shape = x.shape
    hs = np.zeros(shape)
    defined = np.zeros(shape, dtype=bool)
    wave_from = np.full(shape, np.nan)
    tp = np.full(shape, np.nan)
    if sea.waves is not None:
        w = _sample(sea.waves, x, y, t)
        hs = np.broadcast_to(np.asarray(w.hs, dtype=float), shape)
        dx = np.broadcast_to(np.asarray(w.dir_x, dtype=float), shape)
        dy = np.broadcast_to(np.asarray(w.dir_y, dtype=float), shape)
        good = np.isfinite(hs) & np.isfinite(dx) & np.isfinite(dy)
        ok &= good
        hs = np.where(good, hs, 0.0)
        defined = good & (np.hypot(dx, dy) >= UNDEFINED_DIRECTION)
        wave_from = np.where(defined, np.arctan2(-dy, -dx), np.nan)
        if getattr(w, 'tp', None) is not None:
            tp = np.broadcast_to(np.asarray(w.tp, dtype=float), shape).copy()
    c_par = np.zeros(shape)
    c_perp = np.zeros(shape)
    if sea.currents is not None:
        c = _sample(sea.currents, x, y, t)
        u = np.broadcast_to(np.asarray(c.u, dtype=float), shape)
        v = np.broadcast_to(np.asarray(c.v, dtype=float), shape)
        good = np.isfinite(u) & np.isfinite(v)
        ok &= good
        u, v = np.where(good, u, 0.0), np.where(good, v, 0.0)
        cos_t, sin_t = np.cos(track), np.sin(track)
        c_par = u * cos_t + v * sin_t
        c_perp = -u * sin_t + v * cos_t
    wind_speed = wind_from = None
    if getattr(sea, 'wind', None) is not None:
        w = _sample(sea.wind, x, y, t)
        u = np.broadcast_to(np.asarray(w.u, dtype=float), shape)
        v = np.broadcast_to(np.asarray(w.v, dtype=float), shape)
        good = np.isfinite(u) & np.isfinite(v)
        ok &= good
        u, v = np.where(good, u, 0.0), np.where(good, v, 0.0)
        wind_speed, wind_from = np.hypot(u, v), np.arctan2(-v, -u)
    scale = np.ones(shape)
    if sea.chart_scale is not None:
        scale = np.broadcast_to(np.asarray(sea.chart_scale.sample(x, y), dtype=float), shape)
        ok &= np.isfinite(scale) & (scale > 0.0)
        scale = np.where(ok, scale, 1.0)
    return SeaSample(hs=hs, defined=defined, wave_from=wave_from, tp=tp, c_par=c_par,
                     c_perp=c_perp, scale=scale, ok=ok, wind_speed=wind_speed,
                     wind_from=wind_from)


def leg_sea(sea, xy, node_times_s, quadrature=DEFAULT_QUADRATURE):
    """
    Return the :class:`LegSea` of the polyline ``xy`` (N+1, 2) sampled at ``node_times_s`` (N, q).

    ``sea`` a :class:`~ship_routing.sea.motion.Sea` (its waves, currents and
    chart scale are sampled; land and boxes are the planner's business).
    """
    xy = np.asarray(xy, dtype=float)
    nodes, weights = np.polynomial.legendre.leggauss(count('quadrature', quadrature))
    frac, weights = 0.5 * (nodes + 1.0), 0.5 * weights
    d = np.diff(xy, axis=0)
    s_m = np.hypot(d[:, 0], d[:, 1])
    track = np.arctan2(d[:, 1], d[:, 0])
    x = xy[:-1, 0, None] + frac[None, :] * d[:, 0, None]
    y = xy[:-1, 1, None] + frac[None, :] * d[:, 1, None]
    t = np.broadcast_to(np.asarray(node_times_s, dtype=float), x.shape)
    at = sample_sea(sea, x, y, t, track[:, None], np.ones(x.shape, dtype=bool))
    return LegSea(s_m=s_m, track=track, frac=frac, weights=weights, hs=at.hs,
                  wave_from=at.wave_from, c_par=at.c_par, c_perp=at.c_perp, scale=at.scale,
                  ok=at.ok, tp=at.tp, wind_speed=at.wind_speed, wind_from=at.wind_from)


class _Legs:
    """Time, fuel and power of every leg at water speeds V (N,), for one :class:`LegSea`."""

    def __init__(self, performance, legs, wave_period_s, max_power_kw, avoidance=None):
        self.perf = performance
        self.avoidance = avoidance
        self.legs = legs
        self.tp = np.nan if wave_period_s is None else float(wave_period_s)
        # Each node's peak period from the wave field, the voyage's where it has none (as
        # PowerSetting takes it).
        self.node_tp = self.tp if legs.tp is None else \
            np.where(np.isnan(legs.tp), self.tp, legs.tp)
        self.max_power_kw = max_power_kw
        self.n = legs.s_m.size
        # The price of time leg k adds to the later legs (the adjoint): λ·b_k + a_k.
        self.a = np.zeros(self.n)
        self.b = np.zeros(self.n)
        self._tiled = None          # the legs repeated GRID_POINTS times (best's grid)
        self._history = []          # (log λ, speeds) of best's earlier answers (warm starts)

    def heading(self, v):
        """Return the heading α (N, q) holding each leg at water speed v (N,)."""
        ratio = np.clip(-self.legs.c_perp / v[:, None], -1.0, 1.0)
        return self.legs.track[:, None] + np.arcsin(ratio)

    def ground(self, v):
        """Return G (N, q): √(V² − c⊥²) + c∥ (NaN where |c⊥| ≥ V)."""
        with np.errstate(invalid='ignore'):
            return np.sqrt(v[:, None] ** 2 - self.legs.c_perp ** 2) + self.legs.c_par

    def rel(self, v):
        """Return the waves' direction relative to the bow (N, q) at water speeds v (N,)."""
        lg = self.legs
        return np.where(np.isnan(lg.wave_from), 0.0, lg.wave_from - self.heading(v))

    def safe(self, v):
        """
        Return (N, q): v is outside every region of the IMO avoid rules at the node.

        :meth:`~ship_routing.sea.imo_avoidance.Avoidance.safe_speed_kn` keeps a
        safe speed as it is and lowers an unsafe one; all True without rules.
        """
        if self.avoidance is None or not self.avoidance.avoid:
            return np.ones(self.legs.hs.shape, dtype=bool)
        kn = np.broadcast_to((v / KN_MS)[:, None], self.legs.hs.shape)
        tp = self.legs.tp if self.legs.tp is not None else np.nan
        return self.avoidance.safe_speed_kn(kn, self.legs.hs, self.rel(v), tp) >= kn

    def safe_cap(self, v):
        """Return the fastest speed (N,) at most v that every node's avoid rules allow."""
        if self.avoidance is None or not self.avoidance.avoid:
            return v
        for _ in range(SAFE_STEPS):
            kn = np.broadcast_to((v / KN_MS)[:, None], self.legs.hs.shape)
            tp = self.legs.tp if self.legs.tp is not None else np.nan
            cap = self.avoidance.safe_speed_kn(kn, self.legs.hs, self.rel(v), tp).min(axis=1)
            new = np.minimum(v, cap * KN_MS)
            if np.array_equal(new, v):
                break
            v = new
        return v

    def power(self, v):
        """Return the brake power P (kW; N × q) at every node at water speeds v (N,)."""
        lg = self.legs
        rel = self.rel(v)
        wind = () if lg.wind_speed is None else (lg.wind_speed, lg.wind_from - self.heading(v))
        return np.asarray(self.perf.power_kw(np.broadcast_to(v[:, None], lg.hs.shape), lg.hs,
                                             rel, self.node_tp, *wind), dtype=float)

    def price(self, v, lam):
        """Return (J, time, fuel, mean power) per leg at water speeds v (N,), λ (kg/s)."""
        lg = self.legs
        g = self.ground(v)
        p = self.power(v)
        rate = np.asarray(self.perf.fuel_rate_kg_per_s(np.clip(p, 0.0, self.perf.mcr_kw)),
                          dtype=float)
        with np.errstate(divide='ignore', invalid='ignore'):
            dt = lg.s_m[:, None] * lg.weights[None, :] / (lg.scale * g)
        bad = ~(np.isfinite(dt) & (g > 0.0) & lg.ok & (p <= self.max_power_kw * (1 + 1e-12))
                & self.safe(v))
        dt = np.where(bad, np.inf, dt)
        time = dt.sum(axis=1)
        fuel = (rate * np.where(bad, 0.0, dt)).sum(axis=1)
        fuel = np.where(np.isfinite(time), fuel, np.inf)
        with np.errstate(invalid='ignore'):
            mean_p = np.where(np.isfinite(time), (p * np.where(bad, 0.0, dt)).sum(axis=1) / time,
                              np.nan)
        with np.errstate(invalid='ignore'):
            # A leg not sailable (time ∞) at λ = 0 prices 0·∞ = NaN: the grid takes it as ∞
            # and find_minimum never accepts it (no warning for an expected case).
            j = fuel + lam * time
        return j, time, fuel, mean_p

    def speed_range(self):
        """Return (lo, hi) per leg: the water speeds with a positive G at power ≤ the limit."""
        lg = self.legs
        perf = self.perf
        c2 = lg.c_par ** 2 + lg.c_perp ** 2
        need = np.where(lg.c_par < 0.0, np.sqrt(c2), np.abs(lg.c_perp)).max(axis=1)
        lo = np.maximum(perf.min_speed_ms, need * (1.0 + 1e-9) + 1e-9)
        hi = np.full(self.n, perf.max_speed_ms)
        ok = lg.ok.all(axis=1) & (lo <= hi)
        lo = np.where(ok, lo, perf.min_speed_ms)

        def over(v, where=None):
            legs = self if where is None else self.subset(where)
            return legs.power(v).max(axis=1) - self.max_power_kw

        at_lo = over(lo) > 0.0
        ok &= ~at_lo
        todo = ok & (over(hi) > 0.0)
        if todo.any():
            hi = np.where(todo, self._crossing(over, todo, lo, hi), hi)
        # IMO avoid rules: the fastest speed outside every region at every node.
        hi = np.where(ok, self.safe_cap(hi), hi)
        ok &= lo <= hi
        # The engine's least load of its SFOC curve (no fuel rate is known below it).
        p_min = perf.sfoc.min_load * perf.mcr_kw
        if p_min > 0.0:
            def under(v, where=None):
                legs = self if where is None else self.subset(where)
                return legs.power(v).min(axis=1) - p_min

            ok &= ~(under(hi) < 0.0)
            todo = ok & (under(lo) < 0.0)
            if todo.any():
                lo = np.where(todo, self._crossing(lambda v, w=None: -under(v, w), todo, lo, hi,
                                                   below=False), lo)
        return lo, hi, ok

    def _crossing(self, excess, todo, lo, hi, below=True):
        """
        Return per leg the speed of [lo, hi] where ``excess`` (> 0 at hi, ≤ 0 at lo) crosses 0.

        Chandrupatla's bracketed root (``scipy.optimize.elementwise.find_root``,
        to ``LIMIT_TOL_MS``) on the legs ``todo``, then the end of its final
        bracket on the allowed side: the largest speed found with ``excess``
        ≤ 0 (``below``), or the smallest (not ``below``: ``excess`` > 0 at lo,
        ≤ 0 at hi) — as the bisection it replaces, in a few calls.
        """
        idx = np.flatnonzero(todo)
        out = np.where(todo, lo, hi) if below else np.where(todo, hi, lo)

        def f(x, where):
            return excess(x, idx[where.astype(np.intp)])

        res = elementwise.find_root(
            f, (lo[idx], hi[idx]), args=(np.arange(idx.size, dtype=float),),
            tolerances={'xatol': LIMIT_TOL_MS, 'xrtol': 0.0, 'fatol': 0.0, 'frtol': 0.0},
            maxiter=LIMIT_MAX_ITER)
        (xl, xr), (fl, fr) = res.bracket, res.f_bracket
        if below:
            pick = np.where(fr <= 0.0, xr, xl)
            safe = np.where(fr <= 0.0, fr, fl) <= 0.0
        else:
            pick = np.where(fl <= 0.0, xl, xr)
            safe = np.where(fl <= 0.0, fl, fr) <= 0.0
        # A bracket end on the wrong side (round-off): the known-good end.
        out[idx] = np.where(safe, pick, (lo if below else hi)[idx])
        return out

    def subset(self, index):
        """Return the legs ``index`` only (their sea, adjoint and power limit)."""
        lg = self.legs
        sub = dataclasses.replace(
            lg, s_m=lg.s_m[index], track=lg.track[index], hs=lg.hs[index],
            wave_from=lg.wave_from[index], c_par=lg.c_par[index], c_perp=lg.c_perp[index],
            scale=lg.scale[index], ok=lg.ok[index],
            tp=None if lg.tp is None else lg.tp[index],
            wind_speed=None if lg.wind_speed is None else lg.wind_speed[index],
            wind_from=None if lg.wind_from is None else lg.wind_from[index])
        out = _Legs(self.perf, sub, self.tp, self.max_power_kw, self.avoidance)
        out.a, out.b = self.a[index], self.b[index]
        return out

    def best(self, lam, lo, hi, ok):
        """
        Return the water speed (N,) minimising J_k on [lo_k, hi_k].

        A grid of ``GRID_POINTS`` speeds (priced in one call), then
        Chandrupatla's bracketing minimisation
        (``scipy.optimize.elementwise.find_minimum``) where the grid's best is
        interior, golden-section search in the end cells unless a step of
        ``SPEED_TOL_MS`` inwards from the end costs more (the end is then the
        minimum of the cell, as golden section assumes: one unimodal cell).
        Chandrupatla's bracket is narrowed where it can be (a warm start):
        the speeds at the two nearest earlier λ (on log λ) extrapolated to
        this one, ± twice the step from the nearest (at least
        ``WARM_MIN_MS``), when that bracket lies in the grid's best cell and
        its middle costs no more than its ends and the grid's best.
        """
        if not np.isfinite(lam):
            return hi.copy()
        key = math.log(lam) if lam > 0.0 else None
        lam = lam * (1.0 + self.b) + self.a
        grid = lo[:, None] + (hi - lo)[:, None] * np.linspace(0.0, 1.0, GRID_POINTS)[None, :]
        if self._tiled is None:
            self._tiled = self.subset(np.tile(np.arange(self.n), GRID_POINTS))
        values = self._tiled.price(grid.T.reshape(-1), np.tile(lam, GRID_POINTS))[0].reshape(
            GRID_POINTS, self.n).T
        values = np.where(np.isfinite(values), values, np.inf)
        j = np.argmin(values, axis=1)
        rows = np.arange(self.n)
        v = grid[rows, j].copy()
        fv = values[rows, j]
        inner = (j > 0) & (j < GRID_POINTS - 1) & np.isfinite(fv) & \
            (values[rows, np.maximum(j - 1, 0)] > fv)
        if inner.any():
            idx = np.flatnonzero(inner)
            bracket = self._warm(key, idx, lam, lo, hi, grid[idx, j[idx] - 1], grid[idx, j[idx]],
                                 grid[idx, j[idx] + 1], fv[idx])

            def objective(x, where):
                k = where.astype(np.intp)
                return self.subset(idx[k]).price(x, lam[idx[k]])[0]

            res = elementwise.find_minimum(
                objective, bracket, args=(np.arange(idx.size, dtype=float),),
                tolerances={'xatol': SPEED_TOL_MS, 'xrtol': 0.0, 'fatol': 0.0, 'frtol': 0.0},
                maxiter=MINIMUM_MAX_ITER)
            better = res.f_x < fv[idx]
            v[idx] = np.where(better, res.x, v[idx])
        edge = np.flatnonzero(~inner & np.isfinite(fv))
        end = (j[edge] == 0) | (j[edge] == GRID_POINTS - 1)
        if end.any():
            # A step inwards from an end that costs more: the end is the cell's minimum.
            at = edge[end]
            step = np.where(j[at] == 0, SPEED_TOL_MS, -SPEED_TOL_MS)
            fin = self.subset(at).price(v[at] + step, lam[at])[0]
            edge = np.concatenate((edge[~end], at[~(fin >= fv[at])]))
        if edge.size:
            sub = self.subset(edge)
            je = j[edge]
            a = grid[edge, np.maximum(je - 1, 0)]
            b = grid[edge, np.minimum(je + 1, GRID_POINTS - 1)]
            lam_e = lam[edge]
            c = b - _GOLD * (b - a)
            d = a + _GOLD * (b - a)
            fc = sub.price(c, lam_e)[0]
            fd = sub.price(d, lam_e)[0]
            for _ in range(GOLDEN_STEPS):
                if np.all(b - a <= 2.0 * SPEED_TOL_MS):
                    break
                left = fc <= fd
                b = np.where(left, d, b)
                a = np.where(left, a, c)
                new = np.where(left, b - _GOLD * (b - a), a + _GOLD * (b - a))
                fn = sub.price(new, lam_e)[0]
                c, d, fc, fd = (np.where(left, new, d), np.where(left, c, new),
                                np.where(left, fn, fd), np.where(left, fc, fn))
            pick = np.where(fc <= fd, c, d)
            fpick = np.minimum(fc, fd)
            # The grid's end point when the search found nothing better.
            v[edge] = np.where(fpick < fv[edge], pick, v[edge])
        v = np.where(ok, v, hi)
        if key is not None:
            self._history.append((key, v))
        return v

    def _warm(self, key, idx, lam, lo, hi, left, mid, right, f_mid):
        """Return Chandrupatla's brackets (x1, x2, x3) of the legs ``idx`` (see :meth:`best`)."""
        if key is None or not self._history:
            return left, mid, right
        near = sorted(self._history, key=lambda h: abs(h[0] - key))[:2]
        x0, v0 = near[0]
        p = v0[idx]
        d = np.full(idx.size, WARM_MIN_MS)
        if len(near) > 1 and near[1][0] != x0:
            x1, v1 = near[1]
            p = p + (v0[idx] - v1[idx]) * (key - x0) / (x0 - x1)
            d = np.maximum(2.0 * np.abs(p - v0[idx]), WARM_MIN_MS)
        a, b = p - d, p + d
        inside = (a > left) & (b < right)
        if not inside.any():
            return left, mid, right
        k = np.flatnonzero(inside)
        sub = self.subset(np.tile(idx[k], 3))
        f = sub.price(np.concatenate((a[k], p[k], b[k])), np.tile(lam[idx[k]], 3))[0].reshape(
            3, k.size)
        good = np.zeros(idx.size, dtype=bool)
        good[k] = np.isfinite(f).all(axis=0) & (f[1] <= f[0]) & (f[1] <= f[2]) & \
            (f[1] <= f_mid[k])
        return np.where(good, a, left), np.where(good, p, mid), np.where(good, b, right)


def _solve_price(legs, lam_fixed, required_s, lo, hi, ok, guess=None):
    """
    Return (λ, v, note): the price of time whose schedule meets ``required_s`` (module notes).

    The arrival falls as λ rises.  From ``guess`` (a nearby route's or the
    last pass's λ; else the fastest schedule's fuel rate) λ is bracketed on
    log λ by a step of ``LAMBDA_FIRST_STEP`` (``LAMBDA_COLD_STEP`` without a
    guess), then secant steps (at least
    doubling, at most ``LAMBDA_STEP_GROWTH``-fold), and found by Brent's
    method on log λ (``scipy.optimize.brentq``), stopped at the first
    schedule on the early side within ``ARRIVAL_RTOL`` of the required time
    (else the earliest-side end of the final bracket: a jump of the arrival).
    """
    def arrival(lam):
        v = legs.best(lam, lo, hi, ok)
        return float(legs.price(v, 0.0)[1].sum()), v

    fastest_v = hi.copy()
    fastest = float(legs.price(fastest_v, 0.0)[1].sum())
    lam_lo = None
    if lam_fixed is not None:
        t, v = arrival(lam_fixed)
        if not math.isfinite(required_s) or t <= required_s:
            return lam_fixed, v, ''
        lam_lo, t_lo = lam_fixed, t
    if not math.isfinite(required_s):
        return math.inf, fastest_v, ''
    if fastest > required_s:
        return math.inf, fastest_v, 'late'
    tol = ARRIVAL_RTOL * required_s
    _, _, fuel_fast, _ = legs.price(fastest_v, 0.0)
    scale = max(float(fuel_fast.sum()) / fastest, 1e-12)
    step = LAMBDA_FIRST_STEP
    if lam_lo is not None:
        start = max(1.5 * lam_lo, scale)
    elif guess is not None and math.isfinite(guess) and guess > 0.0:
        start = float(guess)
    else:
        start, step = scale, LAMBDA_COLD_STEP
    # Points (log λ, arrival − required, speeds); the late side (f > 0) and the early side.
    late = None if lam_lo is None else (math.log(lam_lo), t_lo - required_s, None)
    early = None
    x = math.log(start)
    t, v = arrival(start)
    point = (x, t - required_s, v)
    zero_checked = lam_lo is not None
    first_step = step
    for _ in range(LAMBDA_BRACKET_STEPS):
        if point[1] <= 0.0:
            early = point
            if -point[1] <= tol:
                return math.exp(point[0]), point[2], ''
        else:
            late = point
        if early is not None and late is not None:
            break
        if early is not None and not zero_checked and step > first_step:
            zero_checked = True             # a second step down: does the RTA bind at all?
            t0, v0 = arrival(0.0)
            if t0 <= required_s:
                return 0.0, v0, 'the required arrival does not bind: least fuel arrives early'
        last = point
        direction = 1.0 if early is None else -1.0
        x = last[0] + direction * step
        t, v = arrival(math.exp(x))
        point = (x, t - required_s, v)
        if point[1] * last[1] > 0.0 and math.isfinite(point[1]) and point[1] != last[1]:
            # Same side: a secant step past the root (at least doubling, bounded growth).
            to_root = abs(point[1] * step / (point[1] - last[1]))
            grow = to_root / step if point[1] / last[1] < 1.0 else LAMBDA_STEP_GROWTH
            step *= min(max(2.0, 1.5 * grow), LAMBDA_STEP_GROWTH)
        else:
            step *= 2.0
    else:
        return math.inf, fastest_v, ''
    best = [early]
    known = {late[0]: late[1], early[0]: early[1]}

    class _Met(Exception):
        pass

    def miss(x):
        if x in known:
            return known[x]
        t, v = arrival(math.exp(x))
        f = t - required_s
        if f <= 0.0:
            if f > best[0][1]:
                best[0] = (x, f, v)
            if -f <= tol:
                raise _Met
        return f

    try:
        optimize.brentq(miss, late[0], early[0], xtol=1e-13, rtol=4.0 * np.finfo(float).eps,
                        maxiter=LAMBDA_STEPS)
    except (_Met, RuntimeError):
        pass
    x, _, v = best[0]
    return math.exp(x), v, ''


def schedule(performance, sea, xy, *, objective='fuel', required_s=math.nan,
             departure_time_s=0.0, max_power_kw=None, wave_period_s=None,
             charter_usd_per_day=None, fuel_usd_per_t=None, node_times_s=None,
             quadrature=DEFAULT_QUADRATURE, avoidance=None, price_guess=None):
    """
    Return the :class:`SpeedSchedule` of the polyline ``xy`` (N+1, 2) for ``objective``.

    ``performance`` a :class:`~ship_routing.sea.performance.ShipPerformance`;
    ``sea`` a :class:`~ship_routing.sea.motion.Sea` (waves, currents, chart
    scale); ``objective`` 'time' (every leg at its greatest speed at
    ``max_power_kw``, default the MCR), 'fuel' (least fuel arriving within
    ``required_s`` of the departure; required) or 'cost' (least
    ``charter_usd_per_day``·time + ``fuel_usd_per_t``·fuel, and within
    ``required_s`` when given); ``wave_period_s`` the voyage's Tp (needed
    with an added-resistance model in waves; the wave field's own period
    where it has one, as :class:`~ship_routing.sea.performance.PowerSetting`);
    ``node_times_s`` (N, q) a first
    guess of the times at the nodes (seconds after the fields' reference;
    default: the fastest schedule's); ``avoidance`` an
    :class:`~ship_routing.sea.imo_avoidance.Avoidance` whose avoid rules
    no leg's speed may break at any node (the waves' own period), or None;
    ``price_guess`` a first λ (kg/s) to bracket from (e.g. a nearby route's).
    """
    if objective not in OBJECTIVES:
        raise ValueError(f'objective must be one of {list(OBJECTIVES)}, got {objective!r}')
    required_s = float(required_s)
    if objective == 'fuel' and not math.isfinite(required_s):
        raise ValueError('objective fuel needs a required arrival (arrive_by), got none')
    if math.isfinite(required_s) and required_s <= 0.0:
        raise ValueError(f'the required arrival must be after the departure, got '
                         f'{required_s!r} s after it')
    lam_fixed = None
    if objective == 'cost':
        if charter_usd_per_day is None or fuel_usd_per_t is None:
            raise ValueError('objective cost needs charter_usd_per_day and fuel_usd_per_t, got '
                             f'{charter_usd_per_day!r} and {fuel_usd_per_t!r}')
        lam_fixed = (float(positive('charter_usd_per_day', charter_usd_per_day)) / 86400.0) / \
            (float(positive('fuel_usd_per_t', fuel_usd_per_t)) / 1000.0)
    max_power_kw = performance.mcr_kw if max_power_kw is None else \
        positive('max_power_kw', max_power_kw)
    if max_power_kw > performance.mcr_kw * (1.0 + 1e-12):
        raise ValueError(f'max_power_kw = {max_power_kw!r} is above mcr_kw = '
                         f'{performance.mcr_kw!r}')
    xy = np.asarray(xy, dtype=float)
    n = xy.shape[0] - 1
    q = count('quadrature', quadrature)
    nodes = 0.5 * (np.polynomial.legendre.leggauss(q)[0] + 1.0)
    times = None if node_times_s is None else np.asarray(node_times_s, dtype=float)
    result = None
    for _ in range(MAX_TIME_PASSES):
        first = times is None
        when = np.full((n, q), float(departure_time_s)) if first else times
        legs = _Legs(performance, leg_sea(sea, xy, when, q), wave_period_s, max_power_kw,
                     avoidance)
        if result is not None:
            # The last pass's answers warm-start this one's (checked against its own grid).
            legs._history = result[0]._history[-2:]
        lo, hi, ok = legs.speed_range()
        if first:
            # The fastest schedule's node times, then priced again there.
            t_leg = legs.price(hi, 0.0)[1]
            if not np.all(np.isfinite(t_leg)):
                result = (legs, math.inf, hi, ok, '', hi)
                break
            start = departure_time_s + np.concatenate(([0.0], np.cumsum(t_leg)[:-1]))
            times = start[:, None] + nodes[None, :] * t_leg[:, None]
            if not time_dependent(sea):
                result = (legs,) + _solve(legs, objective, lam_fixed, required_s, lo, hi, ok,
                                          price_guess) + (hi,)
                break
            continue
        guess = price_guess if result is None else result[1]
        if objective != 'time':
            _adjoint(legs, sea, xy, when, q, wave_period_s, max_power_kw,
                     hi if result is None else result[2], avoidance)
        result = (legs,) + _solve(legs, objective, lam_fixed, required_s, lo, hi, ok,
                                  guess) + (hi,)
        t_leg = legs.price(result[2], 0.0)[1]
        if not np.all(np.isfinite(t_leg)):
            break
        start = departure_time_s + np.concatenate(([0.0], np.cumsum(t_leg)[:-1]))
        new = start[:, None] + nodes[None, :] * t_leg[:, None]
        moved = float(np.max(np.abs(new - times)))
        times = new
        if moved <= TIME_TOL_S:
            break
    legs, lam, v, ok, note, hi = result
    tol_s = arrival_tolerance_s(sea, required_s) if math.isfinite(required_s) else 0.0
    return _result(legs, objective, lam, v, ok, note, required_s, performance, hi, tol_s)


def _adjoint(legs, sea, xy, when, q, wave_period_s, max_power_kw, v, avoidance=None):
    """
    Set ``legs.a``, ``legs.b``: what a later start of the later legs costs (module notes).

    With s_j leg j's start, J_{≥j} = Σ_{i≥j} (F_i + λ·T_i) changes by
    μ_j = ∂F_j/∂s + λ·∂T_j/∂s + μ_{j+1}·(1 + ∂T_j/∂s) per second of delay
    (μ_N = 0); μ_j = A_j + λ·B_j, and leg k's time is priced at
    λ + μ_{k+1} = λ·(1 + B_{k+1}) + A_{k+1}.  The partials by a forward
    difference of ``TIME_PROBE_S`` at the schedule ``v``.
    """
    probe = _Legs(legs.perf, leg_sea(sea, xy, when + TIME_PROBE_S, q), wave_period_s,
                  max_power_kw, avoidance)
    _, t0, f0, _ = legs.price(v, 0.0)
    _, t1, f1, _ = probe.price(v, 0.0)
    with np.errstate(invalid='ignore'):
        df = np.where(np.isfinite(f0) & np.isfinite(f1), (f1 - f0) / TIME_PROBE_S, 0.0)
        dt = np.where(np.isfinite(t0) & np.isfinite(t1), (t1 - t0) / TIME_PROBE_S, 0.0)
    a = np.zeros(legs.n + 1)
    b = np.zeros(legs.n + 1)
    for j in range(legs.n - 1, -1, -1):
        a[j] = df[j] + a[j + 1] * (1.0 + dt[j])
        b[j] = dt[j] + b[j + 1] * (1.0 + dt[j])
    legs.a, legs.b = a[1:], b[1:]


def time_dependent(sea):
    """Return True when the sea's waves, currents or wind change with time (two slabs or more)."""
    fields = (sea.waves, sea.currents, getattr(sea, 'wind', None))
    return any(_times(f) is not None for f in fields)


def arrival_tolerance_s(sea, required_s):
    """
    Return how late (s) a schedule of ``sea`` for ``required_s`` may arrive and be on time.

    ``ARRIVAL_RTOL``·``required_s`` in a static sea (the λ search's own
    tolerance); ``TIME_TOL_S`` in a changing sea, where the fixed point of
    the node times determines the arrival no closer than that (module notes).
    """
    if time_dependent(sea):
        return TIME_TOL_S
    return ARRIVAL_RTOL * float(required_s)


def _solve(legs, objective, lam_fixed, required_s, lo, hi, ok, guess=None):
    if objective == 'time':
        return math.inf, hi.copy(), ok, ''
    lam, v, note = _solve_price(legs, lam_fixed, required_s, lo, hi, ok, guess)
    return lam, v, ok, note


def _result(legs, objective, lam, v, ok, note, required_s, performance, hi, tol_s=0.0):
    _, time, fuel, power = legs.price(v, 0.0)
    earliest = float(legs.price(hi, 0.0)[1].sum())
    feasible = bool(ok.all() and np.all(np.isfinite(time)))
    total = float(time.sum())
    late = math.nan
    message = note
    if math.isfinite(required_s):
        over = total - required_s
        late = (over if over > tol_s else 0.0) if feasible else math.inf
        if late == 0.0 and note == 'late':
            message = (f'the required arrival is the earliest arrival, within {tol_s:.3g} s: '
                       f'the fastest schedule at max_power_kw {legs.max_power_kw:.6g}, '
                       f'{over:+.3g} s on it')
        elif late > 0.0:
            message = (f'the required arrival cannot be met: the earliest arrival is '
                       f'{earliest / 3600.0:.2f} h after departure, {late / 3600.0:.2f} h late'
                       f' (the fastest schedule at max_power_kw {legs.max_power_kw:.6g})')
    if not feasible:
        bad = int(np.flatnonzero(~(ok & np.isfinite(time)))[0])
        message = (f"leg {bad} has no speed through water within the ship's range at "
                   f'max_power_kw {legs.max_power_kw:.6g} (and '
                   f'{int(np.sum(~(ok & np.isfinite(time)))) - 1} more legs)')
    mid = legs.heading(v)[:, legs.legs.frac.size // 2]
    with np.errstate(divide='ignore', invalid='ignore'):
        true_m = (legs.legs.s_m[:, None] * legs.legs.weights[None, :] / legs.legs.scale).sum(
            axis=1)
        ground = np.where(np.isfinite(time) & (time > 0), true_m / time, 0.0)
    fuel_total = float(fuel.sum()) if feasible else math.inf
    return SpeedSchedule(
        water_speed_ms=v, power_kw=power, fuel_kg=fuel, time_s=time, heading=mid,
        ground_speed_ms=ground, eta_s=np.concatenate(([0.0], np.cumsum(time))),
        fuel_kg_total=fuel_total, co2_kg=float(performance.co2_kg(fuel_total)),
        travel_time_s=total if feasible else math.inf, objective=objective,
        required_s=required_s, earliest_s=earliest, late_s=late,
        price_kg_per_s=float(lam), feasible=feasible, message=message)
