# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
A received wave field made ready for planning when it arrives (issue 17).

The node fills a ``wave_field`` sea over land
(:func:`ship_routing.sea.sea_over_land.fill_waves`) and fits the cubic
splines a plan samples (:meth:`ship_routing.sea.fields.WaveField.fit_splines`:
``hs`` and the direction's two, :data:`FITTED`) at receipt, not at its
first plan; the period's (``tp``: 20 MB and a quarter of the fit for an
ocean forecast) are fitted at the first sample that reads them (a ship
model or a safety rule that uses the period), the same bits.  It keeps the filled field only: the
received values differ from it only in the cells the fill opened, and
those few are kept (:class:`Prepared`), so that a change of
``sea_over_land_cells`` refills from exactly the values received
(:func:`refill`) without holding a second field of the whole forecast.
The cells the fill opened (NaN ``hs`` in some slab before, in none after)
are kept as a :class:`~ship_routing.sea.fields.LandMask` for the coast
guard (:func:`ship_routing.sea.sea_over_land.coast_guard`).
"""

import dataclasses

import numpy as np

from ship_routing.sea import fields
from ship_routing.sea import sea_over_land

#: The values whose splines are fitted at receipt: ``hs``, ``dir_x``, ``dir_y`` (not ``tp``).
FITTED = fields.WaveField.SEA_STATE_SPLINES


@dataclasses.dataclass(frozen=True)
class Prepared:
    """
    A wave field filled ``cells`` cells sea over land, its splines (:data:`FITTED`) fitted.

    ``field`` the filled :class:`~ship_routing.sea.fields.WaveField` (the
    received one itself when nothing was filled); ``opened`` the cells the
    fill opened (a LandMask on the field's grid) or None; ``index`` the flat
    indices (nt, ny, nx) of the values the fill replaced and ``received``
    their values as received (``hs``, ``dir_x``, ``dir_y``, ``tp`` or None).
    """

    field: object
    cells: int
    opened: object = None
    index: np.ndarray = None
    received: tuple = ()


def prepare(given, cells, consume=False):
    """
    Return the :class:`Prepared` field of the received wave field ``given``.

    Filled ``cells`` cells (0: not filled) and the splines of ``hs`` and the
    direction fitted (a cubic field, :data:`FITTED`), so that its first plan
    samples it without fitting.
    ``consume``: fill ``given``'s own arrays in place (no second copy of the
    forecast) when they are its own; ``given`` must not be used after.
    Else ``given`` is left as it was; drop it to free its arrays.
    """
    cells = sea_over_land.check_cells(cells)
    names = ('hs', 'dir_x', 'dir_y', 'tp')
    nan = np.isnan(given.hs)
    if cells == 0 or not nan.any():
        given.fit_splines(FITTED)
        return Prepared(given, cells)
    was = nan.any(axis=0)
    arrays = [getattr(given, name) for name in names]
    own = consume and all(a is None or (a.base is None and a.flags.owndata) for a in arrays)
    if own:
        # Only cells without hs change: keep what they held, then fill the arrays themselves.
        index = np.flatnonzero(nan)
        del nan
        received = tuple(None if a is None else a.ravel()[index].copy() for a in arrays)
        for a in arrays:
            if a is not None:
                a.setflags(write=True)
        sea_over_land.fill_wave_arrays(*arrays, cells)
        filled = fields.WaveField(given.x, given.y, *arrays[:3], tp=arrays[3], t=given.t,
                                  interpolation=given.interpolation)
        keep = ~np.isnan(filled.hs.ravel()[index])
        index = index[keep]
        received = tuple(None if r is None else r[keep] for r in received)
    else:
        del nan
        filled = sea_over_land.fill_waves(given, cells)
        changed = np.zeros(given.shape, dtype=bool)
        for name in names:
            old, new = getattr(given, name), getattr(filled, name)
            if old is not None:
                changed |= (old != new) & ~(np.isnan(old) & np.isnan(new))
        index = np.flatnonzero(changed)
        received = tuple(None if a is None else a.ravel()[index].copy() for a in arrays)
    del arrays, given
    now = np.isnan(filled.hs).any(axis=0)
    opened = fields.LandMask(filled.x, filled.y, was & ~now) if (was & ~now).any() else None
    filled.fit_splines(FITTED)
    return Prepared(filled, cells, opened, index, received)


def restore(prepared):
    """Return the wave field as it was received (a new WaveField, bit for bit the values)."""
    field = prepared.field
    if prepared.index is None:
        return field
    values = []
    for name, old in zip(('hs', 'dir_x', 'dir_y', 'tp'), prepared.received):
        now = getattr(field, name)
        if now is None:
            values.append(None)
            continue
        arr = np.array(now)
        arr.ravel()[prepared.index] = old
        arr.setflags(write=False)
        values.append(arr)
    return fields.WaveField(field.x, field.y, *values[:3], tp=values[3], t=field.t,
                            interpolation=field.interpolation)


def refill(prepared, cells):
    """Return ``prepared`` filled ``cells`` cells instead (itself when that is its count)."""
    cells = sea_over_land.check_cells(cells)
    if cells == prepared.cells:
        return prepared
    return prepare(restore(prepared), cells)
