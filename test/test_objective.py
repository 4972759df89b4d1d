# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Objectives through the one pipeline: the exact cases of issue #20 (closed-form fuel)."""

import functools
import math

import numpy as np
import pytest
from ship_routing.sea import fields
from ship_routing.sea.performance import ShipPerformance
from ship_routing.solve import pipeline
from ship_routing.solve.errors import PlanningError
from ship_routing.solve.objective import Voyage
from ship_routing.units import kn_to_ms, nm_to_m

MCR = 30000.0
SFOC = 170.0
#: P = c·V³ every 0.05 kn (PCHIP within 3e-8 of the cube between nodes).
CUBE = [[v, MCR * (v / 25.0) ** 3] for v in np.arange(10.0, 25.001, 0.05)]
C_KW = MCR / kn_to_ms(25.0) ** 3            # kW per (m/s)^3
D = nm_to_m(1200.0)
SETTINGS = pipeline.Settings(spacing_m=nm_to_m(60.0))


@functools.lru_cache(maxsize=None)
def _ship():
    return ShipPerformance(CUBE, MCR, SFOC, 'HFO', 0.7)


def _closed_fuel_kg(v_ms, t_s):
    """Fuel of constant water speed v for t seconds: SFOC·c·v³·t."""
    return SFOC / 3.6e6 * C_KW * v_ms ** 3 * t_s


def _plan(voyage, currents=None):
    return pipeline.plan(None, None, (0.0, 0.0), (D, 0.0), SETTINGS, currents=currents,
                         require_waves=False, voyage=voyage).route


@pytest.mark.parametrize('speed_kn', [13.0, 17.3, 21.7])
def test_calm_cube_law_least_fuel_is_constant_speed_on_the_great_circle(speed_kn):
    """Calm water, P ∝ V³: V = d/T on every leg of the straight route, fuel SFOC·c·d³/T²."""
    t = D / kn_to_ms(speed_kn)
    route = _plan(Voyage(_ship(), 'fuel', required_s=t))
    assert route.objective == 'fuel' and route.late_s == 0.0
    assert abs(route.max_displacement_m) < 1.0
    assert route.travel_time_s <= t and route.travel_time_s == pytest.approx(t, rel=1e-7)
    np.testing.assert_allclose(route.water_speed_ms, D / t, rtol=1e-8)
    assert route.fuel_kg == pytest.approx(_closed_fuel_kg(D / t, t), rel=1e-4)
    assert route.co2_kg == pytest.approx(3.114 * route.fuel_kg, rel=1e-12)
    np.testing.assert_allclose(route.power_kw, C_KW * (D / t) ** 3, rtol=1e-6)


def test_time_objective_sails_at_the_power_limit():
    """'time' at a power setting P: V = (P/c)^(1/3) on every leg, T = d/V."""
    power = 0.6 * MCR
    route = _plan(Voyage(_ship(), 'time', max_power_kw=power))
    v = (power / C_KW) ** (1.0 / 3.0)
    assert route.travel_time_s == pytest.approx(D / v, rel=1e-6)
    assert route.fuel_kg == pytest.approx(_closed_fuel_kg(v, D / v), rel=1e-4)


@pytest.mark.parametrize('u_kn, v_kn', [(1.5, 0.0), (-2.0, 0.0), (1.0, -1.5)])
def test_uniform_current_least_fuel_is_the_constant_water_velocity(u_kn, v_kn):
    """Uniform current c: water velocity (d·x̂/T − c) held all the way, fuel SFOC·c·|w|³·T."""
    t = D / kn_to_ms(16.0)
    c = np.array([kn_to_ms(u_kn), kn_to_ms(v_kn)])
    w = np.hypot(D / t - c[0], -c[1])
    route = _plan(Voyage(_ship(), 'fuel', required_s=t), fields.UniformCurrent(*c))
    assert abs(route.max_displacement_m) < 1.0
    assert route.travel_time_s == pytest.approx(t, rel=1e-7) and route.travel_time_s <= t
    np.testing.assert_allclose(route.water_speed_ms, w, rtol=1e-8)
    assert route.fuel_kg == pytest.approx(_closed_fuel_kg(w, t), rel=1e-4)
    # The heading crabs into the cross current: sin(α) = −c⊥ / V.
    np.testing.assert_allclose(np.sin(route.heading), -c[1] / w, atol=1e-9)


def test_an_rta_the_power_setting_cannot_meet_reports_the_earliest_arrival():
    """At P = 0.5 MCR the earliest arrival is d/(P/c)^(1/3); an RTA before it is late by that."""
    power = 0.5 * MCR
    earliest = D / (power / C_KW) ** (1.0 / 3.0)
    required = 0.9 * earliest
    route = _plan(Voyage(_ship(), 'fuel', required_s=required, max_power_kw=power))
    assert route.earliest_s == pytest.approx(earliest, rel=1e-6)
    assert route.travel_time_s == pytest.approx(earliest, rel=1e-6)
    assert route.late_s == pytest.approx(earliest - required, rel=1e-5)
    assert any('cannot be met' in w and 'late' in w for w in route.warnings)
    np.testing.assert_allclose(route.power_kw, power, rtol=1e-6)


def test_an_rta_later_than_the_least_fuel_arrival_does_not_bind():
    """With constant SFOC and P ∝ V³ fuel falls with speed: the least speed, arriving early."""
    v_min = kn_to_ms(10.0)
    route = _plan(Voyage(_ship(), 'fuel', required_s=1.2 * D / v_min))
    np.testing.assert_allclose(route.water_speed_ms, v_min, rtol=1e-6)
    assert route.late_s == 0.0 and route.travel_time_s < 1.2 * D / v_min


def test_cost_objective_balances_charter_and_fuel_in_closed_form():
    """Cost a·T + b·fuel: per leg (b·SFOC·c·V³ + a)·L/V is least at V = (a/(2b·SFOC·c))^⅓."""
    charter, price = 40000.0, 600.0
    a = charter / 86400.0                   # USD/s
    b = price / 1000.0                      # USD/kg
    k = SFOC / 3.6e6 * C_KW                 # kg/s per (m/s)^3
    v = (a / (2.0 * b * k)) ** (1.0 / 3.0)
    assert kn_to_ms(10.0) < v < kn_to_ms(25.0)
    route = _plan(Voyage(_ship(), 'cost', charter_usd_per_day=charter, fuel_usd_per_t=price))
    # The minimum is flat: the speed to PCHIP's slope error, the cost far closer.
    np.testing.assert_allclose(route.water_speed_ms, v, rtol=1e-5)
    cost = a * route.travel_time_s + b * route.fuel_kg
    assert cost == pytest.approx((b * k * v ** 3 + a) * D / v, rel=1e-6)


def test_cost_with_an_rta_it_would_miss_speeds_up_to_meet_it():
    charter, price = 5000.0, 600.0          # a cheap charter: slow steaming, unless the RTA
    t = D / kn_to_ms(18.0)
    route = _plan(Voyage(_ship(), 'cost', required_s=t, charter_usd_per_day=charter,
                         fuel_usd_per_t=price))
    assert route.travel_time_s == pytest.approx(t, rel=1e-7) and route.late_s == 0.0
    np.testing.assert_allclose(route.water_speed_ms, D / t, rtol=1e-8)


def test_voyage_refuses_bad_objectives_naming_them():
    with pytest.raises(ValueError, match="objective must be one of.*'speed'"):
        Voyage(_ship(), 'speed')
    with pytest.raises(ValueError, match='objective fuel needs arrive_by'):
        Voyage(_ship(), 'fuel')
    with pytest.raises(ValueError, match='objective cost needs fuel_usd_per_t'):
        Voyage(_ship(), 'cost', charter_usd_per_day=1.0)
    with pytest.raises(ValueError, match='arrive_by must be after the departure'):
        Voyage(_ship(), 'fuel', required_s=-5.0)
    with pytest.raises(ValueError, match='max_power_kw.*above'):
        Voyage(_ship(), 'time', max_power_kw=2 * MCR)
    with pytest.raises(ValueError, match='performance must be a ShipPerformance'):
        Voyage(object(), 'time')


def test_a_power_limit_that_cannot_reach_the_least_speed_is_refused():
    with pytest.raises(PlanningError, match='does not reach min_speed_kn'):
        _plan(Voyage(_ship(), 'time', max_power_kw=0.01 * MCR))


def test_hamilton_ships_keep_no_fuel():
    route = pipeline.plan(pipeline.make_ship('constant', calm_speed_kn=15.0), None, (0.0, 0.0),
                          (D, 0.0), SETTINGS, require_waves=False).route
    assert route.water_speed_ms is None and math.isnan(route.fuel_kg)
    assert route.objective == 'time'


def _storm(tp_s):
    """Return a 6 m storm on the chord, waves from ahead (toward −x), uniform period or none."""
    x = np.linspace(-0.25 * D, 1.25 * D, 16)
    y = np.linspace(-0.5 * D, 0.5 * D, 11)
    hs = 1.0 + 5.0 * np.exp(-(((x[None, :] - 0.5 * D) / (0.2 * D)) ** 2
                              + (y[:, None] / (0.15 * D)) ** 2))
    tp = None if tp_s is None else np.full(hs.shape, tp_s)
    return fields.WaveField(x, y, hs, -np.ones_like(hs), np.zeros_like(hs), tp=tp)


@functools.lru_cache(maxsize=None)
def _kcs():
    import os
    from ship_routing.files.ship_file import load_ship
    return load_ship(os.path.join(os.path.dirname(__file__), '..', 'examples', 'ship_kcs.yaml'))


def _storm_plan(tp_field_s):
    voyage = Voyage(_kcs(), 'time', wave_period_s=10.0)
    return pipeline.plan(None, _storm(tp_field_s), (0.0, 0.0), (D, 0.0), SETTINGS,
                         voyage=voyage).route


def test_the_wave_fields_period_prices_the_time_plan_per_point():
    """
    A field whose period is the voyage's Tp everywhere plans as a field without one.

    (To round-off: the field's cubic spline of a constant period is the
    constant to ~1e-15, which the optimiser moves by micrometres.)

    A longer period moves the waves toward the KCS hull's resonance (STAWAVE-2's
    R_AW/Hs² peaks near Tp = 12 s at these speeds): 12 s slows the ship; 18 s,
    past the peak, less added resistance than 10 s: faster.
    """
    base = _storm_plan(None)
    same = _storm_plan(10.0)
    np.testing.assert_allclose(same.xy, base.xy, rtol=0.0, atol=1e-3)
    assert same.travel_time_s == pytest.approx(base.travel_time_s, rel=1e-12)
    assert same.fuel_kg == pytest.approx(base.fuel_kg, rel=1e-12)
    slower, faster = _storm_plan(12.0), _storm_plan(18.0)
    assert slower.travel_time_s > base.travel_time_s * (1 + 1e-4)
    assert faster.travel_time_s < base.travel_time_s * (1 - 1e-4)
