# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Unit conversions and heading conventions (SPEC §6)."""

import math

import numpy as np
import pytest
from ship_routing import units


def test_exact_definitions():
    """1 n mi = 1852 m, 1 kn = 1852/3600 m/s, 1 ft = 0.3048 m."""
    assert units.nm_to_m(1.0) == 1852.0
    assert units.kn_to_ms(3600.0) == pytest.approx(1852.0, rel=1e-15)
    assert units.ft_to_m(1.0) == 0.3048
    assert units.s_to_h(5400.0) == 1.5


def test_round_trips_on_arrays():
    """Every conversion inverts its partner elementwise."""
    v = np.array([0.0, 1.5, -3.0, 4800.0])
    np.testing.assert_allclose(units.m_to_nm(units.nm_to_m(v)), v, rtol=1e-15)
    np.testing.assert_allclose(units.ms_to_kn(units.kn_to_ms(v)), v, rtol=1e-15)
    np.testing.assert_allclose(units.m_to_ft(units.ft_to_m(v)), v, rtol=1e-15)
    np.testing.assert_allclose(units.s_to_h(units.h_to_s(v)), v, rtol=1e-15)


@pytest.mark.parametrize('yaw, true_deg', [
    (0.0, 90.0),                # east
    (math.pi / 2, 0.0),         # north
    (math.pi, 270.0),           # west
    (-math.pi / 2, 180.0),      # south
    (math.radians(42.4), 47.6),  # the Ranta great circle's initial heading
])
def test_yaw_and_true_heading(yaw, true_deg):
    """True heading is (90° − yaw) mod 360° and back (REP-103 vs. compass)."""
    assert units.yaw_to_true_deg(yaw) == pytest.approx(true_deg, abs=1e-12)
    assert units.wrap_pi(units.true_deg_to_yaw(true_deg) - yaw) == pytest.approx(0.0, abs=1e-12)


def test_true_heading_is_half_open():
    """A heading a hair west of north prints as 0°, never as 360°."""
    assert units.yaw_to_true_deg(math.pi / 2 + 1e-13) == 0.0
    out = units.yaw_to_true_deg(np.linspace(-10, 10, 101))
    assert np.all((out >= 0.0) & (out < 360.0))
