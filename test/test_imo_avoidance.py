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
    sc = scenario_from_dict({**BASE, 'ship': {**ship, 'roll_period_s': 22.0},
                             'safety': {'parametric_rolling': 'avoid'}})
    assert sc.safety.ship.roll_period_s == 22.0
