# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Sailings: great circle, rhumb line and Ranta's composite (SPEC §2.3).

Positions are latitude and longitude in degrees (north and east positive),
distances in metres and courses in **degrees true** (clockwise from north,
in [0, 360)); every name that carries a course ends in ``_deg``.  A route
whose longitude difference exceeds 180° is sailed the short way round
(west when it is exactly 180°).  All functions broadcast over numpy arrays
and return floats for scalar input.

Two earths are offered:

* ``'sphere'`` -- the navigator's sphere, on which one nautical mile is one
  minute of arc (radius ``10800/π`` n mi, :data:`NAVIGATOR_RADIUS_M`);
* ``'wgs84'`` -- the WGS84 ellipsoid.

Great circles (geodesics) come from PROJ (:class:`pyproj.Geod`).  PROJ has
no rhumb line, so rhumb lines and the composite are computed here from the
isometric latitude ψ (Mercator's latitude): ``ψ = arsinh(tan φ)`` on the
sphere, ``ψ = arsinh(tan φ) − e·artanh(e·sin φ)`` on the ellipsoid, with
meridian arcs measured by PROJ along the meridian.
"""

import functools
import math
from typing import NamedTuple

import numpy as np
import pyproj

from ship_routing.units import NM_M, wrap_pi

from ship_routing.validation import finite_array

#: Radius of the navigator's sphere: one nautical mile per minute of arc.
NAVIGATOR_RADIUS_M = 10800.0 / math.pi * NM_M
#: Names accepted by every ``earth`` argument.
EARTHS = ('sphere', 'wgs84')


class GreatCircle(NamedTuple):
    """A great-circle (geodesic) sailing."""

    #: Length of the geodesic, m.
    distance_m: object
    #: Course at the departure, degrees true.
    initial_course_deg: object
    #: Course at the arrival, degrees true.
    final_course_deg: object


class RhumbLine(NamedTuple):
    """A rhumb-line (loxodrome) sailing."""

    #: Length of the rhumb line, m.
    distance_m: object
    #: The constant course, degrees true.
    course_deg: object


class CompositeRhumb(NamedTuple):
    """Ranta's composite: a rhumb line up to the arrival's parallel, then that parallel."""

    #: Total length, m.
    distance_m: object
    #: Course of the rhumb-line leg, degrees true (the optimal course).
    course_deg: object
    #: Latitude of the corner (the arrival's latitude), degrees.
    corner_lat_deg: object
    #: Longitude of the corner, degrees in [-180, 180).
    corner_lon_deg: object
    #: Length of the rhumb-line leg, m.
    rhumb_distance_m: object
    #: Length of the parallel-sailing leg, m.
    parallel_distance_m: object
    #: Course along the parallel, degrees true (90 east, 270 west).
    parallel_course_deg: object


@functools.lru_cache(maxsize=None)
def geod(earth='sphere'):
    """Return the :class:`pyproj.Geod` of an earth model ('sphere' or 'wgs84')."""
    if earth == 'sphere':
        return pyproj.Geod(a=NAVIGATOR_RADIUS_M, f=0.0)
    if earth == 'wgs84':
        return pyproj.Geod(ellps='WGS84')
    raise ValueError(f'earth must be one of {EARTHS}, got {earth!r}')


def eccentricity(earth='sphere'):
    """Return the first eccentricity e of an earth model (0 on the sphere)."""
    return math.sqrt(geod(earth).es)


def isometric_latitude(lat_deg, earth='sphere'):
    """
    Return the isometric latitude ψ (radians) of geodetic latitudes in degrees.

    ψ = arsinh(tan φ) − e·artanh(e·sin φ) (Snyder 1987, eq. 7-7 with 3-7);
    on the sphere e = 0 and ψ = arsinh(tan φ), the form of SPEC §2.3.
    The poles (ψ = ±∞) are refused.
    """
    lat = _latitude('lat_deg', lat_deg, poles=False)
    phi = np.radians(lat)
    e = eccentricity(earth)
    psi = np.arcsinh(np.tan(phi)) - e * np.arctanh(e * np.sin(phi))
    return _scalar_or_array(psi, lat_deg)


def parallel_radius_m(lat_deg, earth='sphere'):
    """Return the radius of the parallel of latitude, ν·cos φ = a·cos φ/(1 − e²sin²φ)^½, m."""
    lat = _latitude('lat_deg', lat_deg)
    g = geod(earth)
    phi = np.radians(lat)
    radius = g.a * np.cos(phi) / np.sqrt(1.0 - g.es * np.sin(phi) ** 2)
    return _scalar_or_array(radius, lat_deg)


def great_circle(lat1, lon1, lat2, lon2, earth='sphere'):
    """
    Return the great-circle (geodesic) distance and courses between two positions.

    Computed by PROJ (:meth:`pyproj.Geod.inv`).  Returns
    :class:`GreatCircle` ``(distance_m, initial_course_deg, final_course_deg)``.
    """
    lat1, lon1, lat2, lon2 = _positions(lat1, lon1, lat2, lon2)
    az12, az21, dist = geod(earth).inv(lon1, lat1, lon2, lat2)
    initial = _true_deg(az12)
    final = _true_deg(np.asarray(az21) + 180.0)
    return GreatCircle(*(_scalar_or_array(v, lat1) for v in (dist, initial, final)))


def great_circle_points(lat1, lon1, lat2, lon2, n, earth='sphere'):
    """
    Return ``n`` equally spaced points on the great circle, both end points included.

    Scalar positions only.  Returns ``(lat_deg, lon_deg)``, two arrays of
    shape ``(n,)``, longitudes in [-180, 180).
    """
    lat1, lon1, lat2, lon2 = (float(v) for v in _positions(lat1, lon1, lat2, lon2))
    if int(n) != n or n < 2:
        raise ValueError(f'n must be an integer >= 2, got {n!r}')
    line = geod(earth).inv_intermediate(lon1, lat1, lon2, lat2, npts=int(n),
                                        initial_idx=0, terminus_idx=0,
                                        return_back_azimuth=True)
    lats = np.array(line.lats, dtype=float)
    lons = wrap_lon_deg(np.array(line.lons, dtype=float))
    # PROJ reproduces the end points to rounding; make them exact.
    lats[0], lats[-1] = lat1, lat2
    lons[0], lons[-1] = wrap_lon_deg(lon1), wrap_lon_deg(lon2)
    return lats, lons


def destination(lat, lon, course_deg, distance_m, earth='sphere'):
    """
    Return the position reached along the great circle leaving at a course.

    Computed by PROJ (:meth:`pyproj.Geod.fwd`).  Returns ``(lat_deg,
    lon_deg)``, longitudes in [-180, 180).
    """
    lat = _latitude('lat', lat)
    lon = finite_array('lon', lon)
    course = finite_array('course_deg', course_deg)
    dist = finite_array('distance_m', distance_m)
    lat, lon, course, dist = np.broadcast_arrays(lat, lon, course, dist)
    lon2, lat2, _ = geod(earth).fwd(lon, lat, course, dist)
    return _scalar_or_array(lat2, lat), _scalar_or_array(wrap_lon_deg(lon2), lat)


def rhumb_line(lat1, lon1, lat2, lon2, earth='sphere'):
    """
    Return the rhumb-line distance and constant course between two positions.

    tan C = Δλ/Δψ and s = Δm/cos C (Δm the meridian arc, R·Δφ on the
    sphere); along a parallel s = ν·cos φ·|Δλ|.  Returns
    :class:`RhumbLine` ``(distance_m, course_deg)``.  Latitudes must lie
    strictly between the poles.
    """
    lat1, lon1, lat2, lon2 = _positions(lat1, lon1, lat2, lon2, poles=False)
    dlam = _delta_lon(lon1, lon2)
    dpsi = np.asarray(isometric_latitude(lat2, earth) - isometric_latitude(lat1, earth))
    dm = _meridian_arc(lat1, lat2, earth)
    dist = _rhumb_length(dm, dpsi, dlam, lat1, lat2, earth)
    course = _true_deg(np.degrees(np.arctan2(dlam, dpsi)))
    return RhumbLine(_scalar_or_array(dist, lat1), _scalar_or_array(course, lat1))


def composite_rhumb(lat1, lon1, lat2, lon2, earth='sphere'):
    """
    Return Ranta's shortest composite of a rhumb line and a parallel sailing (SPEC §2.3).

    The ship sails a rhumb line at course θ (from the meridian) from φ1 up
    to the arrival's parallel φ2, then along φ2 to λ2.  The length

        D(θ) = Δm/cos θ + (|Δλ| − |Δψ|·tan θ)·r2

    (on the sphere Δm = R·Δφ and r2 = R·cos φ2, SPEC §2.3) is least where
    sin θ = |Δψ|·r2/|Δm|.  The rhumb leg may not overshoot λ2, so θ is at
    most the plain rhumb line's angle; when the optimum lies beyond it (for
    instance every route toward the equator, where sin θ would exceed 1)
    the composite is the plain rhumb line.  Returns :class:`CompositeRhumb`.
    """
    lat1, lon1, lat2, lon2 = _positions(lat1, lon1, lat2, lon2, poles=False)
    dlam = _delta_lon(lon1, lon2)
    dpsi = np.asarray(isometric_latitude(lat2, earth) - isometric_latitude(lat1, earth))
    dm = _meridian_arc(lat1, lat2, earth)
    r2 = np.asarray(parallel_radius_m(lat2, earth))
    abs_m, abs_psi, abs_lam = np.abs(dm), np.abs(dpsi), np.abs(dlam)
    with np.errstate(divide='ignore', invalid='ignore'):
        sin_opt = np.where(abs_m > 0.0, abs_psi * r2 / abs_m, np.inf)
        tan_opt = sin_opt / np.sqrt(1.0 - np.minimum(sin_opt, 1.0) ** 2)
        # Longitude run of the rhumb leg, |Δψ|·tan θ, never beyond λ2.
        lam_leg = np.where(sin_opt < 1.0, np.minimum(abs_psi * tan_opt, abs_lam), abs_lam)
    # Same latitude: the whole route is the parallel (and the rhumb line).
    lam_leg = np.where(abs_m > 0.0, lam_leg, abs_lam)
    sign_lam = np.where(dlam < 0.0, -1.0, 1.0)
    rhumb_leg = _rhumb_length(dm, dpsi, sign_lam * lam_leg, lat1, lat2, earth)
    parallel_leg = r2 * (abs_lam - lam_leg)
    course = _true_deg(np.degrees(np.arctan2(sign_lam * lam_leg, dpsi)))
    corner_lon = wrap_lon_deg(lon1 + np.degrees(sign_lam * lam_leg))
    parallel_course = np.where(dlam < 0.0, 270.0, 90.0)
    values = (rhumb_leg + parallel_leg, course, lat2 + 0.0 * lon1, corner_lon,
              rhumb_leg, parallel_leg, parallel_course)
    return CompositeRhumb(*(_scalar_or_array(v, lat1) for v in values))


def wrap_lon_deg(lon_deg):
    """Return longitudes in degrees wrapped to [-180, 180) (float for scalar input)."""
    out = np.mod(np.asarray(lon_deg, dtype=float) + 180.0, 360.0) - 180.0
    out = np.where(out >= 180.0, -180.0, out)
    return float(out) if np.ndim(lon_deg) == 0 else out


def _rhumb_length(dm, dpsi, dlam, lat1, lat2, earth):
    """Return sqrt(Δm² + (q·Δλ)²) with q = Δm/Δψ, or the mid parallel's radius when Δφ → 0."""
    flat = np.abs(np.radians(lat2 - lat1)) < 1e-6
    with np.errstate(divide='ignore', invalid='ignore'):
        q = np.where(flat, parallel_radius_m(0.5 * (lat1 + lat2), earth), dm / dpsi)
    return np.hypot(dm, q * dlam)


def _meridian_arc(lat1, lat2, earth):
    """Return the signed meridian arc from lat1 to lat2 (m), measured by PROJ."""
    zero = np.zeros_like(lat1)
    _, _, arc = geod(earth).inv(zero, lat1, zero, lat2)
    return np.sign(lat2 - lat1) * np.asarray(arc)


def _delta_lon(lon1, lon2):
    """Return the short-way longitude difference λ2 − λ1 in radians, in [-π, π)."""
    return np.asarray(wrap_pi(np.radians(lon2 - lon1)))


def _positions(lat1, lon1, lat2, lon2, poles=True):
    """Validate and broadcast two positions (degrees) to float arrays."""
    arrays = (_latitude('lat1', lat1, poles), finite_array('lon1', lon1),
              _latitude('lat2', lat2, poles), finite_array('lon2', lon2))
    return tuple(np.array(a, dtype=float) for a in np.broadcast_arrays(*arrays))


def _latitude(name, value, poles=True):
    """Return a latitude array in degrees, refusing values outside [-90, 90] (or the poles)."""
    arr = finite_array(name, value)
    bad = np.abs(arr) > 90.0 if poles else np.abs(arr) >= 90.0
    if bad.any():
        limit = 'within [-90, 90]' if poles else 'strictly between -90 and 90'
        raise ValueError(f'{name} must be {limit} degrees, got {float(arr[bad].flat[0])!r}')
    return arr


def _true_deg(deg):
    """Return angles in degrees normalised to [0, 360)."""
    out = np.mod(np.asarray(deg, dtype=float), 360.0)
    return np.where(out >= 360.0, 0.0, out)


def _scalar_or_array(value, like):
    """Return value as a float when ``like`` is a scalar, otherwise as an array."""
    value = np.asarray(value, dtype=float)
    return float(value) if np.ndim(like) == 0 and value.ndim == 0 else value
