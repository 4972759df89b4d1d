# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""YAML scenarios: strict validation and seas placed on the chart (SPEC §5, §7)."""

import copy
import datetime as dt
import math
import pathlib

import numpy as np
import pytest
from ship_routing import units
from ship_routing.files import scenario
from ship_routing.geo.chart import LambertChart
from ship_routing.sea.hamilton_sea import HamiltonSea
from ship_routing.sea.speed_models import ContinuousWaveModel

EXAMPLE = pathlib.Path(__file__).resolve().parent.parent / 'examples' / 'north_pacific.yaml'
BASE = {
    'departure': '2026-01-15T00:00:00Z',
    'from': {'lat': 35.0, 'lon': 140.5},
    'to': [46.333333, -124.5],
    'ship': {'model': 'eq13'},
}


def build(**changes):
    """Return the scenario of BASE with top-level keys replaced."""
    data = copy.deepcopy(BASE)
    data.update(changes)
    return scenario.scenario_from_dict(data)


def test_the_example_loads_with_its_positions_and_chart():
    """examples/north_pacific.yaml: Ranta's positions, a route chart, Hamilton's eq. 13 ship."""
    sc = scenario.load_scenario(EXAMPLE)
    assert sc.name == 'Yokohama to Juan de Fuca' and sc.source == str(EXAMPLE)
    assert sc.start == (35.0, 140.5) and sc.goal == pytest.approx((46.333333, -124.5))
    assert sc.departure_utc == dt.datetime(2026, 1, 15, tzinfo=dt.timezone.utc)
    ref = LambertChart.for_route(*sc.start, *sc.goal)
    assert (sc.chart.lat0_deg, sc.chart.lon0_deg) == (ref.lat0_deg, ref.lon0_deg)
    assert (sc.chart.lat1_deg, sc.chart.lat2_deg) == (30.0, 60.0)
    assert sc.great_circle_nm() == pytest.approx(4113.3, abs=0.05)  # SPEC §2.3
    assert repr(sc.ship) == repr(ContinuousWaveModel.named('eq13'))
    assert (sc.case, sc.method) == (2, 'fast')
    assert sc.spacing_m == units.nm_to_m(60.0)
    lat, lon = sc.chart.to_geographic(*sc.start_xy)
    assert (lat, lon) == pytest.approx(sc.start, abs=1e-9)


def test_hamilton_pattern_lies_along_the_chord_from_the_departure():
    """SPEC §5 laid on the chart: origin at the departure, x axis toward the arrival."""
    sc = build(sea={'waves': {'type': 'hamilton', 'hmax_ft': 20.0, 'w1_nm': 1000.0,
                              'w2_nm': 3000.0}})
    (x0, y0), (x1, y1) = sc.start_xy, sc.goal_xy
    ux, uy = (x1 - x0, y1 - y0) / np.hypot(x1 - x0, y1 - y0)
    # 2000 n mi along the chord and 100 n mi to its left: H = 20 − 0.06·|100 − (−1)| ft,
    # waves travelling back along the chord (head seas for the ship).
    along, left = units.nm_to_m(2000.0), units.nm_to_m(100.0)
    s = sc.waves.sample(x0 + along * ux - left * uy, y0 + along * uy + left * ux)
    assert units.m_to_ft(float(s.hs)) == pytest.approx(20.0 - 0.06 * 101.0, abs=1e-9)
    assert (float(s.dir_x), float(s.dir_y)) == pytest.approx((-ux, -uy), abs=1e-12)
    # Past the central region the height decays with d_x (0.03 ft per n mi): at 3500 n mi,
    # on the segment's line y = W3, d_x = 500.
    s = sc.waves.sample(x0 + units.nm_to_m(3500.0) * ux + units.nm_to_m(1.0) * uy,
                        y0 + units.nm_to_m(3500.0) * uy - units.nm_to_m(1.0) * ux)
    assert units.m_to_ft(float(s.hs)) == pytest.approx(20.0 - 0.03 * 500.0, abs=1e-9)
    assert isinstance(sc.waves.pattern, HamiltonSea)


def test_uniform_waves_come_from_a_true_direction_everywhere():
    """Waves from 270°T travel toward 090°T: chart yaw γ, the meridian convergence."""
    sc = build(sea={'waves': {'type': 'uniform', 'hs_m': 3.0, 'from_deg': 270.0}})
    lat = np.array([35.0, 51.7, 46.0])
    lon = np.array([140.5, -177.3, -124.5])
    x, y = sc.chart.to_chart(lat, lon)
    s = sc.waves.sample(x, y)
    np.testing.assert_allclose(s.hs, 3.0)
    yaw = np.arctan2(s.dir_y, s.dir_x)
    gamma = sc.chart.convergence_rad(lat, lon)
    np.testing.assert_allclose(yaw, gamma, atol=1e-12)
    assert abs(gamma[0]) > math.radians(20.0)  # a wrong frame would be far off
    np.testing.assert_allclose(np.hypot(s.dir_x, s.dir_y), 1.0, rtol=1e-12)


def test_uniform_waves_have_data_everywhere_the_sea_asks_without_the_convergence():
    """``has_data`` is True where ``sample`` gives a finite hs; the Sea's mask is the same."""
    sc = build(sea={'waves': {'type': 'uniform', 'hs_m': 3.0, 'from_deg': 270.0}})
    x = np.linspace(-2e6, 2e6, 7)[:, None]
    y = np.linspace(-1e6, 1e6, 5)[None, :]
    got = sc.waves.has_data(x, y, 3600.0)
    assert got.shape == (7, 5) and got.all()
    assert np.array_equal(got, np.isfinite(sc.waves.sample(x, y).hs))
    nan = scenario.TrueUniformWaves(sc.chart, float('nan'), 270.0)
    assert not nan.has_data(x, y).any()
    sea = sc.sea()
    k = sc.chart_scale
    px = np.linspace(k.x[0] - 1e5, k.x[-1] + 1e5, 40)         # some outside the scale's box
    py = np.linspace(k.y[0], k.y[-1], 40)
    mask = sea.navigable(px, py, 0.0)
    assert 0 < mask.sum() < mask.size
    sea.waves = _Sampled(sc.waves)                           # the same waves, no has_data
    assert np.array_equal(sea.navigable(px, py, 0.0), mask)


class _Sampled:
    """Waves that can only be sampled (the Sea judges their data by ``hs``)."""

    def __init__(self, waves):
        self.sample = waves.sample


def test_uniform_current_sets_a_true_direction_at_the_drift():
    """Set 135°T at 2 kn: |c| = 2 kn along chart.true_deg_to_yaw(135°)."""
    sc = build(sea={'currents': {'type': 'uniform', 'set_deg': 135.0, 'drift_kn': 2.0}})
    lat, lon = np.array([35.0, 46.0]), np.array([140.5, -124.5])
    c = sc.currents.sample(*sc.chart.to_chart(lat, lon))
    np.testing.assert_allclose(np.hypot(c.u, c.v), units.kn_to_ms(2.0), rtol=1e-12)
    np.testing.assert_allclose(np.arctan2(c.v, c.u), sc.chart.true_deg_to_yaw(135.0, lat, lon),
                               atol=1e-12)


def test_band_and_shear_currents_convert_to_si():
    """A band through (lat, lon) carries its drift there; shear kn per n mi becomes 1/s."""
    sc = build(sea={'currents': {'type': 'band', 'drift_kn': 1.5, 'half_width_nm': 100.0,
                                 'lat': 42.0, 'lon': 180.0, 'set_deg': 90.0}})
    c = sc.currents.sample(*sc.chart.to_chart(42.0, 180.0))
    assert float(np.hypot(c.u, c.v)) == pytest.approx(units.kn_to_ms(1.5), rel=1e-12)
    assert math.atan2(float(c.v), float(c.u)) == pytest.approx(
        sc.chart.true_deg_to_yaw(90.0, 42.0, 180.0), abs=1e-12)
    assert sc.currents.half_width_m == units.nm_to_m(100.0)
    sc = build(sea={'currents': {'type': 'shear', 'shear_kn_per_nm': 0.01, 'u0_kn': 1.0}})
    c = sc.currents.sample(0.0, units.nm_to_m(50.0))
    assert float(c.u) == pytest.approx(units.kn_to_ms(1.0 + 0.01 * 50.0), rel=1e-12)


def test_ship_models_and_solver_options():
    """Named, continuous and constant ships; solver settings in SI."""
    sc = build(ship={'model': 'continuous', 'c0_kn': 16.0, 'c1_kn_per_ft': 0.3,
                     'c2_kn_per_ft': 0.1, 'min_speed_kn': 2.0},
               solver={'case': 1, 'spacing_nm': 120, 'method': 'relaxation'})
    assert (sc.ship.c0_kn, sc.ship.c1_kn_per_ft, sc.ship.c2_kn_per_ft) == (16.0, 0.3, 0.1)
    assert sc.min_speed_ms == units.kn_to_ms(2.0)
    assert (sc.case, sc.spacing_m, sc.method) == (1, units.nm_to_m(120.0), 'relaxation')
    assert build(ship={'model': 'constant', 'speed_kn': 12}).ship.calm_speed_ms == \
        units.kn_to_ms(12.0)
    assert build(ship={'model': 'james', 'transition_deg': 5}).ship.transition_deg == 5.0
    assert build(chart={'earth': 'wgs84', 'lat0_deg': 45.0, 'lon0_deg': 180.0}).chart.earth \
        == 'wgs84'


@pytest.mark.parametrize('changes, message', [
    ({'sea': {'waves': {'type': 'uniform', 'hs_m': -1, 'from_deg': 0}}},
     'sea.waves.hs_m must be >= 0, got -1'),
    ({'sea': {'waves': {'type': 'uniform', 'hz_m': 1, 'hs_m': 1, 'from_deg': 0}}},
     "sea.waves.hz_m is not a known key.*got 'hz_m': 1"),
    ({'sea': {'waves': {'type': 'storm'}}}, "sea.waves.type must be one of.*got 'storm'"),
    ({'sea': {'waves': 'hamilton'}}, "sea.waves 'hamilton' needs its parameters"),
    ({'sea': {'waves': {'type': 'hamilton'}}}, 'sea.waves.hmax_ft is required'),
    ({'sea': {'waves': {'type': 'hamilton', 'hmax_ft': 'big'}}},
     "sea.waves.hmax_ft must be a number, got 'big'"),
    ({'sea': {'currents': {'type': 'uniform', 'set_deg': 90, 'drift_kn': True}}},
     'sea.currents.drift_kn must be a number, got True'),
    ({'sea': {'currents': {'type': 'band', 'drift_kn': 1, 'half_width_nm': 0, 'lat': 0,
                           'lon': 0, 'set_deg': 0}}},
     'sea.currents.half_width_nm must be > 0, got 0'),
    ({'sea': {'swell': 1}}, "sea.swell is not a known key.*got 'swell': 1"),
    ({'ship': {'model': 'clipper'}}, "ship.model must be one of.*got 'clipper'"),
    ({'ship': {'model': 'eq13', 'speed_kn': 12}},
     "ship.speed_kn does not apply to ship.model 'eq13', got 12"),
    ({'ship': {'model': 'constant'}}, 'ship.speed_kn is required'),
    ({'ship': {'model': 'continuous', 'c0_kn': 18, 'c1_kn_per_ft': 0.1, 'c2_kn_per_ft': 0.2}},
     r'ship.c1_kn_per_ft must be >= \|ship.c2_kn_per_ft\|'),
    ({'from': {'lat': 95, 'lon': 0}}, 'from.lat must be <= 90, got 95'),
    ({'to': [1, 2, 3]}, r'to must be \[lat, lon\].*got \[1, 2, 3\]'),
    ({'to': {'lat': 35.0, 'lon': 140.5}}, 'to must differ from from'),
    ({'departure': '2026-01-15T00:00:00'}, 'departure must give a time zone.*2026-01-15T00:00'),
    ({'departure': 'soon'}, "departure must be an ISO 8601 time.*got 'soon'"),
    ({'solver': {'case': 3}}, 'solver.case must be 1 or 2, got 3'),
    ({'solver': {'spacing_nm': -60}}, 'solver.spacing_nm must be > 0, got -60'),
    ({'solver': {'method': 'guess'}},
     "solver.method must be one of fast, newton, relaxation, got 'guess'"),
    ({'chart': {'earth': 'flat'}}, "chart.earth must be one of sphere, wgs84, got 'flat'"),
    ({'chart': {'lat1_deg': 30, 'lat2_deg': -30}}, 'chart.lat2_deg must not mirror'),
    ({'routing': {}}, "routing is not a known key.*got 'routing'"),
])
def test_validation_names_the_key_and_the_value(changes, message):
    """Every bad key or value raises ValueError naming the key path and the value."""
    with pytest.raises(ValueError, match=message):
        build(**changes)


def test_required_keys_and_mappings():
    """A missing key or a non-mapping document is refused by name."""
    data = copy.deepcopy(BASE)
    del data['ship']
    with pytest.raises(ValueError, match='ship is required'):
        scenario.scenario_from_dict(data)
    with pytest.raises(ValueError, match='the scenario must be a mapping, got'):
        scenario.scenario_from_dict(['departure'])


def test_load_scenario_reports_unreadable_and_invalid_files(tmp_path):
    """A missing file or bad YAML is a ValueError naming the file."""
    with pytest.raises(ValueError, match='nowhere.yaml.*cannot be read'):
        scenario.load_scenario(tmp_path / 'nowhere.yaml')
    bad = tmp_path / 'bad.yaml'
    bad.write_text('from: [1, 2\n', encoding='utf-8')
    with pytest.raises(ValueError, match='bad.yaml.*not valid YAML'):
        scenario.load_scenario(bad)
    good = tmp_path / 'crossing.yaml'
    good.write_text('departure: 2026-01-15T09:00:00+09:00\nfrom: [35, 140.5]\n'
                    'to: [46.3, -124.5]\nship: {model: james}\n', encoding='utf-8')
    sc = scenario.load_scenario(good)
    assert sc.name == 'crossing'  # the file's name by default
    assert sc.departure_utc == dt.datetime(2026, 1, 15, tzinfo=dt.timezone.utc)


def test_calm_sea_plans_the_great_circle_at_calm_speed():
    """
    SPEC §4 problem 1 on the earth: calm water, no current -> T = great circle / V.

    The chart's scale factor makes the solver sail true distances, so the
    minimum-time track is the geodesic (it bows off the chart chord), where
    chart lengths alone would be ~3 % short on this chart.
    """
    sc = build(ship={'model': 'constant', 'speed_kn': 15.0}, solver={'spacing_nm': 60})
    route = sc.plan()
    gc_m = units.nm_to_m(sc.great_circle_nm())
    assert route.travel_time_s == pytest.approx(gc_m / units.kn_to_ms(15.0), rel=2e-4)
    assert route.distance_m == pytest.approx(gc_m, rel=2e-4)
    chord = math.dist(sc.start_xy, sc.goal_xy)
    assert abs(chord / gc_m - 1.0) > 0.01      # the chord is not what was sailed
    field = sc.wave_field(route.xy)
    assert field.hs.max() == 0.0 and field.x[0] < route.xy[:, 0].min()


# --------------------------------------------------------------------------
# forecast files, land and the clock (issue #8)


def test_forecast_and_land_keys_are_checked_by_name():
    """sea.waves grib needs a path; land is builtin or none (builtin by default)."""
    with pytest.raises(ValueError, match=r'sea\.waves\.path is required'):
        build(sea={'waves': {'type': 'grib'}})
    with pytest.raises(ValueError, match=r'sea\.currents\.path must be the path of a NetCDF'):
        build(sea={'currents': {'type': 'netcdf', 'path': ''}})
    with pytest.raises(ValueError, match=r"land must be one of builtin, none, got 'gshhg'"):
        build(land='gshhg')
    assert build().land_source == 'builtin'
    assert build(land='none').land is None


def test_forecast_paths_are_relative_to_the_scenario_file(tmp_path):
    """A missing file is named by its full path beside the scenario."""
    path = tmp_path / 'sc.yaml'
    path.write_text('departure: 2026-01-15T00:00:00Z\nfrom: [45, -30]\nto: [40, -20]\n'
                    'ship: {model: eq13}\nsea: {waves: {type: grib, path: w.grib2}}\n',
                    encoding='utf-8')
    with pytest.raises(ValueError, match='%s: no such file' % (tmp_path / 'w.grib2')):
        scenario.load_scenario(path)
    with pytest.raises(ValueError, match='other.grib2: no such file'):   # --waves wins
        scenario.load_scenario(path, waves=tmp_path / 'other.grib2', land='none')


def test_combined_land_is_the_union_of_its_masks():
    """is_land/contains are the exact union; the raster is the finest grid's, both at centres."""
    from ship_routing.sea.fields import LandMask
    fine = LandMask(np.arange(10.0), np.arange(6.0), np.zeros((6, 10), dtype=bool))
    coarse_land = np.zeros((3, 3), dtype=bool)
    coarse_land[1, 1] = True                        # the cell round (4, 4)
    coarse = LandMask([0.0, 4.0, 8.0], [0.0, 4.0, 8.0], coarse_land)
    both = scenario.combine_land([None, fine, coarse])
    assert (both.x is fine.x) and both.land.shape == (6, 10)
    assert bool(both.is_land(4.0, 4.0)) and bool(both.is_land(5.9, 5.9))
    assert not bool(both.is_land(6.1, 4.0)) and not bool(both.is_land(1.0, 1.0))
    assert bool(both.contains(9.5, 9.0)) and not bool(both.contains(11.0, 0.0))
    assert both.land[4, 4] and both.land[5, 5] and not both.land[4, 6]
    # The coarse cell spans [2, 6) each way: fine centres 2..5 in x and y.
    assert both.land.sum() == 16 and both.land[2:6, 2:6].all()
    assert scenario.combine_land([None]) is None and scenario.combine_land([fine]) is fine


def test_wave_data_gaps_grow_by_one_cell():
    """A WaveField is NaN wherever a bilinear corner is: the mask grows by 3 x 3 cells."""
    from types import SimpleNamespace
    from ship_routing.sea.fields import LandMask
    land = np.zeros((5, 5), dtype=bool)
    land[2, 2] = True
    fc = SimpleNamespace(missing=LandMask(np.arange(5.0), np.arange(5.0), land))
    grown = scenario.no_data_mask('waves', fc)
    assert grown.land.sum() == 9 and grown.land[1:4, 1:4].all()
    assert scenario.no_data_mask('currents', fc) is fc.missing


# --------------------------------------------------------------------------
# forecast files of either format (issue #17)


def _atlantic_files(folder):
    """Write a Copernicus Marine wave file (3 m from 270) and ECMWF GRIB2 currents (0)."""
    from ship_routing.files import forecast_writer as fw
    ref = dt.datetime(2026, 1, 15, tzinfo=dt.timezone.utc)
    lat = np.arange(30.0, 55.01, 0.5)
    lon = np.arange(-50.0, -5.0, 0.5)
    times = [ref + dt.timedelta(hours=h) for h in (0, 24, 48, 72)]
    shape = (len(times), lat.size, lon.size)
    waves = folder / 'cmems_waves.nc'
    fw.write_netcdf_waves(waves, lat, lon, times, {'hs': np.full(shape, 3.0),
                                                   'dir': np.full(shape, 270.0),
                                                   'tp': np.full(shape, 10.0)})
    currents = folder / 'ecmwf_currents.grib2'
    zero = np.zeros((2, lat.size * lon.size))
    fw.write_grib_fields(currents, fw.regular_grid(lat, lon), (0, 72), {'u': zero, 'v': zero},
                         ref, centre='ocean')
    return waves, currents


def test_waves_from_netcdf_and_currents_from_grib_plan_as_the_uniform_sea(tmp_path):
    """sea.waves {type: netcdf}, sea.currents {type: grib}: the same route as uniform 3 m."""
    waves, currents = _atlantic_files(tmp_path)
    common = {'from': [45.0, -35.0], 'to': [40.0, -20.0], 'ship': {'model': 'eq13'},
              'departure': '2026-01-15T06:00:00Z', 'land': 'none',
              'solver': {'spacing_nm': 60}}
    files = scenario.scenario_from_dict(dict(common, sea={
        'waves': {'type': 'netcdf', 'path': str(waves)},
        'currents': {'type': 'grib', 'path': str(currents)}}))
    assert [(role, f.variables) for role, f in files.forecasts] == [
        ('waves', {'hs': 'VHM0', 'dir': 'VMDR', 'tp': 'VTPK'}),
        ('currents', {'u': 'sve', 'v': 'svn'})]
    uniform = scenario.scenario_from_dict(dict(common, sea={
        'waves': {'type': 'uniform', 'hs_m': 3.0, 'from_deg': 270.0}}))
    got, want = files.plan(), uniform.plan()
    assert got.travel_time_s == pytest.approx(want.travel_time_s, rel=2e-4)
    # Calm water is faster: the files' sea is not ignored.
    calm = scenario.scenario_from_dict(dict(common, sea={}))
    assert calm.plan().travel_time_s < 0.99 * got.travel_time_s


def test_a_forecast_type_is_the_format_the_content_shows(tmp_path):
    waves, currents = _atlantic_files(tmp_path)
    common = {'from': [45.0, -35.0], 'to': [40.0, -20.0], 'ship': {'model': 'eq13'},
              'departure': '2026-01-15T06:00:00Z', 'land': 'none'}
    with pytest.raises(ValueError) as info:
        scenario.scenario_from_dict(dict(common, sea={'waves': {'type': 'grib',
                                                                'path': str(waves)}}))
    assert str(info.value) == ("sea.waves.type is 'grib' but %s is NetCDF by its content: "
                               'write type: netcdf' % waves)
    with pytest.raises(ValueError, match=r"sea\.currents\.type is 'netcdf' but .* is GRIB"):
        scenario.scenario_from_dict(dict(common, sea={'currents': {'type': 'netcdf',
                                                                   'path': str(currents)}}))
    with pytest.raises(ValueError, match=r'sea\.waves\.member must be a member number '
                                         r'\(an integer >= 0\), got -1'):
        scenario.scenario_from_dict(dict(common, sea={'waves': {
            'type': 'netcdf', 'path': str(waves), 'member': -1}}))
    with pytest.raises(ValueError, match=r"'VHM0' holds no ensemble members"):
        scenario.scenario_from_dict(dict(common, sea={'waves': {
            'type': 'netcdf', 'path': str(waves), 'member': 2}}))
    # The command line's files take the format of their content.
    path = tmp_path / 'sc.yaml'
    path.write_text('departure: 2026-01-15T06:00:00Z\nfrom: [45, -35]\nto: [40, -20]\n'
                    'ship: {model: eq13}\nland: none\n', encoding='utf-8')
    sc = scenario.load_scenario(path, waves=currents.parent / 'cmems_waves.nc',
                                currents=currents)
    assert [role for role, _ in sc.forecasts] == ['waves', 'currents']


# sea over land (issue #17 item 4)


def _gappy_forecast(chart):
    """Return a wave Forecast on a 50 km chart grid: sea in columns 0-1, missing in 2-7."""
    from ship_routing.files.forecast import Forecast
    from ship_routing.sea.fields import LandMask, WaveField
    x = np.arange(8) * 50e3
    y = np.arange(4) * 50e3
    hs = np.full((4, 8), np.nan)
    hs[:, :2] = 2.0
    field = WaveField(x, y, hs, np.ones(hs.shape), np.zeros(hs.shape))
    # The file's box ends between columns 5 and 6: cells beyond are outside it, not land.
    _, lon_max = chart.to_geographic(5.5 * 50e3, 75e3)
    box = (-60.0, float(lon_max), -89.0, 89.0)
    return Forecast(field, dt.datetime(2026, 1, 1, tzinfo=dt.timezone.utc), 'w.grib2',
                    {'hs': 'swh'}, box, LandMask(x, y, np.isnan(hs)), ('a note',))


def test_fill_forecast_opens_cells_within_reach_inside_the_file_box_only():
    """
    Two cells filled per row: columns 2 and 3 within reach; 4 and 5 too far; 6, 7 outside the box.

    The missing mask shrinks to what is left, the note says how many, and
    the cells opened are the difference of the data-gap masks.
    """
    chart = LambertChart(45.0, -30.0)
    fc = _gappy_forecast(chart)
    filled = scenario.fill_forecast('waves', fc, chart, 2)
    assert np.isfinite(filled.field.hs[0, :, :4]).all()
    assert np.isnan(filled.field.hs[0, :, 4:]).all()
    np.testing.assert_array_equal(filled.missing.land[0], [False] * 4 + [True] * 4)
    assert filled.notes == ('a note', 'sea over land: 8 of 24 cells without data filled from '
                            'the sea within 2 cells')
    beyond = scenario.fill_forecast('waves', fc, chart, 10)
    assert np.isfinite(beyond.field.hs[0, :, :6]).all()      # the box ends after column 5
    assert np.isnan(beyond.field.hs[0, :, 6:]).all()
    assert scenario.fill_forecast('waves', fc, chart, 0) is fc
    opened = scenario.opened_cells('waves', fc, filled)
    # The wave gaps grow by a cell (no_data_mask): opened = columns 1..3 less 1..4 = 2 cells.
    np.testing.assert_array_equal(opened.land[0], [False, True, True, False, False, False,
                                                   False, False])


def test_sea_over_land_cells_is_a_sea_key_checked_by_name(tmp_path):
    with pytest.raises(ValueError, match=r'sea\.sea_over_land_cells must be in \[0, 50\] '
                                         r'cells, got -1'):
        build(sea={'sea_over_land_cells': -1})
    with pytest.raises(ValueError, match=r'sea\.sea_over_land_cells must be a whole number '
                                         r"of cells in \[0, 50\], got 'x'"):
        build(sea={'sea_over_land_cells': 'x'})
    assert build(sea={'sea_over_land_cells': 0}).opened == ()
    path = tmp_path / 'sc.yaml'
    path.write_text('departure: 2026-01-15T00:00:00Z\nfrom: [45, -30]\nto: [40, -20]\n'
                    'ship: {model: eq13}\nsea: {sea_over_land_cells: 2}\n', encoding='utf-8')
    with pytest.raises(ValueError, match=r'sea\.sea_over_land_cells must be in .* got 51'):
        scenario.load_scenario(path, sea_over_land_cells=51)      # --sea-over-land-cells wins


@pytest.mark.parametrize('role', ['waves', 'currents', 'wind'])
def test_a_sea_entry_of_type_none_is_no_field_and_takes_no_other_key(role):
    """``none``, as a word or a mapping, is no field; another key beside its type is refused."""
    base = {'departure': '2026-01-15T00:00:00Z', 'from': [10.0, -30.0], 'to': [10.0, -20.0],
            'land': 'none', 'ship': {'model': 'constant', 'speed_kn': 20.0}}
    for value in ('none', {'type': 'none'}):
        sc = scenario.scenario_from_dict({**base, 'sea': {role: value}})
        assert getattr(sc, role) is None
    with pytest.raises(ValueError, match=f'sea.{role}.speed_kn is not a known key'):
        scenario.scenario_from_dict({**base, 'sea': {role: {'type': 'none', 'speed_kn': 1}}})
