# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The Lambert conformal chart of the thesis (SPEC §2.1, §6), computed by PROJ.

A secant Lambert conformal conic with standard parallels 30° and 60° by
default (cone constant n ≈ 0.716, scale 1 on the standard parallels,
≈ 0.966 at 45°).  Chart coordinates are metres, x east and y north at the
origin (lat0, lon0), which maps to (0, 0) (REP-103).  Positions are
latitude and longitude in degrees; methods broadcast over numpy arrays and
return floats for scalar input.

**Meridian convergence** γ is the angle, counter-clockwise, from the
chart's +y axis to true north at a point; on this chart γ = n·(λ − λ0), so
it is positive east of the central meridian (where the meridians lean
toward the cone's apex, to the west).  It is PROJ's ``meridian_convergence``
(``Proj.get_factors``) with the same sign, in radians.  A geographic vector
(east, north) becomes chart axes by a counter-clockwise rotation through γ,
and a true course C (degrees) is the chart yaw π/2 − C + γ.
"""

import math

import numpy as np
import pyproj

from ship_routing.geo.sailings import (destination, EARTHS, geod, great_circle, isometric_latitude,
                                       NAVIGATOR_RADIUS_M, wrap_lon_deg)
from ship_routing.sea.fields import ScalarField
from ship_routing.units import wrap_pi
from ship_routing.validation import finite


class LambertChart:
    """
    A Lambert conformal conic chart through PROJ (Snyder 1987, ch. 15).

    ``LambertChart(lat0_deg, lon0_deg, lat1_deg=30.0, lat2_deg=60.0,
    earth='sphere')``: origin (lat0, lon0) -> (0, 0); standard parallels
    lat1, lat2; ``earth`` the navigator's sphere or WGS84 as in
    :mod:`ship_routing.geo.sailings`.
    """

    def __init__(self, lat0_deg, lon0_deg, lat1_deg=30.0, lat2_deg=60.0, earth='sphere'):
        self.lat0_deg = _open_latitude('lat0_deg', lat0_deg)
        self.lon0_deg = finite('lon0_deg', lon0_deg)
        self.lat1_deg = _open_latitude('lat1_deg', lat1_deg)
        self.lat2_deg = _open_latitude('lat2_deg', lat2_deg)
        if self.lat1_deg + self.lat2_deg == 0.0:
            raise ValueError('lat2_deg must not mirror lat1_deg about the equator '
                             f'(the cone would be a cylinder), got {self.lat2_deg!r}')
        if earth not in EARTHS:
            raise ValueError(f'earth must be one of {EARTHS}, got {earth!r}')
        self.earth = earth
        figure = f'+R={NAVIGATOR_RADIUS_M!r}' if earth == 'sphere' else '+ellps=WGS84'
        #: The PROJ definition of the chart.
        self.definition = (f'+proj=lcc +lat_1={self.lat1_deg!r} +lat_2={self.lat2_deg!r} '
                           f'+lat_0={self.lat0_deg!r} +lon_0={self.lon0_deg!r} '
                           f'+x_0=0 +y_0=0 {figure} +units=m +no_defs')
        #: The :class:`pyproj.Proj` doing the work.
        self.proj = pyproj.Proj(self.definition)

    @classmethod
    def for_route(cls, lat1, lon1, lat2, lon2, *, lat1_deg=None, lat2_deg=None,
                  earth='sphere'):
        """
        Return a chart centred on a route: origin at the great circle's midpoint.

        The standard parallels default to 30° and 60° in the hemisphere of
        that midpoint (−30° and −60° south of the equator).
        """
        gc = great_circle(lat1, lon1, lat2, lon2, earth=earth)
        if np.ndim(gc.distance_m):
            raise ValueError(f'lat1 must be a scalar position, got shape {np.shape(lat1)}')
        lat_mid, lon_mid = destination(lat1, lon1, gc.initial_course_deg,
                                       0.5 * gc.distance_m, earth=earth)
        sign = -1.0 if lat_mid < 0.0 else 1.0
        lat1_deg = sign * 30.0 if lat1_deg is None else lat1_deg
        lat2_deg = sign * 60.0 if lat2_deg is None else lat2_deg
        return cls(lat_mid, lon_mid, lat1_deg, lat2_deg, earth=earth)

    def __repr__(self):
        """Return the constructor call that rebuilds this chart."""
        return (f'LambertChart(lat0_deg={self.lat0_deg!r}, lon0_deg={self.lon0_deg!r}, '
                f'lat1_deg={self.lat1_deg!r}, lat2_deg={self.lat2_deg!r}, '
                f'earth={self.earth!r})')

    @property
    def crs(self):
        """Return the chart as a :class:`pyproj.CRS`."""
        return self.proj.crs

    @property
    def cone_constant(self):
        """
        Return the cone constant n = ln(m1/m2)/(ψ2 − ψ1) (Snyder 1987, eq. 15-3, 15-8).

        m = cos φ/(1 − e²sin²φ)^½ and ψ the isometric latitude; n = sin φ1
        for a tangent cone (φ1 = φ2).
        """
        phi1, phi2 = math.radians(self.lat1_deg), math.radians(self.lat2_deg)
        if phi1 == phi2:
            return math.sin(phi1)
        es = geod(self.earth).es
        m1 = math.cos(phi1) / math.sqrt(1.0 - es * math.sin(phi1) ** 2)
        m2 = math.cos(phi2) / math.sqrt(1.0 - es * math.sin(phi2) ** 2)
        dpsi = (isometric_latitude(self.lat2_deg, self.earth)
                - isometric_latitude(self.lat1_deg, self.earth))
        return math.log(m1 / m2) / dpsi

    def to_chart(self, lat, lon):
        """Return chart coordinates ``(x_m, y_m)`` of positions in degrees."""
        lat, lon = _broadcast(('lat', lat), ('lon', lon))
        _check_latitude('lat', lat)
        x, y = self.proj(lon, lat, errcheck=False)
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        bad = ~(np.isfinite(x) & np.isfinite(y))
        if bad.any():
            raise ValueError(f'lat has no image on this chart: {float(lat[bad].flat[0])!r}')
        return _out(x, lat), _out(y, lat)

    def to_geographic(self, x, y):
        """Return positions ``(lat_deg, lon_deg)`` of chart coordinates (lon in [-180, 180))."""
        x, y = _broadcast(('x', x), ('y', y))
        lon, lat = self.proj(x, y, inverse=True, errcheck=False)
        lon, lat = np.asarray(lon, dtype=float), np.asarray(lat, dtype=float)
        bad = ~(np.isfinite(lon) & np.isfinite(lat))
        if bad.any():
            raise ValueError(f'x has no position on this chart: {float(x[bad].flat[0])!r}')
        return _out(lat, x), _out(wrap_lon_deg(lon), x)

    def scale_factor(self, lat, lon):
        """Return the point scale factor k (chart length / true length), from PROJ."""
        return _out(self._factors(lat, lon).parallel_scale)

    def scale_field(self, x_range_m, y_range_m, n=129):
        """
        Return the scale factor k on an ``n`` × ``n`` chart grid, as a :class:`ScalarField`.

        k comes from PROJ at every grid point; between them it is bilinear
        (k is smooth: on a 129-point grid over an ocean the interpolation
        error is below 1e-5).  The solver divides chart lengths by k to sail
        true distances (SPEC §2.1: the thesis neglected this ≤ 3 % error).
        """
        (x0, x1), (y0, y1) = x_range_m, y_range_m
        x = np.linspace(finite('x_range_m[0]', x0), finite('x_range_m[1]', x1), int(n))
        y = np.linspace(finite('y_range_m[0]', y0), finite('y_range_m[1]', y1), int(n))
        gx, gy = np.meshgrid(x, y)
        lat, lon = self.to_geographic(gx, gy)
        return ScalarField(x, y, self.scale_factor(lat, lon), name='chart scale')

    def convergence_rad(self, lat, lon):
        """Return the meridian convergence γ (rad, counter-clockwise from chart +y to north)."""
        return _out(np.radians(self._factors(lat, lon).meridian_convergence))

    def rotate_to_chart(self, east, north, lat, lon):
        """Return the chart components ``(u_x, u_y)`` of a vector (east, north) at a point."""
        gamma = self.convergence_rad(lat, lon)
        cos_g, sin_g = np.cos(gamma), np.sin(gamma)
        east, north = np.asarray(east, dtype=float), np.asarray(north, dtype=float)
        like = east + north + gamma
        return (_out(east * cos_g - north * sin_g, like),
                _out(east * sin_g + north * cos_g, like))

    def rotate_to_geographic(self, u_x, u_y, lat, lon):
        """Return geographic components ``(east, north)`` of a chart vector at a point."""
        gamma = self.convergence_rad(lat, lon)
        cos_g, sin_g = np.cos(gamma), np.sin(gamma)
        u_x, u_y = np.asarray(u_x, dtype=float), np.asarray(u_y, dtype=float)
        like = u_x + u_y + gamma
        return (_out(u_x * cos_g + u_y * sin_g, like),
                _out(-u_x * sin_g + u_y * cos_g, like))

    def true_deg_to_yaw(self, true_deg, lat, lon):
        """Return the chart yaw (rad, in [-π, π)) of a true course (degrees) at a point."""
        gamma = self.convergence_rad(lat, lon)
        return wrap_pi(np.pi / 2.0 - np.radians(np.asarray(true_deg, dtype=float)) + gamma)

    def yaw_to_true_deg(self, yaw, lat, lon):
        """Return the true course (degrees in [0, 360)) of a chart yaw (rad) at a point."""
        gamma = self.convergence_rad(lat, lon)
        deg = np.mod(90.0 - np.degrees(np.asarray(yaw, dtype=float) - gamma), 360.0)
        deg = np.where(np.isclose(deg, 360.0, rtol=0.0, atol=1e-9), 0.0, deg)
        return _out(deg, np.asarray(yaw, dtype=float) + gamma)

    def _factors(self, lat, lon):
        """Return PROJ's projection factors at positions (degrees)."""
        lat, lon = _broadcast(('lat', lat), ('lon', lon))
        _check_latitude('lat', lat)
        if np.any(np.abs(lat) == 90.0):
            raise ValueError(f'lat must not be a pole for scale or convergence, got '
                             f'{float(lat[np.abs(lat) == 90.0].flat[0])!r}')
        factors = self.proj.get_factors(lon, lat, errcheck=True)
        # Keep the caller's shape (PROJ returns flat or scalar values).
        return _Factors(np.reshape(factors.parallel_scale, lat.shape),
                        np.reshape(factors.meridian_convergence, lat.shape))


class _Factors:
    """The two PROJ factors the chart uses, shaped like the input."""

    def __init__(self, parallel_scale, meridian_convergence):
        self.parallel_scale = np.asarray(parallel_scale, dtype=float)
        self.meridian_convergence = np.asarray(meridian_convergence, dtype=float)


def _broadcast(*named):
    """Return float arrays of named values broadcast together, refusing non-finite ones."""
    arrays = []
    for name, value in named:
        arr = np.asarray(value, dtype=float)
        bad = ~np.isfinite(arr)
        if bad.any():
            raise ValueError(f'{name} must be finite, got {float(arr[bad].flat[0])!r}')
        arrays.append(arr)
    return tuple(np.array(a) for a in np.broadcast_arrays(*arrays))


def _check_latitude(name, lat):
    """Refuse latitudes outside [-90, 90] degrees."""
    bad = np.abs(lat) > 90.0
    if bad.any():
        raise ValueError(f'{name} must be within [-90, 90] degrees, '
                         f'got {float(lat[bad].flat[0])!r}')


def _open_latitude(name, value):
    """Return a finite latitude strictly between the poles as a float."""
    lat = finite(name, value)
    if not -90.0 < lat < 90.0:
        raise ValueError(f'{name} must be strictly between -90 and 90 degrees, got {lat!r}')
    return lat


def _out(value, like=None):
    """Return a float for a 0-d result, an array otherwise."""
    value = np.asarray(value, dtype=float)
    if like is not None:
        value = np.broadcast_to(value, np.shape(like)).copy() if np.shape(like) else value
    return float(value) if value.ndim == 0 else value
