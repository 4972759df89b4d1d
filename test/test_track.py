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


# --- known answers for every function, written for the mutation run (issue #11) ---------

class CrossTide:
    """
    Still-water speed ``v`` in a current ``(0, c0 + c1·t)`` across the +x chord (SPEC §3).

    Along a track φ: c⊥ = c·cos φ, c∥ = c·sin φ, heading α = φ − asin(c⊥/v),
    G = (v² − c⊥²)^½ + c∥, feasible where |c⊥| < v; ``scale`` a constant chart scale k.
    """

    def __init__(self, c0, c1=0.0, v=1.0, scale=None):
        self.c0, self.c1, self.v, self.scale = c0, c1, v, scale

    def current(self, t):
        return self.c0 + self.c1 * np.asarray(t, dtype=float)

    def made_good(self, x, y, track, t=0.0):
        x, y, track, t = np.broadcast_arrays(*(np.asarray(a, dtype=float)
                                               for a in (x, y, track, t)))
        c = self.current(t)
        c_perp, c_par = c * np.cos(track), c * np.sin(track)
        ok = np.abs(c_perp) < self.v
        ratio = np.where(ok, c_perp / self.v, 0.0)
        ground = np.where(ok, np.sqrt(self.v ** 2 - np.where(ok, c_perp, 0.0) ** 2) + c_par, 0.0)
        scale = None if self.scale is None else np.full(x.shape, float(self.scale))
        return motion.SpeedMadeGood(ground_speed=ground, heading=track - np.arcsin(ratio),
                                    water_speed=np.full(x.shape, self.v), feasible=ok,
                                    chart_scale=scale)


def cross_tide_by_hand(c, v, phi):
    """Return (G, heading) of a track φ in the cross current c, by SPEC §3's formulas."""
    c_perp = c * np.cos(phi)
    return np.sqrt(v * v - c_perp ** 2) + c * np.sin(phi), phi - np.arcsin(c_perp / v)


CURVED_ETA = np.array([0.0, 0.5, 0.2, -0.3, 0.0])        # stations 1 m apart along +x


@pytest.mark.parametrize('case', [1, 2])
def test_a_curved_track_in_a_cross_current(case):
    """Case 2 prices each leg along its course, Case 1 along the chord; both steer the leg."""
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=4)
    sea = CrossTide(0.5)
    slope = np.diff(CURVED_ETA)
    phi, length = np.arctan(slope), np.hypot(1.0, slope)
    g_leg, heading = cross_tide_by_hand(0.5, 1.0, phi)
    g_priced = g_leg if case == 2 else np.sqrt(1.0 - 0.25)   # the chord's G, Case 1
    ev = trk.evaluate_track(sea, st, CURVED_ETA, case=case)
    np.testing.assert_allclose(ev.time_s, length / g_priced, rtol=1e-13)
    np.testing.assert_allclose(ev.eta_s, np.concatenate(([0.0], np.cumsum(length / g_priced))),
                               rtol=1e-13)
    np.testing.assert_allclose(ev.length_m, length, rtol=1e-15)
    np.testing.assert_allclose(ev.course, phi, rtol=1e-15)
    np.testing.assert_allclose(ev.heading, heading, rtol=1e-13)
    np.testing.assert_allclose(ev.ground_speed_ms, g_priced, rtol=1e-13)
    np.testing.assert_array_equal(ev.water_speed_ms, np.ones(4))
    assert ev.travel_time_s == pytest.approx(np.sum(length / g_priced), rel=1e-13)
    np.testing.assert_allclose(ev.xy, np.column_stack((np.arange(5.0), CURVED_ETA)), atol=1e-15)
    time_s, ok = trk.leg_times(sea, st, CURVED_ETA, 0.0, case)
    np.testing.assert_allclose(time_s, length / g_priced, rtol=1e-13)
    assert ok.all()


def test_a_sea_in_chart_metres_reports_true_lengths():
    """With chart scale k = 2 the true length is chart length / k and G stays G (SPEC §6)."""
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=4)
    slope = np.diff(CURVED_ETA)
    g_leg, _ = cross_tide_by_hand(0.3, 1.0, np.arctan(slope))
    ev = trk.evaluate_track(CrossTide(0.3, scale=2.0), st, CURVED_ETA)
    np.testing.assert_allclose(ev.length_m, np.hypot(1.0, slope) / 2.0, rtol=1e-15)
    np.testing.assert_allclose(ev.time_s, np.hypot(1.0, slope) / (2.0 * g_leg), rtol=1e-13)
    np.testing.assert_allclose(ev.ground_speed_ms, g_leg, rtol=1e-13)
    value, ok = trk.psi(CrossTide(0.3, scale=2.0), st.frame, 1.0, 0.0)
    assert value == pytest.approx(1.0 / (2.0 * np.sqrt(1.0 - 0.09)), rel=1e-14) and ok


def test_an_answer_without_chart_attributes_is_priced_by_its_ground_speed():
    """A medium answering a plain named tuple (no chart_speed, no chart_scale) is priced by G."""
    import collections
    answer = collections.namedtuple('Answer', 'ground_speed heading water_speed feasible')

    class Plain:
        def made_good(self, x, y, track, t=0.0):
            x, y, track, t = np.broadcast_arrays(x, y, track, t)
            g = 2.0 + 0.0 * x
            return answer(g, track.copy(), g, np.ones(g.shape, dtype=bool))

    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=4)
    ev = trk.evaluate_track(Plain(), st, np.zeros(5))
    np.testing.assert_allclose(ev.time_s, 0.5, rtol=1e-15)
    np.testing.assert_allclose(ev.length_m, 1.0, rtol=1e-15)
    assert trk.psi(Plain(), st.frame, np.ones(3), np.zeros(3))[0].tolist() == [0.5] * 3


class Thickening:
    """No current, G = 1/(1 + k·t): ψ = 1 + k·t seconds per metre at time t."""

    def __init__(self, k):
        self.k = k

    def made_good(self, x, y, track, t=0.0):
        x, y, track, t = np.broadcast_arrays(*(np.asarray(a, dtype=float)
                                               for a in (x, y, track, t)))
        g = 1.0 / (1.0 + self.k * t)
        return motion.SpeedMadeGood(ground_speed=g, heading=track.copy(), water_speed=g,
                                    feasible=np.ones(g.shape, dtype=bool))


def passes_by_hand(k, lengths, departure, tol, max_passes):
    """Evaluate_track's documented passes: price at departure, then at the last ETAs' midpoints."""
    max_passes = len(lengths) + 1 if max_passes is None else max_passes
    tau = lengths * (1.0 + k * departure)
    etas = np.concatenate(([0.0], np.cumsum(tau)))
    for _ in range(max_passes - 1):
        tau = lengths * (1.0 + k * (departure + 0.5 * (etas[1:] + etas[:-1])))
        new = np.concatenate(([0.0], np.cumsum(tau)))
        change, etas = np.max(np.abs(new - etas)), new
        if change < tol:
            break
    return tau, etas


@pytest.mark.parametrize('k, tol, max_passes, departure', [
    (0.5, 1e-3, None, 0.0),      # stops at the N + 1 = 4 passes' limit
    (0.5, 1e-3, 1, 2.0),         # one pass: every leg at the departure time
    (0.5, 1e-3, 2, 0.0),         # two passes
    (0.02, 2.5, None, 1.0),      # settles before the limit: pass 3 changes by 1.94 < 2.5 s
    (0.004, None, None, 0.0),    # the default tolerance, 1 ms: pass 2 changes by 0.12 s
])
def test_passes_of_a_time_dependent_sea(k, tol, max_passes, departure):
    """The ETAs are those of the documented passes, computed here by hand."""
    st = trk.make_stations((0.0, 0.0), (30.0, 0.0), n_legs=3)
    kwargs = {} if tol is None else {'time_tol_s': tol}
    if max_passes is not None:
        kwargs['max_passes'] = max_passes
    ev = trk.evaluate_track(Thickening(k), st, np.zeros(4), departure_time_s=departure, **kwargs)
    tau, etas = passes_by_hand(k, np.full(3, 10.0), departure, 1e-3 if tol is None else tol,
                               max_passes)
    np.testing.assert_allclose(ev.time_s, tau, rtol=1e-13)
    np.testing.assert_allclose(ev.eta_s, etas, rtol=1e-13)
    if max_passes is None and tol is None:
        assert abs(tau[0] - 10.0 * (1.0 + k * 5.0)) > 1e-3   # not the first pass's answer


@pytest.mark.parametrize('case', [1, 2])
def test_headings_are_read_at_each_legs_sailed_midpoint_time(case):
    """A current growing in time: leg k's heading is the one at its own midpoint ETA."""
    sea = CrossTide(0.1, 0.02)
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=4)
    slope = np.diff(CURVED_ETA)
    phi, length = np.arctan(slope), np.hypot(1.0, slope)
    departure = 3.0
    ev = trk.evaluate_track(sea, st, CURVED_ETA, case=case, departure_time_s=departure,
                            max_passes=60, time_tol_s=1e-14)
    # Leg by leg: τ = L / G(departure + E + τ/2), solved by a fixed point of its own.
    start, want_time, want_heading = 0.0, [], []
    for k in range(4):
        tau = 1.0
        for _ in range(200):
            t_mid = departure + start + 0.5 * tau
            g = cross_tide_by_hand(sea.current(t_mid), 1.0, phi[k] if case == 2 else 0.0)[0]
            tau = length[k] / g
        want_time.append(tau)
        want_heading.append(cross_tide_by_hand(sea.current(departure + start + 0.5 * tau), 1.0,
                                               phi[k])[1])
        start += tau
    np.testing.assert_allclose(ev.time_s, want_time, rtol=1e-11)
    np.testing.assert_allclose(ev.heading, want_heading, rtol=1e-11)
    assert abs(want_heading[3] - cross_tide_by_hand(sea.current(departure), 1.0, phi[3])[1]) > 1e-3


def test_infeasible_legs_steer_their_course_with_no_speed():
    """On an infeasible leg: heading = course, water and ground speed 0, time +inf."""
    st = trk.make_stations((0.0, 1.0), (4.0, 1.0), n_legs=4)
    eta = np.array([0.0, -0.5, -2.0, -0.5, 0.0])
    ev = trk.evaluate_track(rp.linear_speed_medium(1.0), st, eta, case=2)
    assert ev.feasible.tolist() == [True, False, False, True]
    assert ev.heading.dtype == ev.water_speed_ms.dtype == ev.ground_speed_ms.dtype == float
    np.testing.assert_array_equal(ev.heading[1:3], ev.course[1:3])
    np.testing.assert_array_equal(ev.water_speed_ms[1:3], 0.0)
    np.testing.assert_array_equal(ev.ground_speed_ms[1:3], 0.0)
    np.testing.assert_array_equal(ev.time_s[1:3], np.inf)
    # Leg 0 from y = 1 to y = 0.5: V = y at its midpoint 0.75, no current: G = V.
    length = np.hypot(1.0, 0.5)
    assert ev.time_s[0] == pytest.approx(length / 0.75, rel=1e-13)
    assert ev.ground_speed_ms[0] == pytest.approx(0.75, rel=1e-13)
    assert ev.water_speed_ms[0] == pytest.approx(0.75, rel=1e-13)


def test_psi_is_infinite_wherever_the_answer_is_unusable():
    """ψ = 1/G only where feasible with a finite G > 0; +inf elsewhere (never NaN)."""
    class Told:
        def __init__(self, g, ok):
            self.g, self.ok = np.array(g), np.array(ok)

        def made_good(self, x, y, track, t=0.0):
            return motion.SpeedMadeGood(ground_speed=self.g, heading=np.zeros(4),
                                        water_speed=self.g, feasible=self.ok)

    frame = trk.RouteFrame((0.0, 0.0), (1.0, 0.0))
    told = Told([2.0, 3.0, 0.0, np.nan], [True, False, True, True])
    value, ok = trk.psi(told, frame, np.zeros(4), np.zeros(4))
    assert ok.tolist() == [True, False, False, False]
    np.testing.assert_array_equal(value, [0.5, np.inf, np.inf, np.inf])
    value, ok = trk.psi(Told([2.0, -1.0, 4.0, 8.0], [True, True, True, True]), frame,
                        np.zeros(4), np.zeros(4))
    np.testing.assert_array_equal(value, [0.5, np.inf, 0.25, 0.125])
    assert ok.tolist() == [True, False, True, True]


def test_psi_broadcasts_a_medium_answering_one_value():
    """A medium answering a 0-d speed for every point gives ψ of the points' shape."""
    class Still:
        def made_good(self, x, y, track, t=0.0):
            return motion.SpeedMadeGood(ground_speed=np.float64(4.0), heading=np.float64(0.0),
                                        water_speed=np.float64(4.0), feasible=np.True_)

    frame = trk.RouteFrame((0.0, 0.0), (1.0, 0.0))
    value, ok = trk.psi(Still(), frame, np.zeros(3), np.zeros(3))
    assert value.shape == ok.shape == (3,)
    np.testing.assert_array_equal(value, 0.25)


def test_psi_times_default_to_zero_and_broadcast():
    """ψ is asked at t = 0 unless told; an array of times at one place gives one ψ per time."""
    frame = trk.RouteFrame((0.0, 0.0), (1.0, 0.0))
    sea = Thickening(0.5)
    assert trk.psi(sea, frame, 0.5, 0.0)[0] == pytest.approx(1.0, rel=1e-15)
    assert trk.psi(sea, frame, 0.5, 0.0, None, 4.0)[0] == pytest.approx(3.0, rel=1e-15)
    value, ok = trk.psi(sea, frame, 0.5, 0.0, None, np.array([0.0, 2.0, 6.0]))
    np.testing.assert_allclose(value, [1.0, 2.0, 4.0], rtol=1e-15)
    assert ok.shape == (3,)


class Varying:
    """G = 2 + 0.3x + 0.2y + 0.1xy + (0.25 + 0.1x)·sin α + 0.15y·cos α + t/100 (x < 2.05 only)."""

    def made_good(self, x, y, track, t=0.0):
        x, y, track, t = np.broadcast_arrays(*(np.asarray(a, dtype=float)
                                               for a in (x, y, track, t)))
        g = (2.0 + 0.3 * x + 0.2 * y + 0.1 * x * y + (0.25 + 0.1 * x) * np.sin(track)
             + 0.15 * y * np.cos(track) + 0.01 * t)
        return motion.SpeedMadeGood(ground_speed=g, heading=track.copy(), water_speed=g,
                                    feasible=x < 2.05)


def varying_psi(x, y, p, t=0.0):
    """ψ = 1/G of :class:`Varying` on the +x chord from the origin (ξ = x, η = y, yaw atan p)."""
    yaw = np.arctan(p)
    return 1.0 / (2.0 + 0.3 * x + 0.2 * y + 0.1 * x * y + (0.25 + 0.1 * x) * np.sin(yaw)
                  + 0.15 * y * np.cos(yaw) + 0.01 * t)


@pytest.mark.parametrize('case', [1, 2])
def test_psi_derivatives_of_a_sea_varying_in_every_argument(case):
    """Every stencil difference of eq. 8 / 10 against ψ computed here, by hand, point by point."""
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=4)
    steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m)
    hx, hy, hp = steps.dxi, steps.deta, steps.dp
    xi, eta, p, t = np.array([0.5, 1.0, 1.5]), np.array([0.1, -0.2, 0.3]), \
        np.array([0.1, -0.2, 0.3]), np.array([1.0, 2.0, 3.0])
    der = trk.psi_derivatives(Varying(), st.frame, xi, eta, p, t, case, steps)
    q = p if case == 2 else np.zeros(3)

    def at(dx, dy, dp):
        return varying_psi(xi + dx * hx, eta + dy * hy, q + dp * hp if case == 2 else q, t)

    np.testing.assert_allclose(der.psi, at(0, 0, 0), rtol=1e-14)
    np.testing.assert_allclose(der.psi_x, (at(1, 0, 0) - at(-1, 0, 0)) / (2 * hx), rtol=1e-9)
    np.testing.assert_allclose(der.psi_y, (at(0, 1, 0) - at(0, -1, 0)) / (2 * hy), rtol=1e-9)
    np.testing.assert_allclose(der.psi_yy,
                               (at(0, 1, 0) - 2 * at(0, 0, 0) + at(0, -1, 0)) / hy ** 2, rtol=1e-7)
    assert der.feasible.all() and der.centre_feasible.all()
    if case == 1:
        for name in ('psi_p', 'psi_px', 'psi_py', 'psi_pp'):
            np.testing.assert_array_equal(getattr(der, name), np.zeros(3))
            assert getattr(der, name).shape == (3,)
        return
    np.testing.assert_allclose(der.psi_p, (at(0, 0, 1) - at(0, 0, -1)) / (2 * hp), rtol=1e-9)
    np.testing.assert_allclose(der.psi_pp, (at(0, 0, 1) - 2 * at(0, 0, 0) + at(0, 0, -1))
                               / hp ** 2, rtol=1e-5)
    np.testing.assert_allclose(der.psi_px, (at(1, 0, 1) - at(1, 0, -1) - at(-1, 0, 1)
                                            + at(-1, 0, -1)) / (4 * hx * hp), rtol=1e-7)
    np.testing.assert_allclose(der.psi_py, (at(0, 1, 1) - at(0, 1, -1) - at(0, -1, 1)
                                            + at(0, -1, -1)) / (4 * hy * hp), rtol=1e-7)
    for name in ('psi_x', 'psi_y', 'psi_yy', 'psi_p', 'psi_pp', 'psi_px', 'psi_py'):
        assert np.all(np.abs(getattr(der, name)) > 1e-4), name


def test_psi_derivatives_next_to_an_infeasible_stencil_point():
    """A station whose ξ + h point is infeasible is flagged; its neighbours keep their values."""
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=4)
    steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m)      # h = 0.1
    xi, eta, p = np.array([1.0, 2.0, 3.0]), np.zeros(3), np.array([0.2, 0.2, 0.2])
    der = trk.psi_derivatives(Varying(), st.frame, xi, eta, p, 0.0, 2, steps)
    assert der.feasible.tolist() == [True, False, False]
    assert der.centre_feasible.tolist() == [True, True, False]      # ξ = 2 itself is feasible
    assert der.psi[0] == pytest.approx(varying_psi(1.0, 0.0, 0.2), rel=1e-14)
    assert der.psi[1] == der.psi[2] == np.inf
    want = (varying_psi(1.1, 0.0, 0.2) - varying_psi(0.9, 0.0, 0.2)) / 0.2
    assert der.psi_x[0] == pytest.approx(want, rel=1e-9)
    for name in ('psi_x', 'psi_y', 'psi_p', 'psi_pp', 'psi_px', 'psi_py', 'psi_yy'):
        assert np.all(np.isfinite(getattr(der, name))), name


def test_leg_geometry_and_points_by_hand():
    """Leg midpoints, slopes Δη/Δξ and lengths Δξ·(1 + p²)^½ on stations 2.5 m apart."""
    st = trk.make_stations((0.0, 0.0), (10.0, 0.0), n_legs=4)
    eta = np.array([0.0, 1.0, 3.0, 2.0, 0.0])
    mid_xi, mid_eta, slope, length = trk.leg_geometry(st, eta)
    np.testing.assert_allclose(mid_xi, [1.25, 3.75, 6.25, 8.75], rtol=1e-15)
    np.testing.assert_allclose(mid_eta, [0.5, 2.0, 2.5, 1.0], rtol=1e-15)
    np.testing.assert_allclose(slope, [0.4, 0.8, -0.4, -0.8], rtol=1e-15)
    np.testing.assert_allclose(length, [np.hypot(2.5, 1.0), np.hypot(2.5, 2.0),
                                        np.hypot(2.5, 1.0), np.hypot(2.5, 2.0)], rtol=1e-15)
    for case, want_p in ((1, np.zeros(4)), (2, slope)):
        xi_l, eta_l, p_l, t_l = trk.leg_points(st, eta, 7.0, case)
        np.testing.assert_array_equal(p_l, want_p)
        assert p_l.shape == (4,)
        np.testing.assert_array_equal(t_l, np.full(4, 7.0))
        np.testing.assert_array_equal(xi_l, mid_xi)
    assert trk.leg_points(st, eta, 0.0)[2].tolist() == slope.tolist()   # Case 2 by default


def test_frozen_leg_times_read_the_previous_etas():
    """Legs are judged at departure + the mean of the frozen station ETAs (else at departure)."""
    st = trk.make_stations((0.0, 0.0), (30.0, 0.0), n_legs=3)
    sea = Thickening(0.5)
    etas = np.array([0.0, 4.0, 10.0, 20.0])
    time_s, ok = trk.frozen_leg_times(sea, st, np.zeros(4), 1.0, etas)
    np.testing.assert_allclose(time_s, 10.0 * (1.0 + 0.5 * (1.0 + np.array([2.0, 7.0, 15.0]))),
                               rtol=1e-14)
    assert ok.all()
    for unknown in (None, np.array([0.0, 4.0, np.inf, np.inf])):
        time_s, _ = trk.frozen_leg_times(sea, st, np.zeros(4), 1.0, unknown)
        np.testing.assert_allclose(time_s, 10.0 * 1.5, rtol=1e-14)
    # Case 1 judges the legs along the chord: a cross current's G = (1 − c²)^½.
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=4)
    time_s, _ = trk.frozen_leg_times(CrossTide(0.6), st, CURVED_ETA, 0.0, None, case=1)
    np.testing.assert_allclose(time_s, np.hypot(1.0, np.diff(CURVED_ETA)) / 0.8, rtol=1e-13)
    time_s, ok = trk.leg_times(CrossTide(0.6), st, np.array([0.0, 0.0, 0.0, 0.0, 0.0]), 0.0, 1)
    np.testing.assert_allclose(time_s, 1.0 / 0.8, rtol=1e-13)
    time_s, ok = trk.leg_times(CrossTide(1.5), st, np.zeros(5), 0.0)
    assert not ok.any() and np.all(time_s == np.inf)


def test_stations_at_the_edges_of_their_rules():
    """N = 2 legs is legal; spacing at or above L gives 2; L/spacing exact is not rounded up."""
    assert trk.make_stations((0.0, 0.0), (100.0, 0.0), n_legs=2).xi.tolist() == [0.0, 50.0, 100.0]
    assert trk.make_stations((0.0, 0.0), (100.0, 0.0), spacing_m=100.0).n_legs == 2
    assert trk.make_stations((0.0, 0.0), (100.0, 0.0), spacing_m=25.0).n_legs == 4
    assert trk.make_stations((0.0, 0.0), (100.0, 0.0), spacing_m=100.0 / 3.0).n_legs == 3
    assert trk.make_stations((0.0, 0.0), (1.0, 0.0), spacing_m=0.5).n_legs == 2
    # Both given and agreeing: 4 × 25 = 100; 3 × (L/3) = L + 9e-10 m on a 7 778 km chord.
    assert trk.make_stations((0.0, 0.0), (100.0, 0.0), spacing_m=25.0, n_legs=4).n_legs == 4
    far = 7777777.7
    assert trk.make_stations((0.0, 0.0), (far, 0.0), spacing_m=far / 3.0, n_legs=3).n_legs == 3
    # A chord shorter than a metre is a chord.
    assert trk.make_stations((0.0, 0.0), (0.3, 0.4), n_legs=2).frame.length_m == 0.5


@pytest.mark.parametrize('call, message', [
    (lambda: trk.make_stations((0.0, np.nan), (1.0, 0.0), n_legs=2),
     'start_xy must be a pair of finite numbers, got (0.0, nan)'),
    (lambda: trk.make_stations((0.0, 0.0), 'far', n_legs=2),
     "goal_xy must be a pair of finite numbers, got 'far'"),
    (lambda: trk.make_stations((1.0, 2.0), (1.0, 2.0), n_legs=2),
     'goal_xy must differ from start_xy, got (np.float64(1.0), np.float64(2.0)) for both'),
    (lambda: trk.make_stations((0.0, 0.0), (1.0, 0.0), spacing_m=-2.0),
     'spacing_m must be a finite number > 0, got -2.0'),
    (lambda: trk.make_stations((0.0, 0.0), (1.0, 0.0), n_legs=1),
     'n_legs must be an integer >= 2, got 1'),
    (lambda: trk.make_stations((0.0, 0.0), (100.0, 0.0), spacing_m=30.0, n_legs=4),
     'spacing_m=30.0 and n_legs=4 disagree with the chord of 100.0 m'),
    (lambda: trk.FiniteDifferenceSteps.for_spacing(10.0, rel=1.0),
     'fd_step must be a number in (0, 1), got 1.0'),
    (lambda: trk.FiniteDifferenceSteps.for_spacing(10.0, dp=0.0),
     'fd_slope_step must be a number in (0, 1), got 0.0'),
    (lambda: trk.check_case(3), 'case must be 1 or 2, got 3'),
    (lambda: trk.check_case(True), 'case must be 1 or 2, got True'),
])
def test_refusals_word_the_whole_message(call, message):
    """Each refusal names the parameter and the value, word for word."""
    with pytest.raises(ValueError) as err:
        call()
    assert str(err.value) == message


@pytest.mark.parametrize('rel, dp', [(0.0, 1e-3), (1.0, 1e-3), (1.5, 1e-3), (2.0, 1e-3),
                                     (np.nan, 1e-3), (0.1, 0.0), (0.1, 1.0), (0.1, 1.5),
                                     (0.1, 2.0), (0.1, np.inf)])
def test_finite_difference_steps_lie_strictly_between_0_and_1(rel, dp):
    """fd_step and fd_slope_step must lie in the open interval (0, 1)."""
    with pytest.raises(ValueError, match='must be a number in'):
        trk.FiniteDifferenceSteps.for_spacing(10.0, rel=rel, dp=dp)


def test_finite_difference_steps_scale_with_the_spacing():
    """The position steps are rel·D, the slope step dp itself."""
    steps = trk.FiniteDifferenceSteps.for_spacing(50.0, rel=0.2, dp=0.01)
    assert (steps.dxi, steps.deta, steps.dp) == (10.0, 10.0, 0.01)
    assert trk.FiniteDifferenceSteps.for_spacing(50.0) == trk.FiniteDifferenceSteps(5.0, 5.0, 1e-3)


def test_check_case_returns_an_int():
    """Cases 1 and 2 (also as floats) are returned as ints."""
    assert trk.check_case(1) == 1 and trk.check_case(2.0) == 2
    assert isinstance(trk.check_case(2.0), int)


def test_route_frame_of_an_oblique_chord_round_trips():
    """A 3-4-5 chord: ξ along (0.6, 0.8), η along (−0.8, 0.6); chart ↔ route frame."""
    frame = trk.RouteFrame((1, -1), (4, 3))
    assert frame.length_m == 5.0
    assert frame.start.dtype == frame.goal.dtype == float      # integers given, floats kept
    x, y = frame.to_chart(np.array([5.0, 0.0]), np.array([0.0, 2.0]))
    np.testing.assert_allclose(x, [4.0, 1.0 - 1.6], rtol=1e-15)
    np.testing.assert_allclose(y, [3.0, -1.0 + 1.2], rtol=1e-15)
    xi, eta = frame.from_chart(np.array([4.0, 1.0 - 1.6, 2.0]), np.array([3.0, 0.2, 0.0]))
    np.testing.assert_allclose(xi, [5.0, 0.0, 0.6 + 0.8], atol=1e-15)
    np.testing.assert_allclose(eta, [0.0, 2.0, -0.8 + 0.6], atol=1e-15)


def test_track_yaw_wraps_to_half_open_minus_pi_pi():
    """Yaw = bearing + atan p, wrapped into [−π, π): a westward chord turns either way."""
    west = trk.RouteFrame((0.0, 0.0), (-1.0, 0.0))        # bearing π
    assert west.bearing == np.pi
    got = west.track_yaw(np.array([0.0, 0.5, -0.5]))
    np.testing.assert_allclose(got, [-np.pi, np.arctan(0.5) - np.pi, np.pi - np.arctan(0.5)],
                               rtol=1e-15)
    assert got[0] == -np.pi
    assert west.track_yaw(np.array([0.0])).tolist() == [-np.pi]      # π alone wraps too
    assert west.track_yaw(0.0) == -np.pi                              # the scalar path
    south_west = trk.RouteFrame((0.0, 0.0), (-1.0, -1.0))   # bearing −3π/4
    got = south_west.track_yaw(np.array([-1.0, -2.0, 1.0]))
    np.testing.assert_allclose(got, [-np.pi, np.pi - 0.75 * np.pi + np.arctan(-2.0) + np.pi,
                                     -0.5 * np.pi], rtol=1e-15)
    assert got[0] == -np.pi
    assert trk.RouteFrame((0.0, 0.0), (0.0, 1.0)).track_yaw(np.zeros(0)).shape == (0,)


def test_initial_estimates_by_shape_and_their_refusals():
    """None is η = 0; (N−1,) or (N+1,) values; ends within 1e-9·L of zero; words of refusals."""
    st = trk.make_stations((0.0, 0.0), (1000.0, 0.0), n_legs=4)
    zero = trk.initial_estimate(None, st)
    assert zero.shape == (5,) and not zero.any()
    full = trk.initial_estimate([0, 1, 2, 1, 0], st)
    assert full.dtype == float and full.tolist() == [0.0, 1.0, 2.0, 1.0, 0.0]
    assert trk.initial_estimate([1e-7, 1.0, 2.0, 1.0, -1e-7], st)[[0, -1]].tolist() == [0.0, 0.0]
    for bad, message in [
            ([1.0, 2.0], 'initial must have shape (5,) or (3,), got (2,)'),
            ([1.0, np.nan, 1.0], 'initial must be finite, got array([ 0.,  1., nan,  1.,  0.])'),
            ([2e-6, 1.0, 2.0, 1.0, 0.0],
             'initial must be 0 at both ends (fixed end points), got 2e-06 and 0.0'),
            ([0.0, 1.0, 2.0, 1.0, 3.0],
             'initial must be 0 at both ends (fixed end points), got 0.0 and 3.0')]:
        with pytest.raises(ValueError) as err:
            trk.initial_estimate(bad, st)
        assert str(err.value) == message


def test_case1_steers_and_reports_the_sea_at_each_legs_own_midpoint():
    """Case 1 prices along the chord but reports the heading and water speed of the leg itself."""
    st = trk.make_stations((0.0, 0.0), (2.0, 0.0), n_legs=4)
    eta = np.array([0.0, 0.2, -0.1, 0.15, 0.0])
    mid_xi, mid_eta, slope, length = trk.leg_geometry(st, eta)
    ev = trk.evaluate_track(Varying(), st, eta, case=1, departure_time_s=5.0, max_passes=30,
                            time_tol_s=1e-13)
    t_mid = 5.0 + 0.5 * (ev.eta_s[1:] + ev.eta_s[:-1])
    np.testing.assert_allclose(ev.water_speed_ms, 1.0 / varying_psi(mid_xi, mid_eta, slope, t_mid),
                               rtol=1e-13)
    np.testing.assert_allclose(ev.time_s, length * varying_psi(mid_xi, mid_eta, 0.0, t_mid),
                               rtol=1e-11)
    for case, p in ((1, np.zeros(4)), (2, slope)):
        time_s, ok = trk.leg_times(Varying(), st, eta, 2.0, case)
        np.testing.assert_allclose(time_s, length * varying_psi(mid_xi, mid_eta, p, 2.0),
                                   rtol=1e-14)
