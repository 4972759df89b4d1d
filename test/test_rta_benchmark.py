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
