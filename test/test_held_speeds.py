# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""A plan's speed through water held on every leg through another sea: closed forms."""

import functools
import math

import numpy as np
import pytest
from ship_routing.sea import fields
from ship_routing.sea.motion import Sea
from ship_routing.sea.performance import PowerSetting, ShipPerformance
from ship_routing.solve import held_speeds
from ship_routing.solve import speed_schedule as ss
from ship_routing.units import kn_to_ms, nm_to_m

MCR = 30000.0
SFOC = 170.0
#: P = k·V³ every 0.05 kn between 10 and 25 kn (the ship's speed range).
CUBE = [[float(v), MCR * (float(v) / 25.0) ** 3] for v in np.arange(10.0, 25.001, 0.05)]
K_KW = MCR / kn_to_ms(25.0) ** 3
D = nm_to_m(600.0)
XY = np.column_stack([np.linspace(0.0, D, 11), np.zeros(11)])


@functools.lru_cache(maxsize=None)
def _ship():
    return ShipPerformance(CUBE, MCR, SFOC, 'HFO', 0.7)


def _sea(current_kn=0.0):
    return Sea(PowerSetting(_ship(), MCR), currents=fields.UniformCurrent(
        kn_to_ms(current_kn), 0.0))


def _fuel_kg(v, t):
    """SFOC·k·V³·t (kg): the fuel of water speed V for t seconds."""
    return SFOC / 3.6e6 * K_KW * v ** 3 * t


@pytest.mark.parametrize('current_kn', [0.0, 1.0, -1.5])
def test_a_held_speed_through_a_current_along_the_track_takes_d_over_v_plus_c(current_kn):
    """Calm, P = k·V³, current c along the track: time d/(V + c), fuel SFOC·k·V³·d/(V + c)."""
    v, c = kn_to_ms(14.0), kn_to_ms(current_kn)
    required = D / kn_to_ms(14.5)
    got = held_speeds.sail(_ship(), _sea(current_kn), XY, np.full(10, v), required_s=required)
    sched = got.schedule
    t = D / (v + c)
    assert got.not_held == 0 and sched.feasible and sched.objective == 'held'
    np.testing.assert_array_equal(sched.water_speed_ms, v)
    assert sched.travel_time_s == pytest.approx(t, rel=1e-12)
    assert sched.fuel_kg_total == pytest.approx(_fuel_kg(v, t), rel=1e-9)
    np.testing.assert_allclose(sched.power_kw, K_KW * v ** 3, rtol=1e-9)
    assert sched.late_s == (pytest.approx(t - required, rel=1e-9) if t > required else 0.0)
    assert (sched.late_s > 0.0) == (current_kn < 0.5)       # 14 kn + c against 14.5 kn
    assert math.isnan(sched.price_kg_per_s)


def test_a_speed_the_power_limit_does_not_allow_is_sailed_at_the_limit_and_counted():
    """Planned 24 kn on legs 0-4 at a limit of 0.5 MCR: those sail (0.5·MCR/k)^⅓, 5 not held."""
    v_lim = (0.5 * MCR / K_KW) ** (1.0 / 3.0)
    planned = np.r_[np.full(5, kn_to_ms(24.0)), np.full(5, kn_to_ms(15.0))]
    got = held_speeds.sail(_ship(), _sea(), XY, planned, max_power_kw=0.5 * MCR)
    assert got.not_held == 5 and '5 of 10 legs' in got.schedule.message
    np.testing.assert_allclose(got.schedule.water_speed_ms[:5], v_lim, rtol=1e-9)
    np.testing.assert_array_equal(got.schedule.water_speed_ms[5:], planned[5:])
    want = D / 2 / v_lim + D / 2 / kn_to_ms(15.0)
    assert got.schedule.travel_time_s == pytest.approx(want, rel=1e-9)
    assert math.isnan(got.schedule.late_s)            # no required arrival to be late on


def test_a_changing_tide_is_met_at_the_held_speeds_own_times():
    """
    A current along x turning from +1.5 to −1.5 kn over 40 h, V held at 17 kn.

    The ground covered is ∫(V + c(t)) dt = V·T + c₀(T − T²/40 h) = d, a
    quadratic in the arrival T (35 h, before the tide's last slab); fuel
    SFOC·k·V³·T.  The legs' node times are
    linear in time along a leg, an error falling as 1/N² (2e-5 on 10 legs,
    1.2e-6 on 40), hence 40 legs and 1e-5.
    """
    xy = np.column_stack([np.linspace(0.0, D, 41), np.zeros(41)])
    x = np.linspace(-D, 2 * D, 7)
    y = np.linspace(-D, D, 5)
    u = np.empty((2, y.size, x.size))
    u[0], u[1] = kn_to_ms(1.5), kn_to_ms(-1.5)
    tide = fields.CurrentField(x, y, u, np.zeros_like(u), t=np.array([0.0, 40 * 3600.0]),
                               interpolation='linear')
    sea = Sea(PowerSetting(_ship(), MCR), currents=tide)
    v, c0, t40 = kn_to_ms(17.0), kn_to_ms(1.5), 40 * 3600.0
    a, b = c0 / t40, -(v + c0)
    t = (-b - math.sqrt(b * b - 4.0 * a * D)) / (2.0 * a)
    got = held_speeds.sail(_ship(), sea, xy, np.full(40, v))
    assert got.not_held == 0
    assert got.schedule.travel_time_s == pytest.approx(t, rel=1e-5)
    assert got.schedule.fuel_kg_total == pytest.approx(_fuel_kg(v, t), rel=1e-5)
    assert t < t40 and abs(got.schedule.travel_time_s - D / v) > 300.0   # the tide moved it


def test_a_schedule_held_through_its_own_sea_is_that_schedule():
    """The least-fuel schedule for an RTA in a foul current, held where it was made: the same."""
    sea = _sea(-1.0)
    sched = ss.schedule(_ship(), sea, XY, required_s=D / kn_to_ms(13.0))
    got = held_speeds.sail(_ship(), sea, XY, sched.water_speed_ms, required_s=sched.required_s)
    assert got.not_held == 0 and got.schedule.late_s == 0.0
    assert got.schedule.travel_time_s == pytest.approx(sched.travel_time_s, rel=1e-12)
    assert got.schedule.fuel_kg_total == pytest.approx(sched.fuel_kg_total, rel=1e-12)
    np.testing.assert_allclose(got.schedule.eta_s, sched.eta_s, rtol=1e-12)


@pytest.mark.parametrize('speeds', [np.full(9, 7.0), np.r_[np.full(9, 7.0), 0.0],
                                    np.r_[np.full(9, 7.0), np.nan]])
def test_speeds_that_are_not_one_positive_per_leg_are_refused(speeds):
    """Nine speeds for ten legs, a zero or a NaN: a ValueError naming water_speed_ms."""
    with pytest.raises(ValueError, match='water_speed_ms must hold one positive speed per leg'):
        held_speeds.sail(_ship(), _sea(), XY, speeds)


def test_held_speeds_uses_only_the_speed_schedules_public_names():
    """The schedule's pricing through its public API (Legs, node_times), nothing private."""
    import ast
    import inspect
    tree = ast.parse(inspect.getsource(held_speeds))
    private = sorted({node.attr for node in ast.walk(tree) if isinstance(node, ast.Attribute)
                      and isinstance(node.value, ast.Name) and node.value.id == 'ss'
                      and node.attr.startswith('_')})
    assert private == []
