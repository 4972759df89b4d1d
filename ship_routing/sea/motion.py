# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Speed made good and heading to steer with waves and currents together (SPEC §3).

With the current ``c`` split along and across the track direction φ,
``c∥ = c·(cos φ, sin φ)`` and ``c⊥ = c·(−sin φ, cos φ)``, the heading α that
holds the track solves ``V(α)·sin(α − φ) = −c⊥`` and the speed over ground
along the track is ``G = V(α)·cos(α − φ) + c∥``.  ``V(α)`` depends on α only
through the relative wave direction, so α is found by the fixed-point
iteration ``α ← φ + arcsin(−c⊥ / V(α))``; points where it does not settle are
solved by bisection of ``V(φ + δ)·sin δ + c⊥`` over ``δ ∈ [−π/2, π/2]``
instead.  With no current α = φ exactly (Hamilton's Case 2); with no waves
this is Zermelo's navigation problem.
"""

import dataclasses

import numpy as np

from ship_routing.sea import fields
from ship_routing.sea import heading as heading_kernel
from ship_routing.sea import legs_kernel
from ship_routing.sea import motion_kernel
from ship_routing.sea import speed_models
from ship_routing.sea.fields import UNDEFINED_DIRECTION
from ship_routing.units import m_to_ft

#: Fixed-point steps before a point falls back to bisection.
MAX_FIXED_POINT_STEPS = 30
#: Convergence tolerance of the heading iteration (rad) ...
HEADING_TOL_RAD = 1e-12
#: ... together with this bound on |V(α)·sin(α − φ) + c⊥| (m/s).
RESIDUAL_TOL_MS = 1e-13
#: Largest residual |V(α)·sin(α − φ) + c⊥| (m/s) a bisected heading may leave.
ROOT_TOL_MS = 1e-9
#: |d|² above which a wave direction d is surely at least UNDEFINED_DIRECTION long.
_DEFINED_SQUARED = motion_kernel.DEFINED_SQUARED
_BISECTION_STEPS = 60
_SCAN_POINTS = 33


def takes_wind(ship):
    """Return whether the speed model ``ship`` takes wind (``uses_wind`` True: :class:`Sea`)."""
    return bool(getattr(ship, 'uses_wind', False))


def why_no_wind(ship, model=None):
    """
    Return why the speed model ``ship`` cannot take wind, and the remedy (None if it can).

    The one wording of the refusal (wind is never ignored), for the scenario's
    ``sea.wind`` and the node's ``wind_field``: only a ship file's ship whose
    file has a ``wind:`` model (a
    :class:`~ship_routing.sea.performance.PowerSetting` with ``uses_wind``)
    takes wind.  ``model`` is the ``ship.model`` value when the ship is that
    named model (Hamilton's or a constant speed) rather than a ``ship.file``'s;
    the reason names the key that made the ship so.
    """
    if takes_wind(ship):
        return None
    avoided = getattr(ship, 'avoid', ()) if hasattr(ship, 'model') else ()
    inner = ship.model if avoided else ship
    if model is not None:
        why = f"ship.model {model!r} takes no wind (Hamilton's or a constant speed)"
    elif getattr(getattr(inner, 'performance', None), 'wind', 1) is None:
        why = "ship.file's ship has no wind model (wind: none in its file)"
    elif avoided:
        why = (f'safety.{avoided[0]}: avoid wraps the ship in a speed model that takes no '
               f'wind (IMO avoidance)')
    else:
        why = f'the speed model {ship!r} takes no wind'
    return why + '; give ship.file a ship file with a wind: model'


@dataclasses.dataclass(frozen=True)
class SpeedMadeGood:
    """
    Speed made good along a track (SPEC §3), arrays shaped like the broadcast inputs.

    ``ground_speed`` G (m/s along the track, 0 where not feasible), ``heading``
    α to steer (chart yaw, rad; the track direction where not feasible),
    ``water_speed`` V(α) (m/s; 0 where undefined), ``feasible`` (bool), and
    ``chart_scale`` k, the chart's point scale factor (chart length / true
    length; None means 1, a chart whose scale error is neglected).
    :attr:`chart_speed` = k·G is the speed along the track in chart metres
    per second: the speed the solvers divide chart lengths by.
    """

    ground_speed: np.ndarray
    heading: np.ndarray
    water_speed: np.ndarray
    feasible: np.ndarray
    chart_scale: np.ndarray = None

    @property
    def chart_speed(self):
        """Return k·G, the speed along the track in chart metres per second."""
        if self.chart_scale is None:
            return self.ground_speed
        return self.ground_speed * self.chart_scale


class Sea:
    """
    The medium every solver uses: a ship in waves, currents and land (SPEC §3).

    ``ship`` is a speed model (``speed(hs_m, rel)``, ``calm_speed_ms``);
    ``waves`` anything with ``sample(x, y, t)`` returning ``.hs`` (m),
    ``.dir_x``, ``.dir_y`` (direction travelled toward), or None for calm
    water (``V = ship.calm_speed_ms``); ``currents`` anything whose
    ``sample(x, y, t)`` returns ``.u``, ``.v`` (m/s), or None; ``land``
    anything with ``is_land(x, y)``, or None.  A point is not feasible where
    ``|c⊥| >= V``, ``G <= 0``, ``V <= min_speed_ms`` (the steerage floor),
    the wave height is NaN (no data) or on land.

    Where the sampled wave direction is undefined (a vector shorter than
    ``UNDEFINED_DIRECTION``, e.g. where interpolation between opposite
    directions cancels) the sea is judged as head seas (``rel = 0``), the
    slowest case of every published model.

    A trial point never raises (SPEC §3.1): with ``outside='infeasible'``
    (the default) points outside a field's ``contains`` box are not
    feasible; ``outside='raise'`` lets the field raise ``ValueError``
    instead.  Either way a time outside a field's forecast times
    ``[t[0], t[-1]]`` is held at the nearest slab (persistence; see
    :meth:`held_outside` to warn about it).

    For the planners: :meth:`navigable` (cheap: box, land, data),
    :meth:`bounds`, :meth:`resolution_m`, :meth:`time_range`,
    :attr:`time_dependent` and :meth:`held_outside`.

    A speed model with ``uses_wave_period`` True (IMO's criteria,
    :mod:`ship_routing.sea.imo_avoidance`) is called ``speed(hs_m, rel, tp_s)``
    with the waves' period (NaN where the field has none).

    ``wind``: anything whose ``sample(x, y, t)`` returns ``.u``, ``.v`` (m/s,
    the direction the air moves *toward*, chart axes; e.g. a
    :class:`~ship_routing.sea.fields.WindField`), or None.  Only a speed model
    with ``uses_wind`` True takes it (any other is refused: wind is never
    ignored); it is called ``speed(hs_m, rel, tp_s, wind_speed_ms,
    rel_wind_rad)``, arrays of one shape: ``hs_m``, ``rel`` as always (0 and
    0 without waves), ``tp_s`` the waves' period (NaN where none),
    ``wind_speed_ms`` the true wind speed ``|(u, v)|`` and ``rel_wind_rad`` the
    direction the true wind comes *from* relative to the bow (0 head wind, π
    from astern), as :meth:`ShipPerformance.power_kw
    <ship_routing.sea.performance.ShipPerformance.power_kw>` takes them.  Its
    box and times are the waves' rule: outside the box not feasible (or
    raise), times held at the nearest slab; a non-finite wind is not feasible.

    Options beyond the module contract: ``fixed_heading`` (chart yaw, rad)
    judges the relative wave direction for that heading instead of the actual
    one, so that speed depends on position only (SPEC §5 Case 1: James'
    sectors judged for α = 0).

    ``chart_scale``: anything with ``sample(x, y)`` giving the chart's point
    scale factor k (e.g. :meth:`ship_routing.geo.chart.LambertChart.scale_field`),
    or None.  With it the solvers sail true distances on the chart (a leg of
    chart length s takes s / (k·G)); without it they neglect the scale error,
    as Hamilton did (SPEC §2.1, ≤ 3 % between 25° and 65°).

    ``penalty``: zones crossed at a price (a
    :class:`~ship_routing.sea.zone_penalty.ZonePenalty`, ``leg_seconds``), or
    None.  Not part of ``made_good``: the global search and the corridor
    optimiser add each leg's exact penalty to the objective they minimise.
    """

    def __init__(self, ship, waves=None, currents=None, land=None, min_speed_ms=0.0, *,
                 fixed_heading=None, outside='infeasible', chart_scale=None, penalty=None,
                 wind=None):
        if not (hasattr(ship, 'speed') and hasattr(ship, 'calm_speed_ms')):
            raise ValueError(f'ship must be a speed model with speed() and calm_speed_ms, '
                             f'got {ship!r}')
        if wind is not None and not takes_wind(ship):
            raise ValueError(f'wind needs a speed model that uses wind (uses_wind True): '
                             f'{why_no_wind(ship)}')
        if wind is not None and not hasattr(wind, 'sample'):
            raise ValueError(f'wind must have sample(x, y, t) or be None, got {wind!r}')
        min_speed_ms = float(min_speed_ms)
        if not (np.isfinite(min_speed_ms) and min_speed_ms >= 0.0):
            raise ValueError(f'min_speed_ms must be finite and >= 0, got {min_speed_ms!r}')
        if fixed_heading is not None:
            fixed_heading = float(fixed_heading)
            if not np.isfinite(fixed_heading):
                raise ValueError(f'fixed_heading must be finite, got {fixed_heading!r}')
        if outside not in ('raise', 'infeasible'):
            raise ValueError(f"outside must be 'raise' or 'infeasible', got {outside!r}")
        self.ship = ship
        self.waves = waves
        self.currents = currents
        self.land = land
        self.min_speed_ms = min_speed_ms
        self.fixed_heading = fixed_heading
        self.outside = outside
        if chart_scale is not None and not hasattr(chart_scale, 'sample'):
            raise ValueError(f'chart_scale must have sample(x, y) or be None, got {chart_scale!r}')
        self.chart_scale = chart_scale
        if penalty is not None and not hasattr(penalty, 'leg_seconds'):
            raise ValueError(f'penalty must have leg_seconds() or be None, got {penalty!r}')
        self.penalty = penalty
        self.wind = wind

    def __repr__(self):
        wind = '' if self.wind is None else f', wind={self.wind!r}'
        return (f'Sea(ship={self.ship!r}, waves={self.waves!r}, currents={self.currents!r}, '
                f'land={self.land!r}, min_speed_ms={self.min_speed_ms!r}{wind})')

    def _inside(self, field, x, y):
        """Boolean mask of points a field can be sampled at; None when all of them are."""
        contains = getattr(field, 'contains', None)
        if self.outside == 'raise' or field is None or contains is None:
            return None
        return _view(np.asarray(contains(x, y), dtype=bool), x.shape)

    @property
    def _with_period(self):
        """Return True if the ship's model asks for the waves' period: speed(hs_m, rel, tp_s)."""
        return bool(getattr(self.ship, 'uses_wave_period', False)) or self._with_wind

    @property
    def _with_wind(self):
        """Return True if the ship's model is given the wind: speed(hs_m, rel, tp_s, U, β)."""
        return self.wind is not None

    @staticmethod
    def _sample(field, x, y, t, inside, period=True):
        """
        Sample a field at the inside points only; outside ones take an inside stand-in.

        ``period`` False: a wave field's period is not sampled (``tp`` None).
        """
        if inside is None or inside.all():
            return _held_sample(field, x, y, t, period)
        if not inside.any():
            return None
        k = np.flatnonzero(inside)[0]
        xs = np.where(inside, x, x.flat[k])
        ys = np.where(inside, y, y.flat[k])
        return _held_sample(field, xs, ys, t, period)

    def _fields(self):
        """Return the fields that bound the sea (waves, currents, wind, chart scale) present."""
        return [f for f in (self.waves, self.currents, self.wind, self.chart_scale)
                if f is not None]

    def _gridded(self):
        """Return the gridded fields: those with ``x``/``y`` axes and ``contains``."""
        return [f for f in self._fields()
                if hasattr(f, 'x') and hasattr(f, 'y') and hasattr(f, 'contains')]

    def _timed(self):
        """Return the fields with more than one forecast time (a ``t`` axis)."""
        return [f for f in self._fields() if _times(f) is not None]

    def segments_on_land(self, ax, ay, bx, by):
        """
        Return per segment A→B whether it crosses a land cell (exact), or None.

        The land masks of a forecast's sea (:func:`.motion_kernel.packed`) are
        asked in one compiled pass, with the answer of ``self.land.segments_hit``;
        None for any other sea or land (ask ``self.land.segments_hit`` then).
        """
        return motion_kernel.segments_on_land(self, ax, ay, bx, by)

    def segments_sailable(self, ax, ay, bx, by, t, counts, yaw, before=None):
        """
        Return per leg A→B: every dense sample passes and no land cell is crossed, or None.

        ``ax, ay, bx, by`` (M,) finite chart metres, ``t`` (M,) seconds,
        ``counts`` (M,) samples per leg (ends included, at least 2, at fractions
        ``k/(n − 1)``), ``yaw`` (M,) the course each leg's samples are judged
        along (``made_good`` feasible as well as :meth:`navigable`) or None
        (navigable only): the verdicts of :meth:`navigable`, :meth:`made_good`
        and :meth:`segments_on_land` at those samples, in one compiled pass
        (:mod:`.legs_kernel`); ``before`` is called first.  None when the sea
        is not the kernels' kind, a sample needs the heading's bisection, or a
        subclass answers those methods in its own way (ask them, as ever).
        """
        if type(self).segments_on_land is not Sea.segments_on_land:
            return None
        if before is None and (type(self).navigable is not Sea.navigable
                               or (yaw is not None and type(self).made_good is not Sea.made_good)):
            return None
        if before is not None:
            before()
        return legs_kernel.segments_sailable(self, ax, ay, bx, by, t, counts, yaw, (
            MAX_FIXED_POINT_STEPS, HEADING_TOL_RAD, RESIDUAL_TOL_MS))

    def navigable_grid(self, xs, ys, t=0.0, before=None):
        """
        Return :meth:`navigable` at the raster ``(xs[i], ys[j])`` (1-D axes), (ys, xs), or None.

        The same mask as :meth:`navigable` of the meshgrid's points, in one
        compiled pass that takes each axis' tests once
        (:func:`.motion_kernel.navigable_grid`); ``t`` a scalar, ``before``
        called first.  None when the sea is not the kernels' kind or a subclass
        answers :meth:`navigable` in its own way (ask that, as ever).
        """
        if before is None and type(self).navigable is not Sea.navigable:
            return None
        if np.ndim(t) != 0:
            return None
        if before is not None:
            before()
        return motion_kernel.navigable_grid(self, xs, ys, t)

    def navigable(self, x, y, t=0.0):
        """
        Return a boolean mask (the broadcast shape of x, y, t): may a ship be here at all.

        True where the point is not land, inside every field's box (waves,
        currents, wind, chart scale; whatever ``outside`` says) and the wave height
        there is finite (not NaN: no data), times held as in :meth:`made_good`.
        No speed-model work: cheap enough for dense samples along legs.
        A forecast's sea is judged in one compiled pass (:mod:`.motion_kernel`).
        """
        fast = motion_kernel.navigable(self, x, y, t)
        if fast is not None:
            return fast
        x, y, t = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (x, y, t)))
        ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(t)
        for field in self._fields():
            if hasattr(field, 'contains'):
                ok &= _view(np.asarray(field.contains(x, y), dtype=bool), x.shape)
        if self.waves is not None and ok.any():
            xs, ys, ts = (a if ok.all() else np.where(ok, a, a[ok].flat[0]) for a in (x, y, t))
            if hasattr(self.waves, 'has_data'):     # (no spline or direction work)
                ok &= self.waves.has_data(xs, ys, ts, hold_time=True)
            else:
                hs = np.asarray(_held_sample(self.waves, xs, ys, ts).hs, dtype=float)
                ok &= _view(np.isfinite(hs), x.shape)
        if self.land is not None and ok.any():
            ok &= ~_view(np.asarray(self.land.is_land(np.where(ok, x, 0.0),
                                                      np.where(ok, y, 0.0)),
                                    dtype=bool), x.shape)
        return ok

    def current_at(self, x, y, t=0.0):
        """
        Return ``(u, v)`` (m/s, toward, chart axes) of the current at points (x, y, t).

        Zeros without currents; times outside the forecast held as in
        :meth:`made_good`; NaN outside the current field's box.
        """
        x, y, t = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (x, y, t)))
        if self.currents is None:
            return np.zeros(x.shape), np.zeros(x.shape)
        inside = self._inside(self.currents, x, y)
        cur = self._sample(self.currents, x, y, t, inside)
        if cur is None:
            return np.full(x.shape, np.nan), np.full(x.shape, np.nan)
        u, v = (np.array(_view(np.asarray(c, dtype=float), x.shape)) for c in (cur.u, cur.v))
        if inside is not None:
            u, v = np.where(inside, u, np.nan), np.where(inside, v, np.nan)
        return u, v

    def bounds(self):
        """
        Return ``(xmin, xmax, ymin, ymax)`` (chart m): the box every gridded field covers.

        The intersection of the cell-centre boxes of the gridded fields
        (waves, currents, wind, chart scale with ``x``/``y`` axes and ``contains``;
        empty if ``xmin > xmax`` or ``ymin > ymax``), None when none is
        gridded (analytic seas).  The land mask does not restrict it.
        """
        grids = self._gridded()
        if not grids:
            return None
        return (max(float(f.x[0]) for f in grids), min(float(f.x[-1]) for f in grids),
                max(float(f.y[0]) for f in grids), min(float(f.y[-1]) for f in grids))

    def resolution_m(self):
        """Return the finest grid spacing (m) of the gridded fields and the land mask, or None."""
        steps = []
        grids = self._gridded() + ([self.land] if hasattr(self.land, 'x') else [])
        for field in grids:
            for axis in (np.asarray(field.x, dtype=float), np.asarray(field.y, dtype=float)):
                if axis.size > 1:
                    steps.append(float(np.diff(axis).min()))
        return min(steps) if steps else None

    @property
    def time_dependent(self):
        """Return True if some field has more than one forecast time."""
        return bool(self._timed())

    def time_range(self):
        """
        Return ``(t_first, t_last)`` (s): the earliest and latest forecast times, or None.

        Over the fields with more than one time slab (outside the range every
        field is held, so the sea no longer changes); None if the sea is static.
        """
        timed = [_times(f) for f in self._timed()]
        if not timed:
            return None
        return min(float(t[0]) for t in timed), max(float(t[-1]) for t in timed)

    def held_outside(self, t_values):
        """Return True if any of ``t_values`` (s) is outside a timed field's ``[t[0], t[-1]]``."""
        t = np.asarray(t_values, dtype=float)
        return any(bool(((t < times[0]) | (t > times[-1])).any())
                   for times in (_times(f) for f in self._timed()))

    def made_good_concurrent(self):
        """
        Return True if :meth:`made_good` may be asked from several threads at once.

        When it is this class's own and the sea is the compiled kernel's kind
        without the circular's ``avoid`` (:func:`.motion_kernel.packed`): that
        kernel runs without the GIL on arrays only read, and the splines either
        path reads (the waves' sea state, the currents', the chart scale's) are
        fitted here first, so that no call fits them while another reads.
        """
        if type(self).made_good is not Sea.made_good:
            return False
        pack = motion_kernel.packed(self)
        if pack is None or pack.avoid is not None:
            return False
        self.waves.fit_splines(self.waves.SEA_STATE_SPLINES)
        for field in (self.currents, self.chart_scale):
            if field is not None:
                field.fit_splines()
        return True

    def point_prices(self, x, y, track, before=None):
        """
        Return ψ and feasibility at fixed points, asked at times (a ``PointPrices``).

        ``x``, ``y`` (K, P) chart metres along ``track`` (scalar, (K, 1) or (K, P)
        chart yaw): the numbers :meth:`made_good` and
        :func:`ship_routing.solve.track.psi_from` give there, without their
        per-call work (:class:`.motion_kernel.PointPrices`); ``before`` is called
        before every answer.  None when the sea is not the compiled kernel's
        kind, or a subclass answers :meth:`made_good` in its own way (ask that,
        as ever).
        """
        if type(self).made_good is not Sea.made_good and before is None:
            return None
        return motion_kernel.point_prices(self, x, y, track, (
            MAX_FIXED_POINT_STEPS, HEADING_TOL_RAD, RESIDUAL_TOL_MS), before)

    def made_good(self, x, y, track, t=0.0):
        """
        Return the :class:`SpeedMadeGood` along ``track`` (chart yaw, rad) at (x, y, t).

        ``x``, ``y`` chart metres, ``t`` seconds after the fields' reference
        time; all four broadcast against each other.  Fields are sampled once
        per call, at the broadcast positions of ``x``, ``y``, ``t`` alone (so a
        ``track`` with more dimensions prices several directions per sample);
        only the speed model is iterated.  A non-finite x, y or t (a trial past an
        infeasible leg) is not feasible there, never an exception.  A forecast's sea
        (gridded fields, Hamilton's continuous model; or it or a constant speed under
        the circular's ``avoid`` without a current) is priced in one compiled pass
        with the same answers (:mod:`.motion_kernel`).
        """
        fast = motion_kernel.made_good(self, x, y, track, t, (
            MAX_FIXED_POINT_STEPS, HEADING_TOL_RAD, RESIDUAL_TOL_MS))
        if fast is not None:
            ground, heading, water, feasible, scale = fast
            return SpeedMadeGood(ground_speed=ground, heading=heading, water_speed=water,
                                 feasible=feasible, chart_scale=scale)
        x, y, track, t = (np.asarray(a, dtype=float) for a in (x, y, track, t))
        shape = np.broadcast(x, y, track, t).shape
        # Fields are sampled at the broadcast positions only (x, y, t without the
        # track): several track directions at one position share one sample.
        if not x.shape == y.shape == t.shape:
            x, y, t = np.broadcast_arrays(x, y, t)
        narrow = track                      # the track as given (e.g. one per direction)
        track = _to(track, shape)
        ok = np.isfinite(track)
        track_safe = track if ok.all() else np.where(ok, track, 0.0)
        # A trial may ask where or when no ship can be (an ETA after an infeasible leg is
        # +inf): not navigable there, never an exception (issue #7).
        where_ok = np.isfinite(x + y + t)
        if not where_ok.all():
            ok = ok & _view(where_ok, shape)
            x, y, t = (np.where(where_ok, a, 0.0) for a in (x, y, t))

        # Currents, split along and across the track.
        c_par = c_perp = None
        if self.currents is not None:
            inside = self._inside(self.currents, x, y)
            if inside is None:
                inside = np.ones(x.shape, dtype=bool)
            ok &= inside
            c_par = np.zeros(shape)
            c_perp = np.zeros(shape)
            cur = self._sample(self.currents, x, y, t, inside)
            if cur is not None:
                u = np.where(inside, _view(cur.u, x.shape), 0.0)
                v = np.where(inside, _view(cur.v, x.shape), 0.0)
                cos_t, sin_t = np.cos(track_safe), np.sin(track_safe)
                c_par = u * cos_t + v * sin_t
                c_perp = -u * sin_t + v * cos_t
                finite = np.isfinite(c_par) & np.isfinite(c_perp)
                ok &= finite
                c_par = np.where(finite, c_par, 0.0)
                c_perp = np.where(finite, c_perp, 0.0)

        # Wind (a model with uses_wind only): its true speed and the chart yaw it comes
        # from, by the waves' rule for the box, the times and data.
        wind_speed = wind_from = None
        if self.wind is not None:
            inside = self._inside(self.wind, x, y)
            if inside is not None:
                ok &= inside
            sample = self._sample(self.wind, x, y, t, inside)
            if sample is None:
                wu = wv = np.zeros(x.shape)
            else:
                wu = _to(np.asarray(sample.u, dtype=float), x.shape)
                wv = _to(np.asarray(sample.v, dtype=float), x.shape)
                good = np.isfinite(wu) & np.isfinite(wv)
                if inside is not None:
                    good &= inside
                if not good.all():
                    ok &= good
                    wu, wv = np.where(good, wu, 0.0), np.where(good, wv, 0.0)
            wind_speed = np.hypot(wu, wv)
            wind_from = np.arctan2(-wv, -wu)

        # Waves: height and the direction they come from.  Hamilton's eq. 11 with no
        # current is priced by one compiled pass (heading_kernel.still_water_speed:
        # cos(rel) from the waves' unit vector and the track as given, no angle taken);
        # numpy's float64 arctan2 and cosine, about 10 ns a value each, and the dozen
        # array operations of the general path were most of a planner's call.
        compiled = self.currents is None and self.fixed_heading is None and \
            type(self.ship) is speed_models.ContinuousWaveModel
        still = from_angle = defined = None
        period = ()                         # (tp,) for a model that uses the wave period
        if self.waves is None:
            hs = None
            if self._with_wind:
                # Wind without waves: the model is asked at Hs 0 (no period).
                hs, from_angle = np.zeros(x.shape), np.zeros(x.shape)
                period = (np.full(x.shape, np.nan),)
        else:
            inside = self._inside(self.waves, x, y)
            if inside is not None:
                ok &= inside
            sample = self._sample(self.waves, x, y, t, inside, self._with_period)
            if sample is None:
                hs = np.zeros(x.shape)
                from_angle = np.zeros(x.shape)
                defined = np.zeros(x.shape, dtype=bool)
                if self._with_period:
                    period = (np.full(x.shape, np.nan),)
            else:
                hs = _to(np.asarray(sample.hs, dtype=float), x.shape)
                dx = _to(np.asarray(sample.dir_x, dtype=float), x.shape)
                dy = _to(np.asarray(sample.dir_y, dtype=float), x.shape)
                # A finite sum proves all three finite (the usual case: one test).
                good = inside if np.isfinite(hs + dx + dy).all() else \
                    np.isfinite(hs) & np.isfinite(dx) & np.isfinite(dy) & \
                    (True if inside is None else inside)
                if good is not None and not good.all():
                    ok &= good
                    hs = np.where(good, hs, 0.0)
                    dx = np.where(good, dx, 0.0)
                    dy = np.where(good, dy, 0.0)
                if self._with_period:
                    tp = np.full(x.shape, np.nan) if sample.tp is None else \
                        _to(np.asarray(sample.tp, dtype=float), x.shape)
                    period = (tp if good is None or good.all() else np.where(good, tp, np.nan),)
                # Every vector well above the threshold (the usual case): decided by the
                # squares alone (a margin far above their round-off), without hypot.
                squared = dx * dx
                squared += dy * dy
                if squared.size == 0 or squared.min() >= _DEFINED_SQUARED:
                    defined = None                  # no undefined point: rel needs no mask
                else:
                    defined = np.hypot(dx, dy) >= UNDEFINED_DIRECTION
                    if defined.all():
                        defined = None
                if compiled:
                    # The unit vector the waves come from (NaN: no direction, head seas).
                    if defined is None:
                        inv = -1.0 / np.sqrt(squared)
                    else:
                        inv = np.where(defined, -1.0 / np.sqrt(np.where(defined, squared, 1.0)),
                                       np.nan)
                    still = (dx * inv, dy * inv)
                else:
                    from_angle = np.arctan2(-dy, -dx)
            # hs, from_angle and defined stay at the positions' shape: rel and the speed
            # model broadcast them against the heading (the same values, no views).

        if self.land is not None:
            ok &= ~_view(np.asarray(self.land.is_land(x, y), dtype=bool), x.shape)

        def water_speed(heading):
            if hs is None:
                return np.full(shape, float(self.ship.calm_speed_ms))
            judged = heading if self.fixed_heading is None else self.fixed_heading
            rel = from_angle - judged if defined is None else \
                np.where(defined, from_angle - judged, 0.0)
            if wind_from is None:
                vel = np.asarray(self.ship.speed(hs, rel, *period), dtype=float)
            else:
                vel = _wind_speed(self.ship, shape, hs, rel, period[0], wind_speed,
                                  wind_from - judged)
            finite = np.isfinite(vel)
            if vel.shape == shape and vel.flags.writeable and finite.all():
                return vel                          # the model's own fresh array
            return np.where(finite, _view(vel, shape), 0.0)

        def water_speed_at(where):
            # V(heading) at the flat indices ``where`` of the broadcast shape only (the
            # same elementwise values as water_speed): for the bisection fallback.
            if hs is None:
                return lambda heading: np.full(np.shape(heading), float(self.ship.calm_speed_ms))
            hs_w = np.broadcast_to(hs, shape).reshape(-1)[where]
            from_w = np.broadcast_to(from_angle, shape).reshape(-1)[where]
            def_w = None if defined is None else \
                np.broadcast_to(defined, shape).reshape(-1)[where]
            period_w = tuple(np.broadcast_to(p, shape).reshape(-1)[where] for p in period)
            wind_w = None if wind_from is None else tuple(
                np.broadcast_to(w, shape).reshape(-1)[where] for w in (wind_speed, wind_from))

            def speed_w(heading):
                judged = heading if self.fixed_heading is None else self.fixed_heading
                rel = from_w - judged if def_w is None else np.where(def_w, from_w - judged, 0.0)
                if wind_w is None:
                    vel = np.asarray(self.ship.speed(hs_w, rel, *period_w), dtype=float)
                else:
                    vel = _wind_speed(self.ship, np.shape(heading), hs_w, rel, period_w[0],
                                      wind_w[0], wind_w[1] - judged)
                return np.where(np.isfinite(vel), np.broadcast_to(vel, np.shape(heading)), 0.0)
            return speed_w

        slope_model = getattr(self.ship, 'speed_slope', None)
        if hs is None or self.fixed_heading is not None or not callable(slope_model) \
                or wind_from is not None:
            # (a fixed heading: V is constant, no Newton; a slope takes no wind)
            water_speed_slope = None
        else:
            def water_speed_slope(heading):
                # (V, ∂V/∂heading) with the same V as water_speed: rel = from − heading.
                rel = from_angle - heading if defined is None else \
                    np.where(defined, from_angle - heading, 0.0)
                vel, dv = (np.asarray(a, dtype=float) for a in slope_model(hs, rel))
                finite = np.isfinite(vel) & np.isfinite(dv)
                if defined is not None:
                    dv = np.where(defined, dv, 0.0)
                return (np.where(finite, np.broadcast_to(vel, shape), 0.0),
                        np.where(finite, -np.broadcast_to(dv, shape), 0.0))

        if self.currents is None:
            # No current (Hamilton's Case 2): α = φ exactly and G = V(φ), the same
            # values _solve_heading and V·cos(α − φ) + c∥ give, without the work.
            heading = track_safe
            if still is not None:
                narrow_safe = narrow if np.isfinite(narrow).all() else \
                    np.where(np.isfinite(narrow), narrow, 0.0)
                speed = ground = _to(heading_kernel.still_water_speed(
                    self.ship, hs, still[0], still[1], narrow_safe), shape)
            else:
                speed = ground = water_speed(track_safe)    # finite: water_speed says so
            ok &= (ground > 0.0) & (speed > self.min_speed_ms)
            water = speed
        else:
            if hs is not None and self.fixed_heading is None and \
                    type(self.ship) is speed_models.ContinuousWaveModel:
                heading, speed, ok = _compiled_heading(
                    self.ship, hs, from_angle, defined, track_safe, c_perp, ok, shape,
                    water_speed, water_speed_at)
            else:
                heading, speed, ok = _solve_heading(
                    water_speed, track_safe, c_perp, ok,
                    hs is None or self.fixed_heading is not None, water_speed_at,
                    water_speed_slope)
            ground = speed * np.cos(heading - track_safe) + c_par
            ok &= (ground > 0.0) & (speed > self.min_speed_ms) & (np.abs(c_perp) < speed)
            water = np.where(np.isfinite(speed), speed, 0.0)
        scale = None
        compiled_scale = None if self.chart_scale is None else \
            motion_kernel.chart_scale(self, x, y)
        if compiled_scale is not None:
            # A ScalarField (the planner's chart scale): one compiled pass, the same numbers.
            k, inside = compiled_scale
            ok &= _view(inside, shape)
            scale = _view(k, shape)
        elif self.chart_scale is not None:
            inside = self._inside(self.chart_scale, x, y)
            if inside is None:
                inside = np.ones(x.shape, dtype=bool)
            ok &= _view(inside, shape)
            k = self._sample(self.chart_scale, x, y, t, inside)
            k = np.ones(x.shape) if k is None else np.where(inside, k, 1.0)
            scale = _view(k, shape)
        if ok.all():
            # Every point feasible (the usual case): fresh copies, as np.where makes (the
            # heading needs none when it is this call's own broadcast of the track).
            ground_out = np.array(ground, copy=True)
            heading_out = heading if not np.may_share_memory(heading, narrow) else \
                np.array(heading, copy=True)
        else:
            ground_out, heading_out = np.where(ok, ground, 0.0), np.where(ok, heading, track)
        return SpeedMadeGood(
            ground_speed=ground_out,
            heading=heading_out,
            water_speed=water,
            feasible=ok,
            chart_scale=scale,
        )


def _times(field):
    """Return a field's forecast times if it has more than one, else None."""
    times = getattr(field, 't', None)
    if times is None or np.ndim(times) != 1 or len(times) < 2:
        return None
    return np.asarray(times, dtype=float)


def _held_sample(field, x, y, t, period=True):
    """
    Sample ``field`` with times outside its forecast held at the nearest slab.

    ``period`` False: a :class:`~ship_routing.sea.fields.WaveField`'s period is
    left out (``tp`` None; its splines are not read).
    """
    if not period and isinstance(field, fields.WaveField):
        return field.sample(x, y, t, hold_time=True, period=False)
    if isinstance(field, fields._Grid):
        return field.sample(x, y, t, hold_time=True)
    times = _times(field)
    if times is not None:
        t = np.clip(t, times[0], times[-1])
    return field.sample(x, y, t)


def _view(arr, shape):
    """Return ``arr`` broadcast to ``shape`` (read it only): itself when it has that shape."""
    return arr if np.shape(arr) == shape else np.broadcast_to(arr, shape)


def _wind_speed(ship, shape, *args):
    """Return ``ship.speed(hs_m, rel, tp_s, U, β)`` with the five arrays of ``shape``."""
    return np.asarray(ship.speed(*(_to(np.asarray(a, dtype=float), shape) for a in args)),
                      dtype=float)


def _to(arr, shape):
    """Return ``arr`` broadcast to ``shape`` (itself when it has that shape already)."""
    if arr.shape == shape:
        return arr
    # A broadcast copy: for the few hundred points of a planner's call cheaper than
    # np.broadcast_to's view (whose iterator set-up costs several microseconds).
    out = np.empty(shape, dtype=arr.dtype)
    out[...] = arr
    return out


def _solve_heading(water_speed, track, c_perp, ok, constant_speed, water_speed_at,
                   water_speed_slope=None):
    """
    Solve ``V(α)·sin(α − φ) = −c⊥`` for α (SPEC §3).

    Fixed-point steps ``α ← φ + arcsin(−c⊥ / V(α))`` until the change is below
    ``HEADING_TOL_RAD`` and the residual below ``RESIDUAL_TOL_MS`` (with
    ``water_speed_slope(α) -> (V, ∂V/∂α)``, from the model's ``speed_slope``:
    the first such step, then Newton's steps on ``f(δ) = V(φ + δ)·sin δ + c⊥``,
    ``δ ← δ − f / (V'·sin δ + V·cos δ)``, quadratic instead of linear); points
    that leave the domain ``|c⊥| < V`` or do not settle within
    ``MAX_FIXED_POINT_STEPS`` are solved by bisection on
    ``δ = α − φ ∈ [−π/2, π/2]``; they stay infeasible if no root is bracketed
    or if bisection ends on a jump of V rather than a root (a speed model
    discontinuous in heading, e.g. James' sharp sectors, may have no heading
    that holds the track: use ``transition_deg > 0`` with currents).
    ``water_speed_at(where)`` gives V(heading) at the flat indices ``where``
    only (the bisection works on its points alone).  Return (heading,
    V(heading), ok).
    """
    speed = water_speed(track)
    heading = track.copy()
    pending = ok & (c_perp != 0.0)
    fallback = np.zeros(track.shape, dtype=bool)
    if water_speed_slope is not None and not constant_speed and pending.any():
        return _newton_heading(water_speed, water_speed_slope, track, c_perp, ok, speed,
                               pending, water_speed_at)
    for _ in range(1 if constant_speed else MAX_FIXED_POINT_STEPS):
        if not pending.any():
            break
        inside = pending & (speed > np.abs(c_perp))
        fallback |= pending & ~inside
        pending = inside
        ratio = np.where(pending, -c_perp / np.where(pending, speed, 1.0), 0.0)
        new = np.where(pending, track + np.arcsin(ratio), heading)
        change = np.abs(new - heading)
        heading = new
        speed = np.where(pending, water_speed(heading), speed)
        residual = np.abs(speed * np.sin(heading - track) + c_perp)
        pending &= ~((change < HEADING_TOL_RAD) & (residual <= RESIDUAL_TOL_MS))
    if not constant_speed:
        # Not settled within the step budget: solve those points robustly.
        fallback |= pending
    if fallback.any():
        heading, speed, ok = _bisect(water_speed_at, track, c_perp, ok, fallback, heading,
                                     speed)
    return heading, speed, ok


def _compiled_heading(model, hs, from_angle, defined, track, c_perp, ok, shape, water_speed,
                      water_speed_at):
    """
    :func:`_newton_heading` for Hamilton's continuous model, compiled (:mod:`.heading`).

    The same steps per point; points that do not settle go to :func:`_bisect`.
    Return (heading, V(heading), ok) of the broadcast ``shape``.
    """
    def flat(a, dtype=float):
        return np.array(_view(a, shape), dtype=dtype).reshape(-1)   # writable
    speed = np.array(_view(water_speed(track), shape), dtype=float).reshape(-1)
    heading = flat(track)
    pending = flat(ok & (c_perp != 0.0), bool)
    fallback = heading_kernel.solve(
        model, flat(m_to_ft(hs)), flat(from_angle),
        np.ones(heading.size, dtype=bool) if defined is None else flat(defined, bool),
        flat(track), flat(c_perp), pending, heading, speed,
        max_steps=MAX_FIXED_POINT_STEPS, heading_tol=HEADING_TOL_RAD,
        residual_tol=RESIDUAL_TOL_MS)
    heading = heading.reshape(shape)
    speed = speed.reshape(shape)
    heading = np.where(ok, heading, track)
    if fallback.any():
        heading, speed, ok = _bisect(water_speed_at, track, c_perp, ok,
                                     fallback.reshape(shape), heading, speed)
    return heading, speed, ok


def _newton_heading(water_speed, water_speed_slope, track, c_perp, ok, speed, pending,
                    water_speed_at):
    """
    Newton's method of :func:`_solve_heading` (a model with ``speed_slope``).

    From the first fixed-point step ``δ = arcsin(−c⊥ / V(φ))``, steps
    ``δ ← δ − f(δ) / f'(δ)`` with ``f(δ) = V(φ + δ)·sin δ + c⊥`` until the
    change is below ``HEADING_TOL_RAD`` and ``|f|`` below ``RESIDUAL_TOL_MS``.
    A point whose step leaves ``|δ| < π/2``, whose ``f'`` is not positive
    (the root of most way is where f rises) or that does not settle within
    ``MAX_FIXED_POINT_STEPS`` goes to the bisection, as do points with
    ``|c⊥| >= V(φ)``.
    """
    half_pi = 0.5 * np.pi
    inside = pending & (speed > np.abs(c_perp))
    fallback = pending & ~inside
    pending = inside
    delta = np.where(pending, np.arcsin(np.where(pending, -c_perp / np.where(pending, speed,
                                                                             1.0), 0.0)), 0.0)
    heading = track + delta
    vel, dv = water_speed_slope(heading)
    speed = np.where(pending, vel, speed)
    for _ in range(MAX_FIXED_POINT_STEPS):
        if not pending.any():
            break
        sin_d, cos_d = np.sin(delta), np.cos(delta)
        f = vel * sin_d + c_perp
        slope = dv * sin_d + vel * cos_d
        good = pending & (slope > 0.0) & np.isfinite(f)
        fallback |= pending & ~good
        pending = good
        step = np.where(pending, f / np.where(pending, slope, 1.0), 0.0)
        new = delta - step
        escaped = pending & ~(np.abs(new) < half_pi)
        fallback |= escaped
        pending &= ~escaped
        delta = np.where(pending, new, delta)
        heading = track + delta
        vel, dv = water_speed_slope(heading)
        speed = np.where(pending, vel, speed)
        residual = np.abs(vel * np.sin(delta) + c_perp)
        pending &= ~((np.abs(step) < HEADING_TOL_RAD) & (residual <= RESIDUAL_TOL_MS))
    fallback |= pending
    heading = np.where(ok, heading, track)
    if fallback.any():
        heading, speed, ok = _bisect(water_speed_at, track, c_perp, ok, fallback, heading,
                                     speed)
    return heading, speed, ok


def _bisect(water_speed_at, track, c_perp, ok, pending, heading, speed):
    """
    Bisection fallback of :func:`_solve_heading` on the pending points alone.

    ``f(δ) = V(φ + δ)·sin δ + c⊥`` is scanned at ``_SCAN_POINTS`` values of
    ``δ ∈ [−π/2, π/2]``; of the intervals where f changes sign, the one whose
    ends make the most way along the track (largest ``V·cos δ``) is bisected.
    Points with no sign change have no heading that holds the track.  The
    work is in proportion to the pending points, not to the whole call (a
    graph prices every node in every direction and only some of them meet a
    current too strong for the fixed point): ``water_speed_at(where)`` gives
    V(heading) at the flat indices ``where``.
    """
    where = np.flatnonzero(pending)
    speed_w = water_speed_at(where)
    tr = _view(track, pending.shape).reshape(-1)[where]
    cp = _view(c_perp, pending.shape).reshape(-1)[where]
    deltas = np.linspace(-0.5 * np.pi, 0.5 * np.pi, _SCAN_POINTS)
    v_scan = np.stack([speed_w(tr + d) for d in deltas])
    f_scan = v_scan * np.sin(deltas)[:, None] + cp
    way = v_scan * np.cos(deltas)[:, None]
    crossing = (((f_scan[:-1] <= 0.0) & (f_scan[1:] >= 0.0))
                | ((f_scan[:-1] >= 0.0) & (f_scan[1:] <= 0.0)))
    score = np.where(crossing, 0.5 * (way[:-1] + way[1:]), -np.inf)
    k = np.argmax(score, axis=0)
    bracketed = crossing.any(axis=0)
    ok = np.array(ok, dtype=bool, copy=True)
    heading = np.array(_view(heading, pending.shape), dtype=float, copy=True)
    speed = np.array(_view(speed, pending.shape), dtype=float, copy=True)
    ok_flat, heading_flat, speed_flat = ok.reshape(-1), heading.reshape(-1), speed.reshape(-1)
    ok_flat[where[~bracketed]] = False
    if bracketed.any():
        b = where[bracketed]
        speed_b = water_speed_at(b)
        tr_b, cp_b, k_b = tr[bracketed], cp[bracketed], k[bracketed]
        lo, hi = deltas[k_b], deltas[k_b + 1]
        f_lo = f_scan[k_b, np.flatnonzero(bracketed)]
        for _ in range(_BISECTION_STEPS):
            mid = 0.5 * (lo + hi)
            f_mid = speed_b(tr_b + mid) * np.sin(mid) + cp_b
            same = (f_mid > 0.0) == (f_lo > 0.0)
            lo = np.where(same, mid, lo)
            f_lo = np.where(same, f_mid, f_lo)
            hi = np.where(same, hi, mid)
        delta = 0.5 * (lo + hi)
        heading_flat[b] = tr_b + delta
        speed_flat[b] = speed_b(heading_flat[b])
        residual = np.abs(speed_flat[b] * np.sin(delta) + cp_b)
        ok_flat[b[~(residual <= ROOT_TOL_MS)]] = False
    return heading, speed, ok
