# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""A leg is navigable only if every dense sample along it is (issue #7: no leg on land)."""

import numpy as np
import pytest

from ship_routing.sea import fields
from ship_routing.sea import motion
from ship_routing.sea import reference_problems as rp
from ship_routing.sea import speed_models
from ship_routing.solve import legs

AXIS = np.arange(0.0, 101.0, 1.0) * 1000.0            # 1 km cells over 100 km


def _sea_with_wall(x0_km, y0_km, y1_km, width_cells=1):
    """Return a sea with a one-cell-thick north-south wall at x0 from y0 to y1 (km)."""
    land = np.zeros((AXIS.size, AXIS.size), dtype=bool)
    ix = int(round(x0_km))
    land[int(round(y0_km)):int(round(y1_km)) + 1, ix:ix + width_cells] = True
    mask = fields.LandMask(AXIS, AXIS, land)
    return motion.Sea(speed_models.ConstantSpeed(10.0), land=mask)


def test_a_leg_across_a_thin_wall_is_not_navigable_though_both_ends_are():
    sea = _sea_with_wall(50.0, 20.0, 80.0)
    ok = legs.segments_navigable(sea, [10e3, 10e3, 10e3], [50e3, 10e3, 90e3],
                                 [90e3, 90e3, 90e3], [50e3, 10e3, 90e3])
    # Through the wall; south of it (y = 10 km); north of it (y = 90 km).
    np.testing.assert_array_equal(ok, [False, True, True])
    assert bool(sea.navigable(10e3, 50e3)) and bool(sea.navigable(90e3, 50e3))


def test_the_default_step_resolves_a_wall_of_one_cell():
    """Half the finest grid spacing: 500 m samples cannot step over a 1 km cell."""
    sea = _sea_with_wall(50.0, 0.0, 100.0)
    assert legs.default_step(sea) == pytest.approx(500.0)
    # A diagonal leg crossing the wall at an arbitrary point.
    assert not legs.segments_navigable(sea, 3.3e3, 7.7e3, 97.1e3, 91.3e3)[0]
    # Samples 4 km apart (x = 11, 15, ..., 47, 51 km) step over the cell [49.5, 50.5] km,
    # but the land mask is asked which cells the leg crosses: caught at any step.
    x = np.arange(11e3, 91e3 + 1.0, 4e3)
    assert not sea.land.is_land(x, np.full_like(x, 50e3)).any()
    assert not legs.segments_navigable(sea, 11e3, 50e3, 91e3, 50e3, step_m=4e3)[0]
    assert not legs.segments_navigable(sea, 11e3, 50e3, 91e3, 50e3)[0]


def test_sample_counts_keep_samples_at_most_a_step_apart():
    n = legs.sample_count(np.array([0.0, 999.0, 1000.0, 1001.0]), 100.0)
    np.testing.assert_array_equal(n, [2, 11, 11, 12])
    assert legs.sample_count(np.array([5.0]), None)[0] == legs.DEFAULT_SAMPLES
    assert legs.sample_count(np.array([1e12]), 1.0)[0] == legs.MAX_SAMPLES


def test_time_is_passed_per_segment():
    """A wave field whose data vanish (NaN) after t = 1 h: the same leg is navigable before."""
    x = y = np.linspace(0.0, 100e3, 11)
    hs = np.ones((2, 11, 11))
    hs[1, 5, 5] = np.nan
    waves = fields.WaveField(x, y, hs, np.ones_like(hs), np.zeros_like(hs), t=[0.0, 3600.0],
                             interpolation='linear')
    sea = motion.Sea(speed_models.ConstantSpeed(10.0), waves=waves)
    ok = legs.segments_navigable(sea, [5e3, 5e3], [50e3, 50e3], [95e3, 95e3], [50e3, 50e3],
                                 t=[0.0, 3600.0])
    np.testing.assert_array_equal(ok, [True, False])


def test_a_medium_without_navigable_is_probed_in_every_direction():
    """Zermelo u = 0.8 y, V = 1: at y = -2 the current (1.6) beats the ship going east only."""
    def shear(x, y):
        return 0.8 * y, 0.0 * y

    medium = rp.ZermeloMedium(lambda x, y: np.ones_like(x), current=shear)
    east = np.asarray(medium.made_good(1.0, -2.0, 0.0).feasible)
    assert not bool(east)                                 # one direction is closed ...
    assert bool(legs.navigable_points(medium, 1.0, -2.0))  # ... the water is not
    assert legs.segments_navigable(medium, 0.0, -2.0, 3.0, -2.0)[0]


def test_no_segments_gives_an_empty_answer():
    assert legs.segments_navigable(motion.Sea(speed_models.ConstantSpeed(10.0)), [], [], [],
                                   []).size == 0


def test_a_clipped_corner_of_a_land_cell_is_caught_however_short():
    """A leg that cuts a 1 m triangle off a cell's corner: no sample lands there, the cells do."""
    sea = _sea_with_wall(50.0, 50.0, 50.0)                 # one land cell [49.5, 50.5] km
    # y = x - 0.999 km passes 1 m inside the cell's south-east corner (50.5, 49.5) km.
    a = np.array([40e3, 39.001e3])
    b = a + 20e3
    assert not legs.segments_navigable(sea, a[0], a[1], b[0], b[1])[0]
    # 2 m further south-east it misses the cell and is navigable.
    assert legs.segments_navigable(sea, a[0], a[1] - 2.0, b[0], b[1] - 2.0)[0]
    hit = sea.land.segments_hit([a[0], a[0], 0.0], [a[1], a[1] - 2.0, 0.0],
                                [b[0], b[0], 1e3], [b[1], b[1] - 2.0, 0.0])
    np.testing.assert_array_equal(hit, [True, False, False])
    # Dense samples alone (every 500 m) would have missed the clip.
    x = np.linspace(a[0], b[0], 57)
    assert not sea.land.is_land(x, x - 0.999e3).any()
