# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Synthetic seas for benchmarks and simulation: storms, moving storms, land layouts (issue #7).

Pure numpy, SI, chart metres, deterministic from a seed.  The route these seas
are drawn for runs along +x from ``START_XY`` to ``GOAL_XY`` (4000 n mi); the
default grid (221 x 121 nodes, 20 n mi) covers it with 200 n mi to spare at
either end and 1200 n mi to each side.

* :func:`storm_sea`: Gaussian storms, ``hs_k = peak_k·exp(−r²/(2σ_k²))``, whose
  waves travel counter-clockwise round each centre (cyclonic, northern
  hemisphere), over a uniform background swell; components add in energy,
  ``Hs = (Σ Hs_k²)^½`` (capped at ``max_hs_m``), and the direction is the
  energy-weighted mean of the components' unit vectors.  About half the seas
  also carry a current band (Fales-style triangular or Gaussian profile).
* :func:`moving_storm_sea`: the same on forecast slabs every 3-12 h, the
  storms' centres moving at a few knots across the route.
* :func:`land_layout`: a :class:`~ship_routing.sea.fields.LandMask` of one of
  ``LAYOUTS``; every layout leaves start and goal in water connected by a
  4-connected path of water cells (checked by a flood fill).
"""

import collections
import math

import numpy as np
from scipy import ndimage

from ship_routing.sea.fields import CurrentField, LandMask, WaveField
from ship_routing.units import kn_to_ms, nm_to_m

#: Departure and arrival of the route the synthetic seas are drawn for (chart m).
START_XY = (0.0, 0.0)
GOAL_XY = (nm_to_m(4000.0), 0.0)
#: Default grid spacing (m) and node counts.
SPACING_M = nm_to_m(20.0)
NX = 221
NY = 121
#: The land layouts :func:`land_layout` draws.
LAYOUTS = ('island_on_chord', 'wall_one_open_end', 'two_peninsulas', 'strait',
           'coast_at_ends', 'archipelago')
#: Storms' core radius (m) below which their direction vector fades (no singularity).
CORE_M = nm_to_m(10.0)
#: Moving storms are placed to cross the chord when a ship at this speed gets there.
MEET_SPEED_KN = 15.0

#: One storm: centre (m), peak significant height (m), e-folding radius σ (m),
#: velocity of the centre (m/s; zero for a static sea).
Storm = collections.namedtuple('Storm', ['x', 'y', 'peak_hs_m', 'sigma_m', 'u', 'v'])
#: A straight current band: a point on its axis (m), axis yaw (rad), drift on
#: the axis (m/s, toward the axis yaw), half width (m), profile.
Band = collections.namedtuple('Band', ['x', 'y', 'yaw', 'drift_ms', 'half_width_m', 'profile'])


def _check_int(name, value, minimum):
    if isinstance(value, bool) or int(value) != value or value < minimum:
        raise ValueError(f'{name} must be an integer >= {minimum}, got {value!r}')
    return int(value)


def _check_positive(name, value):
    value = float(value)
    if not (np.isfinite(value) and value > 0.0):
        raise ValueError(f'{name} must be finite and > 0, got {value!r}')
    return value


def grid_axes(nx=NX, ny=NY, spacing_m=SPACING_M, start_xy=START_XY, goal_xy=GOAL_XY):
    """Return the axes ``(x, y)`` (m) of an nx x ny grid centred on the route's midpoint."""
    nx = _check_int('nx', nx, 2)
    ny = _check_int('ny', ny, 2)
    spacing_m = _check_positive('spacing_m', spacing_m)
    cx = 0.5 * (start_xy[0] + goal_xy[0])
    cy = 0.5 * (start_xy[1] + goal_xy[1])
    x = cx + (np.arange(nx) - 0.5 * (nx - 1)) * spacing_m
    y = cy + (np.arange(ny) - 0.5 * (ny - 1)) * spacing_m
    return x, y


def storm_components(gx, gy, storms, swell_hs_m, swell_yaw, max_hs_m, t=0.0):
    """
    Return ``(hs, dir_x, dir_y)`` of storms over a swell at points (gx, gy) and time t (s).

    Storm k (centre moved by its velocity over t) has height
    ``peak·exp(−r²/(2σ²))`` and travels along the counter-clockwise tangent
    ``(−r_y, r_x)/(r² + CORE_M²)^½``; energies add, ``Hs = min(max_hs_m,
    (swell² + Σ Hs_k²)^½)``; the direction is ``Σ E_k·d_k`` (renormalised where
    it is defined, else left (0, 0): head seas by the medium's convention).
    """
    energy = np.full(gx.shape, float(swell_hs_m) ** 2)
    vx = energy * math.cos(swell_yaw)
    vy = energy * math.sin(swell_yaw)
    for s in storms:
        rx = gx - (s.x + s.u * t)
        ry = gy - (s.y + s.v * t)
        r2 = rx * rx + ry * ry
        e = (s.peak_hs_m * np.exp(-0.5 * r2 / s.sigma_m ** 2)) ** 2
        norm = np.sqrt(r2 + CORE_M ** 2)
        energy = energy + e
        vx = vx - e * ry / norm
        vy = vy + e * rx / norm
    hs = np.minimum(np.sqrt(energy), max_hs_m)
    length = np.hypot(vx, vy)
    ok = length > 1e-12
    safe = np.where(ok, length, 1.0)
    return hs, np.where(ok, vx / safe, 0.0), np.where(ok, vy / safe, 0.0)


def band_current(gx, gy, band):
    """
    Return ``(u, v)`` (m/s) of a current band at points (gx, gy).

    ``n`` the distance across the axis: triangular profile
    ``drift·max(0, 1 − |n|/w)`` (Fales: zero at the edges, the drift on the
    axis), Gaussian ``drift·exp(−n²/(2(w/2)²))``.
    """
    c, s = math.cos(band.yaw), math.sin(band.yaw)
    n = -(gx - band.x) * s + (gy - band.y) * c
    if band.profile == 'triangular':
        f = np.maximum(0.0, 1.0 - np.abs(n) / band.half_width_m)
    else:
        f = np.exp(-0.5 * (n / (0.5 * band.half_width_m)) ** 2)
    return band.drift_ms * f * c, band.drift_ms * f * s


def _random_storms(rng, n, start_xy, goal_xy, max_hs_m, speed_kn=(0.0, 0.0)):
    length = math.hypot(goal_xy[0] - start_xy[0], goal_xy[1] - start_xy[1])
    storms = []
    for k in range(n):
        along = rng.uniform(0.1, 0.9) * length
        across = rng.uniform(-500.0, 500.0) * 1852.0
        peak = max_hs_m if k == 0 else rng.uniform(0.4, 1.0) * max_hs_m
        sigma = nm_to_m(rng.uniform(120.0, 350.0))
        speed = kn_to_ms(rng.uniform(*speed_kn))
        heading = rng.choice([-1.0, 1.0]) * math.pi / 2 + rng.uniform(-0.5, 0.5)
        storms.append(Storm(start_xy[0] + along, start_xy[1] + across, peak, sigma,
                            speed * math.cos(heading), speed * math.sin(heading)))
    return storms


def _random_band(rng, start_xy, goal_xy):
    length = math.hypot(goal_xy[0] - start_xy[0], goal_xy[1] - start_xy[1])
    along = rng.uniform(0.25, 0.75) * length
    across = nm_to_m(rng.uniform(-300.0, 300.0))
    # Mostly along (fair or foul) or across the route.
    yaw = rng.choice([0.0, math.pi, 0.5 * math.pi]) + rng.uniform(-0.4, 0.4)
    return Band(start_xy[0] + along, start_xy[1] + across, float(yaw),
                rng.uniform(1.0, 2.0), nm_to_m(rng.uniform(60.0, 200.0)),
                str(rng.choice(['triangular', 'gaussian'])))


def storm_sea(seed, nx=NX, ny=NY, spacing_m=SPACING_M, *, n_storms=None, max_hs_m=12.0,
              swell_hs_m=None, swell_yaw=None, current=None, storms=None, band=None,
              start_xy=START_XY, goal_xy=GOAL_XY):
    """
    Return ``(WaveField, CurrentField or None)``: a storm sea drawn from ``seed``.

    ``n_storms`` (default 3-8 at random), the first at ``max_hs_m`` and the
    others at 40-100 % of it, σ 120-350 n mi, within 500 n mi of the chord;
    swell 0.5-2.5 m toward a random yaw (``swell_hs_m``, ``swell_yaw`` fix
    them); ``current`` True/False forces a current band (default: about half
    the seeds).  ``storms`` (list of :class:`Storm`) and ``band``
    (:class:`Band`) replace the random ones (the storms are kept as the wave
    field's ``storms`` attribute).  Heights never exceed
    ``max_hs_m`` (eq. 13 keeps way below 12.19 m in head seas).
    """
    rng = np.random.default_rng(seed)
    max_hs_m = _check_positive('max_hs_m', max_hs_m)
    x, y = grid_axes(nx, ny, spacing_m, start_xy, goal_xy)
    if n_storms is None:
        n_storms = int(rng.integers(3, 9))
    n_storms = _check_int('n_storms', n_storms, 0)
    drawn = _random_storms(rng, n_storms, start_xy, goal_xy, max_hs_m)
    storms = drawn if storms is None else list(storms)
    swell = rng.uniform(0.5, 2.5) if swell_hs_m is None else float(swell_hs_m)
    syaw = rng.uniform(-math.pi, math.pi) if swell_yaw is None else float(swell_yaw)
    with_current = rng.random() < 0.5 if current is None else bool(current)
    drawn_band = _random_band(rng, start_xy, goal_xy)
    gx, gy = np.meshgrid(x, y)
    hs, dx, dy = storm_components(gx, gy, storms, swell, syaw, max_hs_m)
    waves = WaveField(x, y, hs, dx, dy)
    waves.storms = tuple(storms)
    if band is None and not with_current:
        return waves, None
    u, v = band_current(gx, gy, drawn_band if band is None else band)
    return waves, CurrentField(x, y, u, v)


def moving_storm_sea(seed, nx=NX, ny=NY, spacing_m=SPACING_M, *, step_h=None, horizon_h=480.0,
                     n_storms=None, max_hs_m=12.0, speed_kn=(3.0, 8.0), current=None,
                     storms=None, start_xy=START_XY, goal_xy=GOAL_XY):
    """
    Return ``(WaveField with a t axis, CurrentField or None)``: storms moving across the route.

    Slabs every ``step_h`` hours (default 3-12 h at random) from 0 to at least
    ``horizon_h``; 1-3 storms (``n_storms``) moving at ``speed_kn`` (a range,
    knots) roughly across the route (±30° of ±y); the swell and the optional
    current band (static) as in :func:`storm_sea`.  ``storms`` replaces the
    random ones (their ``u``, ``v`` in m/s).
    """
    rng = np.random.default_rng(seed)
    max_hs_m = _check_positive('max_hs_m', max_hs_m)
    horizon_h = _check_positive('horizon_h', horizon_h)
    x, y = grid_axes(nx, ny, spacing_m, start_xy, goal_xy)
    step = float(rng.choice([3.0, 6.0, 12.0])) if step_h is None else \
        _check_positive('step_h', step_h)
    if n_storms is None:
        n_storms = int(rng.integers(1, 4))
    n_storms = _check_int('n_storms', n_storms, 0)
    drawn = _random_storms(rng, n_storms, start_xy, goal_xy, max_hs_m, speed_kn)
    if storms is None:
        # Start each storm on the far side of the chord from where it is heading, so
        # that it crosses the route during the voyage.
        storms = []
        for s in drawn:
            meet_s = (s.x - start_xy[0]) / kn_to_ms(MEET_SPEED_KN)
            offset = nm_to_m(rng.uniform(-150.0, 150.0))
            storms.append(s._replace(y=start_xy[1] + offset - s.v * meet_s))
    storms = list(storms)
    swell = rng.uniform(0.5, 2.5)
    syaw = rng.uniform(-math.pi, math.pi)
    with_current = rng.random() < 0.5 if current is None else bool(current)
    band = _random_band(rng, start_xy, goal_xy)
    n_slabs = int(math.ceil(horizon_h / step)) + 1
    t = np.arange(n_slabs) * step * 3600.0
    gx, gy = np.meshgrid(x, y)
    hs = np.empty((n_slabs, ny, nx))
    dx = np.empty_like(hs)
    dy = np.empty_like(hs)
    for k, tk in enumerate(t):
        hs[k], dx[k], dy[k] = storm_components(gx, gy, storms, swell, syaw, max_hs_m, tk)
    waves = WaveField(x, y, hs, dx, dy, t=t)
    waves.storms = tuple(storms)
    if not with_current:
        return waves, None
    u, v = band_current(gx, gy, band)
    return waves, CurrentField(x, y, u, v)


# --- land ------------------------------------------------------------------------

def _cell_index(axis, q):
    return int(np.argmin(np.abs(axis - q)))


def connected(land, x_axis, y_axis, start_xy, goal_xy):
    """Return True when start and goal lie in water cells joined by 4-connected water cells."""
    i0, j0 = _cell_index(y_axis, start_xy[1]), _cell_index(x_axis, start_xy[0])
    i1, j1 = _cell_index(y_axis, goal_xy[1]), _cell_index(x_axis, goal_xy[0])
    if land[i0, j0] or land[i1, j1]:
        return False
    labels, _ = ndimage.label(~land, structure=ndimage.generate_binary_structure(2, 1))
    return bool(labels[i0, j0] == labels[i1, j1])


def _disc(gx, gy, cx, cy, r):
    return (gx - cx) ** 2 + (gy - cy) ** 2 <= r * r


def land_layout(name, x_axis, y_axis, start_xy=START_XY, goal_xy=GOAL_XY, *, seed=0,
                strait_width_m=nm_to_m(25.0)):
    """
    Return the :class:`LandMask` of layout ``name`` (one of ``LAYOUTS``) on the given axes.

    In the route frame (ξ along the chord of length L, η to port):
    'island_on_chord' a disc of radius 0.06·L centred on the chord's middle;
    'wall_one_open_end' a 60 n mi thick wall across the chord at ξ = L/2 from
    beyond the grid's starboard edge to η = +0.1·L (open to port);
    'two_peninsulas' one from starboard at ξ = L/3 up to η = +0.05·L and one
    from port at ξ = 2L/3 down to η = −0.05·L; 'strait' a 120 n mi thick
    barrier across the whole grid at ξ = L/2, pierced by one channel
    ``strait_width_m`` wide centred at η = +0.04·L (the only way through);
    'coast_at_ends' coasts 10 n mi behind the departure and beyond the arrival
    and shelves 15 n mi off the chord for 300 n mi at each end (starboard at
    the start, port at the goal); 'archipelago' 25-40 islands of 10-60 n mi
    radius from ``seed`` within 400 n mi of the chord, one on it, none within
    30 n mi of start or goal.  Raises ValueError when the cells do not leave a
    4-connected water path from start to goal (e.g. axes too coarse for the strait).
    """
    if name not in LAYOUTS:
        raise ValueError(f'name must be one of {LAYOUTS}, got {name!r}')
    x_axis = np.asarray(x_axis, dtype=float)
    y_axis = np.asarray(y_axis, dtype=float)
    sx, sy = map(float, start_xy)
    ex, ey = map(float, goal_xy)
    length = math.hypot(ex - sx, ey - sy)
    if not length > 0.0:
        raise ValueError(f'goal_xy must differ from start_xy, got {goal_xy!r}')
    strait_width_m = _check_positive('strait_width_m', strait_width_m)
    c, s = (ex - sx) / length, (ey - sy) / length
    gx, gy = np.meshgrid(x_axis, y_axis)
    xi = (gx - sx) * c + (gy - sy) * s
    eta = -(gx - sx) * s + (gy - sy) * c
    nm = 1852.0
    if name == 'island_on_chord':
        land = xi ** 2 + eta ** 2 - length * xi + 0.25 * length ** 2 <= (0.06 * length) ** 2
    elif name == 'wall_one_open_end':
        land = (np.abs(xi - 0.5 * length) <= 30.0 * nm) & (eta <= 0.1 * length)
    elif name == 'two_peninsulas':
        land = (((np.abs(xi - length / 3.0) <= 30.0 * nm) & (eta <= 0.05 * length))
                | ((np.abs(xi - 2.0 * length / 3.0) <= 30.0 * nm) & (eta >= -0.05 * length)))
    elif name == 'strait':
        centre = 0.04 * length
        land = (np.abs(xi - 0.5 * length) <= 60.0 * nm) & (
            np.abs(eta - centre) > 0.5 * strait_width_m)
    elif name == 'coast_at_ends':
        land = ((xi < -10.0 * nm) | (xi > length + 10.0 * nm)
                | ((xi < 300.0 * nm) & (eta < -15.0 * nm))
                | ((xi > length - 300.0 * nm) & (eta > 15.0 * nm)))
    else:
        rng = np.random.default_rng(seed)
        for _ in range(100):
            land = _disc(xi, eta, 0.5 * length + rng.uniform(-0.2, 0.2) * length, 0.0,
                         nm_to_m(rng.uniform(15.0, 40.0)))
            for _ in range(int(rng.integers(25, 41))):
                cx = rng.uniform(0.05, 0.95) * length
                cy = nm_to_m(rng.uniform(-400.0, 400.0))
                r = nm_to_m(rng.uniform(10.0, 60.0))
                if (math.hypot(cx, cy) < r + 30.0 * nm
                        or math.hypot(cx - length, cy) < r + 30.0 * nm):
                    continue
                land |= _disc(xi, eta, cx, cy, r)
            if connected(land, x_axis, y_axis, start_xy, goal_xy):
                break
    if not connected(land, x_axis, y_axis, start_xy, goal_xy):
        raise ValueError(f'x_axis, y_axis leave no water path from start to goal for layout '
                         f'{name!r} (cells too coarse?), got spacing '
                         f'{float(np.min(np.diff(x_axis)))!r} m')
    return LandMask(x_axis, y_axis, land)
