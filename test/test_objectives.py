# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The scenario's ship file and objective keys, through ``ship-routing plan`` (issue #20)."""

import csv
import io
import json
import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from ship_routing import cli
from ship_routing.files import export
from ship_routing.files import objectives
from ship_routing.files.scenario import load_scenario
from ship_routing.units import kn_to_ms, nm_to_m
import yaml

MCR = 30000.0
SFOC = 170.0
C_KW = MCR / kn_to_ms(25.0) ** 3
#: A cube-law ship (P = c·V³ every 0.05 kn), constant SFOC, no waves or wind model.
CUBE_SHIP = {
    'name': 'cube', 'length_m': 230.0, 'beam_m': 32.2, 'draught_m': 10.8,
    'block_coefficient': 0.651, 'mcr_kw': MCR, 'sfoc_g_per_kwh': SFOC, 'fuel': 'MDO',
    'propulsive_efficiency': 0.7, 'waves': 'none',
    'calm_power_kw': [[round(float(v), 2), MCR * (float(v) / 25.0) ** 3]
                      for v in np.arange(10.0, 25.001, 0.05)]}
DEPARTURE = '2026-01-15T00:00:00Z'
#: 600 n mi west to east along 40°N (a great circle close to the parallel).
SCENARIO = {'name': 'calm run', 'departure': DEPARTURE, 'from': {'lat': 40.0, 'lon': -40.0},
            'to': {'lat': 40.0, 'lon': -27.0}, 'chart': {'earth': 'sphere'},
            'ship': {'file': 'cube.yaml'}, 'land': 'none', 'solver': {'spacing_nm': 30}}


def _write(tmp_path, scenario=None, ship=None):
    (tmp_path / 'cube.yaml').write_text(yaml.safe_dump(ship or CUBE_SHIP), encoding='utf-8')
    path = tmp_path / 'run.yaml'
    path.write_text(yaml.safe_dump(scenario or SCENARIO), encoding='utf-8')
    return str(path)


def run(argv):
    out = io.StringIO()
    code = cli.main(argv, out=out)
    return code, out.getvalue()


def _hours(h):
    return '2026-01-%02dT%02d:%02d:00Z' % (15 + h // 24, h % 24, 0)


def test_calm_cube_law_fuel_plan_is_the_closed_form(tmp_path):
    """P ∝ V³ in calm water: V = d/T on every leg and fuel SFOC·c·d³/T² over the route's d."""
    path = _write(tmp_path)
    code, text = run(['plan', path, '--objective', 'fuel', '--arrive-by', _hours(40), '--json'])
    got = json.loads(text)
    assert code == 0 and got['objective'] == 'fuel' and got['late_h'] == 0.0
    t = 40 * 3600.0
    d = nm_to_m(got['distance_nm'])
    assert got['travel_time_h'] == pytest.approx(40.0, rel=1e-7)
    assert got['travel_time_h'] <= 40.0
    fuel_t = SFOC / 3.6e6 * C_KW * (d / t) ** 3 * t / 1000.0
    assert got['fuel_t'] == pytest.approx(fuel_t, rel=1e-4)
    assert got['co2_t'] == pytest.approx(3.206 * got['fuel_t'], rel=1e-12)
    assert got['mean_speed_kn'] == pytest.approx(got['distance_nm'] / 40.0, rel=1e-6)
    legs = got['waypoints'][:-1]
    assert [w['speed_kn'] for w in legs] == pytest.approx([got['mean_speed_kn']] * len(legs),
                                                          rel=1e-6)
    assert got['waypoints'][-1]['speed_kn'] is None
    assert got['waypoints'][-1]['fuel_t'] == pytest.approx(got['fuel_t'], rel=1e-12)
    assert got['mean_power_kw'] == pytest.approx(C_KW * kn_to_ms(got['mean_speed_kn']) ** 3,
                                                 rel=1e-5)
    # d is the route's true length: within the chart's discretisation of the great circle.
    assert got['distance_nm'] == pytest.approx(got['great_circle_nm'], rel=1e-3)


def test_an_rta_that_cannot_be_met_reports_how_late(tmp_path):
    """At 60 % MCR the earliest arrival is d/(0.6·MCR/c)^(1/3); an RTA 10 h sooner is late."""
    sc = dict(SCENARIO, ship={'file': 'cube.yaml', 'power_kw': 0.6 * MCR},
              objective='fuel', arrive_by=_hours(10))
    code, text = run(['plan', _write(tmp_path, sc), '--json'])
    got = json.loads(text)
    v = (0.6 * MCR / C_KW) ** (1.0 / 3.0)
    earliest_h = nm_to_m(got['distance_nm']) / v / 3600.0
    assert code == 0 and got['earliest_arrival_h'] == pytest.approx(earliest_h, rel=1e-6)
    assert got['travel_time_h'] == pytest.approx(earliest_h, rel=1e-6)
    assert got['late_h'] == pytest.approx(earliest_h - 10.0, rel=1e-5)
    assert any('cannot be met' in w for w in got['warnings'])
    code, text = run(['plan', _write(tmp_path, sc)])
    assert 'LATE' in text and 'fuel' in text


def test_report_and_exports_carry_speed_power_and_fuel(tmp_path):
    path = _write(tmp_path)
    files = [str(tmp_path / name) for name in ('r.csv', 'r.gpx', 'r.geojson')]
    argv = ['plan', path, '--objective', 'fuel', '--arrive-by', _hours(40)]
    for f in files:
        argv += ['--export', f]
    code, text = run(argv)
    assert code == 0
    assert 'objective             fuel, arrive by 2026-01-16T16:00:00Z (met)' in text
    assert 'STW kn' in text and 'power kW' in text and 'fuel t' in text
    with open(files[0], encoding='utf-8', newline='') as handle:
        rows = list(csv.DictReader(handle))
    assert tuple(rows[0]) == export.CSV_COLUMNS
    assert float(rows[0]['speed_kn']) > 10.0 and float(rows[0]['power_kw']) > 0.0
    assert rows[-1]['speed_kn'] == '' and float(rows[-1]['fuel_t']) > 0.0
    ext = '{%s}' % export.GPX_EXTENSIONS_NS
    pts = ET.parse(files[1]).getroot().iter('{%s}rtept' % export.GPX_NS)
    first = next(pts).find('{%s}extensions' % export.GPX_NS)
    assert float(first.find(ext + 'speed_kn').text) == pytest.approx(float(rows[0]['speed_kn']))
    with open(files[2], encoding='utf-8') as handle:
        props = json.load(handle)['features'][0]['properties']
    assert props['fuel_t'] == pytest.approx(float(rows[-1]['fuel_t']), rel=1e-12)
    assert props['objective'] == 'fuel' and props['co2_t'] > props['fuel_t']


def test_cost_objective_from_the_scenario(tmp_path):
    """Cost a·T + b·fuel, calm cube law: V = (a/(2b·SFOC·c))^(1/3) on every leg."""
    charter, price = 40000.0, 600.0
    sc = dict(SCENARIO, objective='cost',
              cost={'charter_usd_per_day': charter, 'fuel_usd_per_t': price})
    code, text = run(['plan', _write(tmp_path, sc), '--json'])
    got = json.loads(text)
    v = (charter / 86400.0 / (2.0 * price / 1000.0 * SFOC / 3.6e6 * C_KW)) ** (1.0 / 3.0)
    assert code == 0 and got['objective'] == 'cost' and got['arrive_by_utc'] is None
    assert kn_to_ms(got['mean_speed_kn']) == pytest.approx(v, rel=1e-5)


def test_time_objective_sails_at_the_power_limit(tmp_path):
    sc = dict(SCENARIO, ship={'file': 'cube.yaml', 'power_kw': 0.5 * MCR})
    sce = load_scenario(_write(tmp_path, sc))
    assert sce.voyage.objective == 'time'
    route = sce.plan()
    v = (0.5 * MCR / C_KW) ** (1.0 / 3.0)
    np.testing.assert_allclose(route.water_speed_ms, v, rtol=1e-6)
    assert route.travel_time_s == pytest.approx(route.distance_m / v, rel=1e-6)


@pytest.mark.parametrize('change, match', [
    ({'objective': 'fuel'}, 'arrive_by is required with objective: fuel'),
    ({'objective': 'speed'}, "objective must be one of time, fuel, cost, got 'speed'"),
    ({'objective': 'cost', 'cost': {'charter_usd_per_day': 1.0}},
     'cost.fuel_usd_per_t is required'),
    ({'cost': {'charter_usd_per_day': 1.0, 'fuel_usd': 2.0}}, 'cost.fuel_usd is not a known'),
    ({'cost': {'charter_usd_per_day': -1.0}}, 'cost.charter_usd_per_day must be a finite'),
    ({'arrive_by': '2026-01-14T00:00:00Z'}, 'arrive_by must be after the departure'),
    ({'arrive_by': '2026-01-16T00:00:00'}, 'arrive_by'),
    ({'ship': {'file': 'cube.yaml', 'model': 'eq13'}}, 'ship.model is not a known key'),
    ({'ship': {'file': 'cube.yaml', 'power_kw': 2 * MCR}}, 'ship.power_kw must be <='),
    ({'ship': {'file': 'missing.yaml'}}, 'missing.yaml: cannot be read'),
    ({'ship': {'model': 'eq13'}, 'objective': 'fuel', 'arrive_by': '2026-01-16T00:00:00Z'},
     'objective needs a ship file'),
    ({'ship': {'model': 'eq13'}, 'arrive_by': '2026-01-16T00:00:00Z'},
     'arrive_by needs a ship file'),
])
def test_bad_objective_keys_are_refused_naming_them(tmp_path, change, match):
    with pytest.raises(ValueError, match=match):
        load_scenario(_write(tmp_path, dict(SCENARIO, **change)))


def test_a_wave_model_needs_the_voyages_wave_period(tmp_path):
    ship = dict(CUBE_SHIP, waves='stawave2')
    ship['calm_power_kw'] = [r for r in ship['calm_power_kw'] if r[0] >= 12.0]
    with pytest.raises(ValueError, match='ship.wave_period_s is required'):
        load_scenario(_write(tmp_path, ship=ship))
    sc = dict(SCENARIO, ship={'file': 'cube.yaml', 'wave_period_s': 9.0})
    assert load_scenario(_write(tmp_path, sc, ship)).voyage.wave_period_s == 9.0


def test_command_line_overrides_and_refusals(tmp_path):
    sce = load_scenario(_write(tmp_path))
    fuel = objectives.with_objective(sce, 'fuel', _hours(40))
    assert fuel.voyage.objective == 'fuel' and fuel.voyage.required_s == 40 * 3600.0
    assert objectives.with_objective(sce) is sce
    with pytest.raises(ValueError, match='arrive_by is required with objective: fuel'):
        objectives.with_objective(sce, 'fuel')
    with pytest.raises(ValueError, match="objective cost needs the scenario's cost"):
        objectives.with_objective(sce, 'cost')
    hamilton = load_scenario(_write(tmp_path, dict(SCENARIO, ship={'model': 'eq13'})))
    assert hamilton.voyage is None
    with pytest.raises(ValueError, match='objective needs a ship file'):
        objectives.with_objective(hamilton, 'fuel', _hours(40))
    route = hamilton.plan()
    assert route.water_speed_ms is None and math.isnan(route.fuel_kg)
    code, text = run(['plan', _write(tmp_path, dict(SCENARIO, ship={'model': 'eq13'})),
                      '--json'])
    got = json.loads(text)
    assert got['fuel_t'] is None and got['objective'] == 'time'
    assert got['waypoints'][0]['speed_kn'] is None


def test_sweep_with_an_rta_picks_the_departure_of_least_fuel(tmp_path):
    """Calm cube law: a departure allowed T to the RTA burns SFOC·c·d³/T² (least: the first)."""
    sc = dict(SCENARIO, objective='fuel', arrive_by=_hours(40))
    code, text = run(['sweep', _write(tmp_path, sc), '--from', DEPARTURE, '--to', _hours(12),
                      '--every-h', '6', '--serial', '--json'])
    got = json.loads(text)
    assert code == 0 and got['objective'] == 'fuel' and got['best_index'] == 0
    rows = got['departures']
    assert [r['arrival_utc'] for r in rows] == ['2026-01-16T16:00:00Z'] * 3
    d = nm_to_m(rows[0]['distance_nm'])
    for r, allowed_h in zip(rows, (40, 34, 28)):
        t = allowed_h * 3600.0
        assert r['fuel_t'] == pytest.approx(SFOC / 3.6e6 * C_KW * d ** 3 / t ** 2 / 1000.0,
                                            rel=1e-4)
        assert r['late_h'] == 0.0
    code, text = run(['sweep', _write(tmp_path, sc), '--from', DEPARTURE, '--to', _hours(12),
                      '--every-h', '6', '--serial'])
    assert 'fuel t' in text and 'Objective fuel, arrive by 2026-01-16T16:00:00Z' in text


def test_fleet_voyages_with_a_ship_file_and_an_rta_show_fuel(tmp_path, capsys):
    _write(tmp_path)
    voyages = [{'name': 'cube', 'from': {'lat': 40.0, 'lon': -40.0},
                'to': {'lat': 40.0, 'lon': -27.0}, 'departure': DEPARTURE,
                'ship': {'file': 'cube.yaml'}, 'objective': 'fuel', 'arrive_by': _hours(40)},
               {'name': 'hamilton', 'from': {'lat': 40.0, 'lon': -40.0},
                'to': {'lat': 40.0, 'lon': -27.0}, 'departure': DEPARTURE, 'ship': 'eq13'}]
    path = tmp_path / 'voyages.yaml'
    path.write_text(yaml.safe_dump(voyages), encoding='utf-8')
    code, text = run(['fleet', str(path), '--scenario', str(tmp_path / 'run.yaml'), '--serial',
                      '--json'])
    got = json.loads(text)
    assert code == 0
    cube, hamilton = got['voyages']
    d, t = nm_to_m(cube['distance_nm']), 40 * 3600.0
    assert cube['objective'] == 'fuel' and cube['late_h'] == 0.0
    assert cube['travel_time_h'] == pytest.approx(40.0, rel=1e-7)
    assert cube['fuel_t'] == pytest.approx(SFOC / 3.6e6 * C_KW * d ** 3 / t ** 2 / 1000.0,
                                           rel=1e-4)
    assert hamilton['fuel_t'] is None and hamilton['objective'] == 'time'
    code, text = run(['fleet', str(path), '--scenario', str(tmp_path / 'run.yaml'), '--serial'])
    assert 'fuel t' in text
    voyages[1]['arrive_by'] = _hours(40)
    path.write_text(yaml.safe_dump(voyages), encoding='utf-8')
    code, _ = run(['fleet', str(path), '--scenario', str(tmp_path / 'run.yaml'), '--serial'])
    assert code == 2
    assert "voyage 'hamilton': arrive_by needs a ship file" in capsys.readouterr().err


def test_a_ship_files_particulars_reach_the_imo_rules(tmp_path):
    """The file's length (and, for the rolling rules, T_R or GM beside ship.file) drive IMO."""
    surf = dict(SCENARIO, safety={'surf_riding': 'warn'})
    sc = load_scenario(_write(tmp_path, surf))
    assert sc.safety.ship.length_m == CUBE_SHIP['length_m']
    assert sc.voyage is not None
    # avoid binds the voyage too: its route's speed model and every leg's scheduled speed.
    avoided = load_scenario(_write(tmp_path, dict(SCENARIO, safety={'surf_riding': 'avoid'})))
    assert avoided.voyage.safety is avoided.safety and avoided.safety.avoided
    rolling = dict(SCENARIO, safety={'synchronous_rolling': 'warn'})
    with pytest.raises(ValueError, match=r'ship.roll_period_s \(or ship.gm_m'):
        load_scenario(_write(tmp_path, rolling))
    given = dict(rolling, ship={'file': 'cube.yaml', 'roll_period_s': 21.5})
    assert load_scenario(_write(tmp_path, given)).safety.ship.roll_period_s == 21.5
    # GM beside the file, with the file's beam and draught: the IS Code's estimate,
    # T_R = 2·C·B/√GM with C = 0.373 + 0.023·B/d − 0.043·L/100 (IS Code 2008, 2.3.4).
    by_gm = dict(rolling, ship={'file': 'cube.yaml', 'gm_m': 1.5})
    b, d, length = CUBE_SHIP['beam_m'], CUBE_SHIP['draught_m'], CUBE_SHIP['length_m']
    c = 0.373 + 0.023 * b / d - 0.043 * length / 100.0
    expect = 2.0 * c * b / math.sqrt(1.5)
    assert load_scenario(_write(tmp_path, by_gm)).safety.ship.roll_period_s == \
        pytest.approx(expect, rel=1e-9)
    both = dict(rolling, ship={'file': 'cube.yaml', 'gm_m': 1.5, 'roll_period_s': 21.5})
    with pytest.raises(ValueError, match='^ship.roll_period_s 21.5 and ship.gm_m 1.5 are both '
                                         'given: give one'):
        load_scenario(_write(tmp_path, both))


def test_warn_verdicts_judge_the_speed_the_schedule_sails(tmp_path):
    """
    Synchronous rolling, warn: judged at each leg's scheduled speed, not at full power.

    Following seas, T_W = 10 s: ``T_E = 3·T_W²/(3·T_W + V·cos α) ≈ 300/(30 − V)``
    (circular §1.6; α within 5° of 180° on this great circle).  At full power
    (25 kn) T_E = 60 s; on the fuel schedule of a 40 h RTA (V = d/40 h ≈ 15
    kn) T_E ≈ 20 s, T_R = 20 s ± 10 %: every leg warns, with the T_E of its
    own scheduled speed (the report's JSON, waypoint notes and the node's
    diagnostics read the same events).
    """
    from ship_routing.solve import safety_report
    sc = dict(SCENARIO, sea={'waves': {'type': 'uniform', 'hs_m': 3.0, 'from_deg': 270,
                                       'period_s': 10.0}},
              ship={'file': 'cube.yaml', 'roll_period_s': 20.0},
              safety={'synchronous_rolling': 'warn'})
    path = _write(tmp_path, sc)
    code, text = run(['plan', path, '--objective', 'fuel', '--arrive-by', _hours(40), '--json'])
    got = json.loads(text)
    assert code == 0 and got['late_h'] == 0.0
    legs = got['waypoints'][:-1]
    events = got['safety']['events']
    assert [e['waypoint'] for e in events] == list(range(len(legs)))
    for e, w in zip(events, legs):
        assert e['rule'] == 'warn' and e['phenomenon'] == 'synchronous_rolling'
        assert e['speed_kn'] == pytest.approx(w['speed_kn'], rel=1e-9)
        assert 14.0 < e['speed_kn'] < 16.0
        # The great circle is within 5° of the parallel, waves from 270°T everywhere.
        cos_alpha = math.cos(math.radians(e['encounter_deg']))
        assert cos_alpha < -math.cos(math.radians(5.0))
        assert e['encounter_period_s'] == pytest.approx(
            300.0 / (30.0 + e['speed_kn'] * cos_alpha), rel=1e-9)
        assert 'WARNING synchronous rolling may occur' in w['safety']
    # At full power (the time objective, 25 kn: T_E = 60 s) nothing warns.
    code, text = run(['plan', path, '--json'])
    assert code == 0 and json.loads(text)['safety']['events'] == []
    # The node's diagnostics: route_events of the same route, one note per leg.
    sce = objectives.with_objective(load_scenario(path), 'fuel', _hours(40), None)
    route = sce.plan()
    values = safety_report.diagnostic_values(
        safety_report.route_events(sce.sea(), route, sce.safety), sce.safety)
    assert values['safety_events'] == route.n_legs
    assert 'WARNING synchronous rolling' in values['safety_wp000']


def test_the_voyages_wave_period_is_the_forecasts_median_along_the_great_circle(tmp_path):
    """No ship.wave_period_s: Tp rising linearly 6 -> 12 s west to east gives its middle, 9 s."""
    import datetime as dt
    from ship_routing.files.forecast_writer import write_grib_waves
    lat = np.arange(46.0, 33.9, -1.0)
    lon = np.arange(310.0, 343.1, 1.0)            # 50°W .. 17°W: the route's box and more
    shape = (1, lat.size, lon.size)
    # Tp linear in longitude, 9 s at the route's middle meridian (33.5°W).
    tp = 9.0 + (lon - (360.0 - 33.5)) * (3.0 / 6.5)
    write_grib_waves(tmp_path / 'tp.grib2', lat, lon, [0],
                     {'hs': np.full(shape, 2.0), 'dir': np.full(shape, 270.0),
                      'tp': np.broadcast_to(tp, shape).copy()},
                     dt.datetime(2026, 1, 15, tzinfo=dt.timezone.utc))
    ship = dict(CUBE_SHIP, waves='stawave2')
    ship['calm_power_kw'] = [r for r in ship['calm_power_kw'] if r[0] >= 12.0]
    sc = dict(SCENARIO, sea={'waves': {'type': 'grib', 'path': 'tp.grib2'}})
    scenario = load_scenario(_write(tmp_path, sc, ship))
    # The great circle bows north of the chart's chord a little: the middle stays at 33.5°W.
    assert scenario.voyage.wave_period_s == pytest.approx(9.0, abs=0.02)
    assert scenario.ship.tp_s == scenario.voyage.wave_period_s
    assert any('ship.wave_period_s not given: 9' in n for n in scenario.notes)
    given = dict(sc, ship={'file': 'cube.yaml', 'wave_period_s': 11.0})
    assert load_scenario(_write(tmp_path, given, ship)).voyage.wave_period_s == 11.0
    uniform = dict(SCENARIO, sea={'waves': {'type': 'uniform', 'hs_m': 2.0, 'from_deg': 270.0,
                                            'period_s': 7.5}})
    assert load_scenario(_write(tmp_path, uniform, ship)).voyage.wave_period_s == 7.5
    no_period = dict(SCENARIO, sea={'waves': {'type': 'uniform', 'hs_m': 2.0,
                                              'from_deg': 270.0}})
    with pytest.raises(ValueError, match='ship.wave_period_s is required .* gives no period'):
        load_scenario(_write(tmp_path, no_period, ship))


def test_an_eta_window_slows_the_fastest_plan_to_the_earliest(tmp_path):
    """Calm cube law, 'time' at the MCR (24 h) in a window [30 h, 40 h]: V = d/30 h, c·d³/E²."""
    window = [_hours(30), _hours(40)]
    code, text = run(['plan', _write(tmp_path, dict(SCENARIO, eta_window=window)), '--json'])
    got = json.loads(text)
    assert code == 0 and got['objective'] == 'time'
    t = 30 * 3600.0
    d = nm_to_m(got['distance_nm'])
    assert got['travel_time_h'] == pytest.approx(30.0, rel=1e-7)
    assert got['fuel_t'] == pytest.approx(SFOC / 3.6e6 * C_KW * d ** 3 / t ** 2 / 1000.0,
                                          rel=1e-4)
    assert got['eta_window_utc'] == window and got['wait_h'] == 0.0
    assert got['arrive_by_utc'] == _hours(40) and got['late_h'] == 0.0
    # The same from the command line; --arrive-by replaces the window.
    code, text = run(['plan', _write(tmp_path), '--eta-window', *window, '--json'])
    assert json.loads(text)['travel_time_h'] == pytest.approx(30.0, rel=1e-7)
    code, text = run(['plan', _write(tmp_path, dict(SCENARIO, eta_window=window)),
                      '--arrive-by', _hours(40), '--json'])
    fast = json.loads(text)
    assert fast['eta_window_utc'] is None
    assert fast['travel_time_h'] == pytest.approx(d / kn_to_ms(25.0) / 3600.0, rel=1e-6)
    code, text = run(['plan', _write(tmp_path, dict(SCENARIO, eta_window=window))])
    assert 'ETA window            %s to %s' % tuple(window) in text


@pytest.mark.parametrize('change, match', [
    ({'eta_window': [_hours(30), _hours(40)], 'arrive_by': _hours(40)},
     'eta_window and arrive_by exclude each other'),
    ({'eta_window': [_hours(40), _hours(30)]}, 'eta_window earliest must not be after'),
    ({'eta_window': [_hours(30)]}, r'eta_window must be \[EARLIEST, LATEST\]'),
    ({'eta_window': ['2026-01-14T00:00:00Z', _hours(30)]},
     'eta_window earliest must not be before the departure'),
    ({'eta_window': [_hours(30), _hours(40)], 'ship': {'model': 'eq13'}},
     'eta_window needs a ship file'),
])
def test_bad_eta_windows_are_refused_naming_them(tmp_path, change, match):
    with pytest.raises(ValueError, match=match):
        load_scenario(_write(tmp_path, dict(SCENARIO, **change)))


def test_a_fuel_ensemble_reports_each_routes_rta_fuel_through_every_member(
        tmp_path, monkeypatch):
    """
    Two calm members, P ∝ V³, RTA 40 h: each route's schedule in each member burns SFOC·c·d³/T².

    ``--json``: per route ``fuels_t`` and ``lates_h`` per member, the fuel's
    mean, P90 and worst, lateness 0; the plan as published (d/T held on
    every leg) the same through both (``held_*``); the table shows the fuel
    columns, and the picture's title and legend say fuel, not travel time.
    """
    from ship_routing.files.forecast_writer import write_grib_waves
    import datetime
    lat = np.arange(45.0, 34.99, -0.5)
    lon = np.arange(-45.0, -21.99, 0.5)
    calm = np.zeros((1, lat.size, lon.size))
    ref = datetime.datetime(2026, 1, 15, tzinfo=datetime.timezone.utc)
    members = []
    for name in ('a', 'b'):
        members += ['--member', str(tmp_path / ('%s.grib2' % name))]
        write_grib_waves(members[-1], lat, lon, [0], {'hs': calm, 'dir': calm + 90.0,
                                                      'tp': calm + 10.0}, ref)
    path = _write(tmp_path, dict(SCENARIO, objective='fuel', arrive_by=_hours(40)))
    import matplotlib.figure
    texts = []
    save = matplotlib.figure.Figure.savefig

    def savefig(fig, *args, **kwargs):
        ax = fig.axes[0]
        texts.append((ax.get_title(), [t.get_text() for t in ax.get_legend().get_texts()]))
        return save(fig, *args, **kwargs)

    monkeypatch.setattr(matplotlib.figure.Figure, 'savefig', savefig)
    picture = tmp_path / 'ensemble.png'
    code, text = run(['ensemble', path, '--serial', '--json', '--plot', str(picture)] + members)
    assert code == 0, text
    got = json.loads(text)
    ((title, legend),) = texts
    assert title.endswith('route by least mean lateness, then mean fuel (t)'), title
    assert 'travel time' not in title and 'travel time' not in ' '.join(legend)
    assert any(t.startswith('recommended: ') and t.endswith('(least mean lateness, then mean '
                                                            'fuel (t))') for t in legend), legend
    assert got['voyage_objective'] == 'fuel'
    assert got['criterion'] == 'mean lateness, then mean fuel (t)'
    t = 40 * 3600.0
    d = nm_to_m(json.loads(run(['plan', path, '--json'])[1])['distance_nm'])
    fuel_t = SFOC / 3.6e6 * C_KW * (d / t) ** 3 * t / 1000.0
    assert [r['name'] for r in got['routes']] == ['a', 'b']
    for r in got['routes']:
        assert set(r['fuels_t']) == {'a', 'b'} and set(r['lates_h']) == {'a', 'b'}
        for m in ('a', 'b'):
            assert r['fuels_t'][m] == pytest.approx(fuel_t, rel=1e-4)
            assert r['lates_h'][m] == 0.0
        for key in ('fuel_mean_t', 'fuel_p90_t', 'fuel_worst_t'):
            assert r[key] == pytest.approx(fuel_t, rel=1e-4)
        assert r['late_worst_h'] == 0.0 and r['worst_h'] <= 40.0 * (1 + 1e-8)
        for m in ('a', 'b'):
            assert r['held_fuels_t'][m] == pytest.approx(fuel_t, rel=1e-4)
            assert r['held_times_h'][m] == pytest.approx(40.0, rel=1e-6)
            assert r['held_lates_h'][m] == 0.0 and r['legs_not_held'][m] == 0
        for key in ('held_fuel_mean_t', 'held_fuel_p90_t', 'held_fuel_worst_t'):
            assert r[key] == pytest.approx(fuel_t, rel=1e-4)
        assert r['held_late_worst_h'] == 0.0
        assert r['waits_h'] is None and r['held_waits_h'] is None      # no ETA window
    from ship_routing import batch_cli
    text = batch_cli.ensemble_text(got)
    assert 'fuel worst t' in text and 'late worst h' in text and 'lateness' in text
    assert 'held fuel worst t' in text and 'held late worst h' in text
    assert 'least mean lateness, then mean fuel (t) over the members' in text
