# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The per-leg speed schedule: its optimality, its arrival and its fixed point in time."""

import functools

import numpy as np
import pytest
from ship_routing.sea import fields
from ship_routing.sea.added_resistance import Stawave2
from ship_routing.sea.motion import Sea
from ship_routing.sea.performance import PowerSetting, ShipPerformance
from ship_routing.solve import speed_schedule as ss
from ship_routing.units import kn_to_ms, nm_to_m

MCR = 30000.0
KCS = [[10.0, 1275.0], [12.0, 2296.0], [14.0, 3822.0], [16.0, 6007.0], [18.0, 9040.0],
       [20.0, 13148.0], [22.0, 18599.0], [24.0, 25710.0], [25.0, 30000.0]]
SFOC = [[0.04, 190.0], [0.25, 183.0], [0.5, 172.0], [0.75, 167.0], [1.0, 171.0]]
D = nm_to_m(600.0)
XY = np.column_stack([np.linspace(0.0, D, 21), np.linspace(0.0, 0.2 * D, 21)])


@functools.lru_cache(maxsize=None)
def _ship(waves=False):
    return ShipPerformance(KCS, MCR, SFOC, 'HFO', 0.7, kn_to_ms(12.0), kn_to_ms(25.0),
                           waves=Stawave2(230.0, 32.2, 10.8, 0.651) if waves else None)


def _tidal():
    """Return a current along x turning from +1.5 kn to −1.5 kn over 40 h (linear in t)."""
    x = np.linspace(-D, 2 * D, 7)
    y = np.linspace(-D, D, 5)
    u = np.empty((2, y.size, x.size))
    u[0], u[1] = kn_to_ms(1.5), kn_to_ms(-1.5)
    return fields.CurrentField(x, y, u, np.zeros_like(u), t=np.array([0.0, 40 * 3600.0]),
                               interpolation='linear')


def test_a_turning_tide_least_fuel_is_one_water_speed_in_closed_form():
    """
    Sail one water speed V = (d − ∫c dt)/T in a current uniform in space, turning in time.

    In the water's frame the ship must cover d − ∫₀ᵀ c dt in T whatever its
    schedule, so by Jensen's inequality a convex fuel rate is least at one
    speed: fuel = SFOC·c·V³·T (P ∝ V³).  Without the adjoint of the start
    times (each leg priced at λ alone) the schedule sped up in the foul tide
    and burnt 0.17 % more.
    """
    cube = [[float(v), MCR * (float(v) / 25.0) ** 3] for v in np.arange(10.0, 25.001, 0.05)]
    ship = ShipPerformance(cube, MCR, 170.0, 'HFO', 0.7)
    sea = Sea(PowerSetting(ship, MCR), currents=_tidal())
    xy = np.column_stack([np.linspace(0.0, D, 21), np.zeros(21)])
    t = 36 * 3600.0
    drift = kn_to_ms(1.5) * (t - t * t / (40 * 3600.0))        # ∫₀ᵀ c dt
    v = (D - drift) / t
    got = ss.schedule(ship, sea, xy, required_s=t)
    assert got.feasible and got.late_s == 0.0
    assert t * (1 - 1e-7) <= got.travel_time_s <= t
    # The optimum is flat (speeds to 2e-4) and the legs' node times are linear in time
    # along a leg: one speed v itself is priced 6e-6 late, hence fuel to 3e-5 (1.7e-5 seen;
    # 1.7e-3 without the adjoint).
    np.testing.assert_allclose(got.water_speed_ms, v, rtol=2e-4)
    c_kw = MCR / kn_to_ms(25.0) ** 3
    assert got.fuel_kg_total == pytest.approx(170.0 / 3.6e6 * c_kw * v ** 3 * t, rel=3e-5)
    # Priced again at its own node times, the legs take the times it says (to TIME_TOL_S).
    g = 0.5 * 0.7745966692414834
    when = got.eta_s[:-1, None] + np.array([0.5 - g, 0.5, 0.5 + g]) * got.time_s[:, None]
    again = ss.Legs(ship, ss.leg_sea(sea, xy, when), None, MCR).price(got.water_speed_ms, 0.0)
    assert np.abs(again[1] - got.time_s).max() < 2 * ss.TIME_TOL_S


def test_node_times_are_each_legs_gauss_legendre_fractions_of_its_time_from_its_start():
    g = 0.5 * 0.7745966692414834                       # (√(3/5)) / 2
    got = ss.node_times(100.0, np.array([10.0, 20.0, 40.0]), 3)
    want = np.array([[100.0], [110.0], [130.0]]) + \
        np.array([[10.0], [20.0], [40.0]]) * np.array([0.5 - g, 0.5, 0.5 + g])
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
    assert ss.node_times(0.0, np.array([7.0]), 1).tolist() == [[3.5]]


def test_legs_at_a_speed_take_d_over_v_and_burn_sfoc_k_v_cubed_and_report_as_schedule():
    """The public pricing (Legs.at, price, schedule): calm cube-law water, V on every leg."""
    cube = [[float(v), MCR * (float(v) / 25.0) ** 3] for v in np.arange(10.0, 25.001, 0.05)]
    ship = ShipPerformance(cube, MCR, 170.0, 'HFO', 0.7)
    sea = Sea(PowerSetting(ship, MCR))
    xy = np.column_stack([np.linspace(0.0, D, 11), np.zeros(11)])
    legs = ss.Legs.at(ship, sea, xy, np.zeros((10, 3)))
    lo, hi, ok = legs.speed_range()
    assert ok.all()
    np.testing.assert_allclose(lo, kn_to_ms(10.0), rtol=1e-8)
    np.testing.assert_allclose(hi, kn_to_ms(25.0), rtol=1e-12)
    v = np.full(10, kn_to_ms(16.0))
    _, time, fuel, power = legs.price(v, 0.0)
    np.testing.assert_allclose(time, D / 10 / v, rtol=1e-12)
    np.testing.assert_allclose(power, MCR * (16.0 / 25.0) ** 3, rtol=1e-6)
    np.testing.assert_allclose(fuel, 170.0 / 3.6e6 * power * time, rtol=1e-12)
    got = legs.schedule(v, ok, hi, 'held', required_s=D / v[0] * 0.5)
    assert got.travel_time_s == pytest.approx(D / v[0], rel=1e-12)
    assert got.late_s == pytest.approx(D / v[0] * 0.5, rel=1e-12) and got.feasible
    assert got.earliest_s == pytest.approx(D / kn_to_ms(25.0), rel=1e-12)
    fastest = ss.schedule(ship, sea, xy, objective='time')
    again = legs.schedule(hi, ok, hi, 'time', price_kg_per_s=np.inf)
    for name in ('water_speed_ms', 'time_s', 'fuel_kg', 'eta_s'):
        assert np.array_equal(getattr(again, name), getattr(fastest, name)), name
    assert again.price_kg_per_s == fastest.price_kg_per_s == np.inf


def test_no_perturbation_of_the_speeds_lowers_fuel_plus_price_of_time():
    """In head seas (STAWAVE-2) each leg's speed minimises fuel + λ·time: perturbing raises it."""
    ship = _ship(waves=True)
    hs = np.linspace(1.0, 6.0, 5)[None, :] * np.ones((3, 1))
    x = np.linspace(-D, 2 * D, 5)
    y = np.linspace(-D, D, 3)
    waves = fields.WaveField(x, y, hs, -np.ones_like(hs), np.zeros_like(hs),
                             interpolation='linear')
    sea = Sea(PowerSetting(ship, MCR, tp_s=10.0), waves=waves)
    got = ss.schedule(ship, sea, XY, required_s=D * 1.02 / kn_to_ms(16.0), wave_period_s=10.0)
    assert got.feasible and got.late_s == 0.0 and got.price_kg_per_s > 0.0
    legs = ss.Legs(ship, ss.leg_sea(sea, XY, np.zeros((20, 3))), 10.0, MCR)
    lam = got.price_kg_per_s
    best = legs.price(got.water_speed_ms, lam)[0]
    rng = np.random.default_rng(5)
    for _ in range(5):
        v = np.clip(got.water_speed_ms * (1 + rng.uniform(-0.01, 0.01, 20)), kn_to_ms(12.0),
                    kn_to_ms(25.0))
        assert np.all(legs.price(v, lam)[0] >= best - 1e-9 * best)
    # The seas build along the route: more power for about the same speed.
    assert got.power_kw[-1] > got.power_kw[0] * 1.05


def test_the_power_limit_and_the_sfoc_curve_bound_each_leg():
    """No node above max_power_kw; 'time' sails every leg at that limit or at max speed."""
    ship = _ship()
    sea = Sea(PowerSetting(ship, MCR))
    got = ss.schedule(ship, sea, XY, objective='time', max_power_kw=9040.0)
    np.testing.assert_allclose(got.water_speed_ms, kn_to_ms(18.0), rtol=1e-9)
    np.testing.assert_allclose(got.power_kw, 9040.0, rtol=1e-9)
    with pytest.raises(ValueError, match='objective fuel needs a required arrival'):
        ss.schedule(ship, sea, XY)
    with pytest.raises(ValueError, match='max_power_kw.*above mcr_kw'):
        ss.schedule(ship, sea, XY, objective='time', max_power_kw=2 * MCR)
    with pytest.raises(ValueError, match='objective cost needs charter_usd_per_day'):
        ss.schedule(ship, sea, XY, objective='cost')


def _following_sea_rules():
    """Return (sea, Avoidance): 4 m following seas along x, surf-riding avoided, L = 100 m."""
    from ship_routing.sea import adverse_weather as aw
    from ship_routing.sea import imo_avoidance as imo
    rules = imo.SafetyRules({'surf_riding': 'avoid'}, aw.ShipParticulars(100.0))
    model = rules.limit(PowerSetting(_ship(), MCR))
    sea = Sea(model, fields.UniformWaves(4.0, 0.0, tp_s=10.0))
    return sea, model, rules


def test_the_imo_avoid_rules_cap_every_leg_of_the_schedule():
    """
    Surf-riding (§4.2.1) dead astern, L = 100 m: V ≤ 1.8·√L = 18 kn on every leg.

    'time' at the MCR sails 18 kn (the ship could make 25), an RTA needing
    20 kn cannot be met (late by d/18 kn − T), one at 15 kn is sailed at 15 kn.
    """
    sea, model, _ = _following_sea_rules()
    xy = np.column_stack([np.linspace(0.0, D, 11), np.zeros(11)])
    cap = kn_to_ms(18.0)
    fast = ss.schedule(_ship(), sea, xy, objective='time', avoidance=model)
    np.testing.assert_allclose(fast.water_speed_ms, cap, rtol=1e-8)
    assert np.all(fast.water_speed_ms <= cap)
    assert fast.travel_time_s == pytest.approx(D / cap, rel=1e-8)
    free = ss.schedule(_ship(), sea, xy, objective='time')
    np.testing.assert_allclose(free.water_speed_ms, kn_to_ms(25.0), rtol=1e-8)
    t20 = D / kn_to_ms(20.0)
    late = ss.schedule(_ship(), sea, xy, objective='fuel', required_s=t20, avoidance=model)
    assert np.all(late.water_speed_ms <= cap)
    assert late.late_s == pytest.approx(D / cap - t20, rel=1e-6)
    t15 = D / kn_to_ms(15.0)
    slow = ss.schedule(_ship(), sea, xy, objective='fuel', required_s=t15, avoidance=model)
    assert slow.late_s == 0.0
    np.testing.assert_allclose(slow.water_speed_ms, kn_to_ms(15.0), rtol=1e-6)


def test_a_voyage_with_avoid_rules_plans_and_schedules_within_them():
    """
    Through the pipeline, 'time' and 'cost' (a charter that wants 25 kn) keep out of surf-riding.

    Each leg's speed is at most 1.8·√L/cos(180° − α) kn (§4.2.1, L = 100 m)
    at its own heading α off the waves' course (the ship may tack off dead
    astern, where the cap is lowest), so the voyage is slower than the free
    ship's 25 kn and no faster than 18/cos 45° kn.
    """
    import math
    from ship_routing.solve import pipeline
    from ship_routing.solve.objective import Voyage
    sea, _, rules = _following_sea_rules()
    settings = pipeline.Settings(spacing_m=nm_to_m(60.0))
    for voyage in (Voyage(_ship(), 'time', safety=rules),
                   Voyage(_ship(), 'cost', charter_usd_per_day=400000.0, fuel_usd_per_t=100.0,
                          safety=rules)):
        route = pipeline.plan(None, sea.waves, (0.0, 0.0), (D, 0.0), settings,
                              voyage=voyage).route
        off = np.abs(np.angle(np.exp(1j * route.heading[:-1])))
        cap = np.where(off < math.radians(45.0), kn_to_ms(18.0) / np.cos(off), np.inf)
        assert np.all(route.water_speed_ms <= cap * (1.0 + 1e-9))
        assert D / kn_to_ms(18.0 / math.cos(math.radians(45.0))) < route.travel_time_s
        assert route.travel_time_s > 1.2 * D / kn_to_ms(25.0)


@pytest.mark.parametrize('guess', [None, 1e-3, 1.0, 1e3])
def test_the_price_of_time_is_found_from_any_guess_in_closed_form(guess):
    """
    Calm water, P = c·V³, constant SFOC s: λ = F'(V)·V − F(V) = 2·s·c·V³ at V = d/T.

    Each leg minimises (F(V) + λ)/V per metre, so its speed V* has
    F'(V*)·V* − F(V*) = λ; the RTA asks V* = d/T.  The λ search (bracketed
    from the guess on log λ, then Brent's method) reaches the same speeds,
    fuel and price whether its first guess is 1000 times too small or too
    large, or none is given (the legs are alike, so the arrival, met to
    1e-8, sets their speed; 6e-11 seen).  λ to 5e-5: the table's PCHIP
    slope between its 0.05 kn points (1.1e-5 seen).
    """
    cube = [[float(v), MCR * (float(v) / 25.0) ** 3] for v in np.arange(10.0, 25.001, 0.05)]
    ship = ShipPerformance(cube, MCR, 170.0, 'HFO', 0.7)
    sea = Sea(PowerSetting(ship, MCR))
    v = kn_to_ms(15.3)
    t = D * np.hypot(1.0, 0.2) / v
    lam = 2.0 * 170.0 / 3.6e6 * (MCR / kn_to_ms(25.0) ** 3) * v ** 3
    got = ss.schedule(ship, sea, XY, required_s=t,
                      price_guess=None if guess is None else guess * lam)
    assert got.feasible and got.late_s == 0.0
    assert t * (1 - 1e-8) <= got.travel_time_s <= t
    np.testing.assert_allclose(got.water_speed_ms, v, rtol=1e-9)
    assert got.price_kg_per_s == pytest.approx(lam, rel=5e-5)
    assert got.fuel_kg_total == pytest.approx(lam / 2.0 * t, rel=1e-8)


def test_an_rta_at_the_time_plans_own_arrival_in_a_changing_sea_is_met():
    """
    RTA = T0 (the time schedule's arrival) is met; T0 − 1 h is 1 h late; T0 + 1 h is met.

    In a sea of two time slabs the node times are a fixed point resolved to
    ``TIME_TOL_S``: the fuel schedule's passes land its fastest arrival 0.03 s
    after the time schedule's own (reported late before issue #20's fix), so
    lateness within :func:`~ship_routing.solve.speed_schedule.arrival_tolerance_s`
    is on time, and beyond it is the true amount.
    """
    sea = Sea(PowerSetting(_ship(), MCR), currents=_tidal())
    assert ss.arrival_tolerance_s(sea, 1e5) == ss.TIME_TOL_S
    assert ss.arrival_tolerance_s(Sea(PowerSetting(_ship(), MCR)), 1e5) == \
        pytest.approx(ss.ARRIVAL_RTOL * 1e5)
    fast = ss.schedule(_ship(), sea, XY, objective='time')
    t0 = fast.travel_time_s
    on = ss.schedule(_ship(), sea, XY, objective='fuel', required_s=t0)
    assert on.feasible and on.late_s == 0.0
    assert abs(on.travel_time_s - t0) <= ss.TIME_TOL_S
    assert 'earliest arrival' in on.message and 'cannot be met' not in on.message
    np.testing.assert_allclose(on.water_speed_ms, fast.water_speed_ms, rtol=1e-6)
    early = ss.schedule(_ship(), sea, XY, objective='fuel', required_s=t0 - 3600.0)
    assert early.late_s == pytest.approx(3600.0, abs=ss.TIME_TOL_S)
    assert abs(early.travel_time_s - t0) <= ss.TIME_TOL_S
    assert abs(early.earliest_s - t0) <= ss.TIME_TOL_S and 'cannot be met' in early.message
    later = ss.schedule(_ship(), sea, XY, objective='fuel', required_s=t0 + 3600.0)
    assert later.late_s == 0.0 and later.travel_time_s <= t0 + 3600.0
    assert later.travel_time_s >= t0 + 3600.0 - 1.0 and later.fuel_kg_total < on.fuel_kg_total


def test_an_rta_at_the_earliest_arrival_of_a_static_sea_is_the_fastest_schedule():
    """RTA = the time schedule's own arrival: every leg at its greatest speed, λ reported ∞."""
    ship = _ship()
    sea = Sea(PowerSetting(ship, MCR))
    fast = ss.schedule(ship, sea, XY, objective='time', max_power_kw=9040.0)
    on = ss.schedule(ship, sea, XY, objective='fuel', required_s=fast.travel_time_s,
                     max_power_kw=9040.0)
    assert on.late_s == 0.0 and on.price_kg_per_s == np.inf
    np.testing.assert_array_equal(on.water_speed_ms, fast.water_speed_ms)
    np.testing.assert_allclose(on.water_speed_ms, kn_to_ms(18.0), rtol=1e-9)
    later = ss.schedule(ship, sea, XY, objective='fuel', required_s=1.01 * fast.travel_time_s,
                        max_power_kw=9040.0)
    assert 0.0 < later.price_kg_per_s < np.inf and later.fuel_kg_total < on.fuel_kg_total
