# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""route_planner's miniature plan at configure: a real plan's kernels loaded, stopped on demand."""

import math
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
import ship_routing
from ship_routing.ros import planning
from ship_routing.ros import warm_plan
from ship_routing.solve import pipeline
from ship_routing.units import kn_to_ms, nm_to_m


@pytest.mark.parametrize('spacing_nm', [1.0, 60.0, 250.0])
def test_the_miniature_sea_has_cells_to_fill_land_and_navigable_ends(spacing_nm):
    """A 2 x 2 corner without data in every slab, a land block, the ends 10 spacings apart."""
    spacing = nm_to_m(spacing_nm)
    waves, currents, land, start, goal = warm_plan.miniature_sea(spacing)
    assert waves.shape == (warm_plan.SLABS, warm_plan.NY, warm_plan.NX)
    assert np.isnan(waves.hs).sum() == 4 * warm_plan.SLABS
    assert np.isnan(waves.hs[:, -2:, -2:]).all()
    assert land.land.sum() == 4
    assert waves.x[-1] - waves.x[0] == pytest.approx(warm_plan.LENGTH_SPACINGS * spacing)
    assert math.dist(start, goal) == pytest.approx(10.0 * spacing)
    for x, y in (start, goal):
        assert not land.is_land(np.array([x]), np.array([y]))[0]
        assert waves.has_data(np.array([x]), np.array([y]))[0]
    assert currents.t.size == 2 and np.isfinite(currents.u).all()


def test_it_plans_start_to_goal_no_faster_than_the_ship_and_the_strongest_current_allow():
    """The route joins the ends in at least chord / (calm speed + |current| max), at most GC's."""
    ship = pipeline.make_ship('eq13')
    settings = planning.Settings(spacing_m=nm_to_m(60.0))
    plan = warm_plan.run(ship, settings, 3)
    xy = np.asarray(plan.route.xy)
    _, _, _, start, goal = warm_plan.miniature_sea(settings.spacing_m)
    np.testing.assert_allclose(xy[0], start, atol=1e-6)
    np.testing.assert_allclose(xy[-1], goal, atol=1e-6)
    waves, currents, *_ = warm_plan.miniature_sea(settings.spacing_m)
    fastest = kn_to_ms(18.0) + float(np.hypot(currents.u, currents.v).max())
    time_s = plan.route.travel_time_s
    assert math.dist(start, goal) / fastest <= time_s
    # And no slower than the great circle sailed through the same sea (the pipeline keeps
    # the better), which Hs 2-4 m slows by about 30 % against the calm chord.
    assert time_s <= plan.route.great_circle_time_s
    assert plan.route.great_circle_time_s > 1.2 * math.dist(start, goal) / kn_to_ms(18.0)


@pytest.mark.parametrize('cells', [0, 3])
def test_it_plans_the_node_prepared_waves_with_the_current_and_the_land(monkeypatch, cells):
    """The pipeline gets the waves filled ``cells`` cells, the fitted current, the land, stop."""
    seen, nearest = {}, []

    def plan(ship, waves, start, goal, settings, **kwargs):
        seen.update(kwargs, waves=waves, start=start, goal=goal)
        return 'the plan'
    monkeypatch.setattr(planning, 'plan', plan)
    monkeypatch.setattr(warm_plan.corridor, 'load_kernels', lambda: nearest.append('loaded'))

    def stop():
        return False
    spacing = nm_to_m(60.0)
    assert warm_plan.run(pipeline.make_ship('eq13'), planning.Settings(spacing_m=spacing),
                         cells, stop=stop) == 'the plan'
    # The 2 x 2 corner is within 3 cells of the sea: filled, or left missing with 0.
    assert np.isnan(seen['waves'].hs).sum() == (0 if cells else 4 * warm_plan.SLABS)
    assert seen['waves'].no_data_fixed_in_time()
    assert seen['waves']._coef_count == 3              # hs and the direction fitted
    currents = seen['currents']
    assert currents._coef_count == 2 and np.abs(currents.u).max() > 0.1
    assert seen['land'].land.sum() == 4
    assert seen['cancel'] is stop
    assert seen['start'] == (spacing, 0.0) and seen['goal'] == (11.0 * spacing, 0.0)
    assert nearest == ['loaded']                       # the corridor's skipped kernels too


def test_a_stop_ends_it_before_it_starts_or_while_it_plans():
    """stop() True at once: nothing planned; True after some checks: Stopped, not a plan."""
    ship = pipeline.make_ship('eq13')
    settings = planning.Settings(spacing_m=nm_to_m(60.0))
    with pytest.raises(warm_plan.Stopped):
        warm_plan.run(ship, settings, 3, stop=lambda: True)
    calls = []

    def later():
        calls.append(1)
        return len(calls) > 4          # past the preparation, inside the solver
    with pytest.raises(warm_plan.Stopped):
        warm_plan.run(ship, settings, 3, stop=later)
    assert len(calls) >= 5


LOADED = textwrap.dedent("""
    import sys
    from numba.core.registry import CPUDispatcher

    def loaded():
        '''Return {(module.kernel, signature)} of ship_routing's compiled kernels so far.'''
        out = set()
        for name, mod in list(sys.modules.items()):
            if name.startswith('ship_routing'):
                for key, value in list(vars(mod).items()):
                    if isinstance(value, CPUDispatcher):
                        out.update((name + '.' + key, str(sig)) for sig in value.overloads)
        return out
""")

REAL_PLAN = LOADED + textwrap.dedent("""
    import numpy as np
    from ship_routing.ros import planning, received_waves, warm_plan
    from ship_routing.sea import fields
    from ship_routing.solve import pipeline
    from ship_routing.units import nm_to_m

    ship = pipeline.make_ship('eq13')
    settings = planning.Settings(spacing_m=nm_to_m(30.0))
    planning.prepare_kernels()
    warm_plan.run(ship, settings, 3)
    before = loaded()
    # Another sea, as a forecast comes: 5 slabs of 61 x 31 cells, a coast without data
    # and its land, a current across the route; planned as route_planner plans.
    x = np.linspace(0.0, nm_to_m(900.0), 61)
    y = np.linspace(nm_to_m(-300.0), nm_to_m(300.0), 31)
    t = np.arange(5) * 12 * 3600.0
    gx, gy = np.meshgrid(np.linspace(0, 1, 61), np.linspace(0, 1, 31))
    hs = np.stack([1.5 + 4.0 * np.exp(-((gx - 0.2 * k) ** 2 + (gy - 0.5) ** 2) * 8.0)
                   for k in range(5)])
    dry = (gy > 0.8) & (gx > 0.4) & (gx < 0.7)
    hs[:, dry] = np.nan
    ang = np.broadcast_to(np.pi * (1.0 + 0.5 * gy), hs.shape)
    waves = fields.WaveField(x, y, hs, np.cos(ang), np.sin(ang), tp=np.full(hs.shape, 9.0), t=t)
    prepared = received_waves.prepare(waves, 3, consume=True)
    u = np.broadcast_to(0.8 * np.sin(np.pi * gy), (3,) + gx.shape)
    currents = fields.CurrentField(x, y, u, -0.3 * u, t=t[:3])
    currents.fit_splines()
    land = fields.LandMask(x, y, (gy > 0.9) & (gx > 0.45) & (gx < 0.65))
    plan = planning.plan(ship, prepared.field, (nm_to_m(30.0), 0.0), (nm_to_m(870.0), 0.0),
                         settings, currents=currents, land=land, cancel=lambda: False)
    assert plan.route.travel_time_s > 0.0
    print(len(before), sorted(loaded() - before))
""")


def test_after_it_a_plan_of_another_sea_loads_no_kernel_more():
    """In a fresh process: every kernel a route_planner plan calls was loaded by it."""
    # The package this process imported (a mutation run's copy too), in this environment,
    # before the path this process was given (a mutation run's mutmut, ``make mutants``).
    root = os.path.dirname(os.path.dirname(os.path.abspath(ship_routing.__file__)))
    path = [root] + [p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(path), OPENBLAS_NUM_THREADS='1')
    out = subprocess.run([sys.executable, '-c', REAL_PLAN], env=env, capture_output=True,
                         text=True, timeout=900, check=False)
    assert out.returncode == 0, out.stderr[-3000:]
    count, missing = out.stdout.strip().split(' ', 1)
    assert int(count) >= 10               # it loaded the kernels (not a vacuous snapshot)
    assert missing == '[]'
