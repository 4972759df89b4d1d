# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Penalty zones: priced exactly per leg, crossed only where that saves time (issue #21)."""

import io
import json
import math

import numpy as np
import pytest
import shapely
from ship_routing import batch
from ship_routing.batch_cli import fields_of, settings_of
from ship_routing.files.scenario import scenario_from_dict
from ship_routing.geo.sailings import great_circle
from ship_routing.sea import zone_penalty as zp
from ship_routing.sea.fields import ScalarField
from ship_routing.sea.motion import Sea
from ship_routing.sea.speed_models import ConstantSpeed
from ship_routing.solve import corridor, planner, polish
from ship_routing.solve.errors import PlanningError
from ship_routing.units import HOUR_S, NM_M, nm_to_m

#: The known-answer case (flat chart, n mi, kn): 10 kn from (0, 0) to (600, 0) across a
#: wall x 290…310, |y| <= 100 on the chord.  Crossing it sails 600 n mi and pays 20 n mi
#: at p; going round its corners sails D = 2·√(290² + 100²) + 20 = 633.51 n mi.  So the
#: break-even is p* = (D − 600) / (10 · 20) = 0.16757 h/n mi.  (Cutting a corner of the
#: wall never pays there: a path entering one face and leaving the next pays n = 1 + p·V
#: = 2.68 > √2 times its length inside against the length it saves, Fermat's principle.)
V_KN, L_NM, X1, X2, H = 10.0, 600.0, 290.0, 310.0, 100.0
D_NM = 2.0 * math.hypot(X1, H) + (X2 - X1)
P_STAR = (D_NM - L_NM) / (V_KN * (X2 - X1))


def _wall_sea(hours_per_nm):
    wall = shapely.box(nm_to_m(X1), nm_to_m(-H), nm_to_m(X2), nm_to_m(H))
    return Sea(ConstantSpeed(V_KN),
               penalty=zp.ZonePenalty([('wall', wall, hours_per_nm * HOUR_S / NM_M)]))


def _inside_nm(xy, box, per_leg=4000):
    """Return the n mi of the polyline xy (m) inside the open box, by dense sampling."""
    xy = np.asarray(xy) / NM_M
    total = 0.0
    for a, b in zip(xy[:-1], xy[1:]):
        f = (np.arange(per_leg) + 0.5) / per_leg          # midpoints of per_leg pieces
        p = a + f[:, None] * (b - a)
        inside = (p[:, 0] > box[0]) & (p[:, 0] < box[2]) & (p[:, 1] > box[1]) & \
            (p[:, 1] < box[3])
        total += np.hypot(*(b - a)) / per_leg * inside.sum()
    return total


def test_the_length_inside_is_exact_on_known_segments():
    """Through a 20 x 200 box: 20; along its edge: 0; inside: all; a hole, a multipolygon."""
    box = shapely.box(0.0, -100.0, 20.0, 100.0)
    pen = zp.ZonePenalty([('box', box, 1.0)])
    got = pen.inside_m([-50.0, -50.0, 5.0, 0.0, 30.0, 10.0],
                       [0.0, 100.0, -50.0, -200.0, 0.0, 50.0],
                       [70.0, 70.0, 15.0, 20.0, 40.0, 10.0],
                       [0.0, 100.0, 60.0, 200.0, 0.0, 50.0])[:, 0]
    # Across, along the top edge, in through the bottom (x 5 → 15 over y −50 → 60), a
    # diagonal (x 0 → 20 over y −200 → 200: x 5 → 15 inside), outside, a point.
    np.testing.assert_allclose(got, [20.0, 0.0, math.hypot(10.0, 110.0),
                                     math.hypot(10.0, 200.0), 0.0, 0.0], rtol=1e-12, atol=1e-9)
    ring = shapely.Polygon(shapely.box(0, 0, 10, 10).exterior.coords,
                           [shapely.box(4, 4, 6, 6).exterior.coords])
    two = shapely.MultiPolygon([shapely.box(0, 0, 1, 1), shapely.box(3, 0, 5, 1)])
    pen = zp.ZonePenalty([('ring', ring, 2.0), ('two', two, 3.0)])
    np.testing.assert_allclose(pen.inside_m(-1.0, 0.5, 11.0, 0.5), [[10.0, 3.0]])
    np.testing.assert_allclose(pen.inside_m(-1.0, 5.0, 11.0, 5.0), [[8.0, 0.0]])
    np.testing.assert_allclose(pen.leg_seconds([-1.0, -1.0], [0.5, 5.0], [11.0, 11.0],
                                               [0.5, 5.0]), [2 * 10 + 3 * 3, 2 * 8])


def test_the_length_inside_matches_shapely_on_random_segments():
    """2000 random segments against a star with a hole: GEOS' intersection length, to 1e-9."""
    angle = np.linspace(0.0, 2.0 * np.pi, 41)[:-1]
    radius = np.where(np.arange(40) % 2, 40.0, 100.0)
    star = shapely.Polygon(np.column_stack((radius * np.cos(angle), radius * np.sin(angle))),
                           [shapely.box(-10, -10, 10, 10).exterior.coords])
    rng = np.random.default_rng(21)
    a, b = rng.uniform(-150, 150, (2000, 2)), rng.uniform(-150, 150, (2000, 2))
    got = zp.ZonePenalty([('star', star, 1.0)]).inside_m(a[:, 0], a[:, 1], b[:, 0],
                                                         b[:, 1])[:, 0]
    want = shapely.length(shapely.intersection(
        shapely.linestrings(np.stack((a, b), axis=1)), star))
    assert np.count_nonzero(want) > 500 and np.count_nonzero(want == 0.0) > 100
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9)


def test_the_true_length_divides_by_the_chart_scale():
    """
    Divide by k = 1 + y/1000 (m): a vertical leg over 0 <= y <= 500 sails 1000 ln 1.5 m.

    ∫ dy / k = 405.465 m (Gauss–Legendre on one piece, to 1e-4 of it here).
    """
    x = np.array([-10.0, 10.0])
    y = np.array([-1000.0, 2000.0])
    k = ScalarField(x, y, np.repeat((1.0 + y / 1000.0)[:, None], 2, axis=1), name='k')
    pen = zp.ZonePenalty([('box', shapely.box(-5.0, 0.0, 5.0, 500.0), 1.0)])
    got = float(pen.inside_m(0.0, -100.0, 0.0, 800.0, scale=k)[0, 0])
    assert got == pytest.approx(1000.0 * math.log(1.5), rel=1e-4)
    # A constant k = 2: exactly half the chart length.
    two = ScalarField(x, y, np.full((2, 2), 2.0), name='k')
    assert float(pen.inside_m(0.0, -100.0, 0.0, 800.0, scale=two)[0, 0]) == \
        pytest.approx(250.0, rel=1e-12)


@pytest.mark.parametrize('factor', [0.95, 1.05])
def test_a_penalty_zone_is_crossed_only_where_the_time_saved_exceeds_the_penalty(factor):
    """At 0.95 p* the chord (600 n mi, 20 n mi paid); at 1.05 p* round the corners (D)."""
    p = factor * P_STAR
    route = planner.plan_route(_wall_sea(p), (0.0, 0.0), (nm_to_m(L_NM), 0.0), case=2,
                               spacing_m=nm_to_m(20.0))
    assert route.feasible
    paid_h = route.options['zone_penalty_s'] / HOUR_S
    inside = _inside_nm(route.xy, (X1, -H, X2, H))
    if factor < 1.0:
        # Crossed straight: 60 h sailed, 20 n mi x p paid (the dense check agrees to 1e-3).
        assert np.max(np.abs(route.offset_m)) < 1.0
        assert route.travel_time_s / HOUR_S == pytest.approx(L_NM / V_KN, rel=1e-9)
        assert paid_h == pytest.approx(20.0 * p, rel=1e-9)
        assert inside == pytest.approx(20.0, abs=1e-3)
    else:
        # Round a corner: |y| >= 100 n mi, nothing paid, within 0.05 % of D / V (the
        # stations are 20 n mi apart: a leg cannot turn exactly at the corner).
        assert np.max(np.abs(route.offset_m)) >= nm_to_m(H) - 1.0
        assert inside < 0.05
        assert paid_h < 1e-3 * 20.0 * p
        assert D_NM / V_KN <= route.travel_time_s / HOUR_S <= D_NM / V_KN * 1.0005
    # Either way the objective is the cheaper of the two answers, to 0.05 %.
    best = min(L_NM / V_KN + 20.0 * p, D_NM / V_KN)
    assert (route.travel_time_s / HOUR_S + paid_h) == pytest.approx(best, rel=5e-4)


def test_the_optimiser_gradient_includes_the_penalty():
    """∂J/∂η by the adjoint and the penalty's differences matches J's own central difference."""
    sea = _wall_sea(0.1)
    xy = np.column_stack((np.linspace(0.0, nm_to_m(L_NM), 31),
                          nm_to_m(30.0) * np.sin(np.linspace(0.0, math.pi, 31))))
    frame = corridor.CurvedFrame(np.array([[0.0, 0.0], [nm_to_m(L_NM), 0.0]]))
    s, eta = corridor.corridor_stations(frame, xy, n_legs=30)
    total, grad = polish.travel_time_gradient(sea, frame, s, eta, time_dependent=False)
    free_total, free_grad = polish.travel_time_gradient(Sea(ConstantSpeed(V_KN)), frame, s,
                                                        eta, time_dependent=False)
    # The route crosses the wall once at ~y = 30 n mi: J − T is p x the length inside.
    assert (total - free_total) / HOUR_S == pytest.approx(
        0.1 * _inside_nm(xy, (X1, -H, X2, H)), rel=1e-4)
    h = 50.0
    for k in (14, 15, 16):
        up, down = eta.copy(), eta.copy()
        up[k] += h
        down[k] -= h
        numeric = (polish.travel_time(sea, frame, s, up, time_dependent=False)[0]
                   - polish.travel_time(sea, frame, s, down, time_dependent=False)[0]) / (2 * h)
        assert grad[k] == pytest.approx(numeric, rel=1e-3, abs=1e-9)
        assert abs(grad[k] - free_grad[k]) > 1e-6        # the penalty's share is there


def test_other_methods_refuse_penalty_zones():
    """Newton and the relaxation do not price the penalty: refused, not ignored."""
    with pytest.raises(ValueError, match="method='fast' only"):
        planner.plan_route(_wall_sea(0.1), (0.0, 0.0), (nm_to_m(L_NM), 0.0),
                           method='newton', spacing_m=nm_to_m(20.0))
    from ship_routing.solve import pipeline
    with pytest.raises(PlanningError, match="method 'fast' only"):
        pipeline.plan(ConstantSpeed(V_KN), None, (0.0, 0.0), (nm_to_m(L_NM), 0.0),
                      pipeline.Settings(method='relaxation'), require_waves=False,
                      penalty=_wall_sea(0.1).penalty)


def test_a_scenario_refuses_penalty_zones_with_a_method_that_does_not_price_them(tmp_path):
    """solver.method newton or relaxation with a penalty zone: one line naming both."""
    path = tmp_path / 'eca.geojson'
    path.write_text(json.dumps({'type': 'Feature', 'properties': {'name': 'ECA'},
                                'geometry': {'type': 'Polygon', 'coordinates': [
                                    [[-26, 8], [-24, 8], [-24, 12], [-26, 12], [-26, 8]]]}}))
    base = {'departure': '2026-01-15T00:00:00Z', 'from': [10.0, -30.0], 'to': [10.0, -20.0],
            'ship': {'model': 'constant', 'speed_kn': 15.0}, 'land': 'none',
            'zones': [{'file': str(path), 'penalty_h_per_nm': 0.05}]}
    for method in ('newton', 'relaxation'):
        with pytest.raises(ValueError) as err:
            scenario_from_dict({**base, 'solver': {'method': method}})
        assert str(err.value) == (f'solver.method {method} does not price penalty zones '
                                  "(zone 'ECA': penalty_h_per_nm 0.05): use solver.method "
                                  'fast, or rule avoid')
    # A keep-out zone is honoured by every method (it is land to them): accepted.
    kept = scenario_from_dict({**base, 'zones': [{'file': str(path)}],
                               'solver': {'method': 'newton'}})
    assert kept.method == 'newton' and kept.penalty is None


def _geodesic_inside_nm(route, chart, box, per_leg=2000):
    """Return the true n mi of the route inside the lon/lat box (dense points, great circles)."""
    xy = np.asarray(route.xy)
    total = 0.0
    for a, b in zip(xy[:-1], xy[1:]):
        f = np.linspace(0.0, 1.0, per_leg + 1)
        lat, lon = chart.to_geographic(a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]))
        lat, lon = np.asarray(lat), np.asarray(lon)
        mid_lat, mid_lon = 0.5 * (lat[1:] + lat[:-1]), 0.5 * (lon[1:] + lon[:-1])
        inside = (mid_lon > box[0]) & (mid_lon < box[2]) & (mid_lat > box[1]) & \
            (mid_lat < box[3])
        k = np.flatnonzero(inside)
        if k.size:
            total += float(np.sum(great_circle(lat[k], lon[k], lat[k + 1],
                                               lon[k + 1]).distance_m)) / NM_M
    return total


def test_a_scenario_prices_a_geojson_penalty_zone(tmp_path):
    """
    The 2° x 4° box on the chord 10°N: cheap crossed at its exact price, dear routed round.

    Crossing sails ~118 n mi inside (2° of longitude at 10°N); round the box's corner
    costs about 2 h more at 15 kn.  0.01 h/n mi (1.2 h) is crossed, 0.05 (5.9 h) is not.
    """
    path = tmp_path / 'eca.geojson'
    path.write_text(json.dumps({'type': 'Feature', 'properties': {'name': 'ECA'},
                                'geometry': {'type': 'Polygon', 'coordinates': [
                                    [[-26, 8], [-24, 8], [-24, 12], [-26, 12], [-26, 8]]]}}))
    base = {'departure': '2026-01-15T00:00:00Z', 'from': [10.0, -30.0], 'to': [10.0, -20.0],
            'ship': {'model': 'constant', 'speed_kn': 15.0}, 'land': 'none'}
    free = scenario_from_dict(base).plan()
    box = (-26.0, 8.0, -24.0, 12.0)
    cheap = scenario_from_dict({**base, 'zones': [{'file': str(path),
                                                   'penalty_h_per_nm': 0.01}]})
    assert repr(cheap.penalty) == "ZonePenalty('ECA': 0.01 h/n mi)"
    route = cheap.plan()
    inside = _geodesic_inside_nm(route, cheap.chart, box)
    assert inside == pytest.approx(118.2, abs=0.5)
    # The penalty paid is the rate x the true length inside, by an independent dense check.
    assert route.options['zone_penalty_s'] / HOUR_S == pytest.approx(0.01 * inside, rel=2e-3)
    assert route.travel_time_s == pytest.approx(free.travel_time_s, rel=1e-6)
    # plan's report says so: the zone, its n mi inside and the hours paid.
    from ship_routing import cli
    scenario = tmp_path / 'cheap.yaml'
    priced = {**base, 'zones': [{'file': str(path), 'penalty_h_per_nm': 0.01}]}
    scenario.write_text(json.dumps(priced))
    out = io.StringIO()
    assert cli.main(['plan', str(scenario), '--json'], out=out) == 0
    (zone,) = json.loads(out.getvalue())['safety']['zones']
    assert zone['zone'] == 'ECA' and zone['inside_nm'] == pytest.approx(inside, rel=2e-3)
    assert zone['paid_h'] == pytest.approx(route.options['zone_penalty_s'] / HOUR_S, rel=1e-9)
    out = io.StringIO()
    cli.main(['plan', str(scenario)], out=out)
    assert 'penalty zone ECA: %.1f n mi inside, %.2f h paid' % (
        zone['inside_nm'], zone['paid_h']) in out.getvalue()
    dear = scenario_from_dict({**base, 'zones': [{'file': str(path),
                                                  'penalty_h_per_nm': 0.05}]})
    route = dear.plan()
    assert _geodesic_inside_nm(route, dear.chart, box) < 0.5
    detour_h = (route.travel_time_s - free.travel_time_s) / HOUR_S
    assert 1.0 < detour_h < 0.05 * 118.2
    # A sweep plans through the same priced zones (batch.SeaFields carries them).
    sweep = batch.sweep(dear.ship, fields_of(dear), dear.start_xy, dear.goal_xy,
                        settings_of(dear), [dear.departure_time_s])
    swept = sweep.outcomes[0].route
    assert _geodesic_inside_nm(swept, dear.chart, box) < 0.5
    assert swept.travel_time_s == pytest.approx(route.travel_time_s, rel=1e-9)
    with pytest.raises(ValueError, match=r'zones\[0\].penalty_h_per_nm is required'):
        scenario_from_dict({**base, 'zones': [{'file': str(path), 'rule': 'penalty'}]})
    with pytest.raises(ValueError, match=r'zones\[0\].penalty_h_per_nm must be > 0'):
        scenario_from_dict({**base, 'zones': [{'file': str(path), 'penalty_h_per_nm': 0}]})


def test_a_penalty_zone_across_the_antimeridian_is_priced_on_both_sides(tmp_path):
    """The 4° x 4° box about 180° split as RFC 7946 asks: crossed at 240.1 n mi x p, or not."""
    path = tmp_path / 'split.geojson'
    path.write_text(json.dumps({'type': 'MultiPolygon', 'coordinates': [
        [[[178, -2], [180, -2], [180, 2], [178, 2], [178, -2]]],
        [[[-180, -2], [-178, -2], [-178, 2], [-180, 2], [-180, -2]]]]}))
    base = {'departure': '2026-01-15T00:00:00Z', 'from': [0.0, 175.0], 'to': [0.0, -175.0],
            'ship': {'model': 'constant', 'speed_kn': 15.0}, 'land': 'none'}
    # The box in 0…360 longitudes (the route's points are read back in −180…180).
    box = (178.0, -2.0, 182.0, 2.0)

    def inside_nm(route, chart):
        xy = np.asarray(route.xy)
        total = 0.0
        for a, b in zip(xy[:-1], xy[1:]):
            f = np.linspace(0.0, 1.0, 2001)
            lat, lon = chart.to_geographic(a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]))
            lat, lon = np.asarray(lat), np.mod(np.asarray(lon), 360.0)
            mlat, mlon = 0.5 * (lat[1:] + lat[:-1]), 0.5 * (lon[1:] + lon[:-1])
            k = np.flatnonzero((mlon > box[0]) & (mlon < box[2]) & (mlat > box[1])
                               & (mlat < box[3]))
            if k.size:
                total += float(np.sum(great_circle(lat[k], lon[k], lat[k + 1],
                                                   lon[k + 1]).distance_m)) / NM_M
        return total

    cheap = scenario_from_dict({**base, 'zones': [{'file': str(path),
                                                   'penalty_h_per_nm': 0.002}]})
    route = cheap.plan()
    assert inside_nm(route, cheap.chart) == pytest.approx(240.1, abs=0.5)
    assert route.options['zone_penalty_s'] / HOUR_S == pytest.approx(
        0.002 * inside_nm(route, cheap.chart), rel=2e-3)
    dear = scenario_from_dict({**base, 'zones': [{'file': str(path),
                                                  'penalty_h_per_nm': 0.05}]})
    route = dear.plan()
    assert inside_nm(route, dear.chart) < 0.5 and route.options['zone_penalty_s'] < 60.0
