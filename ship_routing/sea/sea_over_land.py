# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Sea over land: a forecast's fields carried over its missing cells next to the sea (issue #17).

A wave or ocean model has its own, coarse land-sea mask: a cell of a 0.5°
model whose centre is on land has no value, though most of it may be
navigable water.  Weather-routing and ocean post-processing systems extend
the fields a few cells over the model's land (the "sea-over-land"
extrapolation of ocean-model post-processing, as VISIR-2 does for ship
routing: Mannarini et al. 2024, VISIR-2: ship weather routing in Python,
Geosci. Model Dev. 17) so that the coastline, not the model's mask,
decides where the ship may go.

The method (:func:`fill`): ``cells`` passes; in each, every missing cell
with at least one valid cell among its 8 neighbours (the 3 × 3 block) takes
the plain mean of those valid neighbours' values and becomes valid.  The
passes are Jacobi sweeps (a pass reads only the previous pass' values), so
the answer does not depend on any scan order, and after N passes a cell is
filled exactly when its Chebyshev distance to the nearest valid cell is at
most N field cells; cells farther inland stay missing.  Each time slab is
filled on its own.  A filled value is a convex combination of valid
values, so it never leaves the range of its neighbours (no extrapolation
beyond the data).

* Waves (:func:`fill_waves`): ``hs`` and ``tp`` are averaged; the direction
  as its unit vector, renormalised after averaging (the circular mean).
  Opposite seas cancel: where the mean vector is shorter than
  :data:`MIN_RESULTANT` the direction is undefined and the cell is left
  missing in that pass (a later pass may fill it from more neighbours).
  A wave cell is filled in all its values or in none.
* Currents (:func:`fill_currents`): u and v averaged as components (the
  mean vector is never faster than the fastest neighbour).

``cells`` = 0 returns the field unchanged; at most :data:`MAX_CELLS`.

Once the model's mask no longer keeps the ship off the coast, the coastline
must, to its own resolution: a chart coastline sampled at cell centres may
miss a cape's tip between two centres.  :func:`coast_guard` grows it by one
cell in the cells a fill opened (the planners add it to their land).
"""

import numba
import numpy as np

from ship_routing import numba_cache  # noqa: F401 - kernels load cached, without the compiler
from ship_routing.sea.fields import CurrentField, LandMask, WaveField

#: The default number of field cells the sea is carried over the model's land.
DEFAULT_CELLS = 3
#: The most cells a fill may reach (a bound on the work and on how far land is guessed).
MAX_CELLS = 50
#: Below this mean resultant length the neighbours' directions cancel: left missing.
MIN_RESULTANT = 1e-3
#: The 8 neighbours (row, column offsets) in a fixed order: sums never depend on layout.
NEIGHBOURS = tuple((dj, di) for dj in (-1, 0, 1) for di in (-1, 0, 1) if (dj, di) != (0, 0))


def check_cells(value, name='sea_over_land_cells'):
    """Return ``value`` as an int in [0, MAX_CELLS]; ValueError names ``name`` and the value."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer, float)) \
            or value != value or (isinstance(value, float) and not value.is_integer()):
        raise ValueError(f'{name} must be a whole number of cells in [0, {MAX_CELLS}], '
                         f'got {value!r}')
    if not 0 <= value <= MAX_CELLS:
        raise ValueError(f'{name} must be in [0, {MAX_CELLS}] cells, got {value!r}')
    return int(value)


def _as_slabs(values):
    """Return a float copy shaped (nt, ny, nx) (a 2-D array is one slab)."""
    out = np.array(values, dtype=float)
    if out.ndim == 2:
        out = out[None]
    if out.ndim != 3:
        raise ValueError(f'values must be (ny, nx) or (nt, ny, nx), got shape {out.shape}')
    return out


def _mask(mask, shape, name):
    """Return a boolean mask broadcast to ``shape`` (a (ny, nx) mask holds for every slab)."""
    mask = np.asarray(mask, dtype=bool)
    try:
        return np.broadcast_to(mask, shape)
    except ValueError:
        raise ValueError(f'{name} must be (ny, nx) or (nt, ny, nx) = {shape}, '
                         f'got shape {mask.shape}') from None


def _neighbour_means(arrays, cand, neighbours):
    """
    Return the candidates' flat indices and each array's mean over their valid neighbours.

    ``cand`` the candidates' flat indices and ``neighbours`` their
    neighbours' flat indices and use (:func:`_candidates`); each sum in the
    fixed order :data:`NEIGHBOURS`, from 0, a neighbour not used adding 0
    (:func:`_neighbour_sums`); every candidate has at least one valid neighbour.
    """
    index, use = neighbours
    count = np.zeros(cand.size)
    for k in range(len(NEIGHBOURS)):
        count += use[:, k]
    means = []
    for array in arrays:
        total = np.empty(cand.size)
        _neighbour_sums(np.ascontiguousarray(array).reshape(-1), index, use, total)
        means.append(total / count)
    return cand, means


@numba.njit(cache=True)
def _neighbour_sums(flat, index, use, out):
    """Write each candidate's sum of ``flat`` over its neighbours used, in order, to ``out``."""
    for c in range(index.shape[0]):
        total = 0.0
        for k in range(index.shape[1]):
            total += flat[index[c, k]] if use[c, k] else 0.0
        out[c] = total


def _candidates(valid, allowed):
    """
    Return the missing (allowed) cells with a valid cell among their 8 neighbours.

    As flat indices (in C order), with each one's :data:`NEIGHBOURS`' flat
    indices and whether each is inside the slab and valid
    (:func:`_candidates_kernel`).
    """
    size = int(np.count_nonzero(allowed & ~valid))
    cand = np.empty(size, dtype=np.int64)
    index = np.empty((size, len(NEIGHBOURS)), dtype=np.int64)
    use = np.empty((size, len(NEIGHBOURS)), dtype=np.bool_)
    found = _candidates_kernel(valid, allowed, np.array(NEIGHBOURS, dtype=np.int64), cand,
                               index, use)
    return cand[:found], (index[:found], use[:found])


@numba.njit(cache=True)
def _candidates_kernel(valid, allowed, offsets, cand, index, use):
    """
    Write the candidates of a pass (:func:`_candidates`) into ``cand``, ``index`` and ``use``.

    ``valid``, ``allowed`` (nt, ny, nx); a neighbour outside the slab is not
    used (its index is the cell's own).  Return how many were found.
    """
    nt, ny, nx = valid.shape
    found = 0
    for t in range(nt):
        for j in range(ny):
            for i in range(nx):
                if valid[t, j, i] or not allowed[t, j, i]:
                    continue
                own = (t * ny + j) * nx + i
                near = False
                for k in range(offsets.shape[0]):
                    jj, ii = j + offsets[k, 0], i + offsets[k, 1]
                    inside = 0 <= jj < ny and 0 <= ii < nx
                    ok = inside and valid[t, jj, ii]
                    index[found, k] = (t * ny + jj) * nx + ii if inside else own
                    use[found, k] = ok
                    near = near or ok
                if near:
                    cand[found] = own
                    found += 1
    return found


def _fill(arrays, missing, cells, allowed=None, unit=None):
    """
    Fill ``arrays`` (float (nt, ny, nx), in place) over ``missing``; return still missing.

    ``unit`` = (k, l): arrays k and l are a direction's components,
    renormalised after averaging; a cell whose mean is shorter than
    :data:`MIN_RESULTANT` is not filled in that pass.
    """
    valid = ~np.array(missing, dtype=bool, order='C')      # C order, a broadcast mask too
    allowed = np.ones(valid.shape, dtype=bool) if allowed is None \
        else np.ascontiguousarray(allowed, dtype=bool)
    flat_valid = valid.reshape(-1)
    for _ in range(cells):
        cand, neighbours = _candidates(valid, allowed)
        if not cand.size:
            break
        index, means = _neighbour_means(arrays, cand, neighbours)
        if unit is not None:
            k, m = unit
            length = np.hypot(means[k], means[m])
            keep = length >= MIN_RESULTANT
            safe = np.where(keep, length, 1.0)
            means[k], means[m] = means[k] / safe, means[m] / safe
            index = index[keep]
            means = [mean[keep] for mean in means]
        for array, mean in zip(arrays, means):
            np.put(array, index, mean)
        flat_valid[index] = True
    return ~valid


def fill(values, cells, allowed=None):
    """
    Return ``values`` (ny, nx) or (nt, ny, nx) with NaN cells filled from the sea (module doc).

    ``cells`` passes of the mean of the valid 8 neighbours; ``allowed`` (a
    boolean (ny, nx) or (nt, ny, nx) mask, default everywhere) limits the
    cells that may be filled.  Cells out of reach stay NaN.  The shape and
    every valid value are returned unchanged.
    """
    cells = check_cells(cells, 'cells')
    shape = np.shape(values)
    out = _as_slabs(values)
    if cells:
        allowed = None if allowed is None else _mask(allowed, out.shape, 'allowed')
        still = _fill([out], np.isnan(out), cells, allowed)
        out[still] = np.nan
    return out.reshape(shape)


def fill_waves(field, cells, allowed=None):
    """
    Return the :class:`WaveField` with its cells without data (NaN ``hs``) filled (module doc).

    ``hs``, ``tp`` and the direction's unit vector (``dir_x``, ``dir_y``,
    renormalised) from the valid neighbours' means, ``cells`` passes; a cell
    out of reach keeps NaN ``hs`` and its placeholders.  ``allowed`` as in
    :func:`fill`.  ``cells`` = 0, or nothing missing: the field itself.
    """
    cells = check_cells(cells)
    if cells == 0 or not np.isnan(field.hs).any():
        return field
    arrays = [np.array(field.hs), np.array(field.dir_x), np.array(field.dir_y),
              None if field.tp is None else np.array(field.tp)]
    fill_wave_arrays(*arrays, cells, allowed)
    return WaveField(field.x, field.y, *arrays[:3], tp=arrays[3], t=field.t,
                     interpolation=field.interpolation)


def fill_wave_arrays(hs, dir_x, dir_y, tp, cells, allowed=None):
    """
    Fill a wave field's arrays (nt, ny, nx) in place as :func:`fill_waves` fills the field's.

    ``dir_x``, ``dir_y`` the unit vectors a :class:`WaveField` holds; ``tp``
    may be None.  Return whether anything was missing (and ``cells`` > 0);
    the arrays filled are then made read-only (to be handed to a field
    uncopied), else left as they were.
    """
    cells = check_cells(cells)
    missing = np.isnan(hs)
    if cells == 0 or not missing.any():
        return False
    allowed = None if allowed is None else _mask(allowed, missing.shape, 'allowed')
    arrays = [hs, dir_x, dir_y] + ([] if tp is None else [tp])
    still = _fill(arrays, missing, cells, allowed, unit=(1, 2))
    hs[still] = np.nan
    for filled in arrays:
        filled.setflags(write=False)                # handed to the field uncopied
    return True


def fill_currents(field, missing, cells, allowed=None):
    """
    Return ``(CurrentField, still_missing)``: the current filled over its ``missing`` cells.

    A CurrentField holds finite values everywhere, so the cells without data
    are given as ``missing`` (boolean (ny, nx) or (nt, ny, nx)); u and v are
    averaged as components over the valid neighbours (module doc).  Cells
    out of reach keep their values (placeholders) and are returned in
    ``still_missing`` (nt, ny, nx).  ``allowed`` as in :func:`fill`.
    """
    cells = check_cells(cells)
    shape = field.u.shape
    missing = _mask(missing, shape, 'missing')
    if cells == 0 or not missing.any():
        return field, np.array(missing)
    allowed = None if allowed is None else _mask(allowed, shape, 'allowed')
    arrays = [np.array(field.u), np.array(field.v)]
    still = _fill(arrays, missing, cells, allowed)
    for filled in arrays:
        filled.setflags(write=False)                # handed to the field uncopied
    return (CurrentField(field.x, field.y, arrays[0], arrays[1], t=field.t,
                         interpolation=field.interpolation), still)


def coast_guard(coast, opened):
    """
    Return the coastline's margin in the cells a fill opened: a LandMask on its grid, or None.

    ``coast`` a :class:`LandMask` sampled at its cell centres (so its land
    may reach up to a cell beyond its land cells: a cape's tip between two
    centres); ``opened`` masks of the cells a fill made navigable.  The
    coastline grown by one cell (3 × 3), kept only where some ``opened``
    mask holds the cell centre: where the model's own mask no longer keeps
    the ship off, the coastline does, to its resolution.  None when nothing
    was opened.
    """
    from scipy import ndimage
    opened = [m for m in opened if np.asarray(m.land).any()]
    land = np.asarray(coast.land, dtype=bool)
    if not opened or not land.any():
        return None
    gx, gy = np.meshgrid(coast.x, coast.y)
    near = np.zeros(land.shape, dtype=bool)
    for mask in opened:
        near |= np.asarray(mask.is_land(gx, gy), dtype=bool)
    grown = ndimage.binary_dilation(land, structure=np.ones((3, 3), dtype=bool))
    return LandMask(coast.x, coast.y, grown & near & ~land)
