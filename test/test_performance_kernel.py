# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The compiled speed at power against scipy's exact root: the same speeds, cases and refusals."""

import functools
import math
import os

import numpy as np
import pytest

from ship_routing.files.ship_file import load_ship
from ship_routing.sea.added_resistance import Stawave2
from ship_routing.sea.performance import ShipPerformance
from ship_routing.sea.wind_resistance import BlendermannWind
from ship_routing.units import kn_to_ms

HERE = os.path.dirname(os.path.abspath(__file__))
KCS_FILE = os.path.join(HERE, '..', 'examples', 'ship_kcs.yaml')
MCR = 30000.0
CUBE = [[v, MCR * (v / 25.0) ** 3] for v in np.arange(10.0, 25.01, 0.5)]
#: Largest relative speed difference (each root within 1e-10 m/s of the root: 2e-11 of 5 m/s).
RTOL = 1e-10


@functools.lru_cache(maxsize=None)
def _kcs():
    return load_ship(KCS_FILE)


@functools.lru_cache(maxsize=None)
def _ship(waves, wind):
    return ShipPerformance(
        CUBE, MCR, 170.0, 'HFO', 0.7, kn_to_ms(10.0), kn_to_ms(25.0),
        waves=Stawave2(230.0, 32.2, 10.8, 0.651) if waves else None,
        wind=BlendermannWind('tanker_loaded', 900.0, 4000.0) if wind else None)


def _sea(n, seed):
    """Return random (Hs, β, Tp, U, β_w) over the ship's range: calm, NaN and extreme points."""
    rng = np.random.default_rng(seed)
    hs = rng.uniform(0.0, 10.0, n)
    hs[:n // 10] = 0.0
    rel = rng.uniform(-2.0 * math.pi, 2.0 * math.pi, n)
    tp = np.exp(rng.uniform(0.0, math.log(30.0), n))       # the table's whole [1, 30] s
    tp[:20] = [1.0, 30.0] * 10
    u = rng.uniform(0.0, 35.0, n)
    u[n // 10:n // 5] = 0.0
    beta = rng.uniform(-math.pi, math.pi, n)
    hs[-3:] = np.nan
    u[-6:-3] = np.nan
    return hs, rel, tp, u, beta


def _same(ship, power, *sea):
    exact = np.asarray(ship.speed_through_water(power, *sea))
    fast = np.asarray(ship.attainable_speed(power, *sea))
    np.testing.assert_array_equal(np.isnan(fast), np.isnan(exact))
    # Throttled (the ship's top speed) and the bottom of the range: the same number exactly.
    for edge in (ship.max_speed_ms, ship.min_speed_ms):
        np.testing.assert_array_equal(fast == edge, exact == edge)
    ok = np.isfinite(exact)
    assert np.abs(fast[ok] / exact[ok] - 1.0).max(initial=0.0) <= RTOL
    return exact, fast


@pytest.mark.parametrize('power', [MCR, 0.7 * MCR, 0.3 * MCR, 0.1 * MCR])
def test_the_example_ship_matches_the_exact_root_on_random_seas(power):
    """KCS (STAWAVE-2, Blendermann): 4000 random points per power, every case seen."""
    ship = _kcs()
    exact, fast = _same(ship, power, *_sea(4000, int(power)))
    if power == MCR:
        assert (exact == ship.max_speed_ms).any()
    if power <= 0.3 * MCR:
        assert np.isnan(exact[:-6]).any()                  # not attainable in a storm
    assert np.isfinite(exact).sum() > 1000


@pytest.mark.parametrize('waves, wind', [(True, False), (False, True), (False, False)])
def test_a_ship_without_a_model_ignores_that_part_of_the_sea(waves, wind):
    ship = _ship(waves, wind)
    hs, rel, tp, u, beta = _sea(1000, 7)
    _same(ship, 0.6 * MCR, hs, rel, tp, u, beta)
    if not waves:                     # waves ignored: the period is not looked at at all
        _same(ship, 0.6 * MCR, hs, rel, 500.0, u, beta)


def test_calm_water_is_the_inverse_of_the_table():
    """No sea: the power of every table row gives its speed (the PCHIP passes the nodes)."""
    table = np.array(CUBE)
    got = _ship(True, True).attainable_speed(table[:, 1])
    np.testing.assert_allclose(got, kn_to_ms(table[:, 0]), rtol=0.0, atol=1e-9)
    assert got[-1] == kn_to_ms(25.0)


def test_nan_and_throttled_cases_and_shapes():
    ship = _kcs()
    assert math.isnan(ship.attainable_speed(MCR, float('nan'), 0.0, 10.0))
    assert math.isnan(ship.attainable_speed(MCR, 3.0, 0.0, 10.0, float('nan'), 0.0))
    assert math.isnan(ship.attainable_speed(0.05 * MCR, 9.0, 0.0, 11.0, 25.0, 0.0))
    assert ship.attainable_speed(MCR, 0.0, 0.0, float('nan'), 20.0, math.pi) == \
        ship.max_speed_ms                        # a following wind pushes: throttled back
    hs = np.linspace(0.0, 6.0, 12).reshape(3, 4)
    rel = np.array([0.0, 0.5, 1.0, math.pi])
    got = ship.attainable_speed(0.8 * MCR, hs, rel, 10.0)
    assert got.shape == (3, 4)
    np.testing.assert_allclose(got, ship.speed_through_water(0.8 * MCR, hs, rel, 10.0),
                               rtol=RTOL)


@pytest.mark.parametrize('args, message', [
    ((MCR, -1.0, 0.0, 10.0), 'hs_m must be >= 0, got -1.0'),
    ((MCR, 2.0, 0.0, 31.0), r'tp_s = 31.0 is outside the added-resistance table \[1.0, 30.0\]'),
    ((MCR, 2.0, 0.0, float('nan')), 'tp_s = nan is outside'),
    ((MCR, 2.0, 0.0, 10.0, -3.0, 0.0), 'wind_speed_ms must be finite and >= 0, got -3.0'),
    ((MCR, 2.0, 0.0, 10.0, math.inf, 0.0), 'wind_speed_ms must be finite and >= 0, got inf'),
    ((1.5 * MCR, 2.0, 0.0, 10.0), 'power_kw must be in'),
])
def test_the_same_refusals_as_the_exact_root(args, message):
    ship = _kcs()
    for solve in (ship.speed_through_water, ship.attainable_speed):
        with pytest.raises(ValueError, match=message):
            solve(*args)


def test_a_period_outside_the_table_is_not_looked_at_in_calm_water():
    ship = _kcs()
    assert ship.attainable_speed(0.5 * MCR, 0.0, 0.0, float('nan')) == pytest.approx(
        ship.speed_through_water(0.5 * MCR, 0.0, 0.0, float('nan')), rel=RTOL)


@pytest.mark.parametrize('waves, wind', [(True, True), (True, False), (False, True)])
def test_powers_at_is_the_models_power_at_each_speed_and_heading(waves, wind):
    """
    The compiled power of one point's sea at many speeds and headings is power_kw's (1e-10).

    The headings by their cosines and sines; the waves' and the wind's
    directions relative to the bow are the chart yaws they come from less
    the heading; a NaN wave direction is head seas; a period outside the
    wave table is refused where Hs > 0.
    """
    from ship_routing.sea import performance_kernel
    ship = _ship(waves, wind)
    packed = performance_kernel.CompiledBalance.of(ship).packed
    rng = np.random.default_rng(7)
    speeds = rng.uniform(ship.min_speed_ms, ship.max_speed_ms, 40)
    heads = rng.uniform(-math.pi, math.pi, 40)
    out = np.empty(40)
    levels = performance_kernel.level_basis(packed, speeds)
    cos_h, sin_h = np.cos(heads), np.sin(heads)
    np.testing.assert_allclose(levels[0], ship.calm.power_kw(speeds), rtol=1e-13)
    hs, rel, tp, u, beta = (a[20:220] for a in _sea(240, 3))
    for i in range(0, 200, 7):
        for wave_from in (rel[i], math.nan):
            code = performance_kernel.powers_at(packed, speeds, *levels, cos_h, sin_h, hs[i],
                                                wave_from, tp[i],
                                                0.0 if math.isnan(u[i]) else u[i], beta[i],
                                                out)
            assert code == performance_kernel.OK
            wave_rel = 0.0 if math.isnan(wave_from) else wave_from - heads
            want = ship.power_kw(speeds, hs[i], wave_rel, tp[i],
                                 0.0 if math.isnan(u[i]) else u[i], beta[i] - heads)
            np.testing.assert_allclose(out, want, rtol=1e-10)
    if waves:
        for hs_m, code in ((2.0, performance_kernel.BAD_PERIOD), (0.0, performance_kernel.OK)):
            assert performance_kernel.powers_at(packed, speeds, *levels, cos_h, sin_h, hs_m,
                                                0.0, 31.0, 0.0, 0.0, out) == code


def test_one_bisection_finds_the_last_value_at_most_x_as_searchsorted_does():
    """_last_at_most (the splines' span, the calm PCHIP's piece): repeated knots, ties, ends."""
    from ship_routing.sea.performance_kernel import _last_at_most
    a = np.array([0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 2.0, 3.5, 5.0, 5.0, 5.0, 5.0])
    for lo, hi in ((0, a.size - 1), (3, a.size - 5), (4, 4), (2, 7)):
        for x in (-1.0, 0.0, 0.5, 1.0, 2.0, 2.5, 3.5, 4.999, 5.0, 7.0):
            want = max(lo, min(hi, int(np.searchsorted(a[:hi + 1], x, side='right')) - 1))
            assert _last_at_most(a, x, lo, hi) == want, (lo, hi, x)
