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
    ({'ordering': 'random'}, 'ordering'), ({'omega': 2.0}, 'omega'), ({'omega': 0.0}, 'omega'),
    ({'initial': np.ones(5)}, 'initial'), ({'initial': np.ones(11)}, 'initial'),
    ({'fd_step': 0.0}, 'fd_step'), ({'restart_amplitude_m': -1.0}, 'restart_amplitude_m'),
    ({'departure_time_s': np.inf}, 'departure_time_s'),
])
def test_bad_input_raises_naming_the_parameter(kwargs, name):
    kwargs.setdefault('n_legs', 10)
    with pytest.raises(ValueError, match='^%s must ' % name):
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


# --- mutation survivors (issue #11): messages, options, times, guards, one sweep by hand ---

class TimeShear:
    """
    ``V = V0·(1 + t/T1)·(1 + b·y·(1 + t/T0))`` (m/s), no current: a gradient growing in time.

    Uniform along x, isotropic (Case 1 = Case 2); the track bends towards +y,
    and the more so the later a station is sailed.
    """

    V0, B, T0, T1 = 1.0, 0.1, 4.0, 20.0

    def speed(self, y, t):
        # (the factor 1 + t/T1 leaves ψ_y/ψ alone but makes the great circle's time depend
        # on the departure)
        return self.V0 * (1.0 + t / self.T1) * (1.0 + self.B * y * (1.0 + t / self.T0))

    def made_good(self, x, y, track, t=0.0):
        x, y, track, t = np.broadcast_arrays(*(np.asarray(a, dtype=float)
                                               for a in (x, y, track, t)))
        return rp.ZermeloMedium(lambda xx, yy: self.speed(yy, t)).made_good(x, y, track)


def sinus_heading_medium(b, c):
    """
    Return ``V = 1 + b·y + c·(1 + 2y)·sin φ`` (m/s), φ the chart course (anisotropic).

    Along the chord (φ = 0) V = 1 + b·y; along a track V_y depends on φ too.
    """
    return rp.HeadingSpeedMedium(lambda x, y, h: 1.0 + b * y + c * (1.0 + 2.0 * y) * np.sin(h))


def red_black_sweep(eta, omega):
    """Return one red-black SOR sweep η_i ← η_i + ω(avg − η_i) (a uniform sea: no correction)."""
    eta = np.array(eta, dtype=float)
    n = eta.size - 1
    for start in (1, 2):
        i = np.arange(start, n, 2)
        eta[i] += omega * (0.5 * (eta[i + 1] + eta[i - 1]) - eta[i])
    return eta


def test_one_sweep_in_a_uniform_sea_is_sor_on_the_laplacian():
    """Uniform sea: the correction is 0, so a sweep is SOR of (η_{i+1} + η_{i−1})/2, by hand."""
    eta0 = np.array([0.0, 0.3, -0.2, 0.5, 0.1, -0.4, 0.2, 0.0])
    for ordering in ('red-black', 'lexicographic'):
        route = rx.relax(rp.uniform_medium(1.0), (0.0, 0.0), (7.0, 0.0), n_legs=7,
                         initial=eta0, max_sweeps=1, restarts=False, omega=1.2,
                         ordering=ordering, tol_m=1e-9)
        if ordering == 'red-black':
            expected = red_black_sweep(eta0, 1.2)
        else:
            expected = eta0.copy()
            for i in range(1, 7):
                expected[i] += 1.2 * (0.5 * (expected[i + 1] + expected[i - 1]) - expected[i])
        assert route.offset_m == pytest.approx(expected, abs=1e-12), ordering
        assert route.residuals == pytest.approx([np.max(np.abs(expected - eta0))], rel=1e-12)
        assert route.options['final_omega'] == 1.2 and route.sweeps == 1


def test_two_legs_converge_with_one_interior_station():
    """N = 2: the even half-sweep is empty (its change is 0, not a sentinel)."""
    route = rx.relax(rp.uniform_medium(1.0), (0.0, 0.0), (2.0, 0.0), n_legs=2, tol_m=1e-9,
                     initial=np.array([0.5]), restarts=False, omega=1.0)
    assert route.converged and route.sweeps == 2
    assert route.offset_m == pytest.approx(np.zeros(3), abs=0.0)


def test_steps_are_clipped_to_one_spacing():
    """ψ = 1 − y/2 is linear in y (ψ_yy = 0: no stiffness scaling): a step of 4 D is cut to D."""
    medium = rp.ZermeloMedium(
        lambda x, y: 1.0 / np.maximum(1.0 - 0.5 * np.asarray(y), 1e-300))
    for ordering in ('red-black', 'lexicographic'):
        route = rx.relax(medium, (0.0, 0.0), (32.0, 0.0), case=1, n_legs=4, max_sweeps=1,
                         restarts=False, omega=1.0, ordering=ordering)
        assert route.offset_m == pytest.approx([0.0, 8.0, 8.0, 8.0, 0.0], abs=1e-12), ordering


def test_rejected_updates_are_named_with_their_reason():
    """Both reasons, the station's place, the first three and a count of the rest."""
    linear = rp.linear_speed_medium(1.0)
    kept = 'stencil in infeasible water or non-positive denominator, kept its value'

    def rejected(deep, ordering='red-black'):
        initial = np.zeros(9)
        initial[deep] = -2.0
        return rx.relax(linear, (0.0, 1.0), (8.0, 1.0), case=1, n_legs=8, tol_m=1e-6,
                        max_sweeps=1, restarts=False, initial=initial, ordering=ordering)

    route = rejected([2, 4, 5])
    listed = ', '.join('station %d at (%d, -1) m: %s' % (i, i, kept) for i in (2, 4, 5))
    assert '; updates kept their old value at %s;' % listed in route.message
    assert ' more;' not in route.message
    route = rejected([1, 2, 3, 6], ordering='lexicographic')
    listed = ', '.join('station %d at (%d, -1) m: %s' % (i, i, kept) for i in (1, 2, 3))
    assert '; updates kept their old value at %s and 1 more;' % listed in route.message
    route = rejected(range(1, 8))
    assert '%s and 4 more; infeasible leg from station 0 (0, 1) m to station 1 (1, -1) m ' \
           'and 7 more legs' % kept in route.message
    assert route.message.endswith(' and 7 more legs')

    # V = y below y = 1.2, not navigable above: the first sweep overshoots every station
    # into the closed water, the second puts each back where it was and says so.
    capped = rp.ZermeloMedium(lambda x, y: np.where(np.asarray(y) < 1.2, y, np.nan))
    route = rx.relax(capped, (0.0, 1.0), (4.0, 1.0), case=1, n_legs=4, tol_m=1e-6,
                     max_sweeps=2, restarts=False, guards=False, omega=1.0)
    assert route.offset_m == pytest.approx(np.zeros(5), abs=0.0)
    back = 'update into infeasible water, returned to its last feasible value'
    listed = ', '.join('station %d at (%d, 1) m: %s' % (i, i, back) for i in (1, 2, 3))
    assert route.message.endswith('; updates kept their old value at %s' % listed)


def test_one_infeasible_leg_is_named_alone():
    """A leg whose midpoint is closed between two open stations: no 'more legs'."""
    medium = rp.ZermeloMedium(lambda x, y: np.where(
        (np.abs(np.asarray(x) - 0.5) < 0.1) & (np.asarray(y) > 1.1), np.nan, 1.0))
    route = rx.relax(medium, (0.0, 1.0), (4.0, 1.0), case=1, n_legs=4, max_sweeps=1,
                     restarts=False, initial=np.array([0.6, 0.6, 0.6]), omega=1.0)
    assert not route.feasible
    x1, y1 = route.xy[1]
    assert route.message.endswith('; infeasible leg from station 0 (0, 1) m to station 1 '
                                  '(%.6g, %.6g) m' % (x1, y1))


def test_messages_and_options_in_full():
    """The converged and the not-converged message word for word; every option recorded."""
    route = rx.relax(rp.uniform_medium(1.0), (0.0, 0.0), (4.0, 0.0), n_legs=60,
                     tol_m=1e-6, restarts=False)
    sweeps = route.start_sweeps['great_circle']
    assert route.message == ('converged in %d sweeps from the great_circle start (largest '
                             '|delta eta| %.3g m < tol_m %.3g m)'
                             % (sweeps, route.residuals[-1], 1e-6))
    assert route.options == {
        'tol_m': 1e-6, 'max_sweeps': 600, 'ordering': 'red-black',
        'omega': pytest.approx(2.0 / (1.0 + np.sin(np.pi / 60))),
        'final_omega': pytest.approx(2.0 / (1.0 + np.sin(np.pi / 60))),
        'fd_step': trk.DEFAULT_FD_STEP, 'fd_slope_step': trk.DEFAULT_FD_SLOPE_STEP,
        'restarts': False, 'guards': True}
    assert rx.optimal_omega(60) == pytest.approx(2.0 / (1.0 + np.sin(np.pi / 60)), rel=1e-15)
    assert route.departure_time_s == 0.0 and route.spacing_m == pytest.approx(4.0 / 60)
    _, route = solve(2, 40, max_sweeps=3, restarts=False, fd_step=0.05, fd_slope_step=0.02,
                     guards=False, omega=1.5, ordering='lexicographic')
    assert route.message == ('did not converge in max_sweeps=3 sweeps from the great_circle '
                             'start (largest |delta eta| %.3g m, tol_m %.3g m)'
                             % (route.residuals[2], 1e-8))
    assert route.residuals[2] != route.residuals[1]
    assert route.options == {'tol_m': 1e-8, 'max_sweeps': 3, 'ordering': 'lexicographic',
                             'omega': 1.5, 'final_omega': 1.5, 'fd_step': 0.05,
                             'fd_slope_step': 0.02, 'restarts': False, 'guards': False}


def test_the_safeguard_halves_omega_minus_one_after_two_windows():
    """A sweep that cannot settle (changes of 1.01 m for ever): ω − 1 halves at sweeps 8, 16."""
    capped = rp.ZermeloMedium(lambda x, y: np.where(np.asarray(y) < 1.2, y, np.nan))
    finals = []
    for sweeps in (7, 8, 15, 16):
        route = rx.relax(capped, (0.0, 1.0), (4.0, 1.0), case=1, n_legs=4, tol_m=1e-6,
                         max_sweeps=sweeps, restarts=False, guards=False, omega=1.5)
        assert np.min(route.residuals) > 0.5      # window = max(4, N/2) = 4 sweeps
        finals.append(route.options['final_omega'])
    assert finals == [1.5, 1.25, 1.25, 1.125]


def test_restarts_start_port_and_starboard_of_the_answer():
    """V = 1 + y, closed below y = −0.5: only the starboard (−y) restart starts in closed water."""
    medium = rp.ZermeloMedium(lambda x, y: 1.0 + np.asarray(y))
    route = rx.relax(medium, (0.0, 0.0), (4.0, 0.0), case=1, n_legs=8, tol_m=1e-6,
                     max_sweeps=2, restart_amplitude_m=3.0, guards=False, omega=1.0)
    assert np.isfinite(route.starts['port']) and np.isfinite(route.starts['great_circle'])
    assert route.starts['starboard'] == np.inf
    assert route.options['restarts'] is True
    route = rx.relax(medium, (0.0, 0.0), (4.0, 0.0), case=1, n_legs=8, tol_m=1e-6,
                     max_sweeps=2, guards=False, omega=1.0)
    assert np.all(np.isfinite(list(route.starts.values())))   # default amplitude: small


def test_a_changing_sea_is_judged_at_each_station_eta():
    """
    The fixed point solves eq. 8 with every station judged at departure + its ETA.

    The ETAs come from the returned track by the midpoint rule (SPEC §3.1,
    ``evaluate_track``); judged at the departure alone, the same track is far off.
    """
    sea = TimeShear()
    departure = 2.0
    route = rx.relax(sea, (0.0, 0.0), (4.0, 0.0), case=1, n_legs=16, tol_m=1e-10,
                     restarts=False, departure_time_s=departure)
    assert route.converged and route.departure_time_s == departure
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=16)
    ev = trk.evaluate_track(sea, st, route.offset_m, 1, departure, time_tol_s=1e-13)
    # (the route's own ETAs are converged to evaluate_track's default 1e-3 s)
    assert route.travel_time_s == pytest.approx(ev.travel_time_s, abs=1e-3)
    assert route.eta_s == pytest.approx(ev.eta_s, abs=1e-3)
    r, ok = rx.residual(sea, st, route.offset_m, 1, t=departure + ev.eta_s)
    assert np.all(ok) and np.max(np.abs(r)) < 1e-8
    r_dep, _ = rx.residual(sea, st, route.offset_m, 1, t=departure)
    assert np.max(np.abs(r_dep)) > 1e-4
    # The great circle is priced from the departure too.
    gc = trk.evaluate_track(sea, st, np.zeros(17), 1, departure).travel_time_s
    assert route.great_circle_time_s == pytest.approx(gc, abs=1e-3)
    assert gc < trk.evaluate_track(sea, st, np.zeros(17), 1).travel_time_s - 0.1


def test_residual_and_station_targets_closed_form():
    """
    Eq. 8 in the time-shear sea: target = avg + (1 + p̂²)·(D²/2)·b·s/(1 + b·η·s), s = 1 + t/T0.

    ψ = 1/V, so −ψ_y/ψ = b·s/(1 + b·η·s); central differences of step
    0.1·D are exact to O((b·s·h)²) (3e-4 relative here).  Per-station times, the
    default t = 0, zeros at infeasible stations.
    """
    sea = TimeShear()
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=8)
    eta = 0.3 * np.sin(np.pi * st.xi / 4.0) + 0.05 * np.cos(3.0 * st.xi)
    eta[0] = eta[-1] = 0.0
    t = np.linspace(1.0, 9.0, 9)
    d = st.spacing_m
    idx = np.arange(1, 8)
    avg = 0.5 * (eta[idx + 1] + eta[idx - 1])
    p = (eta[idx + 1] - eta[idx - 1]) / (2.0 * d)

    def closed(times):
        s = 1.0 + times / sea.T0
        return (1.0 + p * p) * 0.5 * d * d * sea.B * s / (1.0 + sea.B * eta[idx] * s)

    steps = trk.FiniteDifferenceSteps.for_spacing(d)
    for case in (1, 2):
        target, ok, slope, _ = rx.station_targets(sea, st, eta, idx, case, steps, t[idx])
        assert np.all(ok) and slope == pytest.approx(p, rel=1e-14)
        assert target - avg == pytest.approx(closed(t[idx]), rel=1e-3)
        target0, _, _, _ = rx.station_targets(sea, st, eta, idx, case, steps)
        assert target0 - avg == pytest.approx(closed(0.0), rel=1e-3)
        r, ok = rx.residual(sea, st, eta, case, t=t)
        assert r.shape == (7,) and r + eta[idx] - avg == pytest.approx(closed(t[idx]), rel=1e-3)
        r0, _ = rx.residual(sea, st, eta, case)
        assert r0 + eta[idx] - avg == pytest.approx(closed(0.0), rel=1e-3)
    # An infeasible station: r = 0 there (not NaN, not a stand-in), ok False.
    four = trk.make_stations((0.0, 1.0), (4.0, 1.0), n_legs=4)
    r, ok = rx.residual(rp.linear_speed_medium(1.0), four, np.array([0.0, 0.0, -2.0, 0.0, 0.0]),
                        1)
    assert list(ok) == [True, False, True] and r[1] == 0.0


def test_case1_is_judged_along_the_chord_case2_along_the_track():
    """
    Case 1 sees the chord's speed (c drops out), Case 2 does not.

    Case 1 target, closed form: avg + (1 + p̂²)·(D²/2)·b/(1 + b·η).  (V = 1 + b·y +
    c·(1 + 2y)·sin φ: along the track ψ_y/ψ depends on φ, so the case shows.)
    """
    sea = sinus_heading_medium(0.2, 0.3)
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=8)
    eta = 0.2 * np.sin(np.pi * st.xi / 4.0)
    idx = np.arange(1, 8)
    d = st.spacing_m
    avg = 0.5 * (eta[idx + 1] + eta[idx - 1])
    p = (eta[idx + 1] - eta[idx - 1]) / (2.0 * d)
    steps = trk.FiniteDifferenceSteps.for_spacing(d)
    target1 = rx.station_targets(sea, st, eta, idx, 1, steps)[0]
    assert target1 - avg == pytest.approx((1 + p * p) * 0.5 * d * d * 0.2 / (1 + 0.2 * eta[idx]),
                                          rel=1e-3)
    target2 = rx.station_targets(sea, st, eta, idx, 2, steps)[0]
    assert np.max(np.abs(target2 - target1)) > 1e-3 * d
    # The relaxation solves the equations of the case asked for, in either ordering.
    for ordering in ('red-black', 'lexicographic'):
        for case in (1, 2):
            route = rx.relax(sea, (0.0, 0.0), (4.0, 0.0), case=case, n_legs=8, tol_m=1e-11,
                             restarts=False, ordering=ordering, max_sweeps=3000)
            assert route.converged
            r, _ = rx.residual(sea, st, route.offset_m, case)
            other, _ = rx.residual(sea, st, route.offset_m, 3 - case)
            assert np.max(np.abs(r)) < 1e-9 and np.max(np.abs(other)) > 1e-4, (ordering, case)
            assert route.travel_time_s == pytest.approx(
                trk.evaluate_track(sea, st, route.offset_m, case).travel_time_s, rel=1e-14)
            assert route.great_circle_time_s == pytest.approx(
                trk.evaluate_track(sea, st, np.zeros(9), case).travel_time_s, rel=1e-14)


def test_finite_difference_steps_are_the_ones_asked_for():
    """A coarse slope step moves Case 2's fixed point: it solves the equations of its own steps."""
    sea = sinus_heading_medium(0.2, 0.3)
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=8)
    route = rx.relax(sea, (0.0, 0.0), (4.0, 0.0), case=2, n_legs=8, tol_m=1e-11,
                     restarts=False, fd_step=0.3, fd_slope_step=0.5, max_sweeps=3000)
    own = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m, 0.3, 0.5)
    r, _ = rx.residual(sea, st, route.offset_m, 2, steps=own)
    default, _ = rx.residual(sea, st, route.offset_m, 2)
    assert np.max(np.abs(r)) < 1e-9 and np.max(np.abs(default)) > 1e-6


def test_update_correction_closed_forms_and_refusals():
    """Eq. 8 / eq. 10 from given derivatives; zeros (never stand-ins) where refused."""
    from types import SimpleNamespace

    def der(**kw):
        base = {'psi': 2.0, 'psi_x': 0.3, 'psi_y': -0.5, 'psi_p': 0.1, 'psi_px': 0.2,
                'psi_py': -0.4, 'psi_pp': 0.7, 'psi_yy': 1.5, 'feasible': True,
                'centre_feasible': True}
        base.update(kw)
        return SimpleNamespace(**{k: np.atleast_1d(np.asarray(v)) for k, v in base.items()})

    p, d = 0.5, 3.0
    q = 1.0 + p * p
    corr, ok, stiff = rx.update_correction(der(), p, d, 1)
    assert ok[0] and corr[0] == pytest.approx((0.3 * p + 0.5) * q * 4.5 / 2.0, rel=1e-14)
    assert stiff[0] == pytest.approx(1.5 * q * 4.5 / 2.0, rel=1e-14)
    den = 2.0 / q + 2.0 * 0.1 * p + 0.7 * q
    corr, ok, stiff = rx.update_correction(der(), p, d, 2)
    assert corr[0] == pytest.approx(4.5 * (0.3 * p + 0.5 + (0.2 - 0.4 * p) * q) / den, rel=1e-14)
    assert stiff[0] == pytest.approx(4.5 * 1.5 / den, rel=1e-14)
    for bad, case in ((der(feasible=False), 1), (der(psi_pp=-5.0), 2),
                      (der(psi_x=np.nan), 2), (der(psi_y=-1e300), 1)):
        with np.errstate(over='ignore'):
            corr, ok, stiff = rx.update_correction(bad, p, 1e10, case)
        assert not ok[0] and corr[0] == 0.0 and stiff[0] == 0.0
