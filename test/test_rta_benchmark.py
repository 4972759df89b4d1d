# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The RTA benchmark's own reference (benchmarks/rta_benchmark.py) against closed forms."""

import importlib.util
import os
import types

import numpy as np
import pytest
from ship_routing.sea.performance import ShipPerformance
from ship_routing.units import kn_to_ms, nm_to_m

HERE = os.path.dirname(os.path.abspath(__file__))
_SPEC = importlib.util.spec_from_file_location(
    'rta_benchmark', os.path.join(HERE, '..', 'benchmarks', 'rta_benchmark.py'))
rb = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(rb)

MCR = 30000.0
SFOC = 170.0
#: P = c·V³ every 0.05 kn (PCHIP within 3e-8 of the cube between nodes).
CUBE = [[v, MCR * (v / 25.0) ** 3] for v in np.arange(10.0, 25.001, 0.05)]
C_KW = MCR / kn_to_ms(25.0) ** 3            # kW per (m/s)^3
D = nm_to_m(600.0)


class _Calm:
    """Fields of calm water and no current, everywhere and always; chart scale 1."""

    def sample(self, x, y, t=None, hold_time=True):
        zero = np.zeros(np.broadcast(x, y).shape)
        return types.SimpleNamespace(hs=zero, dir_x=zero, dir_y=zero, u=zero, v=zero)


class _Scale:
    def sample(self, x, y):
        return np.ones(np.broadcast(x, y).shape)


def _pricing():
    perf = ShipPerformance(CUBE, MCR, SFOC, 'HFO', 0.7)
    return rb.TimedPricing(perf, _Calm(), _Calm(), _Scale(), None)


def _closed_fuel_kg(d_m, t_s):
    """Fuel of distance d in time T at the constant speed d/T: SFOC·c·d³/T²."""
    return SFOC / 3.6e6 * C_KW * d_m ** 3 / t_s ** 2


def test_golden_minimum_finds_each_parabola_vertex_within_its_bounds():
    lo, hi = np.array([0.0, -5.0, 2.0]), np.array([4.0, 5.0, 3.0])
    centre = np.array([1.3, -4.2, 7.0])          # the last outside: its bound 3.0
    got = rb.golden_minimum(lambda s: (s - centre) ** 2, lo, hi)
    np.testing.assert_allclose(got, [1.3, -4.2, 3.0], atol=1e-9)


@pytest.mark.parametrize('speed_kn', [13.0, 17.3, 21.7])
def test_speed_schedule_in_calm_cube_law_water_is_the_constant_speed_d_over_t(speed_kn):
    """Unequal legs of one straight line: V = d/T on every leg, fuel SFOC·c·d³/T²."""
    pricing = _pricing()
    xy = np.column_stack((np.array([0.0, 0.1, 0.45, 0.5, 1.0]) * D, np.zeros(5)))
    required = D / kn_to_ms(speed_kn)
    v, fuel, t, lam = rb.speed_schedule(pricing, xy, required, 0.0)
    # λ found to 1e-6 of log λ: the arrival within ~1e-7 of the RTA, never after it.
    assert t <= required and t == pytest.approx(required, rel=1e-6)
    np.testing.assert_allclose(v, D / required, rtol=1e-6)
    assert fuel == pytest.approx(_closed_fuel_kg(D, required), rel=1e-6)
    # The price of time: −dF/dT = 2F/T.
    assert lam == pytest.approx(2.0 * fuel / required, rel=1e-4)


def test_speed_schedule_reports_the_fastest_when_the_rta_cannot_be_met():
    pricing = _pricing()
    xy = np.array([[0.0, 0.0], [D, 0.0]])
    v, fuel, t, _ = rb.speed_schedule(pricing, xy, 0.9 * D / kn_to_ms(25.0), 0.0)
    np.testing.assert_allclose(v, kn_to_ms(25.0), rtol=1e-6)
    assert t == pytest.approx(D / kn_to_ms(25.0), rel=1e-6)


def test_timed_reference_straightens_a_zigzag_to_the_closed_form():
    """From a DP-like zigzag in calm water: the straight line at d/T, fuel SFOC·c·d³/T²."""
    pricing = _pricing()
    frame = rb.Frame((0.0, 0.0), (D, 0.0), 8)
    eta = nm_to_m(np.array([0.0, 20.0, -10.0, 30.0, 25.0, -15.0, 10.0, 5.0, 0.0]))
    required = D / kn_to_ms(18.0)
    eta, v, fuel, t = rb.timed_reference(pricing, frame, eta, required, 0.0)
    assert t <= required * (1.0 + 1e-12)
    assert np.max(np.abs(eta)) < 200.0           # m, of 20-30 n mi
    assert fuel == pytest.approx(_closed_fuel_kg(D, required), rel=1e-5)
    assert fuel >= _closed_fuel_kg(D, required) * (1.0 - 1e-7)


class _Coast:
    """Land south of y = −1000 m: a straight segment hits it when either end is below."""

    def segments_hit(self, x0, y0, x1, y1):
        return np.minimum(y0, y1) < -1000.0


def _coasted():
    perf = ShipPerformance(CUBE, MCR, SFOC, 'HFO', 0.7)
    return rb.TimedPricing(perf, _Calm(), _Calm(), _Scale(), _Coast())


def test_sailable_moves_bound_each_station_by_its_own_legs():
    """Station 3, 500 m off the coast, may move 463 m down (16 n mi / 2^6); the others 926 m."""
    pricing = _coasted()
    frame = rb.Frame((0.0, 0.0), (D, 0.0), 8)
    eta = np.zeros(9)
    eta[3] = -500.0
    v = np.full(8, kn_to_ms(18.0))
    down, up = rb.sailable_moves(pricing, frame, eta, v, 0.0, nm_to_m(16.0))
    reach = nm_to_m(16.0)
    np.testing.assert_allclose(down[2], reach / 64.0)            # station 3 (interior index 2)
    np.testing.assert_allclose(np.delete(down, 2), reach / 32.0)
    np.testing.assert_allclose(up, reach)


def test_voyage_gradients_take_the_sea_side_difference_next_to_land():
    """30 m off the coast (differences of 50 m): dT/dη of the kink 2η/(V·√(L² + η²)), not 0."""
    pricing = _coasted()
    frame = rb.Frame((0.0, 0.0), (D, 0.0), 8)
    eta = np.zeros(9)
    eta[3] = -970.0
    v = np.full(8, kn_to_ms(18.0))
    (tf, _, _), (dtf, _, _), _ = rb.voyage_gradients(pricing, frame, eta, v, 0.0)
    leg = D / 8.0
    exact = 2.0 * eta[3] / (v[0] * np.hypot(leg, eta[3]))
    # One-sided there: h/(2η) ≈ 3 % of the slope.
    assert dtf[0][2] == pytest.approx(exact, rel=0.05)
    assert np.all(np.isfinite(tf))


def test_speed_schedule_keeps_the_mcr_when_the_rta_needs_more():
    """MCR 0.8 of the curve's 25 kn power: an RTA at 24 kn gets 25·0.8^(1/3) kn, late."""
    perf = ShipPerformance(CUBE, 0.8 * MCR, SFOC, 'HFO', 0.7)
    pricing = rb.TimedPricing(perf, _Calm(), _Calm(), _Scale(), None)
    xy = np.column_stack((np.array([0.0, 0.3, 1.0]) * D, np.zeros(3)))
    v, fuel, t, _ = rb.speed_schedule(pricing, xy, D / kn_to_ms(24.0), 0.0)
    np.testing.assert_allclose(v, kn_to_ms(25.0 * 0.8 ** (1.0 / 3.0)), rtol=1e-5)
    assert t == pytest.approx(D / kn_to_ms(25.0 * 0.8 ** (1.0 / 3.0)), rel=1e-5)


def _capped(fraction):
    """Calm cube-law water with the MCR at ``fraction`` of the curve's 25 kn power."""
    perf = ShipPerformance(CUBE, fraction * MCR, SFOC, 'HFO', 0.7)
    return rb.TimedPricing(perf, _Calm(), _Calm(), _Scale(), None)


def test_greatest_speeds_are_the_mcr_speed_or_the_ships_greatest():
    """P = c·V³ ≤ MCR: V* = 25·0.8^(1/3) kn at MCR 0.8·P(25 kn); 25 kn (the range) at P(25 kn)."""
    x0, y0 = np.zeros(3), np.zeros(3)
    x1, y1 = np.array([1.0, 2.0, 3.0]) * D, np.zeros(3)
    v = rb.greatest_speeds(_capped(0.8), x0, y0, x1, y1, np.zeros(3))
    np.testing.assert_allclose(v, kn_to_ms(25.0 * 0.8 ** (1.0 / 3.0)), rtol=1e-7)
    v = rb.greatest_speeds(_capped(1.0), x0, y0, x1, y1, np.zeros(3))
    np.testing.assert_allclose(v, kn_to_ms(25.0), rtol=1e-12)
    # Below the least speed's power: no speed at all.
    v = rb.greatest_speeds(_capped(0.05), x0, y0, x1, y1, np.zeros(3))
    assert np.all(np.isnan(v))


def test_fastest_route_and_its_fuel_at_the_earliest_arrival_are_the_full_power_closed_form():
    """
    From a zigzag in calm water: the straight line at V* (P = MCR), T0 = d/V*.

    At an RTA of its own earliest arrival every leg sails at full power: the
    reference arrives by the RTA with fuel SFOC·MCR·T0 (the power table's
    PCHIP is within ~1e-8 of the cube: T0 to 1e-7).
    """
    pricing = _capped(0.8)
    v_star = kn_to_ms(25.0 * 0.8 ** (1.0 / 3.0))
    t0 = D / v_star
    frame = rb.Frame((0.0, 0.0), (D, 0.0), 8)
    offsets = nm_to_m(np.arange(-30.0, 30.1, 10.0))
    eta, v, t = rb.fastest_programme(pricing, frame, offsets, 0.0)
    np.testing.assert_allclose(eta, 0.0, atol=1e-6)          # the straight line among them
    assert t == pytest.approx(t0, rel=1e-7)
    zigzag = nm_to_m(np.array([0.0, 20.0, -10.0, 30.0, 25.0, -15.0, 10.0, 5.0, 0.0]))
    eta, v, t = rb.fastest_polish(pricing, frame, zigzag, 0.0)
    assert np.max(np.abs(eta)) < 100.0           # m, of 10-30 n mi
    assert t == pytest.approx(t0, rel=1e-7)
    np.testing.assert_allclose(v, v_star, rtol=1e-7)
    required = t
    eta, v, fuel, t = rb.fastest_reference(pricing, frame, eta, required, 0.0)
    assert t <= required
    np.testing.assert_allclose(v, v_star, rtol=1e-7)
    assert fuel == pytest.approx(SFOC / 3.6e6 * 0.8 * MCR * t, rel=1e-9)
    assert fuel == pytest.approx(SFOC / 3.6e6 * 0.8 * MCR * t0, rel=1e-7)


def test_static_legs_price_as_the_static_reference_and_fastest_there_too():
    """Hamilton's pricing behind the timed interface: the same legs; calm: V* and d/V*."""
    perf = ShipPerformance(CUBE, 0.8 * MCR, SFOC, 'HFO', 0.7)
    static = rb.StaticLegs(rb.Pricing(perf, _Calm()))
    timed = _capped(0.8)
    x1 = np.array([0.5, 1.0]) * D
    v = np.array([kn_to_ms(15.0), kn_to_ms(20.0)])
    a = static.price(np.zeros(2), np.zeros(2), x1, np.zeros(2), v, np.zeros(2))
    b = timed.price(np.zeros(2), np.zeros(2), x1, np.zeros(2), v, np.zeros(2))
    for p, q in zip(a, b):
        np.testing.assert_allclose(p, q, rtol=1e-12)
    tau, v, _ = rb.fastest_voyage(static, np.array([[0.0, 0.0], [0.4 * D, 0.0], [D, 0.0]]), 0.0)
    np.testing.assert_allclose(v, kn_to_ms(25.0 * 0.8 ** (1.0 / 3.0)), rtol=1e-7)
    assert tau.sum() == pytest.approx(D / kn_to_ms(25.0 * 0.8 ** (1.0 / 3.0)), rel=1e-7)


def test_a_leg_between_two_sample_times_is_priced_by_their_weights_and_infeasible_at_either():
    """At weight 0 the lower sample alone (not 0·inf = NaN), between them inf stays inf."""
    lower = np.array([10.0, 10.0, np.inf, 10.0])
    upper = np.array([20.0, np.inf, 20.0, 20.0])
    wgt = np.array([0.25, 0.0, 0.5, 0.0])
    got = rb._between(lower, upper, wgt)
    assert got[0] == pytest.approx(12.5, rel=1e-15)
    assert got[1] == 10.0                      # feasible at its own sample time
    assert got[2] == np.inf
    assert got[3] == 10.0


def test_timed_best_says_whether_the_rta_is_met():
    """A 2-stage DP in calm water: an RTA of 18 kn is met; one faster than 25 kn is not."""
    pricing = _pricing()
    frame = rb.Frame((0.0, 0.0), (D, 0.0), 2)
    offsets = nm_to_m(np.array([-10.0, 0.0, 10.0]))
    speeds = kn_to_ms(np.array([10.0, 15.0, 20.0, 24.0]))     # (25 kn: P a hair over MCR)
    table = rb.timed_table(pricing, frame, offsets, speeds, 0.0, D / kn_to_ms(9.0), 600.0,
                           3600.0)
    eta, v, met = rb.timed_best(table, D / kn_to_ms(18.0), 0.0)
    assert met and np.allclose(eta, 0.0)
    np.testing.assert_allclose(v, kn_to_ms(20.0))          # the least level on time
    eta, v, met = rb.timed_best(table, D / kn_to_ms(26.0), 0.0)
    assert not met
    np.testing.assert_allclose(v, kn_to_ms(24.0))          # the earliest


def test_cache_returns_the_stored_result_and_recomputes_when_an_input_changes(tmp_path):
    calls = []

    def compute(value):
        calls.append(value)
        return np.array([1.0, value]), 'DP'

    cache = rb.Cache(str(tmp_path), {'files': {'a': '1'}})
    first = cache.get('row', {'required': 3.0}, lambda: compute(3.0))
    again = cache.get('row', {'required': 3.0}, lambda: compute(99.0))
    assert calls == [3.0]
    np.testing.assert_array_equal(again[0], first[0])
    assert str(again[1]) == 'DP'
    cache.get('row', {'required': 3.0 + 1e-12}, lambda: compute(4.0))     # the key's value
    rb.Cache(str(tmp_path), {'files': {'a': '2'}}).get(                   # an input file
        'row', {'required': 3.0}, lambda: compute(5.0))
    cache.get('row', {'required': 3.0, 'eta': np.zeros(3)}, lambda: compute(6.0))
    cache.get('row', {'required': 3.0, 'eta': np.ones(3)}, lambda: compute(7.0))
    assert calls == [3.0, 4.0, 5.0, 6.0, 7.0]
    assert rb.Cache(None, {}).get('row', {}, lambda: compute(8.0))[0][1] == 8.0
