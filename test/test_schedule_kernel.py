# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The compiled schedule legs against closed forms and the ship's numpy/scipy balance."""

import functools
import math
import os

import numpy as np
import pytest

from ship_routing.files.ship_file import load_ship
from ship_routing.sea import fields
from ship_routing.sea.motion import Sea
from ship_routing.sea.performance import PowerSetting, ShipPerformance
from ship_routing.sea.performance_kernel import CompiledBalance
from ship_routing.solve import speed_schedule as ss
from ship_routing.units import kn_to_ms, nm_to_m

HERE = os.path.dirname(os.path.abspath(__file__))
MCR = 30000.0
SFOC = 170.0
CUBE = [[float(v), MCR * (float(v) / 25.0) ** 3] for v in np.arange(10.0, 25.001, 0.05)]
#: P = C·V³ (kW, m/s) of the cube table (PCHIP through its 0.05 kn points: ~1e-7 off between).
C_KW = MCR / kn_to_ms(25.0) ** 3
#: Fuel rate k·V³ (kg/s).
K = SFOC / 3.6e6 * C_KW
D = nm_to_m(300.0)


@functools.lru_cache(maxsize=None)
def _cube():
    return ShipPerformance(CUBE, MCR, SFOC, 'HFO', 0.7)


@functools.lru_cache(maxsize=None)
def _kcs():
    return load_ship(os.path.join(HERE, '..', 'examples', 'ship_kcs.yaml'))


def _legs(ship, sea, xy, max_power_kw=MCR, wave_period_s=None):
    n = len(xy) - 1
    return ss.Legs(ship, ss.leg_sea(sea, np.asarray(xy, dtype=float), np.zeros((n, 3))),
                   wave_period_s, max_power_kw)


def test_the_compiled_power_is_the_ships_power_at_random_points():
    """STAWAVE-2 and Blendermann (the example ship): the balance's P(V) is power_kw's, to 1e-13."""
    ship = _kcs()
    rng = np.random.default_rng(11)
    n = 3000
    v = rng.uniform(ship.min_speed_ms, ship.max_speed_ms, n)
    hs = rng.uniform(0.0, 9.0, n)
    hs[:300] = 0.0
    rel = rng.uniform(-2 * math.pi, 2 * math.pi, n)
    tp = np.exp(rng.uniform(0.0, math.log(30.0), n))
    u = rng.uniform(0.0, 30.0, n)
    u[300:600] = 0.0
    beta = rng.uniform(-math.pi, math.pi, n)
    out = np.empty(n)
    assert CompiledBalance.of(ship).power(v, hs, rel, tp, u, beta, out)[0] == 0
    exact = ship.power_kw(v, hs, rel, tp, u, beta)
    assert np.abs(out / exact - 1.0).max() < 1e-13
    # A sea the balance refuses is refused with its code (the period outside the table).
    assert CompiledBalance.of(ship).power(v[:1], hs[300:301], rel[:1], np.full(1, 40.0),
                                          u[:1], beta[:1], out[:1])[0] != 0


def test_a_leg_in_calm_water_prices_the_cube_law_in_closed_form():
    """P = C·V³, no current: time d/V, fuel k·V²·d, J = fuel + λ·time; a cross current crabs."""
    ship = _cube()
    xy = [(0.0, 0.0), (D, 0.0), (D, D)]
    legs = _legs(ship, Sea(PowerSetting(ship, MCR)), xy)
    v = np.array([kn_to_ms(14.0), kn_to_ms(21.0)])
    j, time, fuel, power = legs.price(v, 0.2)
    np.testing.assert_allclose(time, D / v, rtol=1e-12)
    np.testing.assert_allclose(fuel, K * v ** 2 * D, rtol=1e-6)
    np.testing.assert_allclose(power, C_KW * v ** 3, rtol=1e-6)
    np.testing.assert_allclose(j, fuel + 0.2 * time, rtol=1e-15)
    # A current c across the first leg and along the second: G = √(V² − c²), then V + c.
    c = 1.5
    legs = _legs(ship, Sea(PowerSetting(ship, MCR), currents=fields.UniformCurrent(0.0, c)), xy)
    _, time, fuel, _ = legs.price(v, 0.0)
    ground = np.array([math.sqrt(v[0] ** 2 - c * c), v[1] + c])
    np.testing.assert_allclose(time, D / ground, rtol=1e-12)
    np.testing.assert_allclose(fuel, K * v ** 3 * D / ground, rtol=1e-6)
    np.testing.assert_allclose(legs.heading(v)[0], math.asin(-c / v[0]), rtol=1e-12)


def test_each_legs_least_fuel_plus_price_of_time_is_the_closed_form_speed():
    """(k·V³ + λ)/V per metre is least at V* = (λ/(2k))^⅓, whatever the leg's length."""
    ship = _cube()
    xy = [(0.0, 0.0), (D, 0.0), (D, 3 * D), (0.0, 3.5 * D)]
    legs = _legs(ship, Sea(PowerSetting(ship, MCR)), xy)
    lo, hi, ok = legs.speed_range()
    assert ok.all()
    for v_star in (kn_to_ms(12.5), kn_to_ms(17.0), kn_to_ms(23.9)):
        lam = 2.0 * K * v_star ** 3
        got = legs.best(lam, lo, hi, ok)
        # To 2e-5: the table's PCHIP slope between its 0.05 kn points sets λ = F'·V − F
        # (5e-6 seen); every leg the same minimum to the search's resolution.
        np.testing.assert_allclose(got, v_star, rtol=2e-5)
        assert np.ptp(got) < 1e-7 * v_star
    # λ = 0 (time is free): the slowest speed; λ = ∞: the fastest.
    np.testing.assert_allclose(legs.best(0.0, lo, hi, ok), ship.min_speed_ms, rtol=1e-12)
    np.testing.assert_array_equal(legs.best(math.inf, lo, hi, ok), hi)


def test_the_power_limit_and_the_sfoc_curves_least_load_bound_the_speeds_in_closed_form():
    """V_max = (P_lim/C)^⅓ and V_min = (load·MCR/C)^⅓, to the bisection's 1e-13 m/s."""
    sfoc = [[0.2, 190.0], [0.5, 172.0], [1.0, 171.0]]
    ship = ShipPerformance(CUBE, MCR, sfoc, 'HFO', 0.7)
    legs = _legs(ship, Sea(PowerSetting(ship, MCR)), [(0.0, 0.0), (D, 0.0), (D, D)],
                 max_power_kw=0.6 * MCR)
    lo, hi, ok = legs.speed_range()
    assert ok.all()
    # To 1e-7: the table's PCHIP between its 0.05 kn points (its power ~1e-7 off the cube).
    np.testing.assert_allclose(hi, (0.6 * MCR / C_KW) ** (1 / 3), rtol=1e-7)
    np.testing.assert_allclose(lo, (0.2 * MCR / C_KW) ** (1 / 3), rtol=1e-7)
    assert np.all(legs.power(hi) <= 0.6 * MCR) and np.all(legs.power(lo) >= 0.2 * MCR)
    # The fuel rate is the SFOC curve's (PCHIP) at the load.
    _, time, fuel, power = legs.price(hi, 0.0)
    np.testing.assert_allclose(fuel, ship.fuel_rate_kg_per_s(power) * time, rtol=1e-12)


def test_the_compiled_schedule_refuses_what_the_ship_refuses():
    """A wave period outside the added-resistance table: the ship's own error, naming tp_s."""
    ship = _kcs()
    sea = Sea(PowerSetting(ship, MCR, tp_s=10.0), waves=fields.UniformWaves(3.0, 0.0, tp_s=45.0))
    with pytest.raises(ValueError, match='tp_s = 45.0 is outside the added-resistance table'):
        ss.schedule(ship, sea, [(0.0, 0.0), (D, 0.0)], required_s=D / 8.0, wave_period_s=10.0)
