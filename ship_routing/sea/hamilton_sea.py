# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The Hamilton (1961) benchmark sea of SPEC §5, exact and on a grid.

In the pattern's own frame (nautical miles, the great circle along y = 0 from
(0, 0) to (4800, 0)) the wave height in feet is

    H = max(0, Hmax − a·d_x − b·|y − W3|),   d_x = max(W1 − x, 0, x − W2)

with decay rates a = 0.03 and b = 0.06 ft per n mi, and the waves circulate
cyclonically (counter-clockwise) round the segment y = W3, W1 <= x <= W2:
with ``x_c = clip(x, W1, W2)`` and ``r = (x − x_c, y − W3)`` they travel along
``(−r_y, r_x)/|r|``.  An eastbound ship meets head seas above the segment,
following seas below it and beam seas at its two ends.

**Transition band.**  Across the band ``|y − W3| < w/2`` (total width w,
default 2 n mi) the travel angle is interpolated linearly in y between its
exact values at the band's edges ``y = W3 ∓ w/2``, turning the short way
round; in the central region W1 <= x <= W2, where those edges are exactly
opposite (east below, west above), it turns counter-clockwise through north.
So an eastbound ship crossing the band sees following → beam → head seas
continuously, and the speed (even in the relative direction) is continuous.
The circulation has winding number one, so one discontinuity must remain: it
sits inside the band at the west end, x = W1, where the short way turns
through south.  With ``w = 0`` the jump is sharp, and on the segment itself
(r = 0) the direction is undefined and returned as (0, 0).

**Rotation** by ``rotation_deg`` (counter-clockwise) turns the whole pattern,
heights and directions, about the chart origin, the departure point.
"""

import math

import numba
import numpy as np

from ship_routing import numba_cache  # noqa: F401 - kernels load cached, without the compiler
from ship_routing.sea import speed_models
from ship_routing.sea.fields import WaveField, WaveSample
from ship_routing.units import FT_M, NM_M, nm_to_m
from ship_routing.validation import at_least, finite

#: Departure (chart metres) of the unrotated benchmark route.
START_XY = (0.0, 0.0)
#: Arrival (chart metres) of the unrotated benchmark route: 4800 n mi east.
GOAL_XY = (nm_to_m(4800.0), 0.0)
#: Hamilton's station spacing D = 60 n mi, in metres.
SPACING_M = nm_to_m(60.0)
#: The region a benchmark grid covers (n mi, before rotation).
GRID_X_NM = (0.0, 4800.0)
GRID_Y_NM = (-1200.0, 1200.0)
#: Default spacing of :meth:`HamiltonSea.default_axes` (n mi).
DEFAULT_GRID_SPACING_NM = 20.0


@numba.njit('void(float64[::1], float64[::1], float64, float64, float64, float64, float64, '
            'float64, float64, float64, float64, float64[::1], float64[::1], float64[::1])',
            cache=True)
def _sample_kernel(x, y, cos_r, sin_r, hmax_ft, w1, w2, w3, decay_x, decay_y, width, hs, dir_x,
                   dir_y):  # pragma: no cover - compiled; tested against height_ft/travel_angle
    """
    Write H (m) and the unit travel direction at chart points (x, y) m: the module's formulas.

    Per point, in the pattern frame (n mi): ``r = (x − clip(x, W1, W2), y − W3)``,
    ``H = max(Hmax − a·|r_x| − b·|r_y|, 0)``, direction ``(−r_y, r_x)/|r|``
    ((0, 0) at r = 0), inside the band ``|r_y| < w/2`` the angle interpolated
    between the band's edges the short way round; turned back to the chart.
    """
    half = 0.5 * width
    two_pi = 2.0 * math.pi
    for i in range(x.size):
        px = (cos_r * x[i] + sin_r * y[i]) / NM_M
        py = (-sin_r * x[i] + cos_r * y[i]) / NM_M
        r_x = px - min(max(px, w1), w2)
        r_y = py - w3
        h = hmax_ft - decay_x * abs(r_x)
        h -= decay_y * abs(r_y)
        hs[i] = max(h, 0.0) * FT_M
        if half > 0.0 and abs(r_y) < half:
            lo = math.atan2(r_x, half)      # travel at y = W3 − w/2: (w/2, r_x)
            hi = math.atan2(r_x, -half)     # travel at y = W3 + w/2: (−w/2, r_x)
            arg = math.pi - (hi - lo)
            turn = math.pi - (arg - two_pi * math.floor(arg / two_pi))     # in (−π, π]
            angle = lo + turn * ((r_y + half) / width)
            ux, uy = math.cos(angle), math.sin(angle)
        else:
            norm = math.hypot(r_x, r_y)
            inv = 1.0 / norm if norm > 0.0 else 0.0
            ux, uy = -r_y * inv, r_x * inv
        dir_x[i] = cos_r * ux - sin_r * uy
        dir_y[i] = sin_r * ux + cos_r * uy


class HamiltonSea:
    """
    The benchmark sea of SPEC §5: an exact ``sample(x, y, t)`` in chart metres.

    ``hmax_ft`` peak height (ft, 0 … 30 in the thesis); ``w1_nm``, ``w2_nm``
    the ends of the central segment and ``w3_nm`` its y; decay rates in ft per
    n mi; ``rotation_deg`` counter-clockwise about the origin;
    ``transition_nm`` the total width of the head/following transition band
    (0 = sharp).  The sea does not change in time.
    """

    def __init__(self, hmax_ft, w1_nm=1200.0, w2_nm=3600.0, w3_nm=-1.0,
                 decay_x_ft_per_nm=0.03, decay_y_ft_per_nm=0.06, rotation_deg=0.0,
                 transition_nm=2.0):
        self.hmax_ft = at_least('hmax_ft', hmax_ft, 0.0)
        self.w1_nm = finite('w1_nm', w1_nm)
        self.w2_nm = finite('w2_nm', w2_nm)
        if self.w2_nm < self.w1_nm:
            raise ValueError(f'w2_nm must be >= w1_nm = {self.w1_nm!r}, got {w2_nm!r}')
        self.w3_nm = finite('w3_nm', w3_nm)
        self.decay_x_ft_per_nm = at_least('decay_x_ft_per_nm', decay_x_ft_per_nm, 0.0)
        self.decay_y_ft_per_nm = at_least('decay_y_ft_per_nm', decay_y_ft_per_nm, 0.0)
        self.rotation_deg = finite('rotation_deg', rotation_deg)
        self.transition_nm = at_least('transition_nm', transition_nm, 0.0)
        self._cos = math.cos(math.radians(self.rotation_deg))
        self._sin = math.sin(math.radians(self.rotation_deg))

    def __repr__(self):
        return (f'HamiltonSea(hmax_ft={self.hmax_ft!r}, w1_nm={self.w1_nm!r}, '
                f'w2_nm={self.w2_nm!r}, w3_nm={self.w3_nm!r}, '
                f'decay_x_ft_per_nm={self.decay_x_ft_per_nm!r}, '
                f'decay_y_ft_per_nm={self.decay_y_ft_per_nm!r}, '
                f'rotation_deg={self.rotation_deg!r}, transition_nm={self.transition_nm!r})')

    # --- the route, rotated with the pattern ---------------------------------------

    def _to_chart(self, px, py):
        return self._cos * px - self._sin * py, self._sin * px + self._cos * py

    @property
    def route_yaw(self):
        """Chart yaw (rad) of the route from start to goal (eastbound before rotation)."""
        return math.radians(self.rotation_deg)

    @property
    def start_xy(self):
        """Departure in chart metres (the origin)."""
        return START_XY

    @property
    def goal_xy(self):
        """Arrival in chart metres: :data:`GOAL_XY` rotated with the pattern."""
        gx, gy = self._to_chart(*GOAL_XY)
        return (float(gx), float(gy))

    # --- the sea -----------------------------------------------------------------

    def height_ft(self, x_nm, y_nm):
        """Return H (ft) at pattern-frame (x_nm, y_nm) n mi (SPEC §5, before rotation)."""
        x_nm = np.asarray(x_nm, dtype=float)
        y_nm = np.asarray(y_nm, dtype=float)
        d_x = np.maximum(np.maximum(self.w1_nm - x_nm, 0.0), x_nm - self.w2_nm)
        return np.maximum(0.0, self.hmax_ft - self.decay_x_ft_per_nm * d_x
                          - self.decay_y_ft_per_nm * np.abs(y_nm - self.w3_nm))

    def travel_angle(self, x_nm, y_nm):
        """
        Return (angle, defined): the pattern-frame yaw (rad) the waves travel toward.

        ``defined`` is False only on the segment itself with a sharp jump.
        """
        x_nm, y_nm = np.broadcast_arrays(np.asarray(x_nm, dtype=float),
                                         np.asarray(y_nm, dtype=float))
        r_x = x_nm - np.clip(x_nm, self.w1_nm, self.w2_nm)
        r_y = y_nm - self.w3_nm
        angle = np.arctan2(r_x, -r_y)
        defined = (r_x != 0.0) | (r_y != 0.0)
        half = 0.5 * self.transition_nm
        if half > 0.0:
            lo = np.arctan2(r_x, half)      # travel at y = W3 − w/2: (w/2, r_x)
            hi = np.arctan2(r_x, -half)     # travel at y = W3 + w/2: (−w/2, r_x)
            turn = np.pi - np.mod(np.pi - (hi - lo), 2.0 * np.pi)   # in (−π, π]
            frac = (r_y + half) / self.transition_nm
            band = np.abs(r_y) < half
            angle = np.where(band, lo + turn * frac, angle)
            defined = defined | band
        return angle, defined

    def sample(self, x, y, t=0.0):
        """
        Return the exact :class:`WaveSample` (hs m, unit travel direction, tp None).

        The same values as :meth:`height_ft` and :meth:`travel_angle` (to
        round-off), computed point by point by a compiled loop from the vector
        ``r``: ``d_x = |r_x|`` and, outside the band, the direction
        ``(−r_y, r_x)/|r|`` without an angle; only the points inside the band
        interpolate angles.  (The planners ask it dozens of times a plan at a
        few hundred points: the numpy form's fixed cost was most of a call.)
        """
        x, y, t = (np.asarray(a, dtype=float) for a in (x, y, t))
        if not (x.shape == y.shape and t.shape in ((), x.shape)):
            x, y, t = np.broadcast_arrays(x, y, t)
        if not np.isfinite(x + y + t).all():
            for name, arr in (('x', x), ('y', y), ('t', t)):
                if not np.isfinite(arr).all():
                    bad = float(arr[~np.isfinite(arr)].flat[0])
                    raise ValueError(f'{name} must be finite, got {bad!r}')
        shape = x.shape
        hs, dir_x, dir_y = (np.empty(shape) for _ in range(3))
        # Contiguous and writable: one compiled signature (numba types read-only arrays apart).
        _sample_kernel(np.require(x, requirements='CW').reshape(-1),
                       np.require(y, requirements='CW').reshape(-1),
                       self._cos, self._sin, self.hmax_ft, self.w1_nm, self.w2_nm, self.w3_nm,
                       self.decay_x_ft_per_nm, self.decay_y_ft_per_nm, self.transition_nm,
                       hs.reshape(-1), dir_x.reshape(-1), dir_y.reshape(-1))
        return WaveSample(hs, dir_x, dir_y, None)

    # --- on a grid ---------------------------------------------------------------

    def default_axes(self, spacing_nm=DEFAULT_GRID_SPACING_NM):
        """
        Return chart axes (x, y) in metres covering the benchmark region.

        The region x ∈ [0, 4800], y ∈ [−1200, 1200] n mi, rotated with the
        pattern, is enclosed in a box whose edges are multiples of the spacing.
        """
        spacing_nm = finite('spacing_nm', spacing_nm)
        if spacing_nm <= 0.0:
            raise ValueError(f'spacing_nm must be > 0, got {spacing_nm!r}')
        corners = np.array([(cx, cy) for cx in GRID_X_NM for cy in GRID_Y_NM])
        cx, cy = self._to_chart(corners[:, 0], corners[:, 1])
        axes = []
        for values in (cx, cy):
            lo = math.floor(round(values.min() / spacing_nm, 9))
            hi = math.ceil(round(values.max() / spacing_nm, 9))
            axes.append(nm_to_m(np.arange(lo, hi + 1) * spacing_nm))
        return axes[0], axes[1]

    def to_wave_field(self, x=None, y=None):
        """
        Return a one-slab :class:`WaveField` of this sea at the grid of axes x, y (m).

        Either axis left None takes :meth:`default_axes`.  A grid cannot
        resolve the transition band: between grid rows on either side of
        y = W3 the interpolated direction flips where the vectors cancel.
        """
        dx, dy = self.default_axes()
        x = np.asarray(dx if x is None else x, dtype=float)
        y = np.asarray(dy if y is None else y, dtype=float)
        if x.ndim != 1 or y.ndim != 1:
            raise ValueError(f'x and y must be 1-D axes, got shapes {x.shape} and {y.shape}')
        gx, gy = np.meshgrid(x, y)
        s = self.sample(gx, gy)
        return WaveField(x, y, s.hs, s.dir_x, s.dir_y)


#: Width of the linear blend across James' sector boundaries in Case 1, degrees.
JAMES_TRANSITION_DEG = 5.0


def benchmark_ship(case):
    """
    Return the ship SPEC §5 prescribes for ``case``: 1, James' sectors; 2, eq. 13.

    Case 1 smooths James' 45°/135° sector boundaries over
    ``JAMES_TRANSITION_DEG`` (SPEC §5 allows "a few degrees ... as the thesis
    did"): with sharp sectors ψ jumps by ~3 % across those rays even in calm
    water, and neither the relaxation nor Newton finds a fixed point at some
    heights.  Case 2 uses the rounded continuous model (18.0, 0.30, 0.15).
    """
    if case == 1:
        return speed_models.JamesSectors(transition_deg=JAMES_TRANSITION_DEG)
    if case == 2:
        return speed_models.ContinuousWaveModel.named('eq13')
    raise ValueError('case must be 1 or 2, got %r' % (case,))
