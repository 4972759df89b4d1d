# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The scenario's ``sea.wind`` and ``--wind FILE`` through ``ship-routing plan`` (issue #20).

A ship file with only a wind model (no waves), at a fixed power on a route
along the equator (a great circle sailed due east): in a uniform wind from
the east every leg sails the speed of the resistance balance
``c·V³ + ½ρ_a·A_F·C_X(0)·((U + V)² − V²)·V/η = P`` (Blendermann, γ = 0), so
the plan's time is d/V, its power P on every leg and its fuel SFOC·P·T.
"""

import datetime
import io
import json
import math
import os

import numpy as np
import pytest
from scipy.optimize import brentq
from ship_routing import cli
from ship_routing.files import scenario as scn
from ship_routing.files.forecast_writer import write_grib_waves
from ship_routing.sea.fields import WindField
from ship_routing.sea.wind_resistance import RHO_AIR
from ship_routing.units import kn_to_ms, ms_to_kn
from wind_ship import MCR, SFOC, SHIP_FILE
import yaml

POWER = 20000.0
C_KW = MCR / kn_to_ms(25.0) ** 3
REF = datetime.datetime(2026, 1, 15, tzinfo=datetime.timezone.utc)
#: 300 n mi due east along the equator.
SCENARIO = {'name': 'windy run', 'departure': '2026-01-15T00:00:00Z',
            'from': {'lat': 0.0, 'lon': -40.0}, 'to': {'lat': 0.0, 'lon': -35.0},
            'ship': {'file': 'wind_ship.yaml', 'power_kw': POWER}, 'land': 'none',
            'solver': {'spacing_nm': 30}}


def _balance_speed(u_along):
    """Return V of c·V³ + ½ρA·0.55·((u_along + V)² − V²)·V/(1000η) = P (head wind u_along)."""
    def excess(v):
        r_aa = 0.5 * RHO_AIR * 740.0 * 0.55 * ((u_along + v) ** 2 - v * v)
        return C_KW * v ** 3 + r_aa * v / 700.0 - POWER
    return brentq(excess, 4.0, 13.0, xtol=1e-13)


def _write(tmp_path, wind='none', ship_file=None, **changes):
    (tmp_path / 'wind_ship.yaml').write_text(yaml.safe_dump(ship_file or SHIP_FILE),
                                             encoding='utf-8')
    data = dict(SCENARIO, sea={'wind': wind}, **changes)
    path = tmp_path / 'run.yaml'
    path.write_text(yaml.safe_dump(data), encoding='utf-8')
    return str(path)


def _plan(argv):
    out = io.StringIO()
    code = cli.main(['plan', *argv, '--json'], out=out)
    assert code == 0, out.getvalue()
    return json.loads(out.getvalue())


def _check_constant_speed(got, speed_ms):
    """Every leg at speed_ms, power P, the time d/V and the fuel SFOC·P·T."""
    legs = got['waypoints'][:-1]
    assert [w['speed_kn'] for w in legs] == pytest.approx([ms_to_kn(speed_ms)] * len(legs),
                                                          rel=1e-7)
    assert got['mean_speed_kn'] == pytest.approx(ms_to_kn(speed_ms), rel=1e-7)
    assert got['mean_power_kw'] == pytest.approx(POWER, rel=1e-6)
    assert got['travel_time_h'] == pytest.approx(got['great_circle_nm'] / ms_to_kn(speed_ms),
                                                 rel=1e-4)
    assert got['fuel_t'] == pytest.approx(SFOC * POWER * got['travel_time_h'] / 1e6, rel=1e-6)


def test_a_head_wind_slows_the_plan_to_the_balance_speed(tmp_path):
    """40 kn from the east on an eastbound ship: V of the balance, time d/V."""
    u = kn_to_ms(40.0)
    calm = _plan([_write(tmp_path)])
    head = _plan([_write(tmp_path, {'type': 'uniform', 'speed_kn': 40.0, 'from_deg': 90.0})])
    _check_constant_speed(calm, kn_to_ms(25.0) * (POWER / MCR) ** (1.0 / 3.0))
    _check_constant_speed(head, _balance_speed(u))
    assert head['travel_time_h'] > calm['travel_time_h'] * 1.04


def test_a_wind_from_astern_speeds_the_plan_up(tmp_path):
    """15 kn from the west (slower than the ship: the air still meets it ahead, γ = 0)."""
    calm = _plan([_write(tmp_path)])
    astern = _plan([_write(tmp_path, {'type': 'uniform', 'speed_kn': 15.0, 'from_deg': 270.0})])
    _check_constant_speed(astern, _balance_speed(-kn_to_ms(15.0)))
    assert astern['travel_time_h'] < calm['travel_time_h']


def _grib_wind(path, u_east, v_north, steps=(0, 6)):
    """Write a GRIB2 10u/10v file (ECMWF paramIds) of a uniform wind over the route."""
    lat = np.arange(10.0, -10.01, -0.5)
    lon = np.arange(-50.0, -19.99, 0.5)
    ones = np.ones((len(steps), lat.size, lon.size))
    write_grib_waves(path, lat, lon, steps, {'u10': u_east * ones, 'v10': v_north * ones}, REF,
                     centre='ecmwf', bits=16)
    return str(path)


def test_a_grib_wind_file_by_the_key_and_by_the_option(tmp_path, monkeypatch):
    """A GFS/ECMWF-style file of 20 m/s from the east: the uniform key's plan, to 1e-6."""
    monkeypatch.setenv('SHIP_ROUTING_CACHE_DIR', str(tmp_path / 'cache'))
    monkeypatch.setenv('SHIP_ROUTING_FORECAST_CACHE', '1')
    _grib_wind(tmp_path / 'wind.grib2', -20.0, 0.0)
    path = _write(tmp_path, {'type': 'grib', 'path': 'wind.grib2'})   # relative: the scenario's
    sc = scn.load_scenario(path)
    assert isinstance(sc.wind, WindField) and [r for r, _ in sc.forecasts] == ['wind']
    assert sc.reference_utc == REF and list(sc.wind.t) == [0.0, 6 * 3600.0]
    by_key = _plan([path])
    _check_constant_speed(by_key, _balance_speed(20.0))
    # Read again: from the forecast cache (one entry, keyed by the wind role), the same field.
    entries = os.listdir(tmp_path / 'cache' / 'forecasts')
    assert len(entries) == 1
    again = scn.load_scenario(path).wind
    np.testing.assert_array_equal(again.u, sc.wind.u)
    np.testing.assert_array_equal(again.t, sc.wind.t)
    assert os.listdir(tmp_path / 'cache' / 'forecasts') == entries
    # --wind replaces the scenario's sea.wind (a path relative to the working directory).
    monkeypatch.chdir(tmp_path)
    plain = _write(tmp_path)
    by_option = _plan([plain, '--wind', 'wind.grib2'])
    assert by_option['travel_time_h'] == pytest.approx(by_key['travel_time_h'], rel=1e-12)


def test_a_netcdf_wind_file_by_the_key(tmp_path):
    """ERA5's u10/v10 (valid_time, latitude, longitude): 20 m/s from the east, as the GRIB."""
    import xarray as xr
    lat = np.arange(10.0, -10.01, -0.5)
    lon = np.arange(-50.0, -19.99, 0.5)
    times = np.array(['2026-01-15T00:00', '2026-01-15T06:00'], dtype='datetime64[ns]')
    shape = (times.size, lat.size, lon.size)
    dims = ('valid_time', 'latitude', 'longitude')
    xr.Dataset({'u10': (dims, np.full(shape, -20.0), {'units': 'm s**-1'}),
                'v10': (dims, np.zeros(shape), {'units': 'm s**-1'})},
               coords={'valid_time': times, 'latitude': lat, 'longitude': lon}).to_netcdf(
        tmp_path / 'era5.nc')
    sc = scn.load_scenario(_write(tmp_path, {'type': 'netcdf', 'path': 'era5.nc'}))
    assert isinstance(sc.wind, WindField)
    assert sc.forecasts[0][1].variables == {'u': 'u10', 'v': 'v10'}
    np.testing.assert_allclose(np.hypot(sc.wind.u, sc.wind.v), 20.0, rtol=1e-12)
    # From the east at the departure: the chart's toward-vector turned by the convergence.
    x, y = sc.start_xy
    w = sc.wind.sample(x, y, 0.0)
    lat0, lon0 = sc.chart.to_geographic(x, y)
    east = sc.chart.rotate_to_chart(-20.0, 0.0, lat0, lon0)
    assert float(w.u) == pytest.approx(float(east[0]), abs=1e-6)
    assert float(w.v) == pytest.approx(float(east[1]), abs=1e-6)


def test_the_wind_is_shifted_onto_the_wave_clock(tmp_path):
    """A wind file issued 6 h after the scenario's clock reference keeps its valid times."""
    later = REF + datetime.timedelta(hours=6)
    lat = np.arange(10.0, -10.01, -0.5)
    lon = np.arange(-50.0, -19.99, 0.5)
    ones = np.ones((2, lat.size, lon.size))
    write_grib_waves(tmp_path / 'waves.grib2', lat, lon, (0, 6),
                     {'hs': 0.0 * ones, 'dir': 90.0 + 0.0 * ones}, REF)
    write_grib_waves(tmp_path / 'wind.grib2', lat, lon, (0, 6),
                     {'u10': -5.0 * ones, 'v10': 0.0 * ones}, later, centre='ecmwf')
    sc = scn.load_scenario(_write(tmp_path, {'type': 'grib', 'path': 'wind.grib2'}),
                           waves=str(tmp_path / 'waves.grib2'))
    assert sc.reference_utc == REF
    np.testing.assert_array_equal(sc.wind.t, [6 * 3600.0, 12 * 3600.0])


@pytest.mark.parametrize('ship, words', [
    ({'model': 'eq13'}, r'^sea.wind \(type: uniform\) needs a ship that takes wind, got: '
                        r"ship.model 'eq13' takes no wind \(Hamilton's or a constant speed\); "
                        r'give ship.file a ship file with a wind: model$'),
    ({'model': 'constant', 'speed_kn': 15.0}, r"ship.model 'constant' takes no wind"),
    ({'file': 'no_wind.yaml'}, r"sea.wind .*: ship.file's ship has no wind model"),
])
def test_a_ship_that_cannot_take_wind_is_refused_naming_the_key(tmp_path, ship, words):
    (tmp_path / 'no_wind.yaml').write_text(yaml.safe_dump(dict(SHIP_FILE, wind='none')),
                                           encoding='utf-8')
    path = _write(tmp_path, {'type': 'uniform', 'speed_kn': 20.0, 'from_deg': 0.0}, ship=ship)
    with pytest.raises(ValueError, match=words) as err:
        scn.load_scenario(path)
    assert '\n' not in str(err.value)


@pytest.mark.parametrize('wind, words', [
    ({'type': 'uniform', 'speed_kn': 20.0}, r'sea.wind.from_deg is required'),
    ({'type': 'uniform', 'speed_kn': -1.0, 'from_deg': 0.0}, r'sea.wind.speed_kn must be >= 0'),
    ({'type': 'uniform', 'speed_ms': 5.0, 'from_deg': 0.0}, r'sea.wind.speed_ms is not a known'),
    ({'type': 'gust'}, r"sea.wind.type must be one of none, uniform, grib, netcdf, got 'gust'"),
    ({'type': 'grib', 'path': 'wind.grib2', 'member': 1}, r'sea.wind.member is not a known'),
    ({'type': 'netcdf', 'path': 'wind.grib2'}, r"sea.wind.type is 'netcdf' but .* is GRIB"),
])
def test_bad_wind_keys_are_refused_naming_them(tmp_path, wind, words):
    _grib_wind(tmp_path / 'wind.grib2', -20.0, 0.0, steps=(0,))
    with pytest.raises(ValueError, match=words):
        scn.load_scenario(_write(tmp_path, wind))


def test_fields_describes_a_wind_file(tmp_path):
    path = _grib_wind(tmp_path / 'wind.grib2', 3.0, -4.0)
    out = io.StringIO()
    assert cli.main(['fields', path, '--json'], out=out) == 0
    info = json.loads(out.getvalue())
    assert info['format'] == 'GRIB2' and len(info['valid_utc']) == 2
    assert info['variables']['u10']['min'] == pytest.approx(3.0, abs=1e-3)
    assert info['variables']['v10']['max'] == pytest.approx(-4.0, abs=1e-3)
    text = io.StringIO()
    assert cli.main(['fields', path], out=text) == 0
    assert 'u10' in text.getvalue() and 'v10' in text.getvalue()


def test_the_voyage_command_refuses_a_wind(tmp_path):
    path = _write(tmp_path, {'type': 'uniform', 'speed_kn': 20.0, 'from_deg': 0.0})
    out = io.StringIO()
    code = cli.main(['voyage', path], out=out)
    assert code == 2


def test_objective_fuel_with_wind_schedules_the_wind(tmp_path):
    """An RTA 10 % later than the head-wind plan at P: the speeds are the wind's (power < P)."""
    head = {'type': 'uniform', 'speed_kn': 40.0, 'from_deg': 90.0}
    fast = _plan([_write(tmp_path, head)])
    hours = fast['travel_time_h'] * 1.1
    arrive = REF + datetime.timedelta(hours=hours)
    got = _plan([_write(tmp_path, head, objective='fuel',
                        arrive_by=arrive.strftime('%Y-%m-%dT%H:%M:%SZ'))])
    assert got['late_h'] == 0.0 and got['travel_time_h'] <= hours + 1e-6
    speed = kn_to_ms(got['mean_speed_kn'])
    # The power of that speed in the head wind (not in calm air), as the schedule reports.
    r_aa = 0.5 * RHO_AIR * 740.0 * 0.55 * ((kn_to_ms(40.0) + speed) ** 2 - speed ** 2)
    assert got['mean_power_kw'] == pytest.approx(C_KW * speed ** 3 + r_aa * speed / 700.0,
                                                 rel=1e-4)
    assert not math.isclose(got['mean_power_kw'], C_KW * speed ** 3, rel_tol=1e-2)
