# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The Lambert conformal chart of SPEC §2.1 against its closed forms (Snyder 1987, ch. 15)."""

import math

import numpy as np
import pytest
from ship_routing.geo import sailings
from ship_routing.geo.chart import LambertChart

EARTHS = sailings.EARTHS
STEP_M = 10.0      # a short step for numerical directions and scales


def _spherical_scale(lat_deg, phi1=math.radians(30.0), phi2=math.radians(60.0)):
    """Snyder eq. 15-3, 15-4: k = cos φ1·tan^n(π/4 + φ1/2) / (cos φ·tan^n(π/4 + φ/2))."""
    n = math.log(math.cos(phi1) / math.cos(phi2)) / math.log(
        math.tan(math.pi / 4 + phi2 / 2) / math.tan(math.pi / 4 + phi1 / 2))
    phi = np.radians(lat_deg)
    return (math.cos(phi1) * math.tan(math.pi / 4 + phi1 / 2) ** n
            / (np.cos(phi) * np.tan(np.pi / 4 + phi / 2) ** n))


@pytest.mark.parametrize('earth', EARTHS)
def test_scale_is_one_on_the_standard_parallels_and_0966_at_45(earth):
    """SPEC §2.1: scale 1 at 30° and 60°, about 0.966 at 45°."""
    chart = LambertChart(45.0, -30.0, earth=earth)
    np.testing.assert_allclose(chart.scale_factor([30.0, 60.0], [-30.0, 50.0]), 1.0,
                               rtol=0.0, atol=1e-9)
    assert chart.scale_factor(45.0, 0.0) == pytest.approx(0.966, abs=0.001)
    # Scale depends on latitude only, and exceeds 1 outside the standard parallels.
    assert chart.scale_factor(45.0, 70.0) == pytest.approx(
        chart.scale_factor(45.0, -30.0), rel=1e-9)
    assert chart.scale_factor(25.0, 0.0) > 1.0 and chart.scale_factor(65.0, 0.0) > 1.0


def test_sphere_scale_matches_snyder():
    """On the sphere PROJ's scale factor is Snyder's closed form (PROJ differentiates: ~1e-11)."""
    lats = np.array([10.0, 25.0, 37.5, 45.0, 52.0, 65.0, 80.0])
    chart = LambertChart(40.0, 0.0)
    np.testing.assert_allclose(chart.scale_factor(lats, 3.0), _spherical_scale(lats),
                               rtol=1e-9)


@pytest.mark.parametrize('earth', EARTHS)
def test_scale_factor_is_the_ratio_of_chart_to_true_length(earth):
    """Conformal: a short step in any direction is scaled by k (chart metres per true metre)."""
    chart = LambertChart(45.0, 0.0, earth=earth)
    lat, lon = 28.0, 17.0
    x0, y0 = chart.to_chart(lat, lon)
    k = chart.scale_factor(lat, lon)
    for course in (0.0, 63.0, 135.0, 270.0):
        lat2, lon2 = sailings.destination(lat, lon, course, STEP_M, earth=earth)
        x1, y1 = chart.to_chart(lat2, lon2)
        assert math.hypot(x1 - x0, y1 - y0) / STEP_M == pytest.approx(k, rel=1e-6)


def test_cone_constant():
    """SPEC §2.1: n ≈ 0.716; on the sphere ln(cos φ1/cos φ2)/ln(tan(π/4+φ2/2)/tan(π/4+φ1/2))."""
    sphere = LambertChart(45.0, 0.0)
    phi1, phi2 = math.radians(30.0), math.radians(60.0)
    exact = math.log(math.cos(phi1) / math.cos(phi2)) / math.log(
        math.tan(math.pi / 4 + phi2 / 2) / math.tan(math.pi / 4 + phi1 / 2))
    assert sphere.cone_constant == pytest.approx(exact, rel=1e-13)
    assert sphere.cone_constant == pytest.approx(0.716, abs=0.0005)
    assert LambertChart(45.0, 0.0, earth='wgs84').cone_constant == pytest.approx(0.716,
                                                                                 abs=0.0005)
    assert LambertChart(45.0, 0.0, 40.0, 40.0).cone_constant == pytest.approx(
        math.sin(math.radians(40.0)), rel=1e-15)
    assert LambertChart(-45.0, 0.0, -30.0, -60.0).cone_constant == pytest.approx(-exact,
                                                                                 rel=1e-13)


@pytest.mark.parametrize('earth', EARTHS)
def test_origin_axes_and_round_trip(earth):
    """(lat0, lon0) -> (0, 0), x east and y north there, and to_geographic inverts to_chart."""
    chart = LambertChart(41.0, 150.0, earth=earth)
    assert chart.to_chart(41.0, 150.0) == pytest.approx((0.0, 0.0), abs=1e-6)
    x_east, y_east = chart.to_chart(*sailings.destination(41.0, 150.0, 90.0, STEP_M, earth))
    x_north, y_north = chart.to_chart(*sailings.destination(41.0, 150.0, 0.0, STEP_M, earth))
    assert x_east == pytest.approx(STEP_M * chart.scale_factor(41.0, 150.0), rel=1e-6)
    assert abs(y_east) < 1e-5 and abs(x_north) < 1e-9
    assert y_north == pytest.approx(STEP_M * chart.scale_factor(41.0, 150.0), rel=1e-6)
    lat, lon = np.meshgrid(np.linspace(-10.0, 80.0, 7), np.linspace(-179.0, 179.0, 9))
    x, y = chart.to_chart(lat, lon)
    assert x.shape == lat.shape
    lat_back, lon_back = chart.to_geographic(x, y)
    np.testing.assert_allclose(lat_back, lat, atol=1e-9)
    np.testing.assert_allclose(lon_back, lon, atol=1e-9)


def test_longitudes_come_back_in_the_navigator_range():
    """A chart on the date line returns longitudes in [-180, 180)."""
    chart = LambertChart(40.0, 175.0)
    lat, lon = chart.to_geographic(*chart.to_chart(40.0, -170.0))
    assert (lat, lon) == pytest.approx((40.0, -170.0), abs=1e-9)


@pytest.mark.parametrize('earth', EARTHS)
@pytest.mark.parametrize('lat0, lat1, lat2', [(45.0, 30.0, 60.0), (-45.0, -30.0, -60.0)])
def test_convergence_is_n_times_longitude_difference(earth, lat0, lat1, lat2):
    """γ = n·(λ − λ0), wrapping across the date line, CCW from chart +y to true north."""
    chart = LambertChart(lat0, 170.0, lat1, lat2, earth=earth)
    lats = np.array([lat0 - 20.0, lat0, lat0 + 10.0, lat0, lat0])
    lons = np.array([150.0, 175.0, -170.0, 170.0, 100.0])
    dlon = np.radians(np.array([-20.0, 5.0, 20.0, 0.0, -70.0]))
    np.testing.assert_allclose(chart.convergence_rad(lats, lons), chart.cone_constant * dlon,
                               rtol=1e-9, atol=1e-14)
    # The sign: a short step due north leaves at chart yaw π/2 + γ.
    for lat, lon in zip(lats, lons):
        x0, y0 = chart.to_chart(lat, lon)
        x1, y1 = chart.to_chart(*sailings.destination(lat, lon, 0.0, STEP_M, earth))
        gamma = chart.convergence_rad(lat, lon)
        assert math.atan2(y1 - y0, x1 - x0) == pytest.approx(math.pi / 2 + gamma, abs=1e-6)


@pytest.mark.parametrize('earth', EARTHS)
def test_rotate_to_chart_follows_the_geographic_axes(earth):
    """East and north unit vectors rotate onto the chart images of east and north steps."""
    chart = LambertChart(50.0, -20.0, earth=earth)
    lat, lon = np.array([35.0, 62.0]), np.array([10.0, -55.0])
    for course, east, north in ((90.0, 1.0, 0.0), (0.0, 0.0, 1.0), (225.0, -0.5 ** 0.5,
                                                                    -0.5 ** 0.5)):
        ux, uy = chart.rotate_to_chart(east, north, lat, lon)
        np.testing.assert_allclose(np.hypot(ux, uy), 1.0, rtol=1e-15)
        x0, y0 = chart.to_chart(lat, lon)
        x1, y1 = chart.to_chart(*sailings.destination(lat, lon, course, STEP_M, earth))
        step = np.hypot(x1 - x0, y1 - y0)
        np.testing.assert_allclose(ux, (x1 - x0) / step, atol=1e-6)
        np.testing.assert_allclose(uy, (y1 - y0) / step, atol=1e-6)
        back = chart.rotate_to_geographic(ux, uy, lat, lon)
        np.testing.assert_allclose(back, np.broadcast_to([[east], [north]], (2, 2)),
                                   atol=1e-15)


def test_true_course_and_chart_yaw():
    """A true course sailed a short way leaves at the yaw true_deg_to_yaw gives; and back."""
    chart = LambertChart(45.0, 0.0)
    lat, lon = 30.0, 40.0
    x0, y0 = chart.to_chart(lat, lon)
    for course in (0.0, 47.6, 180.0, 300.0):
        x1, y1 = chart.to_chart(*sailings.destination(lat, lon, course, STEP_M))
        yaw = chart.true_deg_to_yaw(course, lat, lon)
        assert yaw == pytest.approx(math.atan2(y1 - y0, x1 - x0), abs=1e-6)
        assert chart.yaw_to_true_deg(yaw, lat, lon) == pytest.approx(course, abs=1e-9)
    # At the central meridian chart yaw and true course agree as in units.yaw_to_true_deg.
    assert chart.yaw_to_true_deg(0.0, 45.0, 0.0) == pytest.approx(90.0, abs=1e-12)


def test_for_route_centres_on_the_great_circle():
    """The origin is the great circle's midpoint; a southern route gets southern parallels."""
    route = (35.0, 140.5, 46.0 + 20.0 / 60.0, -124.5)
    chart = LambertChart.for_route(*route)
    half = 0.5 * sailings.great_circle(*route).distance_m
    assert sailings.great_circle(route[0], route[1], chart.lat0_deg,
                                 chart.lon0_deg).distance_m == pytest.approx(half, rel=1e-9)
    assert sailings.great_circle(chart.lat0_deg, chart.lon0_deg, route[2],
                                 route[3]).distance_m == pytest.approx(half, rel=1e-9)
    assert (chart.lat1_deg, chart.lat2_deg) == (30.0, 60.0)
    # The great circle is nearly straight on this chart: off the chord by < 2 % of its length.
    lats, lons = sailings.great_circle_points(*route, n=41)
    x, y = chart.to_chart(lats, lons)
    chord_x, chord_y = x[-1] - x[0], y[-1] - y[0]
    offset = np.abs(chord_x * (y - y[0]) - chord_y * (x - x[0])) / math.hypot(chord_x, chord_y)
    assert 0.0 < offset.max() < 0.02 * math.hypot(chord_x, chord_y)
    south = LambertChart.for_route(-35.0, 20.0, -40.0, 110.0, earth='wgs84')
    assert (south.lat1_deg, south.lat2_deg, south.earth) == (-30.0, -60.0, 'wgs84')
    assert south.lat0_deg < 0.0


@pytest.mark.parametrize('call, name', [
    (lambda: LambertChart(90.0, 0.0), 'lat0_deg'),
    (lambda: LambertChart(45.0, float('nan')), 'lon0_deg'),
    (lambda: LambertChart(45.0, 0.0, 30.0, -30.0), 'lat2_deg'),
    (lambda: LambertChart(45.0, 0.0, earth='mars'), 'earth'),
    (lambda: LambertChart(45.0, 0.0).to_chart(95.0, 0.0), 'lat'),
    (lambda: LambertChart(45.0, 0.0).to_chart(-90.0, 0.0), 'lat'),
    (lambda: LambertChart(45.0, 0.0).to_geographic(float('inf'), 0.0), 'x'),
    (lambda: LambertChart(45.0, 0.0).scale_factor(90.0, 0.0), 'lat'),
])
def test_bad_input_names_the_parameter(call, name):
    """Bad input raises ValueError naming the parameter."""
    with pytest.raises(ValueError, match=name):
        call()


def test_scale_field_interpolates_proj_scale_factor():
    """The gridded k equals PROJ's k at random points to 1e-5, and 1 on the standard parallels."""
    chart = LambertChart(45.0, -35.0)
    field = chart.scale_field((-3.0e6, 3.0e6), (-2.0e6, 2.0e6))
    rng = np.random.default_rng(7)
    x = rng.uniform(-3.0e6, 3.0e6, 200)
    y = rng.uniform(-2.0e6, 2.0e6, 200)
    lat, lon = chart.to_geographic(x, y)
    np.testing.assert_allclose(field.sample(x, y), chart.scale_factor(lat, lon), rtol=1e-5)
    # On the 30° and 60° parallels (on the central meridian) k = 1.
    for lat_deg in (30.0, 60.0):
        px, py = chart.to_chart(lat_deg, -35.0)
        if -2.0e6 <= py <= 2.0e6:
            assert field.sample(px, py) == pytest.approx(1.0, abs=1e-5)
    with pytest.raises(ValueError, match='chart scale'):
        field.sample(0.0, 2.5e6)


def test_calm_water_route_on_the_chart_sails_the_great_circle():
    """
    With the chart's scale the solver sails true distances (SPEC §2.1 done better).

    Calm water at 18 kn on a Lambert chart for Ranta's route: the minimum-time
    track is the geodesic, so T = 4113.3 n mi / 18 kn, where neglecting the
    scale (the thesis) is out by the chart's ≈ 0.7 % length error.
    """
    from ship_routing.sea import motion
    from ship_routing.solve import planner
    from ship_routing.sea import speed_models
    from ship_routing.units import NM_M, KN_MS
    lat1, lon1, lat2, lon2 = 35.0, 140.5, 46.0 + 20.0 / 60.0, -124.5
    chart = LambertChart.for_route(lat1, lon1, lat2, lon2)
    start, goal = chart.to_chart(lat1, lon1), chart.to_chart(lat2, lon2)
    xs, ys = (start[0], goal[0]), (start[1], goal[1])
    pad = 0.3 * math.hypot(goal[0] - start[0], goal[1] - start[1])
    scale = chart.scale_field((min(xs) - pad, max(xs) + pad), (min(ys) - pad, max(ys) + pad))
    ship = speed_models.ConstantSpeed(18.0)
    gc_nm = sailings.great_circle(lat1, lon1, lat2, lon2).distance_m / NM_M
    route = planner.plan_route(motion.Sea(ship, chart_scale=scale), start, goal,
                               n_legs=120, tol_m=1.0)
    assert route.converged
    assert route.travel_time_s == pytest.approx(gc_nm * NM_M / (18.0 * KN_MS), rel=2e-4)
    assert route.distance_m / NM_M == pytest.approx(gc_nm, rel=2e-4)
    # The waypoints lie on the great circle: the track bows off the chord as it does.
    lat, lon = chart.to_geographic(route.xy[:, 0], route.xy[:, 1])
    mid = len(lat) // 2
    via = sailings.great_circle(lat1, lon1, lat[mid], lon[mid]).distance_m \
        + sailings.great_circle(lat[mid], lon[mid], lat2, lon2).distance_m
    assert via / NM_M == pytest.approx(gc_nm, abs=0.5)
    flat = planner.plan_route(motion.Sea(ship), start, goal, n_legs=120, tol_m=1.0)
    assert abs(flat.travel_time_s / route.travel_time_s - 1.0) > 3e-3
