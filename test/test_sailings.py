# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Great circle, rhumb line and Ranta's composite against known answers (SPEC §2.3)."""

import math
import warnings

import numpy as np
import pyproj
import pytest
from scipy.optimize import minimize_scalar
from ship_routing.geo import sailings
from ship_routing.units import m_to_nm, NM_M

# Ranta's example (SPEC §2.3): 35°00'N 140°30'E to 46°20'N 124°30'W.
RANTA = (35.0, 140.5, 46.0 + 20.0 / 60.0, -124.5)


def test_navigator_sphere_is_one_mile_per_minute():
    """The navigator's sphere: one minute of arc along a meridian is 1852 m."""
    assert sailings.NAVIGATOR_RADIUS_M * math.radians(1.0 / 60.0) == pytest.approx(NM_M,
                                                                                   rel=1e-15)
    assert sailings.geod('sphere').es == 0.0


def test_ranta_great_circle_on_the_navigator_sphere():
    """SPEC §2.3: the great circle is 4113.3 n mi with initial heading 047.6°."""
    gc = sailings.great_circle(*RANTA)
    assert m_to_nm(gc.distance_m) == pytest.approx(4113.3, abs=0.05)
    assert gc.initial_course_deg == pytest.approx(47.6, abs=0.05)
    # The arrival course of the reverse sailing is the reciprocal of the initial course.
    back = sailings.great_circle(RANTA[2], RANTA[3], RANTA[0], RANTA[1])
    assert back.final_course_deg == pytest.approx((gc.initial_course_deg + 180.0) % 360.0,
                                                  abs=1e-9)
    assert back.distance_m == pytest.approx(gc.distance_m, rel=1e-12)


def test_ranta_great_circle_on_wgs84_is_the_geodesic():
    """On WGS84 the route is the ellipsoid's geodesic: 7 641 232.646 m, initial 047.6606°."""
    wgs84 = sailings.great_circle(*RANTA, earth='wgs84')
    # Karney's inverse problem, asked here of pyproj directly (lon, lat order).
    az12, az21, dist = pyproj.Geod(ellps='WGS84').inv(RANTA[1], RANTA[0], RANTA[3], RANTA[2])
    assert wgs84.distance_m == pytest.approx(dist, rel=1e-9)
    assert wgs84.distance_m == pytest.approx(7641232.646, abs=1e-3)
    assert wgs84.initial_course_deg == pytest.approx(az12 % 360.0, abs=1e-9)
    assert wgs84.initial_course_deg == pytest.approx(47.6606, abs=5e-5)
    # The arrival course is the forward azimuth at the end: the back azimuth + 180°.
    assert wgs84.final_course_deg == pytest.approx((az21 + 180.0) % 360.0, abs=1e-9)
    # Not the navigator's sphere's answer (4113.3 n mi, 047.646°): 0.31 % longer.
    sphere = sailings.great_circle(*RANTA)
    assert wgs84.distance_m / sphere.distance_m == pytest.approx(dist / (4113.3 * NM_M),
                                                                 abs=2e-5)
    assert abs(wgs84.initial_course_deg - sphere.initial_course_deg) > 0.01


def test_wgs84_meridian_quadrant():
    """Equator to pole on WGS84 is 10 001 965.729 m (the known quadrant)."""
    gc = sailings.great_circle(0.0, 0.0, 90.0, 0.0, earth='wgs84')
    assert gc.distance_m == pytest.approx(10001965.729, abs=1e-3)
    assert gc.initial_course_deg == 0.0


def test_great_circle_points_are_equally_spaced_and_end_exactly():
    """Points include both ends and split the geodesic into equal steps."""
    lats, lons = sailings.great_circle_points(*RANTA, n=9)
    assert lats.shape == lons.shape == (9,)
    assert (lats[0], lons[0], lats[-1], lons[-1]) == (RANTA[0], RANTA[1], RANTA[2], RANTA[3])
    steps = sailings.great_circle(lats[:-1], lons[:-1], lats[1:], lons[1:]).distance_m
    total = sailings.great_circle(*RANTA).distance_m
    np.testing.assert_allclose(steps, total / 8.0, rtol=1e-9)
    assert np.all((lons >= -180.0) & (lons < 180.0))
    # The vertex lies north of both ends on this route.
    assert lats.max() > 52.0


def test_destination_inverts_the_great_circle():
    """Sailing the initial course for the distance arrives at the destination."""
    for earth in sailings.EARTHS:
        gc = sailings.great_circle(*RANTA, earth=earth)
        lat, lon = sailings.destination(RANTA[0], RANTA[1], gc.initial_course_deg,
                                        gc.distance_m, earth=earth)
        assert (lat, lon) == pytest.approx((RANTA[2], RANTA[3]), abs=1e-9)


def test_rhumb_along_a_meridian_is_the_latitude_difference_in_minutes():
    """On the navigator's sphere a meridian sailing is Δlat in arc-minutes, course 000/180."""
    north = sailings.rhumb_line(-12.5, 33.0, 47.25, 33.0)
    assert m_to_nm(north.distance_m) == pytest.approx((47.25 + 12.5) * 60.0, rel=1e-12)
    assert north.course_deg == 0.0
    south = sailings.rhumb_line(47.25, 33.0, -12.5, 33.0)
    assert south.course_deg == 180.0


def test_rhumb_along_a_parallel_is_departure():
    """Along a parallel the rhumb line is Δlon·cos φ minutes, course 090 or 270."""
    east = sailings.rhumb_line(60.0, 170.0, 60.0, -170.0)   # across the date line
    assert m_to_nm(east.distance_m) == pytest.approx(20.0 * 60.0 * 0.5, rel=1e-12)
    assert east.course_deg == pytest.approx(90.0, abs=1e-12)
    west = sailings.rhumb_line(-30.0, 10.0, -30.0, -5.0)
    assert m_to_nm(west.distance_m) == pytest.approx(15.0 * 60.0 * math.cos(math.radians(30.0)),
                                                     rel=1e-12)
    assert west.course_deg == pytest.approx(270.0, abs=1e-12)


def test_rhumb_at_45_degrees_on_the_sphere():
    """Where Δλ = Δψ the course is 045° and the distance √2 times the meridian arc."""
    lat2 = 40.0
    dlon = math.degrees(math.asinh(math.tan(math.radians(lat2))))
    rl = sailings.rhumb_line(0.0, 0.0, lat2, dlon)
    assert rl.course_deg == pytest.approx(45.0, abs=1e-10)
    assert m_to_nm(rl.distance_m) == pytest.approx(lat2 * 60.0 * math.sqrt(2.0), rel=1e-12)
    sw = sailings.rhumb_line(lat2, dlon, 0.0, 0.0)
    assert sw.course_deg == pytest.approx(225.0, abs=1e-10)


def test_rhumb_nearly_along_a_parallel_is_continuous():
    """A rhumb line with a tiny latitude change is the mid-parallel's departure, smoothly."""
    dlon = 30.0
    for dlat in (0.0, 1e-9, 1e-7, 1e-5, 5.7295e-5, 5.7297e-5):   # switch at 1e-6 rad
        near = sailings.rhumb_line(45.0, 0.0, 45.0 + dlat, dlon, earth='wgs84')
        departure = sailings.parallel_radius_m(45.0 + 0.5 * dlat, 'wgs84') * math.radians(dlon)
        assert near.distance_m == pytest.approx(departure, abs=1e-3)


def test_wgs84_isometric_latitude_matches_proj_mercator():
    """Ellipsoidal ψ equals PROJ's Mercator northing divided by a."""
    lats = np.array([-70.0, -12.0, 0.0, 35.0, 46.3, 80.0])
    merc = pyproj.Proj('+proj=merc +ellps=WGS84 +lon_0=0 +x_0=0 +y_0=0')
    _, northing = merc(np.zeros_like(lats), lats)
    np.testing.assert_allclose(sailings.isometric_latitude(lats, 'wgs84'),
                               northing / sailings.geod('wgs84').a, rtol=1e-12, atol=1e-14)


def test_wgs84_parallel_radius_matches_proj_mercator_scale():
    """ν·cos φ = a/k with k PROJ's Mercator scale factor."""
    lats = np.array([0.0, 30.0, 60.0, 75.0])
    merc = pyproj.Proj('+proj=merc +ellps=WGS84')
    k = merc.get_factors(np.zeros_like(lats), lats).parallel_scale
    np.testing.assert_allclose(sailings.parallel_radius_m(lats, 'wgs84'),
                               sailings.geod('wgs84').a / np.asarray(k), rtol=1e-12)


def test_wgs84_rhumb_meridian_is_the_meridian_arc():
    """On WGS84 the rhumb line along a meridian is the meridian arc (0° to 45°: 4 984 944.4 m)."""
    rl = sailings.rhumb_line(0.0, 7.0, 45.0, 7.0, earth='wgs84')
    assert rl.distance_m == pytest.approx(4984944.378, abs=1e-2)


def _spec_composite_length(theta, phi1, phi2, dlam):
    """Ranta's D(θ) exactly as SPEC §2.3 writes it (radians, unit sphere)."""
    dpsi = math.asinh(math.tan(phi2)) - math.asinh(math.tan(phi1))
    return (phi2 - phi1) / math.cos(theta) + (dlam - dpsi * math.tan(theta)) * math.cos(phi2)


def test_ranta_composite_minimises_the_spec_length():
    """The closed-form course minimises D(θ) of SPEC §2.3 (checked by scipy)."""
    phi1, phi2 = math.radians(RANTA[0]), math.radians(RANTA[2])
    dlam = math.radians(RANTA[3] + 360.0 - RANTA[1])     # 95° east across the date line
    dpsi = math.asinh(math.tan(phi2)) - math.asinh(math.tan(phi1))
    theta_rhumb = math.atan2(dlam, dpsi)
    best = minimize_scalar(_spec_composite_length, bounds=(0.0, theta_rhumb),
                           args=(phi1, phi2, dlam), method='bounded',
                           options={'xatol': 1e-12})
    comp = sailings.composite_rhumb(*RANTA)
    assert math.radians(comp.course_deg) == pytest.approx(best.x, abs=1e-6)
    assert comp.distance_m / sailings.NAVIGATOR_RADIUS_M == pytest.approx(best.fun, rel=1e-12)
    # The SPEC's closed form sin θ = Δψ·cos φ2/Δφ.
    assert math.sin(math.radians(comp.course_deg)) == pytest.approx(
        dpsi * math.cos(phi2) / (phi2 - phi1), rel=1e-12)


def test_ranta_composite_lies_between_great_circle_and_rhumb_line():
    """For Ranta's example: great circle < composite < rhumb line; report the numbers."""
    gc = m_to_nm(sailings.great_circle(*RANTA).distance_m)
    rl = m_to_nm(sailings.rhumb_line(*RANTA).distance_m)
    comp = sailings.composite_rhumb(*RANTA)
    assert gc < m_to_nm(comp.distance_m) < rl
    assert m_to_nm(comp.distance_m) == pytest.approx(4211.5, abs=0.1)
    assert comp.course_deg == pytest.approx(66.06, abs=0.01)
    assert comp.corner_lat_deg == RANTA[2]
    assert comp.parallel_course_deg == 90.0


def test_composite_legs_are_a_rhumb_line_and_a_parallel():
    """The corner splits the composite into a rhumb line and a parallel sailing."""
    for earth in sailings.EARTHS:
        comp = sailings.composite_rhumb(*RANTA, earth=earth)
        leg1 = sailings.rhumb_line(RANTA[0], RANTA[1], comp.corner_lat_deg,
                                   comp.corner_lon_deg, earth=earth)
        leg2 = sailings.rhumb_line(comp.corner_lat_deg, comp.corner_lon_deg,
                                   RANTA[2], RANTA[3], earth=earth)
        assert leg1.distance_m == pytest.approx(comp.rhumb_distance_m, rel=1e-9)
        assert leg1.course_deg == pytest.approx(comp.course_deg, abs=1e-9)
        assert leg2.distance_m == pytest.approx(comp.parallel_distance_m, rel=1e-9)
        assert comp.distance_m == pytest.approx(leg1.distance_m + leg2.distance_m, rel=1e-12)


def test_wgs84_composite_minimises_the_ellipsoidal_length():
    """On WGS84, D(θ) = Δm/cos θ + (Δλ − Δψ·tan θ)·ν2·cos φ2 is least at the returned course."""
    lat1, lon1, lat2, lon2 = -20.0, 10.0, -52.0, 75.0       # southern hemisphere, poleward
    dm = abs(sailings.rhumb_line(lat1, 0.0, lat2, 0.0, earth='wgs84').distance_m)
    dpsi = abs(sailings.isometric_latitude(lat2, 'wgs84')
               - sailings.isometric_latitude(lat1, 'wgs84'))
    r2 = sailings.parallel_radius_m(lat2, 'wgs84')
    dlam = math.radians(lon2 - lon1)

    def length(theta):
        return dm / math.cos(theta) + (dlam - dpsi * math.tan(theta)) * r2

    best = minimize_scalar(length, bounds=(0.0, math.atan2(dlam, dpsi)), method='bounded',
                           options={'xatol': 1e-12})
    comp = sailings.composite_rhumb(lat1, lon1, lat2, lon2, earth='wgs84')
    # South-easterly: the course from the meridian is measured from south.
    assert math.radians(180.0 - comp.course_deg) == pytest.approx(best.x, abs=1e-6)
    assert comp.distance_m == pytest.approx(best.fun, rel=1e-12)


def test_composite_toward_the_equator_is_the_rhumb_line():
    """Toward the equator sin θ > 1: the best of the family is the plain rhumb line."""
    comp = sailings.composite_rhumb(50.0, -10.0, 20.0, -60.0)
    rl = sailings.rhumb_line(50.0, -10.0, 20.0, -60.0)
    assert comp.distance_m == pytest.approx(rl.distance_m, rel=1e-12)
    assert comp.course_deg == pytest.approx(rl.course_deg, abs=1e-9)
    assert comp.parallel_distance_m == 0.0
    assert comp.parallel_course_deg == 270.0


def test_composite_along_a_parallel_or_meridian():
    """Degenerate composites: the parallel itself, or the meridian itself."""
    par = sailings.composite_rhumb(40.0, 0.0, 40.0, 10.0)
    assert par.distance_m == pytest.approx(sailings.rhumb_line(40.0, 0.0, 40.0, 10.0).distance_m)
    assert par.course_deg == pytest.approx(90.0)
    mer = sailings.composite_rhumb(10.0, 5.0, 40.0, 5.0)
    assert m_to_nm(mer.distance_m) == pytest.approx(30.0 * 60.0, rel=1e-12)
    assert mer.course_deg == 0.0


def test_functions_broadcast_like_scalar_calls():
    """Array input gives the elementwise scalar answers."""
    lat2 = np.array([[46.0, 10.0], [-30.0, 60.0]])
    for func in (sailings.great_circle, sailings.rhumb_line, sailings.composite_rhumb):
        out = func(35.0, 140.5, lat2, -124.5)
        for idx in np.ndindex(lat2.shape):
            one = func(35.0, 140.5, float(lat2[idx]), -124.5)
            for arr, val in zip(out, one):
                assert np.shape(arr) == lat2.shape
                assert arr[idx] == pytest.approx(val, rel=1e-12, abs=1e-9)
            assert isinstance(one[0], float)


@pytest.mark.parametrize('call, name', [
    (lambda: sailings.great_circle(91.0, 0.0, 0.0, 0.0), 'lat1'),
    (lambda: sailings.great_circle(0.0, float('nan'), 0.0, 0.0), 'lon1'),
    (lambda: sailings.rhumb_line(0.0, 0.0, 90.0, 0.0), 'lat2'),
    (lambda: sailings.composite_rhumb(0.0, 0.0, 10.0, 0.0, earth='mars'), 'earth'),
    (lambda: sailings.great_circle_points(0.0, 0.0, 10.0, 0.0, n=1), 'n'),
    (lambda: sailings.destination(0.0, 0.0, 90.0, float('inf')), 'distance_m'),
])
def test_bad_input_names_the_parameter(call, name):
    """Bad input raises ValueError naming the parameter."""
    with pytest.raises(ValueError, match=name):
        call()


@pytest.mark.parametrize('call, message', [
    (lambda: sailings.great_circle(91.0, 0.0, 0.0, 0.0),
     'lat1 must be within [-90, 90] degrees, got 91.0'),
    (lambda: sailings.great_circle(float('nan'), 0.0, 0.0, 0.0), 'lat1 must be finite, got nan'),
    (lambda: sailings.great_circle(0.0, float('nan'), 0.0, 0.0), 'lon1 must be finite, got nan'),
    (lambda: sailings.great_circle(0.0, 0.0, float('nan'), 0.0), 'lat2 must be finite, got nan'),
    (lambda: sailings.great_circle(0.0, 0.0, 0.0, float('inf')), 'lon2 must be finite, got inf'),
    (lambda: sailings.rhumb_line(90.0, 0.0, 0.0, 0.0),
     'lat1 must be strictly between -90 and 90 degrees, got 90.0'),
    (lambda: sailings.composite_rhumb(0.0, 0.0, -90.0, 0.0),
     'lat2 must be strictly between -90 and 90 degrees, got -90.0'),
    (lambda: sailings.isometric_latitude(90.0),
     'lat_deg must be strictly between -90 and 90 degrees, got 90.0'),
    (lambda: sailings.parallel_radius_m(-90.5),
     'lat_deg must be within [-90, 90] degrees, got -90.5'),
    (lambda: sailings.destination(float('nan'), 0.0, 0.0, 0.0), 'lat must be finite, got nan'),
    (lambda: sailings.destination(0.0, float('inf'), 0.0, 0.0), 'lon must be finite, got inf'),
    (lambda: sailings.destination(0.0, 0.0, float('nan'), 0.0),
     'course_deg must be finite, got nan'),
    (lambda: sailings.destination(0.0, 0.0, 0.0, float('-inf')),
     'distance_m must be finite, got -inf'),
    (lambda: sailings.great_circle_points(0.0, 0.0, 10.0, 0.0, n=1),
     'n must be an integer >= 2, got 1'),
    (lambda: sailings.great_circle(0.0, 0.0, 10.0, 0.0, earth='mars'),
     "earth must be one of ('sphere', 'wgs84'), got 'mars'"),
])
def test_refusals_word_the_whole_message(call, message):
    """Each refusal names the parameter, the rule and the value, word for word."""
    with pytest.raises(ValueError) as err:
        call()
    assert str(err.value) == message


def test_a_pole_is_a_position_where_no_rhumb_line_is_asked():
    """Great circles, destinations and parallel radii accept the poles (90° exactly)."""
    quarter = sailings.NAVIGATOR_RADIUS_M * math.pi / 2.0
    gc = sailings.great_circle(90.0, 0.0, 0.0, 30.0)
    assert gc.distance_m == pytest.approx(quarter, rel=1e-12)
    assert gc.final_course_deg == pytest.approx(180.0, abs=1e-9)
    assert sailings.great_circle(-90.0, 0.0, 0.0, 0.0).distance_m == pytest.approx(quarter,
                                                                                   rel=1e-12)
    # R·cos 90° is zero but for cos's rounding (6e-17 of R).
    assert sailings.parallel_radius_m(90.0) == pytest.approx(0.0, abs=1e-6)
    lat, _ = sailings.destination(-90.0, 0.0, 0.0, quarter)
    assert lat == pytest.approx(0.0, abs=1e-9)


def test_the_default_earth_is_the_navigators_sphere():
    """Every ``earth`` defaults to the sphere: e = 0, ψ = arsinh(tan φ), r = R cos φ."""
    radius = sailings.NAVIGATOR_RADIUS_M
    assert sailings.eccentricity() == 0.0
    f = 1.0 / 298.257223563                                  # WGS84's flattening
    assert sailings.eccentricity('wgs84') == pytest.approx(math.sqrt(f * (2.0 - f)), rel=1e-12)
    assert sailings.isometric_latitude(40.0) == pytest.approx(
        math.asinh(math.tan(math.radians(40.0))), rel=1e-14)
    assert sailings.parallel_radius_m(60.0) == pytest.approx(0.5 * radius, rel=1e-14)
    # Ten degrees of arc east along the equator, 600 n mi on the navigator's sphere.
    lat, lon = sailings.destination(0.0, -175.0, 90.0, 600.0 * NM_M)
    assert (lat, lon) == pytest.approx((0.0, -165.0), abs=1e-9)
    assert isinstance(lat, float) and isinstance(lon, float)


def test_two_great_circle_points_are_the_end_points():
    """Two points (n = 2, the fewest allowed) are the departure and the arrival."""
    lats, lons = sailings.great_circle_points(10.0, 20.0, -5.0, 190.0, n=2)
    assert lats.tolist() == [10.0, -5.0]
    assert lons.tolist() == [20.0, -170.0]


def test_a_due_north_course_is_000_not_360():
    """Courses lie in [0, 360): a hair west of north rounds to 000, never to 360."""
    # PROJ's azimuth here is -6e-15°, whose float modulo 360 is exactly 360.0.
    gc = sailings.great_circle(0.0, 0.0, 60.0, -1e-14)
    assert gc.initial_course_deg == 0.0
    # Δλ = -4.4e-16 rad (one step below π before wrap_pi subtracts it): -2.5e-14°.
    assert sailings.rhumb_line(0.0, 0.0, 60.0, -2e-14).course_deg == 0.0
    assert sailings.composite_rhumb(0.0, 0.0, 60.0, -2e-14).course_deg == 0.0


def test_wrap_lon_deg_is_half_open():
    """Longitudes wrap into [-180, 180): 180 is -180, and so is a hair below -180."""
    assert sailings.wrap_lon_deg(200.0) == -160.0
    assert isinstance(sailings.wrap_lon_deg(200.0), float)
    # nextafter(-180) + 180 = -2.8e-14, whose float modulo 360 is 360: wrapped again.
    assert sailings.wrap_lon_deg(np.nextafter(-180.0, -np.inf)) == -180.0
    np.testing.assert_array_equal(
        sailings.wrap_lon_deg(np.array([180.0, -180.0, 540.0, 359.5, -190.0, 3])),
        [-180.0, -180.0, -180.0, -0.5, 170.0, 3.0])


def test_composite_with_a_latitude_change_under_a_metre():
    """Ranta's closed form holds for a sub-metre Δφ: the corner lies well short of λ2."""
    lat1, lat2, dlon = 60.0, 60.0 + 5e-6, 1.0                 # Δφ = 0.56 m, poleward
    phi1, phi2 = math.radians(lat1), math.radians(lat2)
    radius = sailings.NAVIGATOR_RADIUS_M
    dpsi = math.asinh(math.tan(phi2)) - math.asinh(math.tan(phi1))
    sin_theta = dpsi * math.cos(phi2) / (phi2 - phi1)         # SPEC §2.3
    lam_leg = dpsi * math.tan(math.asin(sin_theta))
    comp = sailings.composite_rhumb(lat1, 0.0, lat2, dlon)
    assert radius * (phi2 - phi1) < 1.0
    assert math.degrees(lam_leg) < 0.1 * dlon                 # a short rhumb leg first
    # Δψ's rounding (1e-16 of ψ) is 1e-9 of it, a percent of 1 − sin θ: 1 % on tan θ.
    assert comp.corner_lon_deg == pytest.approx(math.degrees(lam_leg), rel=2e-2)
    assert comp.parallel_distance_m == pytest.approx(
        radius * math.cos(phi2) * (math.radians(dlon) - lam_leg), rel=2e-3)
    assert comp.parallel_course_deg == 90.0


def test_composite_corner_and_parallel_course_of_degenerate_routes():
    """A meridian's corner is the arrival and its (empty) parallel leg is 090; east is 090."""
    mer = sailings.composite_rhumb(10.0, 0.0, 40.0, 0.0)
    assert (mer.corner_lat_deg, mer.corner_lon_deg) == (40.0, 0.0)
    assert mer.parallel_distance_m == 0.0 and mer.parallel_course_deg == 90.0
    par = sailings.composite_rhumb(40.0, 0.0, 40.0, 10.0)
    assert par.parallel_course_deg == 90.0 and par.corner_lat_deg == 40.0
    assert sailings.composite_rhumb(40.0, 0.0, 40.0, -10.0).parallel_course_deg == 270.0
    # 90° east: more than a radian of longitude, still east.
    assert sailings.composite_rhumb(10.0, 0.0, 20.0, 90.0).parallel_course_deg == 90.0


def test_degenerate_sailings_raise_no_floating_point_warning():
    """0/0 along a parallel and sin θ > 1 toward the equator are handled, not warned about."""
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        rl = sailings.rhumb_line(40.0, 0.0, 40.0, 10.0)
        par = sailings.composite_rhumb(40.0, 0.0, 40.0, 10.0)
        equatorward = sailings.composite_rhumb(50.0, -10.0, 20.0, -60.0)
    departure = sailings.NAVIGATOR_RADIUS_M * math.cos(math.radians(40.0)) * math.radians(10.0)
    assert rl.distance_m == pytest.approx(departure, rel=1e-12)
    assert par.distance_m == pytest.approx(departure, rel=1e-12)
    assert equatorward.parallel_distance_m == 0.0
