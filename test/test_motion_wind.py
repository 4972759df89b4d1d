# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The Sea with a wind field (issue #20): known answers of the resistance balance and the heading.

With no waves and the wind along the ship (γ = 0), Blendermann's added
resistance is ``½ρ_a·A_F·C_X(0)·((U·cos β + V)² − V²)`` (C_X(0) = CD_l,AF(0)),
so the speed at power P solves ``c·V³ + R_AA(V)·V/η = P`` for the cube-law
ship: solved here by an independent root (scipy's brentq).  With a current
across the track the heading α solves ``V(α)·sin(α − φ) = −c⊥`` where V
depends on α through the wind relative to the bow.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq
from ship_routing.sea.adverse_weather import ShipParticulars
from ship_routing.sea.fields import UniformCurrent, UniformWind, WindField
from ship_routing.sea.imo_avoidance import Avoidance
from ship_routing.sea.motion import Sea, why_no_wind
from ship_routing.sea.performance import PowerSetting, ShipPerformance
from ship_routing.sea.speed_models import ContinuousWaveModel
from ship_routing.sea.wind_resistance import RHO_AIR
from ship_routing.units import kn_to_ms
from wind_ship import CUBE_TABLE, MCR, performance_with_wind, SFOC, WindPower

PERF = performance_with_wind()
POWER = 20000.0
C_KW = MCR / (25.0 * 1852.0 / 3600.0) ** 3
C_BOW = 0.55                        # Blendermann: container ship, loaded, CD_l,AF(0)
A_F = 740.0


def _balance_speed(u_along):
    """Return V solving c·V³ + ½ρA·C(0)·((u_along + V)² − V²)·V/(1000η) = P (γ = 0)."""
    def excess(v):
        r_aa = 0.5 * RHO_AIR * A_F * C_BOW * ((u_along + v) ** 2 - v * v)
        return C_KW * v ** 3 + r_aa * v / (1000.0 * 0.7) - POWER
    return brentq(excess, 4.0, 13.0, xtol=1e-13)


def _ship():
    return WindPower(PERF, POWER)


def test_a_head_wind_gives_the_balance_speed():
    """20 m/s from ahead (eastbound, wind toward west): V of the balance, slower than calm."""
    ship = _ship()
    sea = Sea(ship, wind=UniformWind(-20.0, 0.0))
    got = sea.made_good(np.zeros(3), np.zeros(3), 0.0)
    assert got.feasible.all()
    np.testing.assert_allclose(got.ground_speed, _balance_speed(20.0), rtol=1e-6)
    np.testing.assert_allclose(got.ground_speed, PERF.speed_through_water(
        POWER, 0.0, 0.0, np.nan, 20.0, 0.0), rtol=1e-12)
    assert got.ground_speed[0] < ship.calm_speed_ms - 0.5
    np.testing.assert_array_equal(got.heading, 0.0)


def test_a_wind_from_astern_pushes_the_ship():
    """5 m/s from astern (slower than the ship: γ = 0 still): faster than in calm air."""
    ship = _ship()
    sea = Sea(ship, wind=UniformWind(5.0, 0.0))
    got = sea.made_good(0.0, 0.0, 0.0)
    assert float(got.ground_speed) == pytest.approx(_balance_speed(-5.0), rel=1e-6)
    assert float(got.ground_speed) > ship.calm_speed_ms
    # Westbound in the same wind it is a head wind again.
    west = sea.made_good(0.0, 0.0, math.pi)
    assert float(west.ground_speed) == pytest.approx(_balance_speed(5.0), rel=1e-6)


def test_calm_air_is_the_calm_speed():
    sea = Sea(_ship(), wind=UniformWind(0.0, 0.0))
    got = sea.made_good(np.zeros(2), np.zeros(2), np.array([0.3, 2.0]))
    np.testing.assert_allclose(got.ground_speed, _ship().calm_speed_ms, rtol=1e-12)


def test_the_heading_in_a_current_holds_the_track_with_the_wind():
    """20 m/s from the north-east, 1 m/s set north: V(α)·sin α = −c⊥ at the wind's V(α)."""
    wind_from = 0.25 * math.pi
    sea = Sea(_ship(), wind=UniformWind(20.0 * math.cos(wind_from + math.pi),
                                        20.0 * math.sin(wind_from + math.pi)),
              currents=UniformCurrent(0.0, 1.0))
    got = sea.made_good(0.0, 0.0, 0.0)

    def speed(delta):
        return float(PERF.speed_through_water(POWER, 0.0, 0.0, np.nan, 20.0, wind_from - delta))
    delta = brentq(lambda d: speed(d) * math.sin(d) + 1.0, -0.5 * math.pi, 0.0, xtol=1e-14)
    assert float(got.heading) == pytest.approx(delta, abs=1e-9)
    assert float(got.water_speed) == pytest.approx(speed(delta), rel=1e-9)
    assert float(got.ground_speed) == pytest.approx(speed(delta) * math.cos(delta), rel=1e-9)
    # Without the wind the heading is Zermelo's at the calm speed: the wind changed it.
    calm = math.asin(-1.0 / _ship().calm_speed_ms)
    assert abs(float(got.heading) - calm) > 1e-3


def test_the_five_arguments_share_the_broadcast_shape():
    """Several tracks per position (the graph's call): the model gets arrays of one shape."""
    ship = _ship()
    sea = Sea(ship, wind=UniformWind(-10.0, 4.0), currents=UniformCurrent(0.3, -0.2))
    tracks = np.linspace(-math.pi, math.pi, 7)[:, None]
    got = sea.made_good(np.zeros(4), np.linspace(0.0, 3.0, 4), tracks)
    assert got.ground_speed.shape == (7, 4) and got.feasible.all() and ship.calls > 0
    # Each direction on its own (one track per call) gives the same numbers.
    for k, track in enumerate(tracks[:, 0]):
        one = sea.made_good(np.zeros(4), np.linspace(0.0, 3.0, 4), track)
        np.testing.assert_allclose(got.ground_speed[k], one.ground_speed, rtol=1e-12)


def test_outside_the_wind_box_is_not_feasible_and_times_are_held():
    x = np.linspace(0.0, 1.0e5, 5)
    y = np.linspace(-5.0e4, 5.0e4, 3)
    u = np.stack([np.full((3, 5), -20.0), np.full((3, 5), 5.0)])
    wind = WindField(x, y, u, np.zeros_like(u), t=np.array([0.0, 3600.0]))
    sea = Sea(_ship(), wind=wind)
    assert sea.bounds() == (0.0, 1.0e5, -5.0e4, 5.0e4)
    assert sea.time_dependent and sea.time_range() == (0.0, 3600.0)
    got = sea.made_good(np.array([5.0e4, 2.0e5]), 0.0, 0.0)
    np.testing.assert_array_equal(got.feasible, [True, False])
    np.testing.assert_array_equal(got.ground_speed[1], 0.0)
    np.testing.assert_array_equal(sea.navigable(np.array([5.0e4, 2.0e5]), 0.0), [True, False])
    # Before the first slab: the head wind held; after the last: the wind from astern.
    early = sea.made_good(5.0e4, 0.0, 0.0, t=-7200.0)
    late = sea.made_good(5.0e4, 0.0, 0.0, t=9000.0)
    assert float(early.ground_speed) == pytest.approx(_balance_speed(20.0), rel=1e-6)
    assert float(late.ground_speed) == pytest.approx(_balance_speed(-5.0), rel=1e-6)
    assert sea.held_outside([9000.0]) and not sea.held_outside([100.0])
    with pytest.raises(ValueError, match='outside the wind field'):
        Sea(_ship(), wind=wind, outside='raise').made_good(2.0e5, 0.0, 0.0)


def test_a_ship_that_takes_no_wind_is_refused():
    with pytest.raises(ValueError, match=r'wind needs a speed model that uses wind .*: the '
                                         r'speed model .*ContinuousWaveModel.* takes no wind'):
        Sea(ContinuousWaveModel.named('eq13'), wind=UniformWind(1.0, 0.0))
    with pytest.raises(ValueError, match=r'wind must have sample'):
        Sea(_ship(), wind=3.0)


def test_why_no_wind_names_the_key_that_made_the_ship():
    """The one wording of the refusal (the scenario's sea.wind, the node's wind_field)."""
    remedy = '; give ship.file a ship file with a wind: model'
    windy = PowerSetting(PERF, POWER)
    assert windy.uses_wind and why_no_wind(windy) is None and why_no_wind(_ship()) is None
    assert why_no_wind(ContinuousWaveModel.named('eq13'), 'eq13') == (
        "ship.model 'eq13' takes no wind (Hamilton's or a constant speed)" + remedy)
    calm_air = ShipPerformance(CUBE_TABLE, MCR, SFOC, 'HFO', 0.7, kn_to_ms(10.0),
                               kn_to_ms(25.0))
    no_wind = "ship.file's ship has no wind model (wind: none in its file)" + remedy
    assert why_no_wind(PowerSetting(calm_air, POWER)) == no_wind
    # The IMO avoidance wrapper takes no wind: named by its first avoided phenomenon; a
    # wrapped ship without a wind model is refused for that first.
    particulars = ShipParticulars(230.0, 20.0)
    wrapped = Avoidance(windy, particulars, ['parametric_rolling', 'surf_riding'])
    assert why_no_wind(wrapped) == ('safety.surf_riding: avoid wraps the ship in a speed '
                                    'model that takes no wind (IMO avoidance)' + remedy)
    assert why_no_wind(Avoidance(PowerSetting(calm_air, POWER), particulars,
                                 ['surf_riding'])) == no_wind
