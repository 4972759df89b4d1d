# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Speed as a control in the global search and the corridor optimiser (issue #20 item 2)."""

import functools

import numpy as np
import pytest
from scipy.optimize import minimize_scalar
from ship_routing.sea import fields, motion
from ship_routing.sea.fields import CurrentSample
from ship_routing.sea.performance import PowerSetting, ShipPerformance
from ship_routing.solve import fuel_route, objective, pipeline
from ship_routing.solve.objective import Voyage
from ship_routing.units import kn_to_ms, nm_to_m

MCR = 30000.0
SFOC = 170.0
CUBE = [[v, MCR * (v / 25.0) ** 3] for v in np.arange(10.0, 25.001, 0.05)]
C_KW = MCR / kn_to_ms(25.0) ** 3
D = nm_to_m(1200.0)


@functools.lru_cache(maxsize=None)
def _ship():
    return ShipPerformance(CUBE, MCR, SFOC, 'HFO', 0.7)


class Jet:
    """A favourable jet along +x: u = c·exp(−((y − y0)/σ)²), v = 0."""

    def __init__(self, c, y0, sigma):
        self.c, self.y0, self.sigma = c, y0, sigma

    def sample(self, x, y, t=0.0):
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        return CurrentSample(self.c * np.exp(-((y - self.y0) / self.sigma) ** 2),
                             np.zeros(x.shape))


@pytest.mark.parametrize('u_kn, v_kn, track_deg',
                         [(0.0, 0.0, 0.0), (2.0, 1.0, 30.0), (-1.5, 0.5, 0.0)])
def test_the_pointwise_cost_is_the_least_fuel_plus_price_of_time_per_metre(u_kn, v_kn,
                                                                           track_deg):
    """
    c* = min_V (SFOC·k·V³ + λ)/G(V), G = √(V² − c⊥²) + c∥: against scipy's bounded minimum.

    The pseudo speed is (F̄ + λ)/c* (5e-5: levels and a parabola) and V* the argmin (1 %).
    """
    ship = _ship()
    lam, rate = 0.4, 0.3
    u, v = kn_to_ms(u_kn), kn_to_ms(v_kn)
    inner = motion.Sea(PowerSetting(ship, MCR), None, fields.UniformCurrent(u, v))
    sea = fuel_route.PricedSea(inner, ship, lam, rate, MCR)
    track = np.radians(track_deg)
    c_par = u * np.cos(track) + v * np.sin(track)
    c_perp = -u * np.sin(track) + v * np.cos(track)

    def cost(speed):
        return (SFOC / 3.6e6 * C_KW * speed ** 3 + lam) / (np.sqrt(speed ** 2 - c_perp ** 2)
                                                           + c_par)

    best = minimize_scalar(cost, bounds=(ship.min_speed_ms, ship.max_speed_ms),
                           method='bounded', options={'xatol': 1e-10})
    mg = sea.made_good(np.array([1000.0]), np.array([0.0]), track)
    assert bool(mg.feasible[0])
    assert float(mg.ground_speed[0]) == pytest.approx((rate + lam) / best.fun, rel=5e-5)
    assert float(mg.water_speed[0]) == pytest.approx(best.x, rel=1e-2)
    assert np.sin(float(mg.heading[0]) - track) == pytest.approx(-c_perp / best.x, abs=1e-2)


def test_a_priced_sea_refuses_a_bad_price_or_rate():
    """λ must be finite and ≥ 0, F̄ finite and > 0 (named)."""
    inner = motion.Sea(PowerSetting(_ship(), MCR))
    with pytest.raises(ValueError, match='price_kg_per_s'):
        fuel_route.PricedSea(inner, _ship(), -1.0, 0.3, MCR)
    with pytest.raises(ValueError, match='mean_rate_kg_per_s'):
        fuel_route.PricedSea(inner, _ship(), 0.1, 0.0, MCR)


def _fuel_plan(currents, required_s, joint):
    settings = pipeline.Settings(spacing_m=nm_to_m(60.0))
    voyage = Voyage(_ship(), 'fuel', required_s=required_s)
    if joint:
        return pipeline.plan(None, None, (0.0, 0.0), (D, 0.0), settings, currents=currents,
                             require_waves=False, voyage=voyage).route
    saved = objective._joint
    objective._joint = lambda voyage, sea, best, sched, note, *args: (best, sched, note)
    try:
        return pipeline.plan(None, None, (0.0, 0.0), (D, 0.0), settings, currents=currents,
                             require_waves=False, voyage=voyage).route
    finally:
        objective._joint = saved


def test_the_joint_route_and_speed_beat_the_two_power_settings_in_a_jet():
    """
    A 4 kn jet 200 n mi off the chord (σ 30 n mi), RTA at 12 kn made good on the chord.

    Riding the jet burns far less than the great circle (the schedule on the
    straight route: 56 402 kg, computed here), and the fuel-optimal ship
    slows inside it, where a constant-power ship does not: the joint route
    (least fuel + λ·time with the speed a control) beats the better of the
    two time-optimal routes by more than 0.01 %, arrives on time, and the
    great circle's own schedule bounds both from above.  From below,
    independently of any route: the ship makes good at most V + c_max along
    x, so over its T_a ≤ T hours under way (T_a ≥ d/(V_max + c_max)) its
    mean V is at least (d − c_max·T_a)/T_a and V_min; F convex, fuel ≥
    min over T_a of T_a·F(that mean) (Jensen): 28 t against its 46 t.
    """
    cur = Jet(kn_to_ms(4.0), nm_to_m(200.0), nm_to_m(30.0))
    t = D / kn_to_ms(12.0)
    old = _fuel_plan(cur, t, joint=False)
    new = _fuel_plan(cur, t, joint=True)
    sea = motion.Sea(PowerSetting(_ship(), MCR), None, cur)
    straight = objective.schedule_route(Voyage(_ship(), 'fuel', required_s=t), sea,
                                        type('R', (), {'xy': np.array([[0.0, 0.0], [D, 0.0]]),
                                                       'departure_time_s': 0.0})())
    assert new.late_s == 0.0 and new.travel_time_s <= t
    assert new.fuel_kg < old.fuel_kg * (1.0 - 1e-4)
    assert new.fuel_kg < 0.85 * straight.fuel_kg_total
    sail = np.linspace(D / (_ship().max_speed_ms + kn_to_ms(4.0)), t, 2001)
    mean = np.maximum((D - kn_to_ms(4.0) * sail) / sail, _ship().min_speed_ms)
    lower = float(np.min(sail * SFOC / 3.6e6 * C_KW * mean ** 3))
    assert lower < new.fuel_kg
    assert 'jointly' in new.message
    # The joint route beat the fastest, so no route at the mean power was planned.
    assert 'mean power' not in new.message and 'mean power' in old.message
    assert new.max_displacement_m == pytest.approx(nm_to_m(200.0), rel=0.1)


# --- wind and the waves' own period in the priced sea ------------------------------------

D_WIND = nm_to_m(600.0)
WIND_SETTINGS = pipeline.Settings(spacing_m=nm_to_m(30.0))


class HalfWind:
    """A uniform wind (u, 0) where y < y0, calm air from y0 on."""

    def __init__(self, u, y0):
        self.u, self.y0 = u, y0

    def sample(self, x, y, t=0.0):
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        return fields.WindSample(np.where(y < self.y0, self.u, 0.0), np.zeros(x.shape))


@functools.lru_cache(maxsize=None)
def _wind_ship():
    from wind_ship import performance_with_wind
    return performance_with_wind()


def _head_wind_kw(v, u):
    """c·V³ + ½ρ_a·A_F·C_X(0)·((U + V)² − V²)·V/η (Blendermann at γ = 0, test_motion_wind)."""
    from ship_routing.sea.wind_resistance import RHO_AIR
    return C_KW * v ** 3 + 0.5 * RHO_AIR * 740.0 * 0.55 * ((u + v) ** 2 - v * v) * v / 700.0


def test_the_priced_sea_prices_a_head_wind_at_every_level():
    """c* = min_V (SFOC·P_w(V) + λ)/V with the wind's balance power: scipy's bounded minimum."""
    ship = _wind_ship()
    lam, rate, u = 0.4, 0.3, kn_to_ms(40.0)
    inner = motion.Sea(PowerSetting(ship, MCR), wind=fields.UniformWind(-u, 0.0))
    sea = fuel_route.PricedSea(inner, ship, lam, rate, MCR)

    def cost(speed):
        return (SFOC / 3.6e6 * _head_wind_kw(speed, u) + lam) / speed

    best = minimize_scalar(cost, bounds=(ship.min_speed_ms, ship.max_speed_ms),
                           method='bounded', options={'xatol': 1e-10})
    calm = minimize_scalar(lambda v: (SFOC / 3.6e6 * C_KW * v ** 3 + lam) / v,
                           bounds=(ship.min_speed_ms, ship.max_speed_ms), method='bounded')
    mg = sea.made_good(np.array([1000.0, 2000.0]), np.array([0.0, 5.0]), 0.0)
    assert mg.feasible.all()
    np.testing.assert_allclose(mg.ground_speed, (rate + lam) / best.fun, rtol=5e-5)
    np.testing.assert_allclose(mg.water_speed, best.x, rtol=1e-2)
    # The wind costs far more than the tolerance: without it c* is 10 % lower.
    assert calm.fun < 0.9 * best.fun


def test_a_fuel_plan_in_a_uniform_wind_is_the_balances_closed_form():
    """40 kn head wind, RTA at 15 kn: V = d/T on the great circle, fuel SFOC·P_w(d/T)·T."""
    u, t = kn_to_ms(40.0), D_WIND / kn_to_ms(15.0)
    route = pipeline.plan(None, None, (0.0, 0.0), (D_WIND, 0.0), WIND_SETTINGS,
                          require_waves=False, wind=fields.UniformWind(-u, 0.0),
                          voyage=Voyage(_wind_ship(), 'fuel', required_s=t)).route
    v = D_WIND / t
    assert abs(route.max_displacement_m) < 1.0 and route.late_s == 0.0
    np.testing.assert_allclose(route.water_speed_ms, v, rtol=1e-8)
    assert route.fuel_kg == pytest.approx(SFOC / 3.6e6 * _head_wind_kw(v, u) * t, rel=1e-6)
    # The joint route was searched in the wind (not skipped) and found nothing better.
    assert 'the joint route and speed were not better' in route.message
    assert 'not planned' not in route.message


def _trapezoid_fuel_kg(u, y0, t):
    """
    Least fuel of (0, 0) → (a, y0) → (D − a, y0) → (D, 0) over a, independently of the planner.

    The diagonals in the wind at the angle θ = atan(y0/a) off the bow (the
    model's power_kw), the top leg in calm air (c·V³); one speed on each,
    the times summing to t (scipy's bounded minima).  In two uniform media
    the least-fuel route is straight in each, refracted at the edge: this
    family holds it.
    """
    ship = _wind_ship()
    lo, hi = ship.min_speed_ms, ship.max_speed_ms

    def trapezoid(a):
        slant, top = 2.0 * np.hypot(a, y0), D_WIND - 2.0 * a
        theta = np.arctan2(y0, a)

        def fuel(v1):
            t2 = t - slant / v1
            v2 = top / t2 if t2 > 0.0 else np.inf
            if not lo <= v2 <= hi:
                return np.inf
            p1 = float(ship.power_kw(v1, 0.0, 0.0, np.nan, u, theta))
            return SFOC / 3.6e6 * (p1 * slant / v1 + C_KW * v2 ** 2 * top)

        return minimize_scalar(fuel, bounds=(slant / t * 1.0001, hi), method='bounded',
                               options={'xatol': 1e-9}).fun

    return minimize_scalar(trapezoid, bounds=(nm_to_m(1.0), 0.5 * D_WIND - 1.0),
                           method='bounded', options={'xatol': 1.0}).fun


def test_a_fuel_route_leaves_a_head_wind_for_the_calm_half_when_that_burns_less():
    """
    40 kn from ahead south of y0 = 30 n mi, calm air north of it; RTA at 15 kn over 600 n mi.

    The great circle in the wind burns SFOC·P_w(d/T)·T = 57.9 t; the best
    detour into the calm half (independently: :func:`_trapezoid_fuel_kg`)
    50.3 t.  The fuel plan leaves the wind (its route north of y0) within
    0.5 % of the detour, and above the calm-air great circle's 44.1 t.
    """
    u, y0, t = kn_to_ms(40.0), nm_to_m(30.0), D_WIND / kn_to_ms(15.0)
    route = pipeline.plan(None, None, (0.0, 0.0), (D_WIND, 0.0), WIND_SETTINGS,
                          require_waves=False, wind=HalfWind(-u, y0),
                          voyage=Voyage(_wind_ship(), 'fuel', required_s=t)).route
    v = D_WIND / t
    straight = SFOC / 3.6e6 * _head_wind_kw(v, u) * t
    detour = _trapezoid_fuel_kg(u, y0, t)
    assert detour < 0.9 * straight
    assert route.late_s == 0.0 and route.travel_time_s <= t
    assert route.max_displacement_m > y0
    assert detour * (1.0 - 1e-3) < route.fuel_kg < detour * 1.005
    assert route.fuel_kg > SFOC / 3.6e6 * C_KW * v ** 3 * t
    assert 'jointly' in route.message


def _kcs_waves(tp_of_y, hs_m=4.0):
    """Head seas (toward −x) of ``hs_m`` over the chart, the period ``tp_of_y(y)`` (or none)."""
    x = np.linspace(-0.25 * D_WIND, 1.25 * D_WIND, 16)
    y = np.linspace(-0.5 * D_WIND, 0.5 * D_WIND, 41)
    hs = np.full((y.size, x.size), hs_m)
    tp = None if tp_of_y is None else tp_of_y(y)[:, None] * np.ones_like(hs)
    return fields.WaveField(x, y, hs, -np.ones_like(hs), np.zeros_like(hs), tp=tp)


@functools.lru_cache(maxsize=None)
def _kcs():
    import os
    from ship_routing.files.ship_file import load_ship
    return load_ship(os.path.join(os.path.dirname(__file__), '..', 'examples', 'ship_kcs.yaml'))


def _priced_kcs(waves, tp_s=7.0, lam=0.9, rate=0.5):
    inner = motion.Sea(PowerSetting(_kcs(), MCR, tp_s=tp_s), waves)
    return fuel_route.PricedSea(inner, _kcs(), lam, rate, MCR, wave_period_s=tp_s)


def test_the_priced_sea_takes_the_waves_own_period_per_point():
    """
    At Tp 12 s (near the KCS hull's resonance) c* is the least (F(P(V, Tp 12)) + λ)/V.

    P from the model's power_kw at the point's own period (scipy's bounded
    minimum, 5e-5); the voyage's 7 s would price it > 1 % cheaper.  A field
    of the voyage's period everywhere prices every point bit for bit as a
    field without periods.
    """
    kcs, lam, rate = _kcs(), 0.9, 0.5

    def least(tp):
        def cost(v):
            p = float(kcs.power_kw(v, 4.0, 0.0, tp))
            if not kcs.sfoc.min_load * MCR <= p <= MCR:
                return np.inf
            return (float(kcs.fuel_rate_kg_per_s(p)) + lam) / v
        return minimize_scalar(cost, bounds=(kcs.min_speed_ms, kcs.max_speed_ms),
                               method='bounded', options={'xatol': 1e-10})

    x, y = np.array([1.0e5, 2.0e5]), np.zeros(2)
    got = _priced_kcs(_kcs_waves(lambda y: np.full(y.shape, 12.0))).made_good(x, y, 0.0)
    res, voyage = least(12.0), least(7.0)
    np.testing.assert_allclose(got.ground_speed, (rate + lam) / res.fun, rtol=5e-5)
    np.testing.assert_allclose(got.water_speed, res.x, rtol=1e-2)
    assert voyage.fun < res.fun * (1.0 - 1e-2)
    # The voyage's period everywhere (its spline is 7 s to ~1e-15): the table, bit for bit.
    xs = np.linspace(0.0, D_WIND, 7)[:, None] + np.zeros((1, 5))
    ys = np.linspace(-nm_to_m(100.0), nm_to_m(100.0), 5)[None, :] + np.zeros((7, 1))
    tracks = np.linspace(-np.pi, np.pi, 9)[:, None, None]
    same = _priced_kcs(_kcs_waves(lambda y: np.full(y.shape, 7.0))).made_good(xs, ys, tracks)
    none = _priced_kcs(_kcs_waves(None)).made_good(xs, ys, tracks)
    for a, b in zip((same.ground_speed, same.heading, same.water_speed),
                    (none.ground_speed, none.heading, none.water_speed)):
        np.testing.assert_array_equal(a, b)


def test_the_priced_search_steers_clear_of_a_resonant_period():
    """
    4 m head seas everywhere, Tp 12 s within 40 n mi of the chord, the voyage's 7 s beyond.

    The priced search at the straight route's λ keeps the great circle when
    the field has no periods and leaves the resonant band when it has; the
    fuel plan's route is outside the band too and beats the fastest route.
    """
    band = nm_to_m(40.0)
    resonant = _kcs_waves(lambda y: np.where(np.abs(y) < band, 12.0, 7.0))
    t = D_WIND / kn_to_ms(17.0)
    voyage = Voyage(_kcs(), 'fuel', required_s=t, wave_period_s=7.0)
    shifts = []
    for waves in (_kcs_waves(None), resonant):
        sea = motion.Sea(voyage.ship_at(MCR), waves)
        sched = objective.schedule_route(voyage, sea, type('R', (), {
            'xy': np.array([[0.0, 0.0], [D_WIND, 0.0]]), 'departure_time_s': 0.0})())
        plan = fuel_route.plan_priced(voyage, sched, waves, (0.0, 0.0), (D_WIND, 0.0),
                                      WIND_SETTINGS, {})
        shifts.append(abs(plan.route.max_displacement_m))
    assert shifts[0] < 1.0 and shifts[1] > band
    route = pipeline.plan(None, resonant, (0.0, 0.0), (D_WIND, 0.0), WIND_SETTINGS,
                          voyage=voyage).route
    assert abs(route.max_displacement_m) > band and route.late_s == 0.0
    assert 'jointly' in route.message
