# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The resistance balance: closed forms in calm water, round trips in a seaway, limits, fuel."""

import functools
import math

import numpy as np
import pytest

from ship_routing.sea.added_resistance import Stawave2
from ship_routing.sea.fields import UniformWaves
from ship_routing.sea.motion import Sea
from ship_routing.sea.performance import PowerSetting, ShipPerformance
from ship_routing.sea.wind_resistance import BlendermannWind
from ship_routing.units import kn_to_ms, ms_to_kn

MCR = 30000.0
#: P = c·V³ tabulated every quarter knot from 10 to 25 kn, MCR at 25 kn.
CUBE = [[v, MCR * (v / 25.0) ** 3] for v in np.arange(10.0, 25.01, 0.25)]


@functools.lru_cache(maxsize=None)
def _ship(waves=True, wind=True):
    """Return a KCS-sized ship with the cube-law table (built once: its wave table ~0.5 s)."""
    return ShipPerformance(
        CUBE, MCR, 170.0, 'HFO', 0.7, kn_to_ms(10.0), kn_to_ms(25.0),
        waves=Stawave2(230.0, 32.2, 10.8, 0.651) if waves else None,
        wind=BlendermannWind('container_loaded', 740.0, 3900.0) if wind else None)


def test_cube_law_gives_the_cube_root_speed():
    """P ∝ V³, no waves or wind: V(P) = 25 kn·(P/MCR)^(1/3) (to PCHIP's 1e-5 on ¼-kn nodes)."""
    ship = _ship()
    p = np.linspace(MCR * 0.4 ** 3, MCR, 101)
    np.testing.assert_allclose(ms_to_kn(ship.speed_through_water(p)),
                               25.0 * (p / MCR) ** (1.0 / 3.0), rtol=1e-5)


def test_mcr_gives_the_tables_top_speed_and_nodes_exactly():
    ship = _ship()
    assert ship.speed_through_water(MCR) == pytest.approx(kn_to_ms(25.0), abs=1e-9)
    table = np.array(CUBE)
    np.testing.assert_allclose(ship.speed_through_water(table[:, 1]), kn_to_ms(table[:, 0]),
                               rtol=0.0, atol=1e-9)


def test_no_waves_no_wind_is_the_calm_curve():
    ship = _ship()
    v = np.linspace(kn_to_ms(10.0), kn_to_ms(25.0), 31)
    np.testing.assert_array_equal(ship.power_kw(v, 0.0, 0.3, float('nan'), 0.0, 1.0),
                                  ship.calm.power_kw(v))


def test_power_and_speed_are_inverse_in_a_seaway():
    """power_kw(speed_through_water(P)) = P in waves and wind (the root solves the balance)."""
    ship = _ship()
    rng = np.random.default_rng(3)
    hs = rng.uniform(0.0, 6.0, 200)
    rel = rng.uniform(-math.pi, math.pi, 200)
    tp = rng.uniform(5.0, 14.0, 200)
    u = rng.uniform(0.0, 20.0, 200)
    beta = rng.uniform(-math.pi, math.pi, 200)
    p = rng.uniform(0.5, 1.0, 200) * MCR
    v = ship.speed_through_water(p, hs, rel, tp, u, beta)
    inside = np.isfinite(v) & (v < ship.max_speed_ms)
    assert inside.sum() > 150
    back = ship.power_kw(v[inside], hs[inside], rel[inside], tp[inside], u[inside],
                         beta[inside])
    np.testing.assert_allclose(back, p[inside], rtol=1e-8)


def test_waves_slow_the_ship_most_in_head_seas():
    """At MCR: speed falls with Hs, head seas slowest, following seas unchanged (β = π)."""
    ship = _ship(wind=False)
    rel = np.radians([0.0, 45.0, 90.0, 135.0, 180.0])
    v = np.array([ship.speed_through_water(MCR, hs, rel, 10.0) for hs in (0.0, 2.0, 4.0, 6.0)])
    assert (np.diff(v, axis=0)[:, :-1] < 0.0).all()          # slower as the sea rises
    assert (np.diff(v, axis=1)[1:, :] > 0.0).all()           # head < bow < beam < ... < following
    np.testing.assert_allclose(v[:, -1], kn_to_ms(25.0), atol=1e-9)
    assert ms_to_kn(v[3, 0]) < 23.0                           # a real loss in 6 m head seas


def test_limits_not_attainable_and_throttled():
    """A storm ahead at low power: NaN (below min speed); a gale astern: max speed, not more."""
    ship = _ship()
    assert math.isnan(ship.speed_through_water(0.05 * MCR, 9.0, 0.0, 11.0, 25.0, 0.0))
    assert ship.speed_through_water(MCR, 0.0, 0.0, float('nan'), 25.0, math.pi) == \
        ship.max_speed_ms
    assert math.isnan(ship.speed_through_water(MCR, float('nan'), 0.0, 9.0))


@pytest.mark.parametrize('power, match', [
    (-1.0, r'power_kw must be in \[0, mcr_kw = 30000.0\], got -1.0'),
    (31000.0, r'power_kw must be in \[0, mcr_kw = 30000.0\], got 31000.0'),
])
def test_power_outside_the_engine_is_refused(power, match):
    with pytest.raises(ValueError, match=match):
        _ship().speed_through_water(power)


def test_refusals_name_the_field():
    with pytest.raises(ValueError, match='tp_s = nan is outside'):
        _ship().speed_through_water(MCR, 2.0, 0.0, float('nan'))
    with pytest.raises(ValueError,
                       match=r'min_speed_kn = 8 gives Froude number 0.0867, outside the'):
        ShipPerformance([[8.0, 1000.0], [25.0, MCR]], MCR, 170.0, 'HFO', 0.7,
                        waves=Stawave2(230.0, 32.2, 10.8, 0.651))
    with pytest.raises(ValueError, match=r'max_speed_kn = 26.0 is above the calm-water table'):
        ShipPerformance(CUBE, MCR, 170.0, 'HFO', 0.7, max_speed_ms=kn_to_ms(26.0))
    with pytest.raises(ValueError, match='propulsive_efficiency must be in'):
        ShipPerformance(CUBE, MCR, 170.0, 'HFO', 1.2)
    with pytest.raises(ValueError, match='fuel must be one of'):
        ShipPerformance(CUBE, MCR, 170.0, 'coal', 0.7)
    with pytest.raises(ValueError, match=r'speed_ms = .* outside the speed range of the ship'):
        _ship().power_kw(kn_to_ms(9.0))


def test_fuel_and_co2():
    """Fuel = SFOC·P; at a speed, the power the balance needs; CO₂ = 3.114·fuel for HFO."""
    ship = _ship()
    assert ship.fuel_rate_kg_per_s(MCR) == pytest.approx(170.0 * MCR / 3.6e6, rel=1e-15)
    v = kn_to_ms(20.0)
    p = float(ship.power_kw(v, 3.0, 0.0, 9.0))
    assert ship.fuel_rate_at_speed_kg_per_s(v, 3.0, 0.0, 9.0) == \
        pytest.approx(170.0 * p / 3.6e6, rel=1e-14)
    assert float(ship.co2_kg(1000.0)) == pytest.approx(3114.0, rel=1e-15)


def test_power_setting_through_the_sea():
    """PowerSetting: the speed model of a power; the Sea's water speed is the balance's."""
    ship = _ship(wind=False)
    setting = PowerSetting(ship, 0.85 * MCR, tp_s=10.0)
    assert setting.calm_speed_ms == pytest.approx(kn_to_ms(25.0 * 0.85 ** (1.0 / 3.0)),
                                                  rel=1e-5)
    np.testing.assert_array_equal(setting.speed(np.zeros(3), np.array([0.0, 1.0, 3.0])),
                                  setting.calm_speed_ms)
    sea = Sea(setting, waves=UniformWaves(4.0, math.pi))      # waves toward −x: from +x
    good = sea.made_good(np.zeros(2), np.zeros(2), np.array([0.0, math.pi]))
    expect = [ship.speed_through_water(0.85 * MCR, 4.0, 0.0, 10.0),
              ship.speed_through_water(0.85 * MCR, 4.0, math.pi, 10.0)]
    # (The compiled root and scipy's are each within 1e-10 m/s of the root.)
    np.testing.assert_allclose(good.water_speed, expect, rtol=1e-10)
    assert good.water_speed[0] < good.water_speed[1]
    with pytest.raises(ValueError, match='tp_s .* is required'):
        PowerSetting(ship, MCR)


def test_power_setting_takes_the_wave_fields_period_per_point():
    """
    The Sea passes each point's Tp; NaN (or none) sails at the voyage's Tp.

    The KCS-sized hull's R_AW/Hs² (STAWAVE-2) peaks near Tp = 12 s at
    these speeds: a 12 s sea slows the ship below the voyage's 10 s, 18 s
    (past the peak) less than 10 s — each the exact root at that period.
    """
    ship = _ship(wind=False)
    setting = PowerSetting(ship, 0.85 * MCR, tp_s=10.0)
    assert setting.uses_wave_period and not setting.uses_wind
    track = np.zeros(1)

    def water(tp_s):
        sea = Sea(setting, waves=UniformWaves(4.0, math.pi, tp_s=tp_s))
        return float(sea.made_good(np.zeros(1), np.zeros(1), track).water_speed[0])

    def exact(tp_s):
        return ship.speed_through_water(0.85 * MCR, 4.0, 0.0, tp_s)

    assert water(None) == water(10.0) == pytest.approx(exact(10.0), rel=1e-10)
    assert water(12.0) == pytest.approx(exact(12.0), rel=1e-10)
    assert water(18.0) == pytest.approx(exact(18.0), rel=1e-10)
    assert water(12.0) < water(10.0) * (1 - 1e-3) and water(18.0) > water(10.0) * (1 + 1e-3)
    hs = np.full(3, 4.0)
    np.testing.assert_array_equal(setting.speed(hs, 0.0, np.array([np.nan, 10.0, np.nan])),
                                  setting.speed(hs, 0.0))
    with pytest.raises(ValueError, match='tp_s = 40.0 is outside the added-resistance table'):
        setting.speed(hs, 0.0, np.array([10.0, 40.0, 10.0]))
    # No added-resistance model: the period is not asked for.
    assert not PowerSetting(_ship(waves=False, wind=False), MCR).uses_wave_period


def test_power_setting_takes_the_wind_and_the_exact_root_on_request():
    """speed(hs, rel, tp, U, β_w): the balance with Blendermann's wind, as the exact root."""
    ship = _ship()
    setting = PowerSetting(ship, 0.6 * MCR, tp_s=10.0)
    exact = PowerSetting(ship, 0.6 * MCR, tp_s=10.0, exact=True)
    assert setting.uses_wind and not PowerSetting(_ship(wind=False), MCR, 10.0).uses_wind
    rng = np.random.default_rng(11)
    hs, rel, u, beta = (rng.uniform(0.0, 6.0, 300), rng.uniform(-3.0, 3.0, 300),
                        rng.uniform(0.0, 30.0, 300), rng.uniform(-3.0, 3.0, 300))
    got = setting.speed(hs, rel, np.nan, u, beta)
    np.testing.assert_allclose(got, ship.speed_through_water(0.6 * MCR, hs, rel, 10.0, u, beta),
                               rtol=1e-9)
    np.testing.assert_allclose(exact.speed(hs, rel, np.nan, u, beta), got, rtol=1e-9)
    # A head wind slows, a following one (slower than the ship) speeds up, none is calm air.
    head, calm, follow = setting.speed(2.0, 0.0, 10.0, np.array([20.0, 0.0, 5.0]),
                                       np.array([0.0, 0.0, math.pi]))
    assert head < calm < follow
    assert calm == setting.speed(2.0, 0.0)
