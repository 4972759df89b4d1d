# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Departure sweeps, ensembles and fleets, serial and on a real Dask LocalCluster (issue #10)."""

import contextlib
import os
import socket
import subprocess
import sys
import warnings

import numpy as np
import pytest

from ship_routing import batch
from ship_routing.sea import fields
from ship_routing.sea import speed_models
from ship_routing.solve import pipeline
from ship_routing.units import h_to_s, kn_to_ms, nm_to_m

SHIP = speed_models.ContinuousWaveModel.named('eq13')      # 18 - (0.30 + 0.15 cos) H kn
X = nm_to_m(np.linspace(-60.0, 660.0, 37))
Y = nm_to_m(np.linspace(-240.0, 240.0, 25))
START, GOAL = (0.0, 0.0), (nm_to_m(600.0), 0.0)
SETTINGS = pipeline.Settings(case=2, spacing_m=nm_to_m(60.0), tol_m=nm_to_m(0.01))


def _storm_passes(t_calm_h):
    """Head seas of 8 m everywhere until t_calm_h - 6 h, calm from t_calm_h on (6-hourly slabs)."""
    t_h = np.arange(0.0, 121.0, 6.0)
    hs = np.where(t_h < t_calm_h, 8.0, 0.0)[:, None, None] * np.ones((1, Y.size, X.size))
    towards_west = -np.ones_like(hs)
    return fields.WaveField(X, Y, hs, towards_west, np.zeros_like(hs), t=h_to_s(t_h))


def test_sweep_finds_the_first_departure_after_the_storm_has_crossed():
    """Storm until 36 h (gone by 42 h): leaving at 42 h sails calm water, 600 n mi / 18 kn."""
    sea = batch.SeaFields(waves=_storm_passes(42.0))
    departures = h_to_s(np.arange(0.0, 61.0, 6.0))
    result = batch.sweep(SHIP, sea, START, GOAL, SETTINGS, departures, serial=True)
    rows = result.rows()
    assert result.best == 7 and rows[7]['best'] and sum(r['best'] for r in rows) == 1
    calm_h = 600.0 / 18.0
    assert rows[7]['travel_time_s'] == pytest.approx(h_to_s(calm_h), rel=1e-6)
    # Leaving earlier meets the 8 m head sea (18 - 0.45 x 26.2 ft = 6.2 kn) for a while.
    for k in range(7):
        assert rows[k]['travel_time_s'] > h_to_s(calm_h) * 1.05, k
        assert rows[k]['max_hs_m'] == pytest.approx(8.0, abs=1e-9)
    assert rows[7]['max_hs_m'] == 0.0
    assert rows[0]['travel_time_s'] > h_to_s(36.0)       # 6.2 kn for most of 36 h first
    assert all(r['converged'] for r in rows)


def _storm(centre_y_nm, peak_m=10.0, sigma_nm=45.0):
    gx, gy = np.meshgrid(X, Y)
    r2 = (gx - nm_to_m(300.0)) ** 2 + (gy - nm_to_m(centre_y_nm)) ** 2
    return peak_m * np.exp(-0.5 * r2 / nm_to_m(sigma_nm) ** 2)


def _member(*centres_nm):
    hs = np.maximum.reduce([_storm(c) for c in centres_nm])
    return batch.SeaFields(waves=fields.WaveField(X, Y, hs, -np.ones_like(hs),
                                                  np.zeros_like(hs)))


def test_ensemble_worst_recommends_the_route_that_avoids_every_storm():
    """Members differ only in where the storm lies; the control holds all three storms."""
    members = {'north': _member(60.0), 'centre': _member(0.0), 'south': _member(-60.0)}
    result = batch.ensemble(SHIP, members, START, GOAL, SETTINGS, deterministic=_member(
        60.0, 0.0, -60.0), objective='worst', serial=True)
    assert set(result.times_s) == {'north', 'centre', 'south', 'deterministic'}
    assert result.recommended == 'deterministic'
    route = result.outcomes['deterministic'].route
    for name, member in members.items():
        hs = member.waves.sample(route.xy[:, 0], route.xy[:, 1]).hs
        assert hs.max() < 2.0, name                       # clear of every storm's core
    worst = {name: s['worst'] for name, s in result.stats.items()}
    assert all(worst['deterministic'] < w for n, w in worst.items() if n != 'deterministic')
    # Each member's own route is the fastest in its own member (it was planned there).
    for name in members:
        own = result.times_s[name][name]
        assert all(own <= result.times_s[other][name] * (1 + 1e-9) for other in result.times_s)
    stats = result.stats['north']
    times = sorted(result.times_s['north'].values())
    assert stats['worst'] == times[-1] and stats['mean'] == pytest.approx(np.mean(times))
    assert stats['p90'] == pytest.approx(np.percentile(times, 90.0))


def _current_ramp(peak_kn):
    """Return a uniform fair current along +x: 0 until 12 h, ``peak_kn`` from 24 h."""
    t_h = np.arange(0.0, 61.0, 6.0)
    u = kn_to_ms(peak_kn) * np.clip((t_h - 12.0) / 12.0, 0.0, 1.0)
    shape = (t_h.size, Y.size, X.size)
    return fields.CurrentField(X, Y, u[:, None, None] * np.ones(shape), np.zeros(shape),
                               t=h_to_s(t_h))


def _ramp_crossing_s(peak_kn, departure_s, distance_m=nm_to_m(100.0), speed_kn=10.0):
    """Return T with distance = V·T + ∫ u dt over [t0, t0 + T] (the ramp's closed form)."""
    from scipy.optimize import brentq
    c, v = kn_to_ms(peak_kn), kn_to_ms(speed_kn)
    t12, t24 = h_to_s(12.0), h_to_s(24.0)

    def drift(t):                       # ∫_0^t u dt
        ramp = np.clip(t - t12, 0.0, t24 - t12)
        return c * (0.5 * ramp ** 2 / (t24 - t12) + max(0.0, t - t24))
    return brentq(lambda T: v * T + drift(departure_s + T) - drift(departure_s) - distance_m,
                  1.0, distance_m / v, xtol=1e-9)


CALM = fields.WaveField(X, Y, np.zeros((Y.size, X.size)), np.ones((Y.size, X.size)),
                        np.zeros((Y.size, X.size)))
SHIP10 = speed_models.ConstantSpeed(10.0)
GOAL100 = (nm_to_m(100.0), 0.0)


def test_sweep_prices_each_departure_in_the_sea_of_its_own_time():
    # 100 n mi at 10 kn in a fair current that rises from 0 at 12 h to 2 kn at 24 h: a
    # departure at 0 h sails in slack water (10 h), later ones ride more of the ramp.
    sea = batch.SeaFields(waves=CALM, currents=_current_ramp(2.0))
    departures = h_to_s(np.array([0.0, 6.0, 12.0, 18.0, 24.0]))
    result = batch.sweep(SHIP10, sea, START, GOAL100, SETTINGS, departures, serial=True)
    rows = result.rows()
    for row, t0 in zip(rows, departures):
        assert row['travel_time_s'] == pytest.approx(_ramp_crossing_s(2.0, t0), rel=1e-6), t0
    assert rows[0]['travel_time_s'] == pytest.approx(h_to_s(10.0), rel=1e-9)
    assert result.best == 4 and rows[4]['travel_time_s'] == pytest.approx(h_to_s(100 / 12))


def test_ensemble_plans_and_cross_sails_every_member_from_the_departure():
    # Members differ in the ramp's strength; leaving at 18 h each route (the chord) takes,
    # in each member, that member's closed form from 18 h: not from the forecast's start.
    members = {'weak': batch.SeaFields(waves=CALM, currents=_current_ramp(1.0)),
               'strong': batch.SeaFields(waves=CALM, currents=_current_ramp(3.0))}
    t0 = h_to_s(18.0)
    result = batch.ensemble(SHIP10, members, START, GOAL100, SETTINGS, departure_time_s=t0,
                            serial=True)
    want = {'weak': _ramp_crossing_s(1.0, t0), 'strong': _ramp_crossing_s(3.0, t0)}
    assert want['strong'] < want['weak'] < h_to_s(9.5)
    for route_name in members:
        for member, expected in want.items():
            assert result.times_s[route_name][member] == pytest.approx(expected, rel=1e-6)


def test_ensemble_refuses_an_unknown_objective():
    with pytest.raises(ValueError, match='objective must be one of'):
        batch.ensemble(SHIP, {'a': _member(0.0)}, START, GOAL, SETTINGS, objective='median',
                       serial=True)


def test_fleet_plans_every_voyage_in_order_and_refuses_duplicate_names():
    calm = batch.SeaFields()
    voyages = [batch.Voyage('east', START, GOAL, 0.0, SHIP),
               batch.Voyage('north', START, (0.0, nm_to_m(120.0)), 0.0,
                            speed_models.ConstantSpeed(12.0))]
    out = batch.fleet(voyages, calm, SETTINGS, serial=True)
    assert [o.name for o in out] == ['east', 'north']
    assert out[0].route.travel_time_s == pytest.approx(nm_to_m(600.0) / kn_to_ms(18.0),
                                                       rel=1e-9)
    assert out[1].route.travel_time_s == pytest.approx(nm_to_m(120.0) / kn_to_ms(12.0),
                                                       rel=1e-9)
    with pytest.raises(ValueError, match='voyage names must be unique'):
        batch.fleet(voyages + voyages[:1], calm, SETTINGS, serial=True)


def test_a_refused_job_is_an_outcome_not_an_exception():
    job = batch.Job('same place', SHIP, START, START, SETTINGS)
    (out,) = batch.run([job], {'forecast': batch.SeaFields()}, serial=True)
    assert out.route is None and out.error_code == 208 and 'equals the start' in out.error


#: Page faults met by allocating, filling and freeing a 1 MiB (256-page) array 20 times.
FAULT_PROBE = """
import resource
import numpy as np

def faults():
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    for _ in range(20):
        np.ones(2 ** 17).sum()
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before
"""


def _fault_probe():
    """Return the probe's page faults in this process, its second run (the heap has grown)."""
    space = {}
    exec(FAULT_PROBE, space)
    space['faults']()
    return space['faults']()


@pytest.mark.skipif(not sys.platform.startswith('linux'), reason='glibc mallopt')
def test_tune_malloc_undoes_dasks_trim_threshold():
    """
    Under Dask's MALLOC_TRIM_THRESHOLD_=65536 every freed 1 MiB buffer is unmapped.

    The next one is then mapped and faulted in afresh (256 pages each of the
    20 times); after :func:`batch.tune_malloc` the freed buffer is reused.
    """
    script = FAULT_PROBE + (
        'from ship_routing import batch\n'
        'faults()\n'
        'print(faults(), batch.tune_malloc(), faults(), faults())\n')
    env = dict(os.environ, MALLOC_TRIM_THRESHOLD_='65536')
    out = subprocess.run([sys.executable, '-c', script], env=env, check=True,
                         capture_output=True, text=True).stdout.split()
    untuned, tuned = int(out[0]), int(out[3])
    assert out[1] == 'True'
    assert untuned >= 20 * 256                  # every array faulted in afresh
    assert tuned < 256                           # not one array's worth in 20


def _held_port(port):
    """Return a socket listening on 127.0.0.1:``port``, or None where another process has it."""
    held = socket.socket()
    try:
        held.bind(('127.0.0.1', port))
        held.listen()
    except OSError:
        held.close()
        return None
    return held


def test_serial_and_dask_localcluster_give_bitwise_equal_routes():
    """
    A real LocalCluster on loopback (2 workers) from batch.client, its malloc tuned.

    Untuned (Dask's MALLOC_TRIM_THRESHOLD_) a worker's probe meets 20 x 256 faults.
    With the dashboard's port 8787 taken (here, or by another cluster) no
    dashboard and no warning: the scheduler's HTTP routes are on a free port.
    """
    pytest.importorskip('dask.distributed')
    sea = batch.SeaFields(waves=_storm_passes(30.0))
    departures = h_to_s(np.array([0.0, 12.0, 24.0, 36.0]))
    serial = batch.sweep(SHIP, sea, START, GOAL, SETTINGS, departures, serial=True)
    environment = dict(os.environ)
    with contextlib.ExitStack() as stack:
        held = _held_port(8787)
        if held is not None:
            stack.callback(held.close)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter('always')
            client = stack.enter_context(batch.client(n_workers=2))
        assert not [w for w in caught if '8787' in str(w.message)], caught
        scheduler = client.cluster.scheduler
        assert scheduler.http_server.port != 8787
        routes = [rule.matcher.regex.pattern
                  for rule in scheduler.http_application.wildcard_router.rules]
        assert routes and not any('status' in r for r in routes), routes   # no dashboard
        assert dict(os.environ) == environment       # not Dask's MALLOC_TRIM_THRESHOLD_ etc.
        dask = batch.sweep(SHIP, sea, START, GOAL, SETTINGS, departures, client=client)
        faults = client.run(_fault_probe)
        profiled = client.run(lambda dask_worker: 'profile' in dask_worker.periodic_callbacks)
    assert len(faults) == 2 and not any(profiled.values())      # no dashboard reads it
    if sys.platform.startswith('linux'):
        assert all(f < 256 for f in faults.values()), faults
    assert dask.best == serial.best
    for a, b in zip(serial.outcomes, dask.outcomes):
        assert a.route.travel_time_s == b.route.travel_time_s
        assert np.array_equal(a.route.xy, b.route.xy)
        assert np.array_equal(a.route.eta_s, b.route.eta_s)
        assert a.max_hs_m == b.max_hs_m or (np.isnan(a.max_hs_m) and np.isnan(b.max_hs_m))


def test_ensemble_reports_each_routes_fuel_and_co2_with_a_ship_file():
    """Calm members, P ∝ V³ at 0.6 MCR ('time'): V = (P/c)^(1/3), fuel SFOC·P·d/V, CO₂ 3.114×."""
    from ship_routing import batch_cli
    from ship_routing.sea.performance import ShipPerformance
    from ship_routing.solve.objective import Voyage
    mcr, sfoc = 30000.0, 170.0
    cube = [[v, mcr * (v / 25.0) ** 3] for v in np.arange(10.0, 25.001, 0.05)]
    voyage = Voyage(ShipPerformance(cube, mcr, sfoc, 'HFO', 0.7), 'time',
                    max_power_kw=0.6 * mcr)
    calm = fields.WaveField(X, Y, np.zeros((Y.size, X.size)), np.ones((Y.size, X.size)),
                            np.zeros((Y.size, X.size)))
    members = {'a': batch.SeaFields(waves=calm), 'b': batch.SeaFields(waves=calm)}
    ship = voyage.ship_at(voyage.power_limit_kw)
    result = batch.ensemble(ship, members, START, GOAL, SETTINGS, voyage=voyage, serial=True)
    v = (0.6 * mcr / (mcr / kn_to_ms(25.0) ** 3)) ** (1.0 / 3.0)
    fuel_kg = sfoc / 3.6e6 * 0.6 * mcr * GOAL[0] / v
    for name in members:
        route = result.outcomes[name].route
        assert route.fuel_kg == pytest.approx(fuel_kg, rel=1e-4)
        assert route.co2_kg == pytest.approx(3.114 * route.fuel_kg, rel=1e-12)
    rows = [{'name': n, 'mark': '', 'travel_time_h': 1.0, 'mean_h': 1.0, 'p90_h': 1.0,
             'worst_h': 1.0, 'max_hs_m': 0.0, 'converged': True, 'error': None,
             'fuel_t': result.outcomes[n].route.fuel_kg / 1000.0,
             'co2_t': batch_cli._co2_t(result.outcomes[n].route)} for n in members]
    assert 'fuel_t' in batch_cli.ENSEMBLE_ROUTE_KEYS and 'co2_t' in batch_cli.ENSEMBLE_ROUTE_KEYS
    table = batch_cli.format_table(rows, batch_cli._with_fuel(batch_cli.ENSEMBLE_COLUMNS, rows))
    assert 'fuel t' in table and 'CO2 t' in table
    assert ('%.1f' % (3.114 * fuel_kg / 1000.0)) in table


def _cube_voyage(required_s):
    from ship_routing.sea.performance import ShipPerformance
    from ship_routing.solve.objective import Voyage
    cube = [[v, 30000.0 * (v / 25.0) ** 3] for v in np.arange(10.0, 25.001, 0.05)]
    return Voyage(ShipPerformance(cube, 30000.0, 170.0, 'HFO', 0.7), 'fuel',
                  required_s=required_s)


def test_a_fuel_ensemble_sails_each_routes_rta_schedule_through_every_member():
    """
    Calm members, P ∝ V³, uniform currents along the track of 0, +1 and −1.5 kn; RTA at 15 kn.

    Every member's route is the straight line; scheduled for the RTA in a
    member of current c it sails V = d/T − c on every leg and burns
    SFOC·k·V³·T (closed form, 1e-4): the fuel per member, its mean, P90
    and worst, nothing late, arriving by the RTA.  The plan of member a as
    published (V_a = d/T − c_a held on every leg) through member m takes
    d/(V_a + c_m), burns SFOC·k·V_a³·d/(V_a + c_m) and is late by what
    that exceeds T.
    """
    t = GOAL[0] / kn_to_ms(15.0)
    voyage = _cube_voyage(t)
    currents = {'still': 0.0, 'fair': kn_to_ms(1.0), 'foul': -kn_to_ms(1.5)}
    members = {n: batch.SeaFields(currents=fields.UniformCurrent(c, 0.0))
               for n, c in currents.items()}
    ship = voyage.ship_at(voyage.power_limit_kw)
    result = batch.ensemble(ship, members, START, GOAL, SETTINGS, voyage=voyage, serial=True,
                            objective='worst')
    k = 30000.0 / kn_to_ms(25.0) ** 3
    want = {n: 170.0 / 3.6e6 * k * (GOAL[0] / t - c) ** 3 * t for n, c in currents.items()}
    for name in members:
        assert set(result.fuel_kg[name]) == set(members)
        for m in members:
            assert result.fuel_kg[name][m] == pytest.approx(want[m], rel=1e-4)
            assert result.late_s[name][m] == 0.0
            assert result.times_s[name][m] <= t * (1.0 + 1e-8)
        values = np.array([want[m] for m in members])
        assert result.fuel_stats[name]['mean'] == pytest.approx(values.mean(), rel=1e-4)
        assert result.fuel_stats[name]['p90'] == pytest.approx(np.percentile(values, 90.0),
                                                               rel=1e-4)
        assert result.fuel_stats[name]['worst'] == pytest.approx(want['foul'], rel=1e-4)
        assert result.late_stats[name]['worst'] == 0.0
        # Its own plan's fuel is its own member's closed form.
        assert result.outcomes[name].route.fuel_kg == pytest.approx(want[name], rel=1e-4)
        # The plan as published: its speeds held through every member.
        v = GOAL[0] / t - currents[name]
        held_t = {m: GOAL[0] / (v + c) for m, c in currents.items()}
        for m in members:
            assert result.not_held[name][m] == 0
            assert result.held_times_s[name][m] == pytest.approx(held_t[m], rel=1e-6)
            assert result.held_fuel_kg[name][m] == pytest.approx(
                170.0 / 3.6e6 * k * v ** 3 * held_t[m], rel=1e-5)
            late = held_t[m] - t
            if abs(late) > 60.0:
                assert result.held_late_s[name][m] == (pytest.approx(late, rel=1e-5)
                                                       if late > 0.0 else 0.0)
        held_fuel = [result.held_fuel_kg[name][m] for m in members]
        assert result.held_fuel_stats[name]['worst'] == max(held_fuel)
        assert result.held_late_stats[name]['worst'] == max(result.held_late_s[name].values())
        assert result.wait_s is None and result.held_wait_s is None     # no window
    # A plan made for a fair current is late in a foul one: (d/(V + c) − T).
    v_fair = GOAL[0] / t - currents['fair']
    assert result.held_late_s['fair']['foul'] == pytest.approx(
        GOAL[0] / (v_fair + currents['foul']) - t, rel=1e-5)
    assert result.held_late_s['fair']['foul'] > 3600.0
    assert result.recommended in members and result.voyage_objective == 'fuel'


def test_a_cost_ensemble_keeps_the_eta_windows_earliest_arrival_in_every_member():
    """
    Calm, P ∝ V³ (fuel rate β·V³), cost priced for V* = 15 kn in still water; window [E, L].

    E = d/16 kn, L = d/12.5 kn; members still (c = 0) and fair (+3 kn along
    the track).  Least cost in still water is V* = (λ/2β)^⅓ (arrives d/15:
    in the window); in the fair current 2βV³ + 3βcV² = λ (V ≈ 13.6 kn,
    16.6 kn over the ground) would arrive before the window opens, so it is
    slowed as the plan is, for least fuel by the earliest E: V = d/E − c =
    13 kn, fuel β·13³·E, no wait.  The still plan as published (15 kn held)
    through the fair current arrives d/18 and waits E − d/18.
    """
    from ship_routing.sea.performance import ShipPerformance
    from ship_routing.solve.objective import Voyage
    d = GOAL[0]
    k = 30000.0 / kn_to_ms(25.0) ** 3
    beta = 170.0 / 3.6e6 * k                                   # kg/s per (m/s)³
    lam = 2.0 * beta * kn_to_ms(15.0) ** 3                     # kg/s: V* = 15 kn
    price = 600.0
    charter = lam * price / 1000.0 * 86400.0
    earliest, latest = d / kn_to_ms(16.0), d / kn_to_ms(12.5)
    cube = [[v, 30000.0 * (v / 25.0) ** 3] for v in np.arange(10.0, 25.001, 0.05)]
    voyage = Voyage(ShipPerformance(cube, 30000.0, 170.0, 'HFO', 0.7), 'cost',
                    required_s=latest, window_s=latest - earliest, charter_usd_per_day=charter,
                    fuel_usd_per_t=price)
    currents = {'still': 0.0, 'fair': kn_to_ms(3.0)}
    members = {n: batch.SeaFields(currents=fields.UniformCurrent(c, 0.0))
               for n, c in currents.items()}
    result = batch.ensemble(voyage.ship_at(voyage.power_limit_kw), members, START, GOAL,
                            SETTINGS, voyage=voyage, serial=True)
    v_fair_cost = np.roots([2.0 * beta, 3.0 * beta * currents['fair'], 0.0, -lam])
    v_fair_cost = float(max(r.real for r in v_fair_cost if abs(r.imag) < 1e-12))
    assert (v_fair_cost + currents['fair']) > kn_to_ms(16.5)     # early without the window
    v15, v13 = kn_to_ms(15.0), kn_to_ms(13.0)
    for name in members:
        got = result.times_s[name]
        # The cost's minimum is flat: its speed to the table's PCHIP slope error (1e-5).
        assert got['still'] == pytest.approx(d / v15, rel=1e-5)
        assert result.fuel_kg[name]['still'] == pytest.approx(beta * v15 ** 2 * d, rel=3e-5)
        assert got['fair'] == pytest.approx(earliest, rel=1e-6)
        assert got['fair'] <= earliest * (1.0 + 1e-8)
        assert result.fuel_kg[name]['fair'] == pytest.approx(beta * v13 ** 3 * earliest,
                                                             rel=1e-5)
        for m in members:
            assert result.late_s[name][m] == 0.0
            assert result.wait_s[name][m] == pytest.approx(0.0, abs=1e-3 * earliest)
    # Each member's own plan: what the ensemble reschedules in that member.
    fair_plan = result.outcomes['fair'].route
    assert fair_plan.travel_time_s == pytest.approx(result.times_s['fair']['fair'], rel=1e-7)
    assert fair_plan.fuel_kg == pytest.approx(result.fuel_kg['fair']['fair'], rel=1e-7)
    np.testing.assert_allclose(fair_plan.water_speed_ms, v13, rtol=1e-6)
    # The still plan held (15 kn, to 1e-5) through the fair current arrives early and waits.
    assert result.held_times_s['still']['fair'] == pytest.approx(d / kn_to_ms(18.0), rel=1e-5)
    assert result.held_wait_s['still']['fair'] == pytest.approx(
        earliest - d / kn_to_ms(18.0), rel=2e-4)
    assert result.held_fuel_kg['still']['fair'] == pytest.approx(
        beta * v15 ** 3 * d / kn_to_ms(18.0), rel=5e-5)
    # The fair plan held (13 kn) through still water arrives d/13 kn: in the window.
    assert result.held_times_s['fair']['still'] == pytest.approx(d / v13, rel=1e-6)
    assert result.held_wait_s['fair']['still'] == 0.0
    assert result.held_late_s['fair']['still'] == 0.0
    assert result.voyage_objective == 'cost'
    assert result.criterion == 'mean lateness, then mean cost (USD)'


@pytest.mark.parametrize('statistic, voyage_objective, words', [
    ('worst', None, 'worst travel time'), ('mean', 'time', 'mean travel time'),
    ('p90', 'fuel', 'p90 lateness, then p90 fuel (t)'),
    ('worst', 'cost', 'worst lateness, then worst cost (USD)')])
def test_an_ensembles_criterion_names_what_its_objective_minimises(statistic, voyage_objective,
                                                                   words):
    """The words of the recommendation (tables, the picture's title): fuel and cost, not time."""
    from ship_routing.files import batch_report
    assert batch.criterion(statistic, voyage_objective) == words
    result = batch.Ensemble({}, {}, {}, statistic, 'a', fuel_kg={} if voyage_objective in (
        'fuel', 'cost') else None, voyage_objective=voyage_objective)
    assert batch_report.ensemble_title('run', '2026-01-15T00:00:00Z', result) == \
        'run, departure 2026-01-15T00:00:00Z: a route by least ' + words


def test_a_fuel_ensemble_of_one_sea_gives_each_route_its_own_plans_fuel():
    """
    Two members that are the same sea (a 4 kn jet off the chord): every statistic is the plan's.

    And an RTA earlier than the fastest arrival is late in every member by
    the plan's own lateness; the plan held at its own speeds is the plan.
    """
    from test_fuel_route import Jet
    jet = batch.SeaFields(currents=Jet(kn_to_ms(4.0), nm_to_m(100.0), nm_to_m(30.0)))
    members = {'a': jet, 'b': jet}
    for speed_kn, late in ((13.0, False), (40.0, True)):
        voyage = _cube_voyage(GOAL[0] / kn_to_ms(speed_kn))
        ship = voyage.ship_at(voyage.power_limit_kw)
        result = batch.ensemble(ship, members, START, GOAL, SETTINGS, voyage=voyage,
                                serial=True)
        for name in members:
            route = result.outcomes[name].route
            assert (route.late_s > 0.0) == late
            for stat in ('mean', 'p90', 'worst'):
                assert result.fuel_stats[name][stat] == pytest.approx(route.fuel_kg, rel=1e-6)
                assert result.stats[name][stat] == pytest.approx(route.travel_time_s, rel=1e-6)
                assert result.late_stats[name][stat] == pytest.approx(route.late_s, rel=1e-6,
                                                                      abs=1e-6)
                # The plan as published, held through its own sea: the plan.
                assert result.held_fuel_stats[name][stat] == pytest.approx(route.fuel_kg,
                                                                           rel=1e-9)
                assert result.held_late_stats[name][stat] == pytest.approx(
                    route.late_s, rel=1e-9, abs=1e-6)
            for m in members:
                assert result.held_times_s[name][m] == pytest.approx(route.travel_time_s,
                                                                     rel=1e-9)
                assert result.not_held[name][m] == 0
