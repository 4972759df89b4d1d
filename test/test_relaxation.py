# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Hamilton's relaxation (SPEC §2.1) against the closed forms of SPEC §4."""

import numpy as np
import pytest

from ship_routing import units
from ship_routing.sea import hamilton_sea
from ship_routing.sea import motion
from ship_routing.sea import reference_problems as rp
from ship_routing.sea import speed_models
from ship_routing.solve import relaxation as rx
from ship_routing.solve import track as trk


def solve(number, n_legs, **kwargs):
    pb = rp.problem(number)
    kwargs.setdefault('tol_m', 1e-8)
    route = rx.relax(pb.medium, pb.start_xy, pb.goal_xy, case=pb.case, n_legs=n_legs, **kwargs)
    return pb, route


def test_problem1_uniform_is_the_great_circle():
    pb, route = solve(1, 10)
    assert route.success and route.converged
    assert route.offset_m == pytest.approx(np.zeros(11), abs=1e-6)
    assert route.travel_time_s == pytest.approx(5.0, rel=1e-12)
    assert route.great_circle_time_s == pytest.approx(5.0, rel=1e-12)
    assert route.distance_m == pytest.approx(5.0)
    assert set(route.starts) == {'great_circle', 'port', 'starboard'}
    assert all(t == pytest.approx(5.0) for t in route.starts.values())


@pytest.mark.parametrize('case', [1, 2])
def test_problem2_linear_speed_circular_arc(case):
    pb = rp.problem(2)
    route = rx.relax(pb.medium, pb.start_xy, pb.goal_xy, case=case, n_legs=100, tol_m=1e-8)
    assert route.converged
    assert route.travel_time_s == pytest.approx(2.88727, rel=5e-4)
    assert route.travel_time_s < route.great_circle_time_s
    # The track is the arc centred on the line V = 0 (x_c = 2, r = sqrt 5).
    xc, radius = pb.extra['centre_x'], pb.extra['radius']
    x, y = route.xy.T
    assert np.hypot(x - xc, y) == pytest.approx(np.full_like(x, radius), abs=1e-3 * radius)
    assert route.max_displacement_m == pytest.approx(radius - 1.0, rel=1e-3)


def test_problem3_uniform_current_returns_to_the_straight_line():
    pb = rp.problem(3)
    st = trk.make_stations(pb.start_xy, pb.goal_xy, n_legs=20)
    bump = 0.3 * np.sin(np.pi * st.xi / st.frame.length_m)
    route = rx.relax(pb.medium, pb.start_xy, pb.goal_xy, case=2, n_legs=20, tol_m=1e-9,
                     initial=bump, restarts=False)
    assert route.converged and set(route.starts) == {'initial'}
    assert np.max(np.abs(route.offset_m)) < 1e-6
    assert route.travel_time_s == pytest.approx(pb.exact_time_s, rel=1e-6)
    # Steer to windward of the track: the current sets north, so the heading is south of east.
    assert route.heading == pytest.approx(np.full(21, np.arcsin(-0.4)), abs=1e-6)
    assert route.course == pytest.approx(np.zeros(21), abs=1e-6)


def test_problem4_linear_shear_zermelo():
    pb, route = solve(4, 40)
    assert route.converged
    assert route.travel_time_s == pytest.approx(3.57067, rel=1e-3)
    assert route.max_displacement_m > 0.0  # into the fair current (u = s·y > 0)
    # V·sec(theta) + s·y is constant along the path (theta the heading steered).
    y_mid = 0.5 * (route.xy[1:, 1] + route.xy[:-1, 1])
    invariant = 1.0 / np.cos(route.heading[:-1]) + 0.5 * y_mid
    assert np.ptp(invariant) < 2e-3 * np.mean(invariant)
    # tan(theta) falls linearly in time at the rate s.
    t_mid = 0.5 * (route.eta_s[1:] + route.eta_s[:-1])
    slope = np.polyfit(t_mid, np.tan(route.heading[:-1]), 1)[0]
    assert slope == pytest.approx(-0.5, rel=1e-2)


def test_problem5_refraction_join_point():
    pb, route = solve(5, 200, restarts=False, tol_m=1e-7)
    assert route.converged
    x, y = route.xy.T
    off_band = y > 1.5 * pb.extra['half_width']
    fit = np.polyfit(x[off_band], y[off_band], 1)
    join = -fit[1] / fit[0]
    assert join == pytest.approx(pb.extra['join_x'], rel=1e-2)
    # sin(theta) = V1/V2: the approach makes 30 degrees with PB.
    assert np.degrees(np.arctan(-1.0 / fit[0])) == pytest.approx(30.0, abs=0.5)


def test_orderings_converge_to_the_same_track():
    kwargs = {'n_legs': 16, 'tol_m': 1e-11, 'restarts': False}
    _, red_black = solve(4, ordering='red-black', **kwargs)
    _, lexicographic = solve(4, ordering='lexicographic', omega=1.0, **kwargs)
    assert red_black.converged and lexicographic.converged
    assert red_black.method == 'relaxation/red-black'
    assert lexicographic.offset_m == pytest.approx(red_black.offset_m, abs=1e-8)


def test_converged_track_solves_the_discrete_equations():
    pb, route = solve(4, 20, tol_m=1e-11, restarts=False)
    st = trk.make_stations(pb.start_xy, pb.goal_xy, n_legs=20)
    r, ok = rx.residual(pb.medium, st, route.offset_m, 2)
    assert np.all(ok) and np.max(np.abs(r)) < 1e-9
    # ... and the great circle does not.
    r0, _ = rx.residual(pb.medium, st, np.zeros(21), 2)
    assert np.max(np.abs(r0)) > 1e-3


def test_guards_do_not_move_the_fixed_point():
    _, guarded = solve(2, 30, tol_m=1e-11, restarts=False)
    _, thesis = solve(2, 30, tol_m=1e-11, restarts=False, guards=False, omega=1.5,
                      max_sweeps=5000)
    assert thesis.converged
    assert thesis.offset_m == pytest.approx(guarded.offset_m, abs=1e-8)


def test_route_arrays_have_the_documented_shapes():
    _, route = solve(4, 12)
    n = 12
    assert route.xy.shape == (n + 1, 2)
    for name in ('along_m', 'offset_m', 'eta_s', 'heading', 'course'):
        assert getattr(route, name).shape == (n + 1,), name
    assert route.ground_speed_ms.shape == (n,)
    assert route.eta_s[0] == 0.0 and route.eta_s[-1] == route.travel_time_s
    assert route.heading[-1] == route.heading[-2] and route.course[-1] == route.course[-2]
    assert route.xy[0] == pytest.approx([0.0, 0.0]) and route.xy[-1] == pytest.approx([4.0, 0.0])
    assert route.sweeps == sum(route.start_sweeps.values())
    assert route.residuals.shape == (route.start_sweeps[min(route.starts,
                                                            key=route.starts.get)],)
    assert route['case'] == 2 and route.n_legs == n
    assert route.to_dict()['travel_time_s'] == route.travel_time_s


def test_sweep_limit_reports_not_converged():
    _, route = solve(2, 40, max_sweeps=3, restarts=False)
    assert not route.converged and not route.success and route.feasible
    assert route.sweeps == 3 and 'max_sweeps=3' in route.message
    assert np.isfinite(route.travel_time_s)


def test_update_into_infeasible_water_is_refused_not_nan():
    # V = y with stations spaced so widely that the first update overshoots below y = 0.
    medium = rp.linear_speed_medium(1.0)
    route = rx.relax(medium, (0.0, 0.05), (40.0, 0.05), case=1, n_legs=4, tol_m=1e-6,
                     max_sweeps=20, restarts=False, guards=False, omega=1.0)
    assert not np.any(np.isnan(route.offset_m)) and not np.isnan(route.travel_time_s)
    assert np.all(route.xy[:, 1] > 0.0)
    assert 'station' in route.message


@pytest.mark.parametrize('kwargs, name', [
    ({'case': 3}, 'case'), ({'case': True}, 'case'), ({'tol_m': 0.0}, 'tol_m'),
    ({'tol_m': -1.0}, 'tol_m'), ({'max_sweeps': 0}, 'max_sweeps'),
    ({'spacing_m': -5.0}, 'spacing_m'), ({'n_legs': 1}, 'n_legs'),
    ({'ordering': 'random'}, 'ordering'), ({'omega': 2.0}, 'omega'),
    ({'initial': np.ones(5)}, 'initial'), ({'initial': np.ones(11)}, 'initial'),
    ({'fd_step': 0.0}, 'fd_step'), ({'restart_amplitude_m': -1.0}, 'restart_amplitude_m'),
    ({'departure_time_s': np.inf}, 'departure_time_s'),
])
def test_bad_input_raises_naming_the_parameter(kwargs, name):
    kwargs.setdefault('n_legs', 10)
    with pytest.raises(ValueError, match=name):
        rx.relax(rp.uniform_medium(1.0), (0.0, 0.0), (1.0, 0.0), **kwargs)


@pytest.mark.parametrize('start, goal, name', [
    ((0.0, 0.0), (0.0, 0.0), 'goal_xy'), ((np.nan, 0.0), (1.0, 0.0), 'start_xy')])
def test_bad_end_points_raise(start, goal, name):
    with pytest.raises(ValueError, match=name):
        rx.relax(rp.uniform_medium(1.0), start, goal, n_legs=10)


def test_a_medium_error_propagates():
    class Boxed:
        def made_good(self, x, y, track, t=0.0):
            if np.any(np.abs(np.asarray(y)) > 0.5):
                raise ValueError('y outside the grid')
            return rp.linear_speed_medium(1.0).made_good(x, np.asarray(y) + 1.0, track, t)

    with pytest.raises(ValueError, match='outside the grid'):
        rx.relax(Boxed(), (0.0, 0.0), (4.0, 0.0), case=1, n_legs=10, tol_m=1e-6)


def test_hamilton_sea_case2_goes_south_into_following_seas():
    sea = motion.Sea(speed_models.ContinuousWaveModel.named('eq13'),
                     waves=hamilton_sea.HamiltonSea(20.0))
    route = rx.relax(sea, hamilton_sea.START_XY, hamilton_sea.GOAL_XY, case=2,
                     spacing_m=hamilton_sea.SPACING_M, restarts=False)
    assert route.success and route.n_legs == 80
    # Great circle: head seas, V = 18 − 0.45·H along the centre (heights fall off
    # outside it), so at least 4800/18 h and well below the all-head 4800/9 h.
    assert units.h_to_s(4800.0 / 18.0) < route.great_circle_time_s < units.h_to_s(4800.0 / 9.0)
    assert route.travel_time_s < 0.7 * route.great_circle_time_s
    assert route.travel_time_s > units.h_to_s(4800.0 / 18.0)
    # South of W3 (following seas), out to about where the wedge of waves ends (20/0.06 n mi).
    assert units.m_to_nm(route.max_displacement_m) == pytest.approx(-1.0 - 20.0 / 0.06, abs=15.0)
