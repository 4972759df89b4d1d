# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The ``ship-routing`` command: nautical reports and stable JSON keys (SPEC §7)."""

import io
import json
import math
import subprocess
import sys

import numpy as np
import pytest
from ship_routing import cli
from ship_routing import units
from ship_routing.sea import hamilton_sea
from ship_routing.sea import motion
from test_independent_answers import dynamic_programme

RANTA = ['--from', '35', '140.5', '--to', '46.33333333333', '-124.5']


def run(argv):
    """Run the command in-process; return (exit code, stdout text)."""
    out = io.StringIO()
    code = cli.main(argv, out=out)
    return code, out.getvalue()


def test_sail_json_ranta_example():
    """SPEC §2.3: the great circle is 4113.3 n mi at 047.6° on the navigator's sphere."""
    code, text = run(['sail'] + RANTA + ['--json'])
    assert code == 0
    got = json.loads(text)
    assert set(got) >= {'great_circle_nm', 'initial_heading_deg', 'rhumb_nm',
                        'rhumb_course_deg', 'composite_nm', 'composite_course_deg'}
    assert got['great_circle_nm'] == pytest.approx(4113.3, abs=0.05)
    assert got['initial_heading_deg'] == pytest.approx(47.6, abs=0.05)
    # The composite lies between the great circle and the rhumb line.
    assert got['great_circle_nm'] < got['composite_nm'] < got['rhumb_nm']


def test_sail_table_and_wgs84_differ():
    """The table names the sailings; WGS84 gives a different, plausible distance."""
    code, text = run(['sail'] + RANTA)
    assert code == 0 and 'great circle' in text and '4113.3' in text and '047.6' in text
    _, wgs = run(['sail'] + RANTA + ['--json', '--earth', 'wgs84'])
    nm = json.loads(wgs)['great_circle_nm']
    assert 4113.3 + 5.0 < nm < 4113.3 * 1.01


def test_sail_rejects_a_latitude_out_of_range(capsys):
    """A latitude beyond 90° is refused with the option and value named."""
    code, _ = run(['sail', '--from', '95', '0', '--to', '0', '0'])
    assert code == 2
    err = capsys.readouterr().err
    assert '--from' in err and '95' in err


def test_fales_json_matches_the_closed_form():
    """SPEC §2.2 with one band 0..D: V1 = V + (D/2)·sin θ after the correction."""
    code, text = run(['fales', '--speed-kn', '15', '--perpendicular-nm', '30',
                      '--along-nm', '200', '--axis-drift-kn', '3', '--json'])
    assert code == 0
    got = json.loads(text)
    assert set(got) >= {'join_distance_nm', 'theta_deg', 'v1_kn', 'v2_kn',
                        'course_offset_deg', 'time_h', 'direct_time_h', 'joins_axis'}
    assert got['v2_kn'] == pytest.approx(18.0, rel=1e-12)
    assert got['joins_axis'] is True
    # The reported x and θ satisfy x = a·V1/(V2² − V1²)^½ and θ = arctan(x/a) exactly.
    v1, v2 = got['v1_kn'], got['v2_kn']
    assert got['join_distance_nm'] == pytest.approx(30.0 * v1 / math.sqrt(v2**2 - v1**2),
                                                    rel=1e-9)
    assert math.radians(got['theta_deg']) == pytest.approx(
        math.atan(got['join_distance_nm'] / 30.0), rel=1e-12)
    assert got['course_offset_deg'] == pytest.approx(90.0 - got['theta_deg'], abs=1e-9)
    # Joining pays: T = (a² + x²)^½/V1 + (y − x)/V2 beats the direct course.
    x = got['join_distance_nm']
    assert got['time_h'] == pytest.approx(math.hypot(30.0, x) / v1 + (200.0 - x) / v2,
                                          rel=1e-9)
    assert got['time_h'] < got['direct_time_h']


def test_fales_foul_current_at_ship_speed_is_refused(capsys):
    """A foul current as fast as the ship is an error naming the drift."""
    code, _ = run(['fales', '--speed-kn', '10', '--perpendicular-nm', '30',
                   '--along-nm', '200', '--axis-drift-kn', '-10', '--foul'])
    assert code == 2
    assert 'drift' in capsys.readouterr().err


def test_bad_band_syntax_is_a_usage_error():
    """--band wants DRIFT_KN:WIDTH_NM; argparse exits 2 naming the option."""
    proc = subprocess.run([sys.executable, '-m', 'ship_routing.cli', 'fales',
                           '--speed-kn', '15', '--perpendicular-nm', '30', '--along-nm',
                           '200', '--axis-drift-kn', '3', '--band', 'x'],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert '--band' in proc.stderr


def test_hamilton_case2_calm_sea_is_the_great_circle():
    """SPEC §5 at Hmax = 0, Case 2: 18 kn everywhere, T = 4800/18 h on the great circle."""
    code, text = run(['hamilton', '--case', '2', '--hmax', '0', '--json'])
    assert code == 0
    (row,) = json.loads(text)
    assert set(row) == {'case', 'hmax_ft', 'great_circle_time_h', 'min_time_h',
                        'time_saved_h', 'max_displacement_nm', 'sweeps', 'solve_ms',
                        'converged'}
    assert row['case'] == 2 and row['hmax_ft'] == 0.0
    assert row['great_circle_time_h'] == pytest.approx(4800.0 / 18.0, rel=1e-12)
    assert row['min_time_h'] == pytest.approx(4800.0 / 18.0, rel=1e-12)
    assert abs(row['max_displacement_nm']) < 1e-3
    assert row['converged'] is True


def test_hamilton_heavy_seas_route_south_and_save_time(tmp_path):
    """At Hmax = 20 ft the route leaves the head seas north of W3 for the south."""
    png = tmp_path / 'route.png'
    code, text = run(['hamilton', '--case', '2', '--hmax', '20', '--json', '--plot', str(png)])
    assert code == 0
    (row,) = json.loads(text)
    assert row['converged'] is True
    # Expected values computed here: the great circle y = 0 by a dense quadrature of 1/V
    # (the fast planner reports sailed legs, to 1e-6), the least time and the displacement
    # by test_independent_answers' dynamic programme over 2 and 4 n mi offsets.
    sea = motion.Sea(hamilton_sea.benchmark_ship(2), waves=hamilton_sea.HamiltonSea(20.0))
    x = np.linspace(0.0, hamilton_sea.GOAL_XY[0], 480001)
    psi = 1.0 / sea.made_good(x, np.zeros_like(x), 0.0).ground_speed
    great_circle_h = units.s_to_h(float(np.sum(0.5 * (psi[1:] + psi[:-1]) * np.diff(x))))
    assert row['great_circle_time_h'] == pytest.approx(great_circle_h, rel=2e-6)
    assert great_circle_h == pytest.approx(415.38, abs=0.01)
    t_fine, eta_fine = dynamic_programme(sea, 2.0)
    t_coarse, _ = dynamic_programme(sea, 4.0)
    fine_h, resolution_h = units.s_to_h(t_fine), units.s_to_h(abs(t_coarse - t_fine))
    assert resolution_h < 0.03
    # Not worse than the grid's best; not better by more than the grid can miss (271.39 h).
    assert fine_h - resolution_h <= row['min_time_h'] <= fine_h * (1.0 + 1e-9)
    assert row['time_saved_h'] == pytest.approx(great_circle_h - fine_h, abs=resolution_h)
    assert row['min_time_h'] == pytest.approx(
        row['great_circle_time_h'] - row['time_saved_h'], rel=1e-12)
    # South of the great circle (following seas) as far as the programme goes (−336 n mi).
    dp_max_nm = units.m_to_nm(eta_fine[np.argmax(np.abs(eta_fine))])
    assert row['max_displacement_nm'] == pytest.approx(dp_max_nm, abs=8.0)
    assert png.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
