# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Sea fields on a regular chart grid: validation and interpolation (SPEC §6 layout).

Grids are rectilinear: ``x`` (nx,) and ``y`` (ny,) strictly increasing cell
centres in chart metres (not necessarily evenly spaced), ``t`` (nt,) strictly
increasing seconds after the field's reference time, values shaped
``(nt, ny, nx)`` (rows in increasing y, x fastest, one slab per time).
Sampling is bilinear in space and linear in time, fully vectorised.  Fields
copy their inputs to float64 and make them read-only.

Also here: analytic seas that stand in for fields (anything whose
``sample(x, y, t)`` returns a :class:`WaveSample` or :class:`CurrentSample`
will do), each with a ``to_*_field(x, y)`` that samples it on a grid.
"""

import collections
import math

import numpy as np

from ship_routing.validation import finite

#: Significant wave height (m), unit direction travelled toward, peak period (s or None).
WaveSample = collections.namedtuple('WaveSample', ['hs', 'dir_x', 'dir_y', 'tp'])
#: Current (m/s) toward +x and +y.
CurrentSample = collections.namedtuple('CurrentSample', ['u', 'v'])

#: An interpolated wave-direction vector shorter than this has no direction:
#: it is returned as (0, 0) (e.g. half way between opposite directions).
UNDEFINED_DIRECTION = 1e-6
#: Points this fraction of an axis' span outside it count as on its edge.
_EDGE_TOL = 1e-9


def _frozen(array):
    """Return a read-only float64 copy."""
    out = np.array(array, dtype=float, copy=True)
    out.setflags(write=False)
    return out


def _axis(name, values, min_len, unit):
    """Validate a strictly increasing finite 1-D axis."""
    try:
        arr = np.array(values, dtype=float, copy=True)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be a 1-D array of numbers, got {values!r}') from None
    if arr.ndim != 1 or arr.size < min_len:
        raise ValueError(f'{name} must be a 1-D array of at least {min_len} values, '
                         f'got shape {arr.shape}')
    if not np.isfinite(arr).all():
        bad = np.flatnonzero(~np.isfinite(arr))[0]
        raise ValueError(f'{name} must be finite, got {float(arr[bad])!r} at index {bad}')
    steps = np.diff(arr)
    if (steps <= 0.0).any():
        bad = np.flatnonzero(steps <= 0.0)[0]
        raise ValueError(f'{name} must increase strictly, got {float(arr[bad])!r} {unit} then '
                         f'{float(arr[bad + 1])!r} {unit} at index {bad + 1}')
    arr.setflags(write=False)
    return arr


def _values(name, values, shape, allow_nan=False, minimum=None):
    """Validate a value array shaped ``(nt, ny, nx)`` (or ``(ny, nx)`` when nt = 1)."""
    try:
        arr = np.array(values, dtype=float, copy=True)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be an array of numbers, got {values!r}') from None
    if arr.ndim == 2 and shape[0] == 1:
        arr = arr[np.newaxis]
    if arr.shape != shape:
        raise ValueError(f'{name} must have shape (nt, ny, nx) = {shape} (or (ny, nx) when '
                         f'nt = 1), got {arr.shape}')
    bad = ~np.isfinite(arr)
    if allow_nan:
        bad &= ~np.isnan(arr)
    if bad.any():
        k = tuple(int(i) for i in np.argwhere(bad)[0])
        rule = 'finite (NaN = no data)' if allow_nan else 'finite'
        raise ValueError(f'{name} must be {rule}, got {float(arr[k])!r} at index {k}')
    if minimum is not None and (arr < minimum).any():
        k = tuple(int(i) for i in np.argwhere(arr < minimum)[0])
        raise ValueError(f'{name} must be >= {minimum}, got {float(arr[k])!r} at index {k}')
    arr.setflags(write=False)
    return arr


def _coordinates(**named):
    """Broadcast named coordinates to float arrays, refusing non-finite values."""
    arrays = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in named.values()))
    for name, arr in zip(named, arrays):
        if not np.isfinite(arr).all():
            bad = float(arr[~np.isfinite(arr)].flat[0])
            raise ValueError(f'{name} must be finite, got {bad!r}')
    return arrays


def _cell(axis, q, name, what, unit):
    """Return the lower cell index and fraction of ``q`` on ``axis``, raising outside it."""
    lo, hi = axis[0], axis[-1]
    tol = _EDGE_TOL * (hi - lo)
    outside = (q < lo - tol) | (q > hi + tol)
    if outside.any():
        bad = float(q[outside].flat[0])
        raise ValueError(f'{name} = {bad!r} {unit} is outside the {what} {name} range '
                         f'[{float(lo)!r}, {float(hi)!r}] {unit}')
    q = np.clip(q, lo, hi)
    i = np.clip(np.searchsorted(axis, q, side='right') - 1, 0, axis.size - 2)
    frac = (q - axis[i]) / (axis[i + 1] - axis[i])
    return i, frac


def _times(t):
    """Validate the forecast times (default ``[0.0]``)."""
    return _axis('t', [0.0] if t is None else t, 1, 's')


class _Grid:
    """Shared grid geometry, location and bilinear weights of the fields."""

    _what = 'field'

    def _set_grid(self, x, y, t):
        self.x = _axis('x', x, 2, 'm')
        self.y = _axis('y', y, 2, 'm')
        self.t = _times(t)
        self.shape = (self.t.size, self.y.size, self.x.size)

    def contains(self, x, y):
        """Return a boolean mask of the points inside the grid's cell-centre box."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        tx = _EDGE_TOL * (self.x[-1] - self.x[0])
        ty = _EDGE_TOL * (self.y[-1] - self.y[0])
        return ((x >= self.x[0] - tx) & (x <= self.x[-1] + tx)
                & (y >= self.y[0] - ty) & (y <= self.y[-1] + ty))

    def _locate(self, x, y, t):
        x, y, t = _coordinates(x=x, y=y, t=t)
        ix, fx = _cell(self.x, x, 'x', self._what, 'm')
        iy, fy = _cell(self.y, y, 'y', self._what, 'm')
        if self.t.size == 1:
            it = np.zeros(x.shape, dtype=int)
            ft = np.zeros(x.shape)
            it1 = it
        else:
            it, ft = _cell(self.t, t, 't', self._what, 's')
            it1 = it + 1
        return ix, fx, iy, fy, it, ft, it1

    @staticmethod
    def _weighted(terms):
        """Sum value*weight terms, a zero weight contributing nothing (even for NaN)."""
        total = 0.0
        for value, weight in terms:
            total = total + np.where(weight == 0.0, 0.0, value * weight)
        return total

    def _slab(self, values, k, ix, fx, iy, fy):
        gx, gy = 1.0 - fx, 1.0 - fy
        return self._weighted([(values[k, iy, ix], gx * gy), (values[k, iy, ix + 1], fx * gy),
                               (values[k, iy + 1, ix], gx * fy),
                               (values[k, iy + 1, ix + 1], fx * fy)])

    def _interp(self, values, loc):
        ix, fx, iy, fy, it, ft, it1 = loc
        return self._weighted([(self._slab(values, it, ix, fx, iy, fy), 1.0 - ft),
                               (self._slab(values, it1, ix, fx, iy, fy), ft)])

    def _slab_gradient(self, values, k, ix, fx, iy, fy):
        v00, v10 = values[k, iy, ix], values[k, iy, ix + 1]
        v01, v11 = values[k, iy + 1, ix], values[k, iy + 1, ix + 1]
        dx = self.x[ix + 1] - self.x[ix]
        dy = self.y[iy + 1] - self.y[iy]
        d_dx = ((v10 - v00) * (1.0 - fy) + (v11 - v01) * fy) / dx
        d_dy = ((v01 - v00) * (1.0 - fx) + (v11 - v10) * fx) / dy
        return d_dx, d_dy

    def _gradient(self, values, loc):
        ix, fx, iy, fy, it, ft, it1 = loc
        a = self._slab_gradient(values, it, ix, fx, iy, fy)
        b = self._slab_gradient(values, it1, ix, fx, iy, fy)
        return (self._weighted([(a[0], 1.0 - ft), (b[0], ft)]),
                self._weighted([(a[1], 1.0 - ft), (b[1], ft)]))

    def gradient(self, name, x, y, t=0.0):
        """
        Return ``(d/dx, d/dy)`` (per metre) of the interpolant of value ``name`` at (x, y, t).

        The derivative of the bilinear interpolant inside the cell holding the
        point (on a cell edge, the cell above/right of it, or the last one).
        """
        if name not in self._names:
            raise ValueError(f'name must be one of {self._names}, got {name!r}')
        values = getattr(self, name)
        if values is None:
            raise ValueError(f'name {name!r} is not present in this field')
        return self._gradient(values, self._locate(x, y, t))


class WaveField(_Grid):
    """
    Significant wave height, direction and optional period on a grid (SPEC §6).

    ``hs`` metres (NaN = no sea-state data = not navigable; otherwise finite
    and >= 0), ``dir_x``, ``dir_y`` the direction the waves travel toward
    (finite; need not be unit length), ``tp`` peak period in seconds (finite,
    >= 0) or None.
    """

    _what = 'wave field'
    _names = ('hs', 'dir_x', 'dir_y', 'tp')

    def __init__(self, x, y, hs, dir_x, dir_y, tp=None, t=None):
        self._set_grid(x, y, t)
        self.hs = _values('hs', hs, self.shape, allow_nan=True, minimum=0.0)
        self.dir_x = _values('dir_x', dir_x, self.shape)
        self.dir_y = _values('dir_y', dir_y, self.shape)
        self.tp = None if tp is None else _values('tp', tp, self.shape, minimum=0.0)

    def __repr__(self):
        return f'WaveField(shape={self.shape}, tp={self.tp is not None})'

    def sample(self, x, y, t=0.0):
        """
        Return the :class:`WaveSample` at (x, y, t), arrays shaped like the broadcast inputs.

        The interpolated direction vector is renormalised to unit length;
        where it is shorter than ``UNDEFINED_DIRECTION`` (opposite directions
        cancelling) the direction is undefined and returned as (0, 0).  A NaN
        ``hs`` at any corner with non-zero weight gives NaN ``hs``.
        """
        loc = self._locate(x, y, t)
        dx = self._interp(self.dir_x, loc)
        dy = self._interp(self.dir_y, loc)
        norm = np.hypot(dx, dy)
        defined = norm >= UNDEFINED_DIRECTION
        scale = np.where(defined, 1.0 / np.where(defined, norm, 1.0), 0.0)
        tp = None if self.tp is None else self._interp(self.tp, loc)
        return WaveSample(self._interp(self.hs, loc), dx * scale, dy * scale, tp)


class CurrentField(_Grid):
    """Current (m/s, direction the water moves toward, chart axes) on a grid (SPEC §6)."""

    _what = 'current field'
    _names = ('u', 'v')

    def __init__(self, x, y, u, v, t=None):
        self._set_grid(x, y, t)
        self.u = _values('u', u, self.shape)
        self.v = _values('v', v, self.shape)

    def __repr__(self):
        return f'CurrentField(shape={self.shape})'

    def sample(self, x, y, t=0.0):
        """Return the :class:`CurrentSample` at (x, y, t), shaped like the broadcast inputs."""
        loc = self._locate(x, y, t)
        return CurrentSample(self._interp(self.u, loc), self._interp(self.v, loc))


class ScalarField(_Grid):
    """
    One scalar on a regular chart grid, bilinear (e.g. a chart's scale factor k).

    ``values`` (ny, nx), every one finite; ``name`` names it in errors.
    """

    _names = ('values',)

    def __init__(self, x, y, values, name='values'):
        self._what = f'{name} field'
        self._set_grid(x, y, None)
        self.values = _values(name, np.asarray(values, dtype=float)[np.newaxis], self.shape)

    def __repr__(self):
        return f'ScalarField(shape={self.shape})'

    def sample(self, x, y, t=0.0):
        """Return the interpolated value at (x, y), shaped like the broadcast inputs."""
        return self._interp(self.values, self._locate(x, y, t))


class LandMask:
    """
    Land cells on a grid of cell centres: ``land`` boolean ``(ny, nx)``.

    A point belongs to its nearest cell when it lies inside the cells' box
    (the centres extended by half the neighbouring spacing; an axis of one
    cell has no extent across it).  Outside the mask is not land.
    """

    def __init__(self, x, y, land):
        self.x = _axis('x', x, 1, 'm')
        self.y = _axis('y', y, 1, 'm')
        arr = np.asarray(land)
        if arr.shape != (self.y.size, self.x.size):
            raise ValueError(f'land must have shape (ny, nx) = {(self.y.size, self.x.size)}, '
                             f'got {arr.shape}')
        if arr.dtype != bool:
            try:
                numeric = np.asarray(arr, dtype=float)
            except (TypeError, ValueError):
                raise ValueError(f'land must be booleans, got dtype {arr.dtype}') from None
            bad = ~np.isin(numeric, (0.0, 1.0))
            if bad.any():
                k = tuple(int(i) for i in np.argwhere(bad)[0])
                raise ValueError(f'land must be booleans (or 0/1), got {arr[k].item()!r} '
                                 f'at index {k}')
        self.land = np.array(arr, dtype=bool, copy=True)
        self.land.setflags(write=False)
        self._x_edges = self._edges(self.x)
        self._y_edges = self._edges(self.y)

    def __repr__(self):
        return f'LandMask(shape={self.land.shape}, land_cells={int(self.land.sum())})'

    @staticmethod
    def _edges(axis):
        if axis.size == 1:
            return np.array([axis[0], axis[0]])
        mid = 0.5 * (axis[1:] + axis[:-1])
        return np.concatenate([[axis[0] - (mid[0] - axis[0])], mid,
                               [axis[-1] + (axis[-1] - mid[-1])]])

    def contains(self, x, y):
        """Return a boolean mask of the points inside the mask's cells."""
        x, y = _coordinates(x=x, y=y)
        return ((x >= self._x_edges[0]) & (x <= self._x_edges[-1])
                & (y >= self._y_edges[0]) & (y <= self._y_edges[-1]))

    def is_land(self, x, y):
        """Return a boolean mask: True where the nearest cell is land (outside: False)."""
        x, y = _coordinates(x=x, y=y)
        inside = self.contains(x, y)
        ix = np.clip(np.searchsorted(self._x_edges, x, side='right') - 1, 0, self.x.size - 1)
        iy = np.clip(np.searchsorted(self._y_edges, y, side='right') - 1, 0, self.y.size - 1)
        return inside & self.land[iy, ix]


# --- analytic seas --------------------------------------------------------------

def _mesh(x, y):
    """Validate grid axes and return them with the (ny, nx) mesh of points."""
    x = _axis('x', x, 2, 'm')
    y = _axis('y', y, 2, 'm')
    gx, gy = np.meshgrid(x, y)
    return x, y, gx, gy


class _AnalyticCurrent:
    """A current given by a formula; sampled on a grid by :meth:`to_current_field`."""

    def to_current_field(self, x, y):
        """Return a one-slab :class:`CurrentField` of this current sampled at the grid points."""
        x, y, gx, gy = _mesh(x, y)
        s = self.sample(gx, gy)
        return CurrentField(x, y, s.u, s.v)


class UniformCurrent(_AnalyticCurrent):
    """The same current ``(u, v)`` m/s everywhere and always (SPEC §4 problem 3)."""

    def __init__(self, u, v):
        self.u = finite('u', u)
        self.v = finite('v', v)

    def __repr__(self):
        return f'UniformCurrent(u={self.u!r}, v={self.v!r})'

    def sample(self, x, y, t=0.0):
        """Return the :class:`CurrentSample` at (x, y, t)."""
        x, y, t = _coordinates(x=x, y=y, t=t)
        return CurrentSample(np.full(x.shape, self.u), np.full(x.shape, self.v))


class ShearCurrent(_AnalyticCurrent):
    """
    Linear shear along x: ``u = u0_ms + shear_per_s·(y − y0_m)``, ``v = 0``.

    SPEC §4 problem 4 (Zermelo) is ``ShearCurrent(0.5)`` with unit speeds.
    """

    def __init__(self, shear_per_s, y0_m=0.0, u0_ms=0.0):
        self.shear_per_s = finite('shear_per_s', shear_per_s)
        self.y0_m = finite('y0_m', y0_m)
        self.u0_ms = finite('u0_ms', u0_ms)

    def __repr__(self):
        return (f'ShearCurrent(shear_per_s={self.shear_per_s!r}, y0_m={self.y0_m!r}, '
                f'u0_ms={self.u0_ms!r})')

    def sample(self, x, y, t=0.0):
        """Return the :class:`CurrentSample` at (x, y, t)."""
        x, y, t = _coordinates(x=x, y=y, t=t)
        return CurrentSample(self.u0_ms + self.shear_per_s * (y - self.y0_m), np.zeros(x.shape))


class BandCurrent(_AnalyticCurrent):
    """
    A current band parallel to an axis, in the manner of Fales (SPEC §2.2).

    The water moves along the axis direction ``axis_yaw`` (chart yaw, rad)
    through ``axis_xy`` with drift ``drift_ms·f(n / half_width_m)``, ``n``
    the signed distance across the axis (+ to its left).  ``profile``
    ``'triangular'``: ``f = max(0, 1 − |n|/w)``, zero at the edges and
    ``drift_ms`` on the axis (averaging ``drift_ms/2`` across each half, as
    Fales' first estimate assumes); ``'uniform'``: ``f = 1`` for ``|n| <= w``,
    else 0.  A negative ``drift_ms`` is a foul (counter-) current.
    """

    def __init__(self, drift_ms, half_width_m, axis_xy=(0.0, 0.0), axis_yaw=0.0,
                 profile='triangular'):
        self.drift_ms = finite('drift_ms', drift_ms)
        self.half_width_m = finite('half_width_m', half_width_m)
        if self.half_width_m <= 0.0:
            raise ValueError(f'half_width_m must be > 0, got {half_width_m!r}')
        try:
            ax, ay = axis_xy
        except (TypeError, ValueError):
            raise ValueError(f'axis_xy must be (x, y) in metres, got {axis_xy!r}') from None
        self.axis_xy = (finite('axis_xy x', ax), finite('axis_xy y', ay))
        self.axis_yaw = finite('axis_yaw', axis_yaw)
        if profile not in ('triangular', 'uniform'):
            raise ValueError(f"profile must be 'triangular' or 'uniform', got {profile!r}")
        self.profile = profile

    def __repr__(self):
        return (f'BandCurrent(drift_ms={self.drift_ms!r}, half_width_m={self.half_width_m!r}, '
                f'axis_xy={self.axis_xy!r}, axis_yaw={self.axis_yaw!r}, '
                f'profile={self.profile!r})')

    def drift(self, x, y):
        """Return the signed speed of the water along the axis direction (m/s) at (x, y)."""
        x, y = _coordinates(x=x, y=y)
        c, s = math.cos(self.axis_yaw), math.sin(self.axis_yaw)
        across = np.abs(-(x - self.axis_xy[0]) * s + (y - self.axis_xy[1]) * c)
        if self.profile == 'triangular':
            shape = np.maximum(0.0, 1.0 - across / self.half_width_m)
        else:
            shape = (across <= self.half_width_m).astype(float)
        return self.drift_ms * shape

    def sample(self, x, y, t=0.0):
        """Return the :class:`CurrentSample` at (x, y, t)."""
        x, y, t = _coordinates(x=x, y=y, t=t)
        d = self.drift(x, y)
        return CurrentSample(d * math.cos(self.axis_yaw), d * math.sin(self.axis_yaw))


class UniformWaves:
    """The same sea everywhere: ``hs_m`` travelling toward ``toward_yaw`` (chart yaw, rad)."""

    def __init__(self, hs_m, toward_yaw, tp_s=None):
        self.hs_m = finite('hs_m', hs_m)
        if self.hs_m < 0.0:
            raise ValueError(f'hs_m must be >= 0, got {hs_m!r}')
        self.toward_yaw = finite('toward_yaw', toward_yaw)
        self.tp_s = None if tp_s is None else finite('tp_s', tp_s)
        if self.tp_s is not None and self.tp_s < 0.0:
            raise ValueError(f'tp_s must be >= 0, got {tp_s!r}')

    def __repr__(self):
        return (f'UniformWaves(hs_m={self.hs_m!r}, toward_yaw={self.toward_yaw!r}, '
                f'tp_s={self.tp_s!r})')

    def sample(self, x, y, t=0.0):
        """Return the :class:`WaveSample` at (x, y, t)."""
        x, y, t = _coordinates(x=x, y=y, t=t)
        tp = None if self.tp_s is None else np.full(x.shape, self.tp_s)
        return WaveSample(np.full(x.shape, self.hs_m), np.full(x.shape, math.cos(self.toward_yaw)),
                          np.full(x.shape, math.sin(self.toward_yaw)), tp)

    def to_wave_field(self, x, y):
        """Return a one-slab :class:`WaveField` of this sea sampled at the grid points."""
        x, y, gx, gy = _mesh(x, y)
        s = self.sample(gx, gy)
        return WaveField(x, y, s.hs, s.dir_x, s.dir_y, tp=s.tp)
