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
then in the grid cells either side of the best by Brent's minimisation
(golden section and parabolic steps), to ``SPEED_TOL_MS``; the legs are
priced and minimised compiled, per leg
(:mod:`ship_routing.solve.schedule_kernel`, the power by the ship's
compiled balance of :mod:`ship_routing.sea.performance_kernel`: the same
formula as the speed at a power).

Minimising Σ J_k is the Lagrangian of "least fuel such that Σ time_k = T"
(Everett's theorem: a minimiser for some λ is optimal among schedules of
its own arrival); the arrival falls as λ rises, so λ is found by regula
falsi on log λ (Illinois, ``LAMBDA_STEPS`` at most) such that the arrival
meets the required time, on the early side.  λ = 0 is the least fuel regardless of
time (the ship then arrives early: the RTA does not bind); λ → ∞ is the
fastest schedule (every leg at its greatest speed; a fuel schedule found
there reports λ = ∞, so no other route is planned for an RTA at the
earliest arrival).  An RTA earlier than the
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

from ship_routing.sea import performance_kernel as pk
from ship_routing.sea.fields import UNDEFINED_DIRECTION
from ship_routing.sea.performance_kernel import CompiledBalance
from ship_routing.solve import schedule_kernel
from ship_routing.units import KN_MS
from ship_routing.validation import count, positive

#: Speeds of the coarse grid of each leg's 1-D search.
GRID_POINTS = 9
#: Absolute tolerance of a leg's speed (m/s) in its 1-D minimisation: at the minimum its
#: fuel + λ·time is flat, so this costs ~(1e-7)² of it (the arrival is met by λ, exactly).
SPEED_TOL_MS = 1e-6
#: Absolute tolerance (m/s) of a leg's speed limits (the power limit, the SFOC curve's
#: least load), found by bisection.
LIMIT_TOL_MS = 1e-13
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
#: The λ search stops at an early arrival within this fraction of ARRIVAL_RTOL (its steps
#: converge superlinearly: about one step more; the legs' minima resolve the arrival to
#: ~3e-10 of it, the floor), else at its best early one.
ARRIVAL_AIM = 0.1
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


def _vector(field, x, y, t, shape):
    """Return (u, v, finite) of a current or wind field at the points: u, v 0 where not finite."""
    sample = _sample(field, x, y, t)
    u = np.broadcast_to(np.asarray(sample.u, dtype=float), shape)
    v = np.broadcast_to(np.asarray(sample.v, dtype=float), shape)
    good = np.isfinite(u) & np.isfinite(v)
    return np.where(good, u, 0.0), np.where(good, v, 0.0), good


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
        u, v, good = _vector(sea.currents, x, y, t, shape)
        ok &= good
        cos_t, sin_t = np.cos(track), np.sin(track)
        c_par = u * cos_t + v * sin_t
        c_perp = -u * sin_t + v * cos_t
    wind_speed = wind_from = None
    if getattr(sea, 'wind', None) is not None:
        u, v, good = _vector(sea.wind, x, y, t, shape)
        ok &= good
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


def node_times(departure_time_s, time_s, quadrature=DEFAULT_QUADRATURE):
    """
    Return the times (N, q) at the legs' Gauss–Legendre nodes, legs sailed in ``time_s`` (N,).

    Seconds on the departure's clock: leg k starts at ``departure_time_s`` +
    Σ_{j<k} time_j and is at the fraction (node + 1)/2 of itself after that
    fraction of its time.
    """
    frac = 0.5 * (np.polynomial.legendre.leggauss(count('quadrature', quadrature))[0] + 1.0)
    start = departure_time_s + np.concatenate(([0.0], np.cumsum(time_s)[:-1]))
    return start[:, None] + frac[None, :] * time_s[:, None]


class Legs:
    """
    Time, fuel and power of every leg at water speeds V (N,), for one :class:`LegSea`.

    The legs' arrays packed once for :mod:`ship_routing.solve.schedule_kernel`,
    which prices them (the module notes' formulas, compiled) and minimises each
    leg's fuel + λ·time.  :meth:`at` samples a route's legs in a sea;
    :meth:`speed_range` gives the speeds each leg allows, :meth:`price` a
    leg's time and fuel at a speed, :meth:`schedule` the
    :class:`SpeedSchedule` of chosen speeds (as :func:`schedule` reports its own).
    """

    @classmethod
    def at(cls, performance, sea, xy, node_times_s, wave_period_s=None, max_power_kw=None,
           avoidance=None, quadrature=DEFAULT_QUADRATURE):
        """
        Return the Legs of the polyline ``xy`` in ``sea`` at ``node_times_s`` (N, q).

        Arguments as :func:`schedule` (``max_power_kw`` default the MCR) and
        :func:`leg_sea`.
        """
        return cls(performance, leg_sea(sea, xy, node_times_s, quadrature), wave_period_s,
                   performance.mcr_kw if max_power_kw is None else max_power_kw, avoidance)

    def __init__(self, performance, legs, wave_period_s, max_power_kw, avoidance=None):
        self.perf = performance
        self.avoidance = avoidance
        self.legs = legs
        self.tp = np.nan if wave_period_s is None else float(wave_period_s)
        # Each node's peak period from the wave field, the voyage's where it has none (as
        # PowerSetting takes it).
        self.node_tp = self.tp if legs.tp is None else \
            np.where(np.isnan(legs.tp), self.tp, legs.tp)
        self.max_power_kw = float(max_power_kw)
        self.n = legs.s_m.size
        # The price of time leg k adds to the later legs (the adjoint): λ·b_k + a_k.
        self.a = np.zeros(self.n)
        self.b = np.zeros(self.n)
        shape = legs.hs.shape

        def nodes(a, dtype=np.float64):
            return np.require(np.broadcast_to(a, shape), dtype, ('C', 'W'))

        def flat(a):
            return np.require(a, np.float64, ('C', 'W'))

        wind = legs.wind_speed is not None
        self._args = (flat(legs.s_m), flat(legs.weights), flat(legs.track), nodes(legs.hs),
                      nodes(legs.wave_from), nodes(legs.c_par), nodes(legs.c_perp),
                      nodes(legs.scale), nodes(legs.ok, np.bool_), nodes(self.node_tp),
                      nodes(np.nan if legs.tp is None else legs.tp),
                      nodes(legs.wind_speed if wind else 0.0),
                      nodes(legs.wind_from if wind else 0.0))
        self._ship = CompiledBalance.of(performance).packed
        self._sfoc = getattr(performance, '_packed_sfoc', None)
        if self._sfoc is None:
            self._sfoc = schedule_kernel.pack_sfoc(performance.sfoc, performance.mcr_kw)
            performance._packed_sfoc = self._sfoc
        rules = avoidance is not None and bool(avoidance.avoid)
        self._prm = np.require(avoidance._params, np.float64, ('C', 'W')) if rules else \
            np.empty(0)

    def heading(self, v):
        """Return the heading α (N, q) holding each leg at water speed v (N,)."""
        ratio = np.clip(-self.legs.c_perp / v[:, None], -1.0, 1.0)
        return self.legs.track[:, None] + np.arcsin(ratio)

    def rel(self, v):
        """Return the waves' direction relative to the bow (N, q) at water speeds v (N,)."""
        lg = self.legs
        return np.where(np.isnan(lg.wave_from), 0.0, lg.wave_from - self.heading(v))

    def _refuse(self, code, k, i, v):
        """Raise the exact path's error for what the kernel refused at leg k, node i."""
        lg = self.legs
        v = np.clip(np.atleast_1d(float(v)), self.perf.min_speed_ms, self.perf.max_speed_ms) \
            if code != pk.BAD_SPEED else np.atleast_1d(float(v))
        heading = lg.track[k] + np.arcsin(np.clip(-lg.c_perp[k, i] / v, -1.0, 1.0))
        rel = 0.0 if np.isnan(lg.wave_from[k, i]) else lg.wave_from[k, i] - heading
        wind = () if lg.wind_speed is None else (lg.wind_speed[k, i], lg.wind_from[k, i] - heading)
        p = self.perf.power_kw(v, lg.hs[k, i], rel, np.broadcast_to(self.node_tp, lg.hs.shape)[
            k, i], *wind)
        if code == schedule_kernel.BAD_LOAD:
            self.perf.fuel_rate_kg_per_s(np.clip(p, 0.0, self.perf.mcr_kw))
        raise AssertionError(f'the compiled schedule refused leg {k} node {i} that the checks '
                             f'pass (code {code})')

    def _done(self, result, v):
        code, k, i = result
        if code != pk.OK:
            self._refuse(code, k, i, v[k] if v is not None else self.perf.min_speed_ms)

    def power(self, v):
        """Return the brake power P (kW; N × q) at every node at water speeds v (N,)."""
        v = np.require(v, np.float64, ('C', 'W'))
        out = np.empty(self.legs.hs.shape)
        self._done(schedule_kernel.node_powers(v, self._args, self._ship, out), v)
        return out

    def price(self, v, lam):
        """Return (J, time, fuel, mean power) per leg at water speeds v (N,), λ (kg/s)."""
        v = np.require(v, np.float64, ('C', 'W'))
        lam = np.require(np.broadcast_to(np.asarray(lam, dtype=float), v.shape), np.float64,
                         ('C', 'W'))
        j, time, fuel, mean_p = (np.empty(v.size) for _ in range(4))
        self._done(schedule_kernel.prices(v, lam, self._args, self._ship, self._sfoc,
                                          self.max_power_kw, self._prm, j, time, fuel, mean_p),
                   v)
        return j, time, fuel, mean_p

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
        ok &= ~(self.power(lo).max(axis=1) > self.max_power_kw)
        todo = ok & (self.power(hi).max(axis=1) > self.max_power_kw)
        if todo.any():
            hi = self._crossing(todo, lo, hi, self.max_power_kw, True)
        # IMO avoid rules: the fastest speed outside every region at every node.
        hi = np.where(ok, self.safe_cap(hi), hi)
        ok &= lo <= hi
        # The engine's least load of its SFOC curve (no fuel rate is known below it).
        p_min = perf.sfoc.min_load * perf.mcr_kw
        if p_min > 0.0:
            ok &= ~(self.power(hi).min(axis=1) < p_min)
            todo = ok & (self.power(lo).min(axis=1) < p_min)
            if todo.any():
                lo = self._crossing(todo, lo, hi, p_min, False)
        return lo, hi, ok

    def _crossing(self, todo, lo, hi, limit, top):
        """
        Return lo (``top``: hi) with the legs ``todo`` at their crossing of ``limit``.

        ``top``: the largest speed with every node's power ≤ the limit
        (above it at hi); else the smallest with every node's power ≥ it
        (below it at lo); to ``LIMIT_TOL_MS`` (schedule_kernel.crossings).
        """
        out = np.require((hi if top else lo).copy(), np.float64, ('C', 'W'))
        lo = np.require(lo, np.float64, ('C', 'W'))
        hi = np.require(hi, np.float64, ('C', 'W'))
        self._done(schedule_kernel.crossings(np.flatnonzero(todo), lo, hi, float(limit), top,
                                             LIMIT_TOL_MS, self._args, self._ship, out), None)
        return out

    def best(self, lam, lo, hi, ok):
        """
        Return the water speed (N,) minimising J_k on [lo_k, hi_k].

        A grid of ``GRID_POINTS`` speeds, then Brent's minimisation in the
        grid's best cells to ``SPEED_TOL_MS``
        (:func:`ship_routing.solve.schedule_kernel.best_speeds`).
        """
        if not np.isfinite(lam):
            return hi.copy()
        lam = np.require(lam * (1.0 + self.b) + self.a, np.float64, ('C', 'W'))
        out = np.empty(self.n)
        self._done(schedule_kernel.best_speeds(
            lam, np.require(lo, np.float64, ('C', 'W')), np.require(hi, np.float64, ('C', 'W')),
            np.require(ok, np.bool_, ('C', 'W')), GRID_POINTS, SPEED_TOL_MS, self._args,
            self._ship, self._sfoc, self.max_power_kw, self._prm, out), None)
        return out

    def schedule(self, v, ok, hi, objective, *, required_s=math.nan, price_kg_per_s=math.nan,
                 note='', tol_s=0.0):
        """
        Return the :class:`SpeedSchedule` of the legs sailed at water speeds ``v`` (N,).

        ``ok`` (N,) the legs that have a speed (:meth:`speed_range`), ``hi``
        their greatest (the earliest arrival); ``objective`` and
        ``price_kg_per_s`` (λ) as reported; ``required_s`` the required
        arrival (NaN: none) and ``tol_s`` how late it may be met (``late_s``
        0 within it); ``note`` the message (``'late'``: the search's own).
        """
        _, time, fuel, power = self.price(v, 0.0)
        earliest = float(self.price(hi, 0.0)[1].sum())
        feasible = bool(ok.all() and np.all(np.isfinite(time)))
        total = float(time.sum())
        late = math.nan
        message = note
        if math.isfinite(required_s):
            over = total - required_s
            late = (over if over > tol_s else 0.0) if feasible else math.inf
            if late == 0.0 and note == 'late':
                message = (f'the required arrival is the earliest arrival, within {tol_s:.3g} s: '
                           f'the fastest schedule at max_power_kw {self.max_power_kw:.6g}, '
                           f'{over:+.3g} s on it')
            elif late > 0.0:
                message = (f'the required arrival cannot be met: the earliest arrival is '
                           f'{earliest / 3600.0:.2f} h after departure, {late / 3600.0:.2f} h late'
                           f' (the fastest schedule at max_power_kw {self.max_power_kw:.6g})')
        if not feasible:
            bad = int(np.flatnonzero(~(ok & np.isfinite(time)))[0])
            message = (f"leg {bad} has no speed through water within the ship's range at "
                       f'max_power_kw {self.max_power_kw:.6g} (and '
                       f'{int(np.sum(~(ok & np.isfinite(time)))) - 1} more legs)')
        mid = self.heading(v)[:, self.legs.frac.size // 2]
        with np.errstate(divide='ignore', invalid='ignore'):
            true_m = (self.legs.s_m[:, None] * self.legs.weights[None, :] / self.legs.scale).sum(
                axis=1)
            ground = np.where(np.isfinite(time) & (time > 0), true_m / time, 0.0)
        fuel_total = float(fuel.sum()) if feasible else math.inf
        return SpeedSchedule(
            water_speed_ms=v, power_kw=power, fuel_kg=fuel, time_s=time, heading=mid,
            ground_speed_ms=ground, eta_s=np.concatenate(([0.0], np.cumsum(time))),
            fuel_kg_total=fuel_total, co2_kg=float(self.perf.co2_kg(fuel_total)),
            travel_time_s=total if feasible else math.inf, objective=objective,
            required_s=required_s, earliest_s=earliest, late_s=late,
            price_kg_per_s=float(price_kg_per_s), feasible=feasible, message=message)


def _solve_price(legs, lam_fixed, required_s, lo, hi, ok, guess=None):
    """
    Return (λ, v, note): the price of time whose schedule meets ``required_s`` (module notes).

    The arrival falls as λ rises.  From ``guess`` (a nearby route's or the
    last pass's λ; else the fastest schedule's fuel rate) λ is bracketed on
    log λ by a step of ``LAMBDA_FIRST_STEP`` (``LAMBDA_COLD_STEP`` without a
    guess), then secant steps (at least
    doubling, at most ``LAMBDA_STEP_GROWTH``-fold), and found by Brent's
    method on log λ (``scipy.optimize.brentq``), stopped at the first
    schedule on the early side within ``ARRIVAL_AIM``·``ARRIVAL_RTOL`` of the
    required time, else at the latest early one found (the early end of the
    final bracket where the arrival jumps).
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
    tol = ARRIVAL_AIM * ARRIVAL_RTOL * required_s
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
    times = None if node_times_s is None else np.asarray(node_times_s, dtype=float)
    result = None
    for _ in range(MAX_TIME_PASSES):
        first = times is None
        when = np.full((n, q), float(departure_time_s)) if first else times
        legs = Legs.at(performance, sea, xy, when, wave_period_s, max_power_kw, avoidance, q)
        lo, hi, ok = legs.speed_range()
        if first:
            # The fastest schedule's node times, then priced again there.
            t_leg = legs.price(hi, 0.0)[1]
            if not np.all(np.isfinite(t_leg)):
                result = (legs, math.inf, hi, ok, '', hi)
                break
            times = node_times(departure_time_s, t_leg, q)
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
        new = node_times(departure_time_s, t_leg, q)
        moved = float(np.max(np.abs(new - times)))
        times = new
        if moved <= TIME_TOL_S:
            break
    legs, lam, v, ok, note, hi = result
    tol_s = arrival_tolerance_s(sea, required_s) if math.isfinite(required_s) else 0.0
    return legs.schedule(v, ok, hi, objective, required_s=required_s, price_kg_per_s=lam,
                         note=note, tol_s=tol_s)


def _adjoint(legs, sea, xy, when, q, wave_period_s, max_power_kw, v, avoidance=None):
    """
    Set ``legs.a``, ``legs.b``: what a later start of the later legs costs (module notes).

    With s_j leg j's start, J_{≥j} = Σ_{i≥j} (F_i + λ·T_i) changes by
    μ_j = ∂F_j/∂s + λ·∂T_j/∂s + μ_{j+1}·(1 + ∂T_j/∂s) per second of delay
    (μ_N = 0); μ_j = A_j + λ·B_j, and leg k's time is priced at
    λ + μ_{k+1} = λ·(1 + B_{k+1}) + A_{k+1}.  The partials by a forward
    difference of ``TIME_PROBE_S`` at the schedule ``v``.
    """
    probe = Legs.at(legs.perf, sea, xy, when + TIME_PROBE_S, wave_period_s, max_power_kw,
                    avoidance, q)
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
    if lam_fixed is None and math.isfinite(lam) and np.array_equal(v, hi):
        # Every leg at its greatest speed: the fastest schedule, whose price is λ → ∞ (an
        # RTA at the earliest arrival itself: no other route or speed is on time and cheaper).
        lam = math.inf
    return lam, v, ok, note
