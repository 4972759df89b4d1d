# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The route frame, stations, ψ derivatives and track pricing."""

import numpy as np
import pytest

from ship_routing.sea import hamilton_sea
from ship_routing.sea import motion
from ship_routing.sea import reference_problems as rp
from ship_routing.sea import speed_models
from ship_routing.solve import track as trk


def test_route_frame_maps_chord_and_left_side():
    frame = trk.RouteFrame((1.0, 2.0), (1.0, 5.0))  # northbound chord
    assert frame.length_m == 3.0 and frame.bearing == pytest.approx(np.pi / 2)
    x, y = frame.to_chart(3.0, 1.0)
    assert (x, y) == pytest.approx((0.0, 5.0))  # left of northbound is west
    assert frame.from_chart(0.0, 5.0) == pytest.approx((3.0, 1.0))
    assert frame.track_yaw(1.0) == pytest.approx(np.pi / 2 + np.pi / 4)


@pytest.mark.parametrize('start, goal, name', [
    ((0.0, 0.0), (0.0, 0.0), 'goal_xy'),
    ((np.nan, 0.0), (1.0, 0.0), 'start_xy'),
    ((0.0, 0.0), (1.0, np.inf), 'goal_xy'),
    ((0.0, 0.0, 0.0), (1.0, 0.0), 'start_xy'),
])
def test_bad_end_points_raise_naming_them(start, goal, name):
    with pytest.raises(ValueError, match=name):
        trk.make_stations(start, goal, n_legs=4)


def test_stations_from_spacing_count_or_default():
    st = trk.make_stations((0.0, 0.0), (100.0, 0.0), spacing_m=30.0)
    assert st.n_legs == 4 and st.spacing_m == 25.0 and st.xi[-1] == 100.0
    st = trk.make_stations((0.0, 0.0), (100.0, 0.0), n_legs=5)
    assert st.xi.tolist() == [0.0, 20.0, 40.0, 60.0, 80.0, 100.0]
    st = trk.make_stations((0.0, 0.0), (4800 * 1852.0, 0.0))
    assert st.n_legs == 80  # Hamilton's 60 n mi
    assert trk.make_stations((0.0, 0.0), (4.0, 0.0)).n_legs == trk.DEFAULT_MIN_LEGS


@pytest.mark.parametrize('kwargs, name', [
    ({'spacing_m': 0.0}, 'spacing_m'), ({'spacing_m': -5.0}, 'spacing_m'),
    ({'spacing_m': np.nan}, 'spacing_m'), ({'n_legs': 1}, 'n_legs'),
    ({'n_legs': 2.5}, 'n_legs'), ({'n_legs': 4, 'spacing_m': 30.0}, 'disagree'),
])
def test_bad_station_parameters_raise(kwargs, name):
    with pytest.raises(ValueError, match=name):
        trk.make_stations((0.0, 0.0), (100.0, 0.0), **kwargs)


def test_psi_derivatives_match_analytic_case1():
    # V = y: psi = 1/y, psi_y = -1/y^2, psi_x = 0 on a chord along x.
    st = trk.make_stations((0.0, 1.0), (4.0, 1.0), n_legs=10)
    steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m, rel=1e-3)
    eta = np.array([0.0, 0.5, 1.0])
    der = trk.psi_derivatives(rp.linear_speed_medium(1.0), st.frame, np.ones(3), eta,
                              np.zeros(3), 0.0, 1, steps)
    y = 1.0 + eta
    assert der.psi == pytest.approx(1.0 / y)
    assert der.psi_y == pytest.approx(-1.0 / y ** 2, rel=1e-6)
    assert der.psi_yy == pytest.approx(2.0 / y ** 3, rel=1e-5)
    assert der.psi_x == pytest.approx(0.0, abs=1e-9)
    assert np.all(der.feasible) and not np.any(der.psi_p)


def test_psi_derivatives_match_analytic_case2():
    # Uniform current w = (0, c): G(phi) = sqrt(V^2 - c^2 cos^2 phi) + c sin phi, p = tan phi.
    c = 0.4
    medium = rp.uniform_current_medium(1.0, (0.0, c))
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=10)
    steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m)
    p = np.array([-0.3, 0.0, 0.5])
    der = trk.psi_derivatives(medium, st.frame, np.ones(3), np.zeros(3), p, 0.0, 2, steps)

    def psi_of(q):
        phi = np.arctan(q)
        return 1.0 / (np.sqrt(1.0 - (c * np.cos(phi)) ** 2) + c * np.sin(phi))

    h = 1e-5
    assert der.psi == pytest.approx(psi_of(p))
    assert der.psi_p == pytest.approx((psi_of(p + h) - psi_of(p - h)) / (2 * h), rel=1e-5)
    assert der.psi_pp == pytest.approx(
        (psi_of(p + 1e-3) - 2 * psi_of(p) + psi_of(p - 1e-3)) / 1e-6, rel=1e-5)
    for name in ('psi_x', 'psi_y', 'psi_px', 'psi_py'):
        assert getattr(der, name) == pytest.approx(0.0, abs=1e-9)


def test_psi_derivatives_flag_an_infeasible_stencil_without_nan():
    st = trk.make_stations((0.0, 1.0), (4.0, 1.0), n_legs=10)
    steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m)
    der = trk.psi_derivatives(rp.linear_speed_medium(1.0), st.frame, np.ones(2),
                              np.array([0.0, -1.0]), np.zeros(2), 0.0, 1, steps)
    assert der.feasible.tolist() == [True, False]
    assert der.centre_feasible.tolist() == [True, False]
    assert np.all(np.isfinite(der.psi_y)) and der.psi[1] == np.inf


def test_evaluate_track_uniform_medium():
    st = trk.make_stations((0.0, 0.0), (3.0, 4.0), n_legs=5)
    ev = trk.evaluate_track(rp.uniform_medium(2.0), st, np.zeros(6))
    assert ev.travel_time_s == pytest.approx(2.5)
    assert ev.eta_s == pytest.approx(np.linspace(0.0, 2.5, 6))
    assert ev.course == pytest.approx(np.full(5, np.arctan2(4.0, 3.0)))
    assert ev.heading == pytest.approx(ev.course) and ev.ground_speed_ms == pytest.approx(2.0)
    assert ev.xy[-1] == pytest.approx([3.0, 4.0])


def test_evaluate_track_steers_into_a_cross_current():
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=4)
    ev = trk.evaluate_track(rp.uniform_current_medium(1.0, (0.0, 0.6)), st, np.zeros(5))
    assert ev.heading == pytest.approx(np.full(4, np.arcsin(-0.6)))
    assert ev.travel_time_s == pytest.approx(4.0 / 0.8)


def test_infeasible_leg_gives_infinite_time_not_nan():
    st = trk.make_stations((0.0, 1.0), (4.0, 1.0), n_legs=4)
    eta = np.array([0.0, -0.5, -2.0, -0.5, 0.0])  # the middle stations dive below y = 0
    ev = trk.evaluate_track(rp.linear_speed_medium(1.0), st, eta, case=1)
    assert ev.travel_time_s == np.inf
    assert ev.feasible.tolist() == [True, False, False, True]
    assert not np.any(np.isnan(ev.eta_s)) and not np.any(np.isnan(ev.ground_speed_ms))


def test_time_dependent_medium_is_priced_at_each_legs_time():
    class Slowing:
        """Speed 1 until t = 1 s, then 0.5."""

        def made_good(self, x, y, track, t=0.0):
            x, y, track, t = np.broadcast_arrays(x, y, track, t)
            g = np.where(t < 1.0, 1.0, 0.5)
            ok = np.ones(x.shape, dtype=bool)
            return rp.SpeedMadeGood(ground_speed=g, heading=track, water_speed=g, feasible=ok)

    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=4)
    ev = trk.evaluate_track(Slowing(), st, np.zeros(5))
    # Leg 0 midpoint at 0.5 s (speed 1); the later midpoints are after 1 s (speed 0.5).
    assert ev.time_s == pytest.approx([1.0, 2.0, 2.0, 2.0])
    ev = trk.evaluate_track(Slowing(), st, np.zeros(5), departure_time_s=5.0)
    assert ev.travel_time_s == pytest.approx(8.0)


def test_psi_derivatives_case2_are_the_fifteen_point_stencil():
    # On the Hamilton sea every derivative of eq. 10 is non-zero somewhere: each must be
    # its central difference of ψ priced point by point.
    sea = motion.Sea(speed_models.ContinuousWaveModel.named('eq13'),
                     waves=hamilton_sea.HamiltonSea(20.0))
    st = trk.make_stations(hamilton_sea.START_XY, hamilton_sea.GOAL_XY, n_legs=40)
    steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m)
    xi = st.xi[[12, 20, 28]]
    eta = np.array([-1.5e5, 3.0e3, 2.0e5])
    p = np.array([-0.2, -0.01, 0.1])
    legs = trk.leg_points(st, np.linspace(0.0, 1e5, 41), 0.0)
    der, (leg_psi, _) = trk.psi_derivatives(sea, st.frame, xi, eta, p, 0.0, 2, steps,
                                            extra=legs)

    def at(dx, dy, dp):
        return trk.psi(sea, st.frame, xi + dx * steps.dxi, eta + dy * steps.deta,
                       p + dp * steps.dp)[0]

    hx, hy, hp = steps.dxi, steps.deta, steps.dp
    np.testing.assert_array_equal(der.psi, at(0, 0, 0))
    np.testing.assert_allclose(der.psi_x, (at(1, 0, 0) - at(-1, 0, 0)) / (2 * hx), rtol=1e-12)
    np.testing.assert_allclose(der.psi_y, (at(0, 1, 0) - at(0, -1, 0)) / (2 * hy), rtol=1e-12)
    np.testing.assert_allclose(der.psi_p, (at(0, 0, 1) - at(0, 0, -1)) / (2 * hp), rtol=1e-12)
    np.testing.assert_allclose(der.psi_pp, (at(0, 0, 1) - 2 * at(0, 0, 0) + at(0, 0, -1))
                               / hp ** 2, rtol=1e-9)
    np.testing.assert_allclose(der.psi_px, (at(1, 0, 1) - at(1, 0, -1) - at(-1, 0, 1)
                                            + at(-1, 0, -1)) / (4 * hx * hp), rtol=1e-9)
    np.testing.assert_allclose(der.psi_py, (at(0, 1, 1) - at(0, 1, -1) - at(0, -1, 1)
                                            + at(0, -1, -1)) / (4 * hy * hp), rtol=1e-9)
    assert np.all(np.abs(der.psi_py) > 0) and np.all(np.abs(der.psi_y) > 0)
    np.testing.assert_array_equal(leg_psi, trk.psi(sea, st.frame, legs[0], legs[1], legs[2])[0])


def test_initial_estimate_leaves_the_callers_array_alone():
    """A first estimate with tiny non-zero ends is cleaned in a copy, not in place."""
    stations = trk.make_stations((0.0, 0.0), (10.0, 0.0), n_legs=4)
    given = np.array([1e-12, 1.0, 2.0, 1.0, -1e-12])
    eta = trk.initial_estimate(given, stations)
    assert eta[0] == 0.0 and eta[-1] == 0.0
    assert given[0] == 1e-12 and given[-1] == -1e-12
    np.testing.assert_array_equal(trk.initial_estimate([1.0, 2.0, 1.0], stations),
                                  [0.0, 1.0, 2.0, 1.0, 0.0])
    with pytest.raises(ValueError, match='initial must have shape'):
        trk.initial_estimate([1.0, 2.0], stations)


def test_psi_derivatives_price_each_point_at_its_own_time():
    """Per-station times and the extra points' own times reach the medium point by point."""
    class Tidal:
        """Speed 1 + x/10 + t/100 + p/5 along any track (time-dependent, heading-dependent)."""

        def made_good(self, x, y, track, t=0.0):
            x, y, track, t = np.broadcast_arrays(x, y, track, t)
            g = 1.0 + 0.1 * x + 0.01 * t + 0.2 * np.tan(track)
            return rp.SpeedMadeGood(ground_speed=g, heading=track, water_speed=g,
                                    feasible=np.ones(g.shape, dtype=bool))

    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=4)
    steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m)
    xi, eta, p = st.xi[1:4], np.array([0.1, -0.2, 0.05]), np.array([0.1, 0.0, -0.1])
    t = np.array([3.0, 7.0, 11.0])
    legs = trk.leg_points(st, np.array([0.0, 0.1, -0.2, 0.05, 0.0]), [1.0, 2.0, 4.0, 8.0])
    for case in (1, 2):
        der, (leg_psi, leg_ok) = trk.psi_derivatives(Tidal(), st.frame, xi, eta, p, t, case,
                                                     steps, extra=legs)
        slope = None if case == 1 else p
        centre = trk.psi(Tidal(), st.frame, xi, eta, slope, t)[0]
        ahead = trk.psi(Tidal(), st.frame, xi + steps.dxi, eta, slope, t)[0]
        astern = trk.psi(Tidal(), st.frame, xi - steps.dxi, eta, slope, t)[0]
        np.testing.assert_array_equal(der.psi, centre)
        np.testing.assert_allclose(der.psi_x, (ahead - astern) / (2 * steps.dxi), rtol=1e-12)
        own = trk.psi(Tidal(), st.frame, legs[0], legs[1], None if case == 1 else legs[2],
                      legs[3])[0]
        np.testing.assert_array_equal(leg_psi, own)
        assert leg_ok.all() and der.feasible.all()
        # Without the extra points: the same stencil.
        alone = trk.psi_derivatives(Tidal(), st.frame, xi, eta, p, t, case, steps)
        np.testing.assert_array_equal(alone.psi_x, der.psi_x)
        np.testing.assert_array_equal(alone.psi_pp, der.psi_pp)


def test_leg_points_reuse_a_given_geometry():
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=4)
    eta = np.array([0.0, 0.3, -0.1, 0.2, 0.0])
    geometry = trk.leg_geometry(st, eta)
    np.testing.assert_array_equal(geometry[2], np.diff(eta) / np.diff(st.xi))
    for got, want in zip(trk.leg_points(st, eta, 1.0, 2, geometry), trk.leg_points(st, eta, 1.0)):
        np.testing.assert_array_equal(got, want)


def test_restart_bump_amplitude_and_ends():
    """The restart bump is A·sin(πξ/L): A = half the largest |η|, at least L/50; zero ends."""
    stations = trk.make_stations((0.0, 0.0), (1000.0, 0.0), n_legs=4)
    eta = np.array([0.0, 30.0, -60.0, 10.0, 0.0])
    bump = trk.restart_bump(stations, eta)
    np.testing.assert_allclose(bump, 30.0 * np.array([0.0, np.sqrt(0.5), 1.0, np.sqrt(0.5), 0.0]),
                               atol=1e-12)
    flat = trk.restart_bump(stations, np.zeros(5))
    assert flat.max() == pytest.approx(1000.0 / 50.0, rel=1e-12)
    assert trk.restart_bump(stations, eta, 5.0)[2] == pytest.approx(5.0, rel=1e-12)
