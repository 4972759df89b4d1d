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
