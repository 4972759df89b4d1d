# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The ETA window [earliest, latest]: by the latest, no earlier than the earliest (issue #20)."""

import functools
import math

import numpy as np
import pytest
from ship_routing.sea.performance import ShipPerformance
from ship_routing.solve import pipeline
from ship_routing.solve.objective import Voyage
from ship_routing.units import kn_to_ms, nm_to_m

MCR = 30000.0
SFOC = 170.0
#: P = c·V³ every 0.05 kn between 10 and 25 kn (the ship's speed range).
CUBE = [[v, MCR * (v / 25.0) ** 3] for v in np.arange(10.0, 25.001, 0.05)]
C_KW = MCR / kn_to_ms(25.0) ** 3
D = nm_to_m(1200.0)
SETTINGS = pipeline.Settings(spacing_m=nm_to_m(60.0))


@functools.lru_cache(maxsize=None)
def _ship():
    return ShipPerformance(CUBE, MCR, SFOC, 'HFO', 0.7)


def _closed_fuel_kg(v_ms, t_s):
    """Fuel of constant water speed v for t seconds: SFOC·c·v³·t."""
    return SFOC / 3.6e6 * C_KW * v_ms ** 3 * t_s


def _plan(voyage):
    return pipeline.plan(None, None, (0.0, 0.0), (D, 0.0), SETTINGS, require_waves=False,
                         voyage=voyage).route


@pytest.mark.parametrize('objective', ['time', 'cost'])
def test_an_early_plan_slows_to_the_constant_speed_d_over_earliest(objective):
    """Calm water, P ∝ V³: arriving no earlier than E costs least at V = d/E, fuel c·d³/E²."""
    earliest, latest = D / kn_to_ms(16.0), D / kn_to_ms(12.0)
    prices = {'charter_usd_per_day': 500000.0, 'fuel_usd_per_t': 600.0} \
        if objective == 'cost' else {}
    fast = _plan(Voyage(_ship(), objective, required_s=latest, **prices))
    assert fast.travel_time_s < earliest               # the plan alone would be early
    route = _plan(Voyage(_ship(), objective, required_s=latest, window_s=latest - earliest,
                         **prices))
    assert route.objective == objective and route.late_s == 0.0
    assert route.travel_time_s == pytest.approx(earliest, rel=1e-7)
    assert route.travel_time_s <= earliest * (1 + 1e-9)
    np.testing.assert_allclose(route.water_speed_ms, D / earliest, rtol=1e-7)
    assert route.fuel_kg == pytest.approx(_closed_fuel_kg(D / earliest, earliest), rel=1e-4)
    assert route.options['wait_s'] == pytest.approx(0.0, abs=1e-3)
    assert route.options['eta_window_s'] == pytest.approx((earliest, latest))
    assert route.fuel_kg < fast.fuel_kg


def test_a_plan_within_the_window_is_unchanged():
    """'fuel' by the latest arrives at the latest: the earliest does not bind."""
    earliest, latest = D / kn_to_ms(18.0), D / kn_to_ms(15.0)
    plain = _plan(Voyage(_ship(), 'fuel', required_s=latest))
    route = _plan(Voyage(_ship(), 'fuel', required_s=latest, window_s=latest - earliest))
    assert route.travel_time_s == pytest.approx(plain.travel_time_s, rel=1e-12)
    assert route.fuel_kg == pytest.approx(_closed_fuel_kg(D / latest, latest), rel=1e-4)
    assert route.options['wait_s'] == 0.0


def test_an_earliest_beyond_the_slowest_speed_waits():
    """The least fuel of all is the slowest speed (10 kn): before E it arrives, then waits."""
    slowest = D / kn_to_ms(10.0)
    earliest, latest = slowest + 7200.0, slowest + 36000.0
    route = _plan(Voyage(_ship(), 'fuel', required_s=latest, window_s=latest - earliest))
    np.testing.assert_allclose(route.water_speed_ms, kn_to_ms(10.0), rtol=1e-6)
    assert route.travel_time_s == pytest.approx(slowest, rel=1e-6)
    assert route.options['wait_s'] == pytest.approx(earliest - route.travel_time_s, rel=1e-9)
    assert route.options['wait_s'] == pytest.approx(7200.0, rel=1e-3)


@pytest.mark.parametrize('window, message', [
    (-1.0, 'eta_window'), (math.inf, 'eta_window'), (2e9, 'earliest')])
def test_a_bad_window_is_refused(window, message):
    with pytest.raises(ValueError, match=message):
        Voyage(_ship(), 'fuel', required_s=1e6, window_s=window)
