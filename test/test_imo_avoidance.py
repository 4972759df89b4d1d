# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""IMO MSC.1/Circ.1228's ``avoid``: the ship slows (or turns) out of every region it names."""

import math

import numpy as np
import pytest
from ship_routing.sea import adverse_weather as aw
from ship_routing.sea import imo_avoidance as imo
from ship_routing.sea.speed_models import ConstantSpeed
from ship_routing.units import kn_to_ms, ms_to_kn, nm_to_m

L150 = aw.ShipParticulars(length_m=150.0, roll_period_s=20.0)


def _safe_kn(avoid, v0_kn, alpha_deg, tw_s, hs_m, ship=L150):
    """Return the speed (kn) the wrapped constant-speed ship sails at α (rel = −α)."""
    model = imo.Avoidance(ConstantSpeed(v0_kn), ship, avoid)
    return ms_to_kn(model.speed(hs_m, -np.radians(alpha_deg), tw_s))


def test_surf_riding_speed_of_figure_2():
    """
    §4.2.1, figure 2: V <= 1.8·√L/cos(180° − α) in 135° < α < 225°.

    L = 100 m: 18 kn dead astern, 18/cos 30° = 20.78 kn at α = 150°; a 15 kn
    ship is not slowed; no limit in beam (90°) or head seas.
    """
    ship = aw.ShipParticulars(100.0)
    got = _safe_kn(['surf_riding'], 25.0, np.array([180.0, 150.0, 210.0, 90.0, 0.0]), 10.0,
                   4.0, ship)
    np.testing.assert_allclose(got, [18.0, 18.0 / math.cos(math.radians(30.0)),
                                     18.0 / math.cos(math.radians(30.0)), 25.0, 25.0],
                               rtol=1e-8)
    assert float(_safe_kn(['surf_riding'], 15.0, 180.0, 10.0, 4.0, ship)) == 15.0
    # No period needed: surf-riding alone does not ask the Sea for one.
    assert not imo.Avoidance(ConstantSpeed(20.0), ship, ['surf_riding']).uses_wave_period


def test_successive_high_wave_band_of_figure_3():
    """
    §4.2.2: λ > 0.8·L, Hs > 0.04·L, 1.8 < T_E/T_W < 3.0.

    L = 150 m, T_W = 10 s (λ = 156 m > 120 m), Hs = 7 m > 6 m.  Dead astern
    T_E/T_W = 30/(30 − V): the band is 13.33 < V < 20 kn, so a 15 kn ship
    slows to 30 − 30/1.8 = 13.33 kn; a 21 kn ship, above the band, sails on;
    with Hs = 5.9 m (< 0.04·L) nothing is avoided.  30° off the stern the band
    is 1/cos 30° wider: 15.40 kn.
    """
    avoid = ['high_wave_attack']
    assert float(_safe_kn(avoid, 15.0, 180.0, 10.0, 7.0)) == pytest.approx(40.0 / 3.0,
                                                                           rel=1e-8)
    assert float(_safe_kn(avoid, 21.0, 180.0, 10.0, 7.0)) == 21.0
    assert float(_safe_kn(avoid, 15.0, 180.0, 10.0, 5.9)) == 15.0
    assert float(_safe_kn(avoid, 16.0, 150.0, 10.0, 7.0)) == pytest.approx(
        40.0 / 3.0 / math.cos(math.radians(30.0)), rel=1e-8)
    assert float(_safe_kn(avoid, 15.0, 0.0, 10.0, 7.0)) == 15.0     # head seas


def test_synchronous_rolling_slows_to_the_margin():
    """
    §4.2.3.1: T_E ≈ T_R, here within ±10 %.

    T_W = 10 s, T_R = 20 s, following seas: T_E = 300/(30 − V) reaches 18 s
    (0.9·T_R) at 13.33 kn, so a 15 kn ship (T_E = 20 s) slows to 13.33 kn.  In
    beam seas T_E = T_W at every speed: with T_W = T_R = 10 s no speed is safe
    on that heading (0: the ship must turn).
    """
    avoid = ['synchronous_rolling']
    assert float(_safe_kn(avoid, 15.0, 180.0, 10.0, 2.0)) == pytest.approx(40.0 / 3.0,
                                                                           rel=1e-8)
    ship = aw.ShipParticulars(150.0, roll_period_s=10.0)
    assert float(_safe_kn(avoid, 15.0, 90.0, 10.0, 2.0, ship)) == 0.0
    # 30° off the beam toward the waves: T_E = 300/(30 + 15·sin 30°) = 8 s, outside.
    assert float(_safe_kn(avoid, 15.0, 60.0, 10.0, 2.0, ship)) == 15.0


def test_parametric_rolling_in_head_and_following_seas():
    """
    §4.2.3.2: T_E ≈ T_R/2 in head or following seas, here within ±10 %.

    T_W = 10 s, T_R = 14 s, head seas: T_E = 300/(30 + V) is inside
    (6.3, 7.7) s for 8.96 < V < 17.62 kn: a 15 kn ship slows to
    300/7.7 − 30 = 8.96 kn; in beam seas (outside the sector) it does not.
    """
    ship = aw.ShipParticulars(150.0, roll_period_s=14.0)
    avoid = ['parametric_rolling']
    assert float(_safe_kn(avoid, 15.0, 0.0, 10.0, 2.0, ship)) == pytest.approx(
        300.0 / 7.7 - 30.0, rel=1e-8)
    assert float(_safe_kn(avoid, 18.0, 0.0, 10.0, 2.0, ship)) == 18.0
    assert float(_safe_kn(avoid, 15.0, 90.0, 10.0, 2.0, ship)) == 15.0


def test_the_safe_speed_is_the_fastest_outside_every_region():
    """
    Against the criteria themselves, on a grid of V0 × α × T_W × Hs.

    The speed never exceeds V0, is V0 wherever V0 is safe (the grid meets some
    boundaries exactly: there V0 to the slack), lies in no region to
    avoid, and is the region's lower end where slowed (a hair faster is inside)
    or 0 (no speed safe on that heading).
    """
    v0 = np.linspace(1.0, 30.0, 30)[:, None, None, None]
    alpha = np.linspace(0.0, 355.0, 72)[None, :, None, None]
    tw = np.array([6.0, 9.0, 10.0, 13.0])[None, None, :, None]
    hs = np.array([3.0, 7.0])[None, None, None, :]
    model = imo.Avoidance(ConstantSpeed(1.0), L150, aw.PHENOMENA)
    model.model = None                                  # (only safe_speed_kn is used)
    rel = -np.radians(alpha)
    got = model.safe_speed_kn(np.broadcast_to(v0, (30, 72, 4, 2)), hs, rel, tw)

    def flagged(speed):
        a = aw.assess(speed, alpha, tw, hs, L150)
        return a.any_phenomenon
    assert np.all(got <= v0)
    assert not flagged(got)[got > 0.0].any()       # (0: not feasible, the ship turns)
    free = ~flagged(np.broadcast_to(v0, got.shape))
    # (to the slack where V0 is a region's boundary exactly: 12 kn is T_E = 0.9·T_R at 6 s)
    np.testing.assert_allclose(got[free], np.broadcast_to(v0, got.shape)[free],
                               rtol=2 * imo.SLACK)
    slowed = ~free & (got > 0.0)
    assert slowed.sum() > 100 and (got == 0.0).sum() > 10
    assert flagged(got * (1.0 + 1e-6))[slowed].all()


def _waves(toward_x=1.0, toward_y=0.0, hs=7.0, tp=10.0):
    from ship_routing.sea.fields import WaveField
    x = np.linspace(-nm_to_m(300.0), nm_to_m(900.0), 61)
    y = np.linspace(-nm_to_m(400.0), nm_to_m(400.0), 41)
    ones = np.ones((y.size, x.size))
    return WaveField(x, y, hs * ones, toward_x * ones, toward_y * ones,
                     tp=None if tp is None else tp * ones)


def test_the_sea_gives_the_model_the_wave_period():
    """
    Sea.made_good passes the forecast's T_W: synchronous rolling slows 15 kn to 13.33 kn.

    Following seas (waves toward +x, sailing east), T_W = 10 s, T_R = 20 s, as
    in the synchronous test; with a 1 kn cross current the heading is solved
    (fixed point) and the speed is the safe speed at that heading.
    """
    from ship_routing.sea.fields import CurrentField
    from ship_routing.sea.motion import Sea
    ship = imo.Avoidance(ConstantSpeed(15.0), L150, ['synchronous_rolling'])
    mg = Sea(ship, waves=_waves(hs=2.0)).made_good(np.zeros(3), np.zeros(3), 0.0)
    np.testing.assert_allclose(ms_to_kn(mg.water_speed), 40.0 / 3.0, rtol=1e-8)
    assert mg.feasible.all()
    w = _waves(hs=2.0)
    cur = CurrentField(w.x, w.y, 0.0 * w.hs[0], kn_to_ms(1.0) + 0.0 * w.hs[0])
    mg = Sea(ship, waves=w, currents=cur).made_good(np.zeros(2), np.zeros(2), 0.0)
    alpha = aw.encounter_angle_deg(mg.heading, 1.0, 0.0)
    speed = ms_to_kn(mg.water_speed)
    assert np.all(np.abs(alpha - 180.0) > 1.0) and mg.feasible.all()
    np.testing.assert_allclose(speed, 15.0 * 0 + ms_to_kn(ship.speed(
        2.0, -np.radians(alpha), 10.0)), rtol=1e-9)
    assert not aw.assess(speed, alpha, 10.0, 2.0, L150).synchronous_rolling.any()
    # A wave field without a period: no verdict, the ship is not slowed.
    mg = Sea(ship, waves=_waves(hs=2.0, tp=None)).made_good(np.zeros(1), np.zeros(1), 0.0)
    np.testing.assert_allclose(ms_to_kn(mg.water_speed), 15.0)


def test_a_heading_with_no_safe_speed_is_turned_away_from():
    """
    Beam seas with T_W = T_R = 10 s: synchronous at every speed on the chord's heading.

    600 n mi east, waves from the north: the ship (15 kn) must leave the beam
    by ±10.5° at least (T_E = 300/(30 ± 15·sin θ) outside (9, 11) s), so no leg
    is sailed within that of the beam and the route is at least
    600/(15·cos 10.5°) = 40.68 h long; it is not infeasible.
    """
    from ship_routing.solve import pipeline
    ship = aw.ShipParticulars(150.0, roll_period_s=10.0)
    model = imo.Avoidance(ConstantSpeed(15.0), ship, ['synchronous_rolling'])
    waves = _waves(toward_x=0.0, toward_y=-1.0, hs=2.0, tp=10.0)
    route = pipeline.plan(model, waves, (0.0, 0.0), (nm_to_m(600.0), 0.0),
                          pipeline.Settings()).route
    assert route.feasible
    hours = route.travel_time_s / 3600.0
    assert hours >= 600.0 / (15.0 * math.cos(math.radians(10.5))) - 1e-6
    assert hours < 600.0 / (15.0 * math.cos(math.radians(30.0)))
    alpha = aw.encounter_angle_deg(route.heading[:-1], 0.0, -1.0)
    assert np.all(np.abs(np.abs(alpha - 180.0) - 90.0) >= 10.4)
    a = aw.assess(ms_to_kn(route.ground_speed_ms), alpha, 10.0, 2.0, ship)
    assert not a.synchronous_rolling.any()


@pytest.mark.parametrize('method', ['newton', 'relaxation'])
def test_every_solver_method_honours_avoid(method):
    """
    Avoid is in the speed model, so newton and the relaxation honour it as fast does.

    Following seas, L = 100 m, 20 kn, 600 n mi east: every method sails at the
    surf-riding limit 1.8·√100 = 18 kn (600/18 = 33.33 h), no leg in the
    region.  Beam seas with T_W = T_R (no safe speed on the chord's heading):
    newton turns at least 10.5° off the beam (see the test above); the
    relaxation, which starts on the chord, refuses (no navigable route)
    rather than return a route in the region.
    """
    from ship_routing.sea.motion import Sea
    from ship_routing.solve import pipeline
    from ship_routing.solve.errors import PlanningError
    settings = pipeline.Settings(method=method)
    ship = aw.ShipParticulars(100.0)
    model = imo.Avoidance(ConstantSpeed(20.0), ship, ['surf_riding'])
    waves = _waves(hs=3.0, tp=10.0)
    route = pipeline.plan(model, waves, (0.0, 0.0), (nm_to_m(600.0), 0.0), settings).route
    assert route.feasible
    assert route.travel_time_s / 3600.0 == pytest.approx(600.0 / 18.0, rel=1e-6)
    assert not aw.assess_route(Sea(model, waves=waves), route, ship).assessment \
        .surf_riding.any()
    ship = aw.ShipParticulars(150.0, roll_period_s=10.0)
    model = imo.Avoidance(ConstantSpeed(15.0), ship, ['synchronous_rolling'])
    waves = _waves(toward_x=0.0, toward_y=-1.0, hs=2.0, tp=10.0)
    if method == 'relaxation':
        with pytest.raises(PlanningError, match='no navigable route'):
            pipeline.plan(model, waves, (0.0, 0.0), (nm_to_m(600.0), 0.0), settings)
        return
    route = pipeline.plan(model, waves, (0.0, 0.0), (nm_to_m(600.0), 0.0), settings).route
    assert route.feasible
    assert route.travel_time_s / 3600.0 >= 600.0 / (15.0 * math.cos(math.radians(10.5))) - 1e-6
    alpha = aw.encounter_angle_deg(route.heading[:-1], 0.0, -1.0)
    assert np.all(np.abs(np.abs(alpha - 180.0) - 90.0) >= 10.4)
    a = aw.assess(ms_to_kn(route.ground_speed_ms), alpha, 10.0, 2.0, ship)
    assert not a.synchronous_rolling.any()


def test_without_drops_one_rule_and_unwraps_the_last():
    """``without`` gives the ship of the same rules but one, and the bare model at the end."""
    bare = ConstantSpeed(15.0)
    both = imo.Avoidance(bare, L150, ['synchronous_rolling', 'surf_riding'])
    assert both.avoid == ('surf_riding', 'synchronous_rolling')
    one = both.without('synchronous_rolling')
    assert one.avoid == ('surf_riding',) and not one.uses_wave_period
    assert one.without('surf_riding') is bare
    with pytest.raises(ValueError, match="avoid must name phenomena .* got 'rolling'"):
        imo.Avoidance(bare, L150, ['rolling'])
    with pytest.raises(ValueError, match='roll_period_s is needed'):
        imo.Avoidance(bare, aw.ShipParticulars(150.0), ['parametric_rolling'])
    with pytest.raises(ValueError, match='surf_riding must be one of off, warn, avoid, '
                                         "got 'sometimes'"):
        imo.SafetyRules({'surf_riding': 'sometimes'}, L150)


BASE = {'departure': '2026-01-15T00:00:00Z', 'from': [10.0, -30.0], 'to': [10.0, -20.0],
        'land': 'none', 'ship': {'model': 'constant', 'speed_kn': 20.0, 'length_m': 100.0},
        'sea': {'waves': {'type': 'uniform', 'hs_m': 4.0, 'from_deg': 270.0,
                          'period_s': 10.0}}}


def test_a_scenario_sets_each_rule_and_its_margins():
    """safety: keys per phenomenon (off, warn, avoid), margins, ship particulars checked."""
    from ship_routing.files.scenario import scenario_from_dict
    sc = scenario_from_dict({**BASE, 'safety': {'surf_riding': 'avoid',
                                                'high_wave_attack': 'warn',
                                                'synchronous': 0.2, 'min_hs_m': 1.0}})
    assert isinstance(sc.ship, imo.Avoidance) and sc.ship.avoid == ('surf_riding',)
    assert sc.safety.warned == ('high_wave_attack',) and sc.safety.margins.synchronous == 0.2
    assert sc.safety.min_hs_m == 1.0 and sc.ship.min_hs_m == 1.0
    assert scenario_from_dict({**BASE, 'safety': {'surf_riding': False}}).safety is None
    with pytest.raises(ValueError, match='ship.length_m is required with safety.surf_riding'):
        scenario_from_dict({**BASE, 'ship': {'model': 'constant', 'speed_kn': 20.0},
                            'safety': {'surf_riding': 'avoid'}})
    with pytest.raises(ValueError, match='safety.parametric_rolling must be one of off, warn, '
                                         "avoid, got 'yes'"):
        scenario_from_dict({**BASE, 'safety': {'parametric_rolling': 'yes'}})
    with pytest.raises(ValueError, match='safety.synchronous must be > 0, got -1'):
        scenario_from_dict({**BASE, 'safety': {'surf_riding': 'warn', 'synchronous': -1}})
    with pytest.raises(ValueError, match='ship.roll_period_s .* is required with '
                                         'safety.synchronous_rolling: warn, got no ship.gm_m'):
        scenario_from_dict({**BASE, 'safety': {'synchronous_rolling': 'warn'}})
    no_period = {**BASE, 'sea': {'waves': {'type': 'uniform', 'hs_m': 4.0, 'from_deg': 270}}}
    with pytest.raises(ValueError, match="safety.high_wave_attack: avoid needs the waves' "
                                         'period, and sea.waves has none'):
        scenario_from_dict({**no_period, 'safety': {'high_wave_attack': 'avoid'}})


def test_a_scenario_estimates_the_roll_period_from_gm_and_beam():
    """No ship.roll_period_s: the IS Code's T_R from GM, B, d and L_wl (14.64 s, as tested)."""
    from ship_routing.files.scenario import scenario_from_dict
    ship = {'model': 'constant', 'speed_kn': 20.0, 'length_m': 150.0, 'gm_m': 1.0,
            'beam_m': 20.0, 'draught_m': 8.0}
    sc = scenario_from_dict({**BASE, 'ship': ship,
                             'safety': {'parametric_rolling': 'avoid'}})
    assert sc.safety.ship.roll_period_s == pytest.approx(14.64)
    measured = {k: v for k, v in ship.items() if k != 'gm_m'}
    sc = scenario_from_dict({**BASE, 'ship': {**measured, 'roll_period_s': 22.0},
                             'safety': {'parametric_rolling': 'avoid'}})
    assert sc.safety.ship.roll_period_s == 22.0
    # Both given: refused in one line naming both, as the node refuses it.
    both = '^ship.roll_period_s 22.0 and ship.gm_m 1.0 are both given: give one'
    with pytest.raises(ValueError, match=both):
        scenario_from_dict({**BASE, 'ship': {**ship, 'roll_period_s': 22.0},
                            'safety': {'parametric_rolling': 'avoid'}})
    # A fleet's voyage with a ship of its own: the same refusal (batch_cli.voyage_rules).
    from ship_routing.batch_cli import voyage_rules
    rules = scenario_from_dict({**BASE, 'ship': ship,
                                'safety': {'parametric_rolling': 'avoid'}}).safety
    assert voyage_rules(rules, {'length_m': 200.0, 'roll_period_s': 18.0}).ship == \
        aw.ShipParticulars(200.0, 18.0)
    with pytest.raises(ValueError, match=both):
        voyage_rules(rules, {**ship, 'roll_period_s': 22.0})


def test_a_gate_of_the_sea_within_round_off_is_judged_at_its_threshold():
    """
    ``Hs > 0.04·L`` (§4.2.2.1): Hs = 0.04·L is not above it, nor is it a few ulps above.

    L = 100 m, following seas, T_W = 10 s: the band is 13.33 < V < 20 kn, so
    an 18 kn ship in Hs > 4 m slows to 40/3 kn.  At Hs 4 m give or take 1e-15
    (a spline's round-off of a forecast's 4 m) neither the rule nor the report
    switches on; 1 mm above, both do.  A ship at the band's upper end (20 kn)
    is at its boundary, outside, at a few ulps either side.
    """
    ship = aw.ShipParticulars(100.0)
    hs = 4.0 * (1.0 + np.array([-4e-16, 0.0, 4e-16, 1e-12, 2.5e-4]))
    got = _safe_kn(['high_wave_attack'], 18.0, 180.0, 10.0, hs, ship)
    np.testing.assert_allclose(got, [18.0] * 4 + [40.0 / 3.0], rtol=1e-8)
    verdict = aw.high_wave_attack(18.0, 180.0, 10.0, hs, 100.0)
    assert verdict.tolist() == [False] * 4 + [True]
    # T_E/T_W = 30/(30 − V·cos α): V = 20 kn is its 3.0, the band's open upper end.
    v0 = 20.0 * (1.0 + np.array([-1e-15, 0.0, 1e-15]))
    top = imo.Avoidance(ConstantSpeed(20.0), ship, ['high_wave_attack']).safe_speed_kn(
        v0, 5.0, -math.pi, 10.0)
    np.testing.assert_array_equal(top, v0)
    # λ = 1.56·T_W² > 0.8·L: at λ = 80 m exactly (T_W = √(80/1.56)) not long enough.
    tw = math.sqrt(80.0 / 1.56)
    assert float(_safe_kn(['high_wave_attack'], 1.8 * tw / 3.0 + 1.0, 0.0, tw, 5.0,
                          ship)) == pytest.approx(1.8 * tw / 3.0 + 1.0)
    # min_hs_m: no rule at or below it, round-off included.
    model = imo.Avoidance(ConstantSpeed(25.0), ship, ['surf_riding'], min_hs_m=4.0)
    assert ms_to_kn(model.speed(4.0 * (1.0 + 4e-16), -math.pi, 10.0)) == pytest.approx(25.0)
    assert ms_to_kn(model.speed(4.01, -math.pi, 10.0)) == pytest.approx(18.0, rel=1e-8)
    # The surf-riding sector's edge (45° off the stern) is a gate too: open, round-off out.
    edge = np.array([135.0 * (1.0 + 1e-15), 135.0, 225.0 * (1.0 - 1e-15)])
    assert np.all(np.isinf(aw.surf_riding_speed_kn(100.0, edge)))


def _threshold_plan(tmp_path, hs_m, monkeypatch):
    """Plan 2° east in a forecast's following sea of ``hs_m`` at 18 kn, L = 100 m, avoid."""
    import datetime as dt
    from ship_routing.files.forecast_writer import write_netcdf_waves
    from ship_routing.files.scenario import scenario_from_dict
    from ship_routing.solve import voyage
    lat = np.arange(8.0, 12.0001, 0.25)
    lon = np.arange(-32.0, -25.9999, 0.25)
    start = dt.datetime(2026, 1, 15, tzinfo=dt.timezone.utc)
    ones = np.ones((2, lat.size, lon.size))
    path = tmp_path / ('waves_%g.nc' % hs_m)
    write_netcdf_waves(str(path), lat, lon, [start, start + dt.timedelta(days=3)],
                       {'hs': hs_m * ones, 'dir': 270.0 * ones, 'tp': 10.0 * ones})
    sc = scenario_from_dict({
        'departure': '2026-01-15T00:00:00Z', 'from': [10.0, -31.0], 'to': [10.0, -29.0],
        'land': 'none', 'sea': {'waves': {'type': 'netcdf', 'path': str(path)}},
        'ship': {'model': 'continuous', 'c0_kn': 18.0, 'c1_kn_per_ft': 0.0,
                 'c2_kn_per_ft': 0.0, 'length_m': 100.0},
        'safety': {'high_wave_attack': 'avoid'}})
    asked = []
    sail = voyage.sail

    def counted(*args, **kwargs):
        sailed = sail(*args, **kwargs)
        asked.append(sailed.evaluations)
        return sailed

    monkeypatch.setattr(voyage, 'sail', counted)
    route = sc.plan()
    monkeypatch.setattr(voyage, 'sail', sail)
    return route, sum(asked)


def test_a_forecast_at_exactly_0_04_l_plans_as_one_just_below(tmp_path, monkeypatch):
    """
    Hs = 4.0 m for L = 100 m (issue #21): bounded work, and the answer of Hs just below.

    The forecast's 4 m reaches the ship as 4 m ± round-off; before the gate's
    tolerance the rule switched on and off along the legs and the ETA
    integrator split them until its caps (200 passes, 65536 intervals: ~10⁷
    points asked of the sea, 3.9·10⁶ here).  Now the sea is asked no more than
    for the route at 3.99 m (a few hundred points), the time is the same (the
    chord at 18 kn), and 1 cm above (4.01 m) the ship slows to 40/3 kn (the
    band's lower end, §4.2.2.2): 18/(40/3) = 1.35 times as long.
    """
    below, asked_below = _threshold_plan(tmp_path, 3.99, monkeypatch)
    at, asked_at = _threshold_plan(tmp_path, 4.0, monkeypatch)
    above, _ = _threshold_plan(tmp_path, 4.01, monkeypatch)
    assert asked_at <= max(2 * asked_below, 5000)
    assert at.travel_time_s == pytest.approx(below.travel_time_s, rel=1e-9)
    assert below.travel_time_s == pytest.approx(
        at.distance_m / kn_to_ms(18.0), rel=1e-6)
    # Slowed on the chord: 1.35 times; turning does not help (outside the band at 18 kn
    # the made good down-sea is at most 40/3 kn at any heading) but for the meridians'
    # convergence north of the chord (the route bows 40 n mi north: < 0.3 % less to go).
    ratio = above.travel_time_s / below.travel_time_s
    assert 1.35 * 0.997 < ratio <= 1.35 * (1.0 + 1e-6)
