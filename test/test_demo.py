# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The demo's navigator table, from a Path: true speeds and degrees true."""

import math

import numpy as np
import pytest
from ship_routing.geo import sailings
from ship_routing.geo.chart import LambertChart
from ship_routing.ros import conversions as cv
from ship_routing.ros import demo
from ship_routing.units import KN_MS


def test_waypoint_rows_give_true_speed_and_heading():
    """Waypoints on a meridian sailed at 18 kn over the earth read 18 kn, 000°T, in order."""
    chart = LambertChart(35.0, 142.0)
    lat = np.linspace(10.0, 40.0, 7)        # far from the standard parallels: k != 1
    lon = np.full_like(lat, 142.0)
    x, y = chart.to_chart(lat, lon)
    legs = sailings.great_circle(lat[:-1], lon[:-1], lat[1:], lon[1:]).distance_m
    eta = np.concatenate(([0.0], np.cumsum(legs / (18.0 * KN_MS))))
    north = chart.true_deg_to_yaw(0.0, lat, lon)
    path = cv.arrays_to_path(np.column_stack((x, y)), eta, north, 'map',
                             cv.parse_utc('2027-01-15T00:00:00Z'))
    rows = demo.waypoint_rows(path, chart, every=1)
    assert [r['wp'] for r in rows] == list(range(7))
    assert [r['sog_kn'] for r in rows[:-1]] == pytest.approx([18.0] * 6, rel=1e-9)
    assert all(min(r['heading'], 360.0 - r['heading']) < 1e-6 for r in rows[:-1])
    assert math.isnan(rows[-1]['sog_kn']) and math.isnan(rows[-1]['heading'])
    assert rows[0]['position'] == "10°00.0'N 142°00.0'E"
    assert rows[0]['eta'] == '15 Jan 00:00Z'
    # Chart lengths would have read up to the scale factor faster.
    k = chart.scale_factor(lat[0], lon[0])
    assert abs(k - 1.0) > 0.05
