# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""A received wave field filled and fitted at receipt, its received values kept exactly."""

import math

import numpy as np
from ship_routing.ros import received_waves as rw
from ship_routing.sea import sea_over_land
from ship_routing.sea.fields import WaveField

NAN = math.nan


def _given(tp=True):
    """Two slabs, 4 x 6: sea in columns 0..1, no data in 2..5 (dir (1, 0), tp 7 there)."""
    hs = np.array([[1.0, 2.0, NAN, NAN, NAN, NAN],
                   [3.0, 4.0, NAN, NAN, NAN, NAN],
                   [5.0, 6.0, NAN, NAN, NAN, NAN],
                   [7.0, 8.0, NAN, NAN, NAN, NAN]])
    hs = np.stack([hs, hs + 1.0])
    ang = np.deg2rad(np.arange(hs.size, dtype=float).reshape(hs.shape) * 7.0)
    dry = np.isnan(hs)
    dir_x = np.where(dry, 1.0, np.cos(ang))
    dir_y = np.where(dry, 0.0, np.sin(ang))
    period = np.where(dry, 7.0, 9.0 + 0.1 * np.arange(hs.size).reshape(hs.shape))
    return WaveField(np.arange(6.0) * 1e4, np.arange(4.0) * 1e4, hs, dir_x, dir_y,
                     tp=period if tp else None, t=[0.0, 3600.0])


def _same(a, b):
    for name in ('hs', 'dir_x', 'dir_y', 'tp'):
        u, v = getattr(a, name), getattr(b, name)
        assert (u is None) == (v is None), name
        if u is not None:
            np.testing.assert_array_equal(u, v, err_msg=name)


def test_a_field_with_missing_coastal_cells_is_filled_and_fitted_at_receipt():
    """Columns 2..3 are within 2 cells of the sea: filled; 4..5 stay missing; splines fitted."""
    given = _given()
    prepared = rw.prepare(given, 2)
    field = prepared.field
    assert np.isfinite(field.hs[:, :, :4]).all() and np.isnan(field.hs[:, :, 4:]).all()
    # The fill itself (sea_over_land's), value for value.
    _same(field, sea_over_land.fill_waves(given, 2))
    # Opened: the columns the fill gave a value in every slab.
    opened = np.zeros((4, 6), dtype=bool)
    opened[:, 2:4] = True
    np.testing.assert_array_equal(prepared.opened.land, opened)
    # The splines a plan samples (hs, the direction) are fitted before the first sample;
    # the period's at the first sample that reads it, the same as fitted with the others.
    assert field._coef_count == 3
    at = (np.array([5e3, 1.5e4, 2.5e4]), np.array([5e3, 1.5e4, 2.5e4]), 1800.0)
    lazy = field.sample(*at).tp
    assert field._coef_count == 4
    fitted = sea_over_land.fill_waves(given, 2)
    fitted.fit_splines()
    np.testing.assert_array_equal(lazy, fitted.sample(*at).tp)
    assert np.isfinite(lazy).all() and (lazy > 9.0).all()


def test_the_received_values_come_back_bit_for_bit_and_refill_as_from_the_message():
    given = _given()
    prepared = rw.prepare(given, 1)
    # Only the cells the fill changed are kept: column 2 in both slabs, 4 values each.
    assert prepared.index.size == 2 * 4
    _same(rw.restore(prepared), given)
    three = rw.refill(prepared, 3)
    _same(three.field, sea_over_land.fill_waves(given, 3))
    assert rw.refill(prepared, 1) is prepared
    off = rw.refill(three, 0)
    _same(off.field, given)
    assert off.opened is None


def test_nothing_missing_or_no_fill_keeps_the_field_itself():
    full = WaveField(np.arange(3.0), np.arange(2.0), np.ones((2, 3)), np.ones((2, 3)),
                     np.zeros((2, 3)))
    prepared = rw.prepare(full, 3)
    assert prepared.field is full and prepared.opened is None and prepared.index is None
    assert full._coef_count == 3
    given = _given(tp=False)
    assert rw.prepare(given, 0).field is given
    assert rw.restore(rw.prepare(given, 0)) is given
    _same(rw.restore(rw.prepare(given, 2)), given)


def test_filling_the_received_arrays_in_place_gives_the_same_field_and_record():
    """consume=True fills the decoder's own arrays: the same values, kept cells and opened."""
    for cells in (1, 3):
        copied = rw.prepare(_given(), cells)
        given = _given()
        hs = given.hs
        consumed = rw.prepare(given, cells, consume=True)
        assert consumed.field.hs is hs                     # no second copy of the forecast
        _same(consumed.field, copied.field)
        np.testing.assert_array_equal(consumed.index, copied.index)
        for a, b in zip(consumed.received, copied.received):
            np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(consumed.opened.land, copied.opened.land)
        _same(rw.restore(consumed), _given())
        assert not consumed.field.hs.flags.writeable
