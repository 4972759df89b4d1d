# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
A planning scenario from a YAML file: chart, sea, ship, departure and arrival (SPEC §7).

The file is nautical (degrees true, knots, n mi, feet for Hamilton's sea,
metres for a significant wave height); :func:`scenario_from_dict` converts
it, with :mod:`ship_routing.units`, into the solver's SI chart world.
Every key is checked: an unknown key or a bad value raises ValueError
naming the key path and the value (``sea.waves.hs_m must be >= 0, got -1``).
Layout (optional keys show their defaults)::

    name: North Pacific             # default: the file name
    departure: 2026-01-15T00:00:00Z # ISO 8601 with a time zone (-> UTC)
    from: {lat: 35.0, lon: 140.5}   # degrees, north and east positive
    to: {lat: 46.33, lon: -124.5}   # (a [lat, lon] list also works)
    chart:                          # Lambert conformal (SPEC §2.1)
      lat0_deg, lon0_deg: the great circle's midpoint
      lat1_deg: 30, lat2_deg: 60    # (-30, -60 south of the equator)
      earth: sphere                 # or wgs84
    ship:                           # or {file: ship.yaml, power_kw, wave_period_s,
                                    #  min_speed_kn}: ship_routing.files.objectives
      model: eq13                   # james | eq11 | eq12a | eq12b | eq13 |
                                    # continuous | constant
      c0_kn, c1_kn_per_ft, c2_kn_per_ft   # continuous only (Hamilton eq. 11 form)
      speed_kn                      # constant only
      transition_deg: 0             # james only: blend across sector edges
      min_speed_kn: 0               # steerage floor
      draught_m                     # needed with a bathymetry file
      length_m                      # between perpendiculars: needed by safety rules
      roll_period_s                 # natural roll period T_R (rolling rules), or
      gm_m, beam_m                  # to estimate it by the IS Code (with draught_m,
      waterline_length_m            # and L_wl, default length_m)
      block_coefficient             # optional: Barrass' open-water squat at calm speed
    sea:
      waves: none                   # or one of
        {type: uniform, hs_m, from_deg, period_s}   # FROM °T; period_s optional
        {type: hamilton, hmax_ft, w1_nm: 1200, w2_nm: 3600, w3_nm: -1,
         decay_x_ft_per_nm: 0.03, decay_y_ft_per_nm: 0.06, transition_nm: 2}
        {type: grib, path: FILE}    # a GRIB2 wave forecast (WW3, ECMWF, NDFD, ...)
        {type: netcdf, path: FILE}  # a NetCDF wave forecast (Copernicus Marine, ERA5)
                                    # either may add member: N (one of an ensemble file)
      currents: none                # or one of
        {type: netcdf, path: FILE}  # a NetCDF current forecast (Copernicus or HYCOM)
        {type: grib, path: FILE}    # a GRIB2 current forecast (ECMWF sve/svn, uoe/von)
        {type: uniform, set_deg, drift_kn}  # set: direction the water goes TOWARD, °T
        {type: band, drift_kn, half_width_nm, lat, lon, set_deg,
         profile: triangular}       # a Fales band through (lat, lon), flowing set_deg
        {type: shear, shear_kn_per_nm, y0_nm: 0, u0_kn: 0}  # u along chart x (SPEC §4.4)
      wind: none                    # or one of (only with a ship file whose ship has wind:)
        {type: uniform, speed_kn, from_deg}  # the true wind at 10 m, FROM °T
        {type: grib, path: FILE}    # a GRIB2 10 m wind forecast (GFS, ECMWF 10u/10v)
        {type: netcdf, path: FILE}  # a NetCDF one (ERA5 u10/v10, CF eastward_wind)
      sea_over_land_cells: 3        # forecasts carried over their cells without data
                                    # next to the sea, up to this many cells (0: off)
    land: builtin                   # the shipped coastline (global-land-mask), or none
    zones: []                       # [{file: x.geojson, rule: avoid, name: ..}] keep out,
                                    # or {file: .., penalty_h_per_nm: 0.1}: crossed at a
                                    # price (GeoJSON polygons, multipolygons); with
                                    # neither, each feature's rule / penalty_h_per_nm
                                    # properties decide (default avoid)
    bathymetry: none                # {file: x.nc}: GEBCO-style elevation(lat, lon) or CF
    limits:
      min_ukc_m: 0                  # under-keel clearance over ship.draught_m
    safety:                         # IMO MSC.1/Circ.1228: off, warn (report) or
      surf_riding: off              #   avoid (never sailed: the ship slows or turns)
      high_wave_attack: off         # (these three need the waves' period)
      synchronous_rolling: off      # (these two need ship.roll_period_s or
      parametric_rolling: off       #  ship.gm_m and ship.beam_m)
      min_hs_m: 0                   # no rule at or below this wave height
      surf_riding_factor: 1.8       # the circular's numbers and what "nearly" means:
      surf_sector_deg: 45           #   adverse_weather.Margins (high_wave_length_ratio
                                    #   0.8, high_wave_height_ratio 0.04, high_wave_band
                                    #   [1.8, 3.0], synchronous 0.1, parametric 0.1,
                                    #   parametric_sector_deg 45)
    objective: time                 # time | fuel | cost, with ship: {file: ...}
    arrive_by: none                 # ISO 8601 RTA (fuel needs it), e.g. 2026-01-25T06:00Z
    eta_window: none                # or [EARLIEST, LATEST] ISO 8601 (instead of arrive_by):
                                    #   by LATEST, and no earlier than EARLIEST (objectives)
    cost: {charter_usd_per_day, fuel_usd_per_t}   # objective: cost
    solver:
      case: 2                       # 1: position only (chord bearing), 2: with heading
      spacing_nm: 60                # station spacing D
      method: fast                  # fast (global search + corridor), newton, relaxation

**Placing the seas on the chart.**  ``uniform`` waves, currents and wind are
uniform on the *earth*: the same true direction everywhere, turned into
chart axes by the meridian convergence at each point
(:meth:`~ship_routing.geo.chart.LambertChart.rotate_to_chart`), the toward-vector
of the architecture's convention.  The ``hamilton`` pattern (SPEC §5) is laid
with its origin at the departure and its x axis along the chart chord to the
arrival, so its great circle is the route's.  A ``band`` is straight on the
chart, along the chart direction of ``set_deg`` at (lat, lon).  A ``shear``
is defined in chart axes.

**Forecast files** (issues #8, #17).  Paths are relative to the scenario
file; ``type`` must be the format the file's content shows (a GRIB file
named ``type: netcdf`` is refused, naming both).  An ensemble file (several
members) needs ``member: N`` (ECMWF's ``number``: 0 the control), else it is
refused; ``ship-routing ensemble --member FILE`` takes all its members.
Each is read (:mod:`ship_routing.files.forecast`) for the route's box
(:func:`~ship_routing.files.forecast.route_box`, ``FORECAST_MARGIN_DEG``)
onto the scenario's chart.  Both forecasts share ONE clock: the wave
forecast's reference time (the current forecast's first valid time
without waves, else the wind's); the currents and the wind are shifted onto it
(:func:`~ship_routing.solve.pipeline.shift_times`) and the departure becomes
``departure_time_s`` on it.  A departure outside the forecast's valid times
is allowed: the Sea holds the nearest slab, and the notes say so.

**Land.**  ``land: builtin`` rasterises the shipped coastline
(:func:`ship_routing.geo.coastline.for_route`) over the box the planner may
search, at a cell fit for the station spacing; the forecasts' cells without
data are not navigable either (:class:`~ship_routing.sea.hazards.HazardMask`), once the forecasts
are carried ``sea.sea_over_land_cells`` cells over them from the sea
(:func:`fill_forecast`, :mod:`ship_routing.sea.sea_over_land`): a model's
coarse land-sea mask then no longer blocks coastal water the coastline
calls navigable.  A departure or
arrival in a land cell (a harbour) is moved to the nearest navigable cell
(:func:`~ship_routing.geo.coastline.nearest_navigable`, at most
``MAX_END_MOVE_NM``), with a warning that says how far.

**Safety: zones and depth** (issue #21).  ``zones`` (:mod:`ship_routing.geo.zones`)
and water shallower than ``ship.draught_m + limits.min_ukc_m`` (+ Barrass'
squat with ``ship.block_coefficient``, :mod:`ship_routing.sea.depth`) in the
``bathymetry`` file (:mod:`ship_routing.files.bathymetry`) are rasterised on
the coastline's cells and join the land (:attr:`Scenario.hazards`); a
departure or arrival inside a zone is refused with the zone's name, one in
shallow water is moved as one on land is.  A zone with ``penalty_h_per_nm``
(rule ``penalty``) is not kept out of: each leg pays that many hours per
n mi it sails inside, exactly, in the objective the 'fast' planner minimises
(:attr:`Scenario.penalty`, :mod:`ship_routing.sea.zone_penalty`); a scenario
with a penalty zone and ``solver.method`` newton or relaxation (which do not
price it) is refused.
"""

from dataclasses import dataclass, replace
import datetime as dt
import functools
import math
import os

import numpy as np

from ship_routing import units
from ship_routing.files import bathymetry as bathymetry_file
from ship_routing.files import forecast
from ship_routing.files import objectives as objective_keys
from ship_routing.files.export import iso_utc, parse_utc
from ship_routing.files.report import position_text
from ship_routing.geo.chart import LambertChart
from ship_routing.geo.coastline import MAX_END_MOVE_NM  # noqa: F401 - the rule's one place
from ship_routing.geo.sailings import great_circle, great_circle_points
from ship_routing.sea import depth
from ship_routing.sea import hazards as hazard_masks
from ship_routing.sea import sea_over_land
from ship_routing.sea.fields import (BandCurrent, CurrentSample, LandMask, ShearCurrent,
                                     WaveField, WaveSample, WindSample)
from ship_routing.sea.motion import Sea, why_no_wind
from ship_routing.sea.speed_models import (ConstantSpeed, ContinuousWaveModel, JamesSectors,
                                           NAMED_COEFFICIENTS)
import yaml

#: Ship model names a scenario accepts.
SHIP_MODELS = ('james', *sorted(NAMED_COEFFICIENTS), 'continuous', 'constant')
WAVE_TYPES = ('none', 'uniform', 'hamilton', 'grib', 'netcdf')
CURRENT_TYPES = ('none', 'uniform', 'band', 'shear', 'netcdf', 'grib')
WIND_TYPES = ('none', 'uniform', 'grib', 'netcdf')
#: The sea components, in the order their forecast files are read.
ROLES = ('waves', 'currents', 'wind')
#: The forecast file formats a sea component may name, and their words.
FILE_TYPES = {'grib': 'GRIB', 'netcdf': 'NetCDF'}
METHODS = ('fast', 'newton', 'relaxation')
#: The circular's margins a scenario's ``safety`` may set (adverse_weather.Margins).
SAFETY_MARGINS = ('surf_riding_factor', 'surf_sector_deg', 'high_wave_length_ratio',
                  'high_wave_height_ratio', 'high_wave_band', 'synchronous', 'parametric',
                  'parametric_sector_deg')
LAND_CHOICES = ('builtin', 'none')
#: Margin (degrees) of the box forecast files are read for, round the great circle.
FORECAST_MARGIN_DEG = 5.0
#: The sea key of the cells a forecast is carried over its cells without data.
SEA_OVER_LAND = 'sea_over_land_cells'


# --------------------------------------------------------------------------
# seas uniform on the earth, and a pattern laid on the chart


class TrueUniformWaves:
    """
    Waves of height ``hs_m`` from ``from_deg`` true everywhere on the earth.

    ``sample`` returns the unit vector the waves travel *toward*
    (``from_deg + 180°``) in chart axes at each point, rotated by the chart's
    meridian convergence there.
    """

    def __init__(self, chart, hs_m, from_deg, period_s=None):
        self.chart = chart
        self.hs_m = float(hs_m)
        self.from_deg = float(from_deg)
        self.period_s = None if period_s is None else float(period_s)
        toward = math.radians(self.from_deg + 180.0)
        self._east, self._north = math.sin(toward), math.cos(toward)

    def __repr__(self):
        return f'TrueUniformWaves(hs_m={self.hs_m!r}, from_deg={self.from_deg!r})'

    def has_data(self, x, y, t=0.0, *, hold_time=False):
        """
        Return where :meth:`sample` gives a finite ``hs``: everywhere (the one height is finite).

        What :meth:`~ship_routing.sea.motion.Sea.navigable` asks of the waves,
        without the chart's convergence (PROJ) that :meth:`sample` computes.
        """
        shape = np.broadcast_shapes(np.shape(x), np.shape(y), np.shape(t))
        return np.full(shape, math.isfinite(self.hs_m))

    def sample(self, x, y, t=0.0):
        """Return the :class:`~ship_routing.sea.fields.WaveSample` at chart (x, y)."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        lat, lon = self.chart.to_geographic(x, y)
        dx, dy = self.chart.rotate_to_chart(self._east, self._north, lat, lon)
        shape = x.shape
        return WaveSample(np.full(shape, self.hs_m), np.broadcast_to(dx, shape).copy(),
                          np.broadcast_to(dy, shape).copy(),
                          None if self.period_s is None else np.full(shape, self.period_s))


class _TrueUniformVector:
    """A vector of ``speed_ms`` toward ``toward_deg`` true everywhere on the earth."""

    _sample = CurrentSample

    def __init__(self, chart, speed_ms, toward_deg):
        self.chart = chart
        toward = math.radians(toward_deg)
        self._east = float(speed_ms) * math.sin(toward)
        self._north = float(speed_ms) * math.cos(toward)

    def sample(self, x, y, t=0.0):
        """Return the field's sample at chart (x, y): u and v in chart axes, m/s."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        lat, lon = self.chart.to_geographic(x, y)
        u, v = self.chart.rotate_to_chart(self._east, self._north, lat, lon)
        return self._sample(np.broadcast_to(u, x.shape).copy(),
                            np.broadcast_to(v, x.shape).copy())


class TrueUniformCurrent(_TrueUniformVector):
    """A current setting ``set_deg`` true at ``drift_ms`` everywhere on the earth."""

    def __init__(self, chart, set_deg, drift_ms):
        self.set_deg = float(set_deg)
        self.drift_ms = float(drift_ms)
        super().__init__(chart, self.drift_ms, self.set_deg)

    def __repr__(self):
        return f'TrueUniformCurrent(set_deg={self.set_deg!r}, drift_ms={self.drift_ms!r})'


class TrueUniformWind(_TrueUniformVector):
    """A true wind of ``speed_ms`` from ``from_deg`` true everywhere on the earth."""

    _sample = WindSample

    def __init__(self, chart, speed_ms, from_deg):
        self.speed_ms = float(speed_ms)
        self.from_deg = float(from_deg)
        super().__init__(chart, self.speed_ms, self.from_deg + 180.0)

    def __repr__(self):
        return f'TrueUniformWind(speed_ms={self.speed_ms!r}, from_deg={self.from_deg!r})'


class PlacedPattern:
    """A sea pattern defined about its own origin, translated to ``origin_xy`` on the chart."""

    def __init__(self, pattern, origin_xy):
        self.pattern = pattern
        self.origin_xy = (float(origin_xy[0]), float(origin_xy[1]))

    def __repr__(self):
        return f'PlacedPattern({self.pattern!r}, origin_xy={self.origin_xy!r})'

    def sample(self, x, y, t=0.0):
        """Return the pattern's sample at chart (x, y) less the origin."""
        return self.pattern.sample(np.asarray(x, dtype=float) - self.origin_xy[0],
                                   np.asarray(y, dtype=float) - self.origin_xy[1], t)


def no_data_mask(role, fc):
    """
    Return the cells of a forecast without data, as a LandMask for the planner.

    For ``role`` 'waves' the forecast's ``missing`` cells grow by one cell
    (3 × 3): a WaveField's height is NaN wherever a bilinear corner is
    (the architecture's rule), i.e. up to a whole cell from a missing
    centre, where the nearest-cell mask alone would call it sea.  Currents
    are filled, so their ``missing`` cells are taken as they are.
    """
    missing = fc.missing
    if role != 'waves' or not missing.land.any():
        return missing
    from scipy import ndimage
    grown = ndimage.binary_dilation(missing.land, structure=np.ones((3, 3), dtype=bool))
    return LandMask(missing.x, missing.y, grown)


def fill_forecast(role, fc, chart, cells):
    """
    Return the forecast carried ``cells`` field cells over its cells without data (sea over land).

    :func:`ship_routing.sea.sea_over_land.fill_waves` (``role`` 'waves') or
    :func:`~ship_routing.sea.sea_over_land.fill_currents` on the chart grid,
    only inside the box the file was read for (the chart cells beyond it
    are outside the forecast, not land); ``missing`` shrinks to the cells
    still without data and a note says how many were filled.  ``cells`` = 0:
    the forecast itself.
    """
    cells = sea_over_land.check_cells(cells)
    before = np.asarray(fc.missing.land, dtype=bool)
    if cells == 0 or not before.any():
        return fc
    field = fc.field
    inside = forecast.box_cells(chart, field.x, field.y, fc.box_lonlat)
    if role == 'waves':
        field = sea_over_land.fill_waves(field, cells, allowed=inside)
        still = np.isnan(field.hs).any(axis=0)
    else:
        field, still = sea_over_land.fill_currents(field, before, cells, allowed=inside)
        still = still.any(axis=0)
    note = forecast.sea_over_land_note(before, still, cells)
    return replace(fc, field=field, missing=LandMask(fc.missing.x, fc.missing.y, still),
                   notes=tuple(fc.notes) + (note,))


def opened_cells(role, before, after):
    """
    Return a LandMask of the cells a fill opened: without data in ``before``, navigable after.

    Both forecasts' :func:`no_data_mask` (``role`` 'waves' or 'currents').
    """
    was, now = no_data_mask(role, before), no_data_mask(role, after)
    return LandMask(was.x, was.y, np.asarray(was.land) & ~np.asarray(now.land))


def combine_land(masks):
    """Return one land mask of ``masks`` (None entries skipped): None, the mask, or the union."""
    return hazard_masks.combine(None, list(masks))


# --------------------------------------------------------------------------
# the scenario


@dataclass(frozen=True)
class Scenario:
    """
    A route to plan: positions, departure, chart, ship, sea and solver settings.

    ``start``, ``goal`` (lat, lon) degrees; ``departure_utc`` aware UTC
    datetime; ``chart`` a :class:`~ship_routing.geo.chart.LambertChart`; ``ship``
    a speed model; ``waves``, ``currents``, ``wind`` objects with ``sample`` (or None);
    ``min_speed_ms``; ``case``, ``spacing_m``, ``method`` for
    :func:`ship_routing.solve.planner.plan_route`; ``land_source``
    ('builtin' or 'none'); ``forecasts`` the files read, as
    ``(role, Forecast)`` pairs (role 'waves', 'currents' or 'wind'); ``reference_utc``
    the forecasts' common clock (None without files); ``notes`` what the
    readers say about the files; ``forecast_warnings`` a departure outside
    a forecast's valid times; ``opened`` LandMasks of the cells the
    sea-over-land fill made navigable (:func:`opened_cells`); ``voyage`` a
    :class:`~ship_routing.solve.objective.Voyage` with a ship file (its
    objective and RTA, :mod:`ship_routing.files.objectives`), else None.
    """

    name: str
    departure_utc: object
    start: tuple
    goal: tuple
    chart: LambertChart
    ship: object
    waves: object
    currents: object
    min_speed_ms: float
    case: int
    spacing_m: float
    method: str
    source: str = '<dict>'
    land_source: str = 'none'
    forecasts: tuple = ()
    opened: tuple = ()
    reference_utc: object = None
    notes: tuple = ()
    forecast_warnings: tuple = ()
    zones: tuple = ()
    bathymetry: object = None
    required_depth_m: float = math.nan
    voyage: object = None
    safety: object = None
    wind: object = None

    @property
    def start_xy(self):
        """Return the departure in chart metres (moved off land, see :attr:`end_moves`)."""
        return self._ends[0][0]

    @property
    def goal_xy(self):
        """Return the arrival in chart metres (moved off land, see :attr:`end_moves`)."""
        return self._ends[1][0]

    @property
    def end_moves(self):
        """Return how far (m) the departure and the arrival were moved off land: (m, m)."""
        return (self._ends[0][1], self._ends[1][1])

    @property
    def planned_start(self):
        """Return the (lat, lon) the route leaves from (the departure, moved off land)."""
        return self._lat_lon(self.start_xy) if self.end_moves[0] else self.start

    @property
    def planned_goal(self):
        """Return the (lat, lon) the route arrives at (the arrival, moved off land)."""
        return self._lat_lon(self.goal_xy) if self.end_moves[1] else self.goal

    def _lat_lon(self, xy):
        lat, lon = self.chart.to_geographic(*xy)
        return (float(lat), float(lon))

    def _given_xy(self, position):
        return tuple(float(v) for v in self.chart.to_chart(*position))

    @functools.cached_property
    def _ends(self):
        """Return ((start_xy, moved_m), (goal_xy, moved_m)): end points off land."""
        from ship_routing.geo import coastline
        out = []
        for label, position in (('from', self.start), ('to', self.goal)):
            inside = [z.name for z in self.zones
                      if z.rule == 'avoid' and bool(z.contains(*position))]
            if inside:
                raise ValueError('%s %s is inside keep-out zone %s' % (
                    label, position_text(*position), ', '.join(repr(n) for n in inside)))
            xy = self._given_xy(position)
            land = self.land
            if land is None or not bool(land.is_land(*xy)):
                out.append((xy, 0.0))
                continue
            try:
                moved, dist = coastline.nearest_navigable(land, xy,
                                                          units.nm_to_m(MAX_END_MOVE_NM))
            except ValueError:
                raise ValueError('%s %s is on land (or without forecast data) with no '
                                 'navigable cell within %g n mi' % (
                                     label, position_text(*position), MAX_END_MOVE_NM)) \
                    from None
            out.append((tuple(float(v) for v in moved), float(dist)))
        return tuple(out)

    @property
    def departure_time_s(self):
        """Return the departure in seconds on the forecasts' clock (0 without files)."""
        if self.reference_utc is None:
            return 0.0
        return (self.departure_utc - self.reference_utc).total_seconds()

    @property
    def warnings(self):
        """Return what the user should know: a departure outside a forecast, end points moved."""
        out = list(self.forecast_warnings)
        for label, given, planned, moved in (
                ('departure', self.start, self.planned_start, self.end_moves[0]),
                ('arrival', self.goal, self.planned_goal, self.end_moves[1])):
            if moved:
                why = ('land or no forecast data' if self.bathymetry is None
                       else 'land, no forecast data or too shallow')
                out.append('%s %s lies in a cell without navigable sea (%s, e.g. a harbour): '
                           'moved %.1f n mi to the nearest navigable cell, %s' % (
                               label, position_text(*given), why, units.m_to_nm(moved),
                               position_text(*planned)))
        return tuple(out)

    def search_box_xy(self):
        """
        Return ``(x0, x1, y0, y1)`` chart metres: the box the planner may search.

        The chart-scale box (:attr:`chart_scale`) cut to the gridded fields'
        boxes: what the :class:`~ship_routing.sea.motion.Sea` allows.
        """
        k = self.chart_scale
        x0, x1, y0, y1 = float(k.x[0]), float(k.x[-1]), float(k.y[0]), float(k.y[-1])
        for field in (self.waves, self.currents, self.wind):
            if hasattr(field, 'x') and hasattr(field, 'contains'):
                x0, x1 = max(x0, float(field.x[0])), min(x1, float(field.x[-1]))
                y0, y1 = max(y0, float(field.y[0])), min(y1, float(field.y[-1]))
        return x0, x1, y0, y1

    @functools.cached_property
    def coastline(self):
        """
        Return the shipped coastline over :meth:`search_box_xy` (a LandMask), or None.

        None with ``land: none``; the cell is
        :func:`~ship_routing.geo.coastline.cell_for_spacing` of the station
        spacing, widened to at most ``coastline.MAX_CELLS`` cells.  Raises
        :class:`~ship_routing.geo.coastline.CoastlineError` without the package.
        """
        if self.land_source != 'builtin':
            return None
        from ship_routing.geo import coastline
        x, y = coastline.box_axes(*self.search_box_xy(), self.spacing_m)
        return coastline.builtin_land_mask(self.chart, x, y)

    @functools.cached_property
    def land(self):
        """
        Return what is not navigable for land's sake, or None: coastline and data gaps.

        The coastline (:attr:`coastline`) and every forecast's ``missing``
        cells (land in the file, or outside it; for waves grown by one cell,
        :func:`no_data_mask`), as one mask (:func:`combine_land`); in the
        cells the sea-over-land fill opened (:attr:`opened`), the coastline
        grown by one of its cells
        (:func:`~ship_routing.sea.sea_over_land.coast_guard`).
        """
        coast = self.coastline
        guard = None if coast is None else sea_over_land.coast_guard(coast, self.opened)
        return combine_land([coast, guard] + [no_data_mask(role, f)
                                              for role, f in self.forecasts]
                            + list(self.hazards))

    @functools.cached_property
    def hazards(self):
        """
        Return the keep-out zones and the shallow water as land masks (a tuple, maybe empty).

        On the coastline's cells over :meth:`search_box_xy` (the same cell
        with ``land: none``): a :class:`~ship_routing.geo.zones.ZoneMask` of
        the zones, a :class:`~ship_routing.sea.depth.ShallowMask` of the
        bathymetry under :attr:`required_depth_m`.
        """
        avoid = any(z.rule == 'avoid' for z in self.zones)
        if not avoid and self.bathymetry is None:
            return ()
        from ship_routing.geo import coastline
        x, y = coastline.box_axes(*self.search_box_xy(), self.spacing_m)
        out = []
        if avoid:
            from ship_routing.geo import zones as zone_files      # shapely: only with zones
            out.append(zone_files.zones_mask(self.zones, self.chart, x, y))
        if self.bathymetry is not None:
            out.append(depth.shallow_mask(self.bathymetry, self.chart, x, y,
                                          self.required_depth_m))
        return tuple(out)

    @functools.cached_property
    def penalty(self):
        """
        Return the penalty zones (rule 'penalty') on the chart, or None.

        A :class:`~ship_routing.sea.zone_penalty.ZonePenalty`: the Sea
        (:meth:`sea`) and the plan add each leg's hours per n mi inside.
        """
        priced = [z for z in self.zones if z.rule == 'penalty']
        if not priced:
            return None
        from ship_routing.sea.zone_penalty import ZonePenalty
        return ZonePenalty.from_zones(priced, self.chart)

    @property
    def earth(self):
        """Return the figure of the earth the chart is drawn on: sphere or wgs84."""
        return self.chart.earth

    def sea(self):
        """
        Return the :class:`~ship_routing.sea.motion.Sea` the solver plans through.

        It carries the chart's scale factor, so that routes are timed over
        true distances rather than chart lengths, and the land (:attr:`land`).
        """
        return Sea(self.ship, waves=self.waves, currents=self.currents, land=self.land,
                   min_speed_ms=self.min_speed_ms, chart_scale=self.chart_scale,
                   penalty=self.penalty, wind=self.wind)

    @functools.cached_property
    def chart_scale(self):
        """
        Return the chart's scale factor k as a field over the route's box (computed once).

        The box is departure and arrival plus half the chord on every side,
        wider than any start the planner tries (its lattice spans a quarter
        of the chord either side).
        """
        (x0, y0), (x1, y1) = self._given_xy(self.start), self._given_xy(self.goal)
        pad = 0.5 * math.hypot(x1 - x0, y1 - y0)
        return self.chart.scale_field((min(x0, x1) - pad, max(x0, x1) + pad),
                                      (min(y0, y1) - pad, max(y0, y1) + pad))

    def plan(self, cancel=None, **settings):
        """
        Return the :class:`~ship_routing.solve.route.Route` of the one planning pipeline.

        :func:`ship_routing.solve.pipeline.plan`, as the node calls it (end
        points checked, Fales' estimate with a current, global search and
        polish); ``settings`` override fields of
        :class:`~ship_routing.solve.pipeline.Settings`.  The land
        (:attr:`land`), the end points moved off it and the departure on the
        forecasts' clock are passed along.  A request that
        cannot be planned raises :class:`~ship_routing.solve.errors.PlanningError`,
        except a route the solver found but that cannot be sailed (code 208): it is
        returned, with ``feasible`` False, so that the report can say so.
        """
        from ship_routing.solve import pipeline
        from ship_routing.solve.errors import ErrorCode, PlanningError
        chosen = {'case': self.case, 'method': self.method, 'spacing_m': self.spacing_m,
                  'min_speed_ms': self.min_speed_ms}
        chosen.update(settings)
        try:
            result = pipeline.plan(self.ship, self.waves, self.start_xy, self.goal_xy,
                                   pipeline.Settings(**chosen), currents=self.currents,
                                   land=self.land, departure_time_s=self.departure_time_s,
                                   chart_scale=self.chart_scale, cancel=cancel,
                                   require_waves=False, penalty=self.penalty,
                                   voyage=self.voyage, wind=self.wind)
        except PlanningError as err:
            if err.code == ErrorCode.NO_VALID_PATH and err.route is not None:
                return err.route
            raise
        return result.route

    def great_circle_nm(self):
        """Return the great-circle distance from departure to arrival in n mi."""
        return units.m_to_nm(great_circle(*self.start, *self.goal, earth=self.earth).distance_m)

    def great_circle_xy(self, n=121):
        """Return ``n`` points of the true great circle in chart metres, (n, 2)."""
        lat, lon = great_circle_points(*self.start, *self.goal, n, earth=self.earth)
        x, y = self.chart.to_chart(lat, lon)
        return np.column_stack((x, y))

    def wave_field(self, xy, margin_m=None, n=(121, 61), t=None):
        """
        Return a :class:`~ship_routing.sea.fields.WaveField` covering points ``xy`` (plots).

        The box is the points' extent plus ``margin_m`` (default a sixth of
        the larger side, at least 100 n mi); calm water is a zero field.
        ``t`` (s on the forecasts' clock, default the departure) is clipped
        to a forecast's valid times; outside a forecast's box, and where it
        has no data, ``hs`` is NaN.
        """
        xy = np.asarray(xy, dtype=float)
        lo, hi = xy.min(axis=0), xy.max(axis=0)
        if margin_m is None:
            margin_m = max(units.nm_to_m(100.0), float(np.max(hi - lo)) / 6.0)
        x = np.linspace(lo[0] - margin_m, hi[0] + margin_m, n[0])
        y = np.linspace(lo[1] - margin_m, hi[1] + margin_m, n[1])
        gx, gy = np.meshgrid(x, y)
        if self.waves is None:
            zero = np.zeros(gx.shape)
            return WaveField(x, y, zero, zero + 1.0, zero)
        t = self.departure_time_s if t is None else float(t)
        times = getattr(self.waves, 't', None)
        if times is not None:
            t = float(np.clip(t, times[0], times[-1]))
        if not hasattr(self.waves, 'contains'):
            s = self.waves.sample(gx, gy, t)
            return WaveField(x, y, s.hs, s.dir_x, s.dir_y)
        inside = np.asarray(self.waves.contains(gx, gy), dtype=bool)
        hs = np.full(gx.shape, np.nan)
        dx, dy = np.ones(gx.shape), np.zeros(gx.shape)
        if inside.any():
            s = self.waves.sample(gx[inside], gy[inside], t)
            hs[inside], dx[inside], dy[inside] = s.hs, s.dir_x, s.dir_y
        return WaveField(x, y, hs, dx, dy)

    def describe(self):
        """Return a one-line description of the scenario for reports."""
        return '%s: departure %s, %s' % (self.name, iso_utc(self.departure_utc), self.chart)


def load_scenario(path, waves=None, currents=None, land=None, member=None,
                  sea_over_land_cells=None, wind=None):
    """
    Read a YAML scenario file and return its :class:`Scenario` (ValueError on bad content).

    ``waves``, ``currents`` and ``wind`` (GRIB or NetCDF files, told by their
    content), paths relative to the working directory, replace ``sea.waves``,
    ``sea.currents`` and ``sea.wind``; ``member`` chooses one member of the ``waves`` file;
    ``land`` ('builtin' or 'none') replaces ``land``; ``sea_over_land_cells``
    replaces ``sea.sea_over_land_cells`` (the command line's ``--waves``,
    ``--currents``, ``--wind``, ``--land``, ``--sea-over-land-cells``).
    """
    try:
        with open(path, encoding='utf-8') as handle:
            data = yaml.safe_load(handle)
    except OSError as exc:
        raise ValueError('scenario file %r cannot be read: %s' % (os.fspath(path), exc)) from None
    except yaml.YAMLError as exc:
        raise ValueError('scenario file %r is not valid YAML: %s'
                         % (os.fspath(path), exc)) from None
    default_name = os.path.splitext(os.path.basename(os.fspath(path)))[0]
    fill = sea_over_land_cells is not None
    if isinstance(data, dict) and (waves or currents or wind or land or fill):
        data = dict(data)
        sea = data.get('sea', {})
        sea = dict(sea) if isinstance(sea, dict) else sea
        if waves:
            sea['waves'] = _file_entry(waves)
            if member is not None:
                sea['waves']['member'] = member
        if currents:
            sea['currents'] = _file_entry(currents)
        if wind:
            sea['wind'] = _file_entry(wind)
        if fill and isinstance(sea, dict):
            sea[SEA_OVER_LAND] = sea_over_land_cells
        if waves or currents or wind or fill:
            data['sea'] = sea
        if land:
            data['land'] = land
    return scenario_from_dict(data, default_name=default_name, source=os.fspath(path),
                              base_dir=os.path.dirname(os.path.abspath(os.fspath(path))))


def scenario_from_dict(data, default_name='scenario', source='<dict>', base_dir=None):
    """
    Return the :class:`Scenario` of a parsed YAML mapping (layout in the module doc).

    Forecast ``path`` keys are relative to ``base_dir`` (default: the working
    directory).  A file that cannot be used raises
    :class:`~ship_routing.files.forecast.ForecastError` (a ValueError) naming it.
    """
    top_required = ('departure', 'from', 'to', 'ship')
    top_optional = ('name', 'chart', 'sea', 'land', 'solver', 'zones', 'bathymetry', 'limits',
                    'safety', 'objective', 'arrive_by', 'eta_window', 'cost')
    top = _Mapping(data, '', required=top_required, optional=top_optional)
    name = top.get('name', default_name)
    if not isinstance(name, str) or not name.strip():
        raise ValueError('name must be non-empty text, got %r' % (name,))
    departure = parse_utc(top.get('departure'), 'departure')
    start = _position(top.get('from'), 'from')
    goal = _position(top.get('to'), 'to')
    if start == goal:
        raise ValueError('to must differ from from, got %r' % (list(goal),))
    chart = _chart(top.get('chart', {}), start, goal)
    performance = None
    if objective_keys.is_ship_file(top.get('ship')):
        performance, particulars, ship_settings = objective_keys.read_ship(top.get('ship'),
                                                                           base_dir)
        top = _Mapping(dict(data, ship=particulars), '', required=top_required,
                       optional=top_optional)
        min_speed_ms = ship_settings['min_speed_ms']
    else:
        ship, min_speed_ms = _ship(top.get('ship'))
    window = objective_keys.eta_window(top.get('eta_window'), top.get('arrive_by'))
    sea = _Mapping(top.get('sea', {}), 'sea', optional=ROLES + (SEA_OVER_LAND,))
    fill_cells = sea_over_land.check_cells(
        sea.get(SEA_OVER_LAND, sea_over_land.DEFAULT_CELLS), sea.key(SEA_OVER_LAND))
    start_xy = chart.to_chart(*start)
    goal_xy = chart.to_chart(*goal)
    land_source = _choice(top.get('land', 'builtin'), 'land', LAND_CHOICES)
    files = _forecast_files(sea, base_dir)
    waves = _waves(sea.get('waves', 'none'), chart, start_xy, goal_xy)
    currents = _currents(sea.get('currents', 'none'), chart)
    wind = _wind(sea.get('wind', 'none'), chart)
    forecasts, reference, notes, held, opened = _read_forecasts(files, chart, start, goal,
                                                                departure, fill_cells)
    for role, fc in forecasts:
        if role == 'waves':
            waves = fc.field
        elif role == 'currents':
            currents = fc.field
        else:
            wind = fc.field
    if performance is not None:
        # The voyage's wave period: the key's, else the forecast's own (issue #20 item 4).
        departure_s = 0.0 if reference is None else (departure - reference).total_seconds()
        ship_settings = objective_keys.voyage_period(performance, ship_settings, waves,
                                                     start_xy, goal_xy, departure_s)
        if ship_settings.get('wave_period_from'):
            notes = list(notes) + ['ship.wave_period_s not given: %.3g s, the median of the '
                                   "wave forecast's period along the great circle"
                                   % ship_settings['wave_period_s']]
        from ship_routing.sea.performance import PowerSetting
        ship = PowerSetting(performance, ship_settings['power_kw'] or performance.mcr_kw,
                            tp_s=ship_settings['wave_period_s'])
    voyage = objective_keys.voyage(performance, None if performance is None else ship_settings,
                                   top.get('objective'), window[1],
                                   top.get('cost'), departure, earliest=window[0])
    ship, safety = _safety(top.get('safety', {}), top.get('ship'), ship)
    _check_wind(sea.get('wind', 'none'), wind, ship, data.get('ship'))
    if voyage is not None and safety is not None and safety.avoided:
        voyage = replace(voyage, safety=safety)     # its schedule keeps out too
    zones = _zones(top.get('zones', []), base_dir)
    bathymetry, required = _depth(top, chart, start, goal, ship, base_dir)
    _check_period(safety, waves)
    if reference is not None:
        for role, fc in forecasts:
            if role in ('currents', 'wind'):
                from ship_routing.solve import pipeline
                shifted = pipeline.shift_times(
                    fc.field, (fc.reference_utc - reference).total_seconds())
                if role == 'currents':
                    currents = shifted
                else:
                    wind = shifted
    solver = _Mapping(top.get('solver', {}), 'solver',
                      optional=('case', 'spacing_nm', 'method'))
    case = solver.get('case', 2)
    if isinstance(case, bool) or case not in (1, 2):
        raise ValueError('solver.case must be 1 or 2, got %r' % (case,))
    spacing_nm = _number(solver.get('spacing_nm', 60.0), 'solver.spacing_nm', above=0.0)
    method = _choice(solver.get('method', 'fast'), 'solver.method', METHODS)
    _check_method(method, zones)
    return Scenario(name=name.strip(), departure_utc=departure, start=start, goal=goal,
                    chart=chart, ship=ship, waves=waves, currents=currents,
                    min_speed_ms=min_speed_ms, case=int(case),
                    spacing_m=units.nm_to_m(spacing_nm), method=method, source=source,
                    land_source=land_source, forecasts=tuple(forecasts), opened=opened,
                    reference_utc=reference, notes=tuple(notes),
                    forecast_warnings=tuple(held), zones=zones, bathymetry=bathymetry,
                    required_depth_m=required, voyage=voyage, safety=safety, wind=wind)


def _path(value, key, base_dir, what):
    """Return a file path given at ``key``, relative to ``base_dir``."""
    if not isinstance(value, str) or not value.strip():
        raise ValueError('%s must be the path of a %s file, got %r' % (key, what, value))
    path = os.path.expanduser(value.strip())
    if base_dir is not None and not os.path.isabs(path):
        path = os.path.join(base_dir, path)
    return path


def _safety(value, ship_value, model):
    """
    Return ``(speed model, SafetyRules or None)`` of ``safety`` (IMO MSC.1/Circ.1228, issue #21).

    The model is wrapped (:class:`~ship_routing.sea.imo_avoidance.Avoidance`)
    when a phenomenon is to be avoided; the rules are None when every one is off.
    """
    from ship_routing.sea import adverse_weather as aw
    from ship_routing.sea import imo_avoidance as imo
    safety = _Mapping(value, 'safety', optional=aw.PHENOMENA + ('min_hs_m',) + SAFETY_MARGINS)
    rules = {}
    for name in aw.PHENOMENA:
        rule = safety.get(name, 'off')
        rule = 'off' if rule is False else rule          # YAML reads a bare off as false
        rules[name] = _choice(rule, safety.key(name), imo.RULES)
    used = [n for n in aw.PHENOMENA if rules[n] != 'off']
    if not used:
        return model, None
    ship = ship_value if isinstance(ship_value, dict) else {}
    first = 'safety.%s: %s' % (used[0], rules[used[0]])
    if ship.get('length_m') is None:
        raise ValueError('ship.length_m is required with %s, got nothing' % first)
    length = _number(ship['length_m'], 'ship.length_m', above=0.0)
    roll = _roll_period(ship, length, [n for n in used if n in imo.NEED_ROLL], rules)
    margins = {}
    for key in SAFETY_MARGINS:
        if key in safety.data:
            raw = safety.data[key]
            margins[key] = (tuple(_number(v, safety.key(key)) for v in raw)
                            if key == 'high_wave_band' and isinstance(raw, list)
                            else _number(raw, safety.key(key)))
    try:
        margins = aw.Margins(**margins)
    except ValueError as exc:
        raise ValueError('safety.%s' % exc) from None
    rules = imo.SafetyRules(rules, aw.ShipParticulars(length, roll), margins,
                            safety.number('min_hs_m', 0.0, at_least=0.0))
    return rules.limit(model), rules


def _roll_period(ship, length, rolling, rules):
    """
    Return ship.roll_period_s, or the IS Code's estimate from GM and beam (None if unneeded).

    Both ``roll_period_s`` and ``gm_m`` given is refused, as the node refuses it
    (:func:`ship_routing.ros.safety_params.roll_period_s`): which one is meant?
    """
    from ship_routing.sea import adverse_weather as aw
    if ship.get('roll_period_s') is not None and ship.get('gm_m') is not None:
        raise ValueError('ship.roll_period_s %r and ship.gm_m %r are both given: give one '
                         '(the measured period, or GM to estimate it)'
                         % (ship['roll_period_s'], ship['gm_m']))
    if 'roll_period_s' in ship:
        return _number(ship['roll_period_s'], 'ship.roll_period_s', above=0.0)
    if not rolling:
        return None
    missing = [k for k in ('gm_m', 'beam_m', 'draught_m') if ship.get(k) is None]
    if missing:
        raise ValueError('ship.roll_period_s (or ship.gm_m, ship.beam_m and ship.draught_m '
                         'to estimate it) is required with safety.%s: %s, got no ship.%s'
                         % (rolling[0], rules[rolling[0]], missing[0]))
    lwl = ship.get('waterline_length_m', length)
    try:
        return aw.natural_roll_period_s(
            _number(ship['gm_m'], 'ship.gm_m', above=0.0),
            _number(ship['beam_m'], 'ship.beam_m', above=0.0),
            _number(ship['draught_m'], 'ship.draught_m', above=0.0),
            _number(lwl, 'ship.waterline_length_m', above=0.0))
    except ValueError as exc:
        raise ValueError('ship: %s' % exc) from None


def _check_period(safety, waves):
    """Refuse a rule that needs the waves' period on a sea that gives none."""
    from ship_routing.sea import imo_avoidance as imo
    if safety is None or waves is None:
        return
    needs = [n for n in imo.NEED_PERIOD if safety.rules[n] != 'off']
    if not needs:
        return
    if isinstance(waves, WaveField):
        has = waves.tp is not None
    elif isinstance(waves, TrueUniformWaves):
        has = waves.period_s is not None
    else:
        has = not isinstance(waves, PlacedPattern)
    if not has:
        raise ValueError("safety.%s: %s needs the waves' period, and sea.waves has none "
                         '(give sea.waves.period_s, or a forecast with a wave period)'
                         % (needs[0], safety.rules[needs[0]]))


def _zones(value, base_dir):
    """Return the keep-out :class:`~ship_routing.geo.zones.Zone` tuple of ``zones``."""
    if not isinstance(value, list):
        raise ValueError('zones must be a list of {file: .., rule: avoid}, got %r' % (value,))
    if not value:
        return ()
    from ship_routing.geo import zones as zone_files          # shapely: only with zones
    out = []
    for k, entry in enumerate(value):
        item = _Mapping(entry, 'zones[%d]' % k, required=('file',),
                        optional=('rule', 'name', 'penalty_h_per_nm'))
        penalty = None
        if 'penalty_h_per_nm' in item.data:
            penalty = item.number('penalty_h_per_nm', above=0.0)
            if item.get('rule', 'penalty') != 'penalty':
                raise ValueError('%s goes with rule: penalty (or no rule), got rule %r'
                                 % (item.key('penalty_h_per_nm'), item.get('rule')))
        rule = None         # neither given: each feature's properties decide (default avoid)
        if 'rule' in item.data or penalty is not None:
            rule = _choice(item.get('rule', 'penalty'), item.key('rule'), zone_files.RULES)
        if rule == 'penalty' and penalty is None:
            raise ValueError('%s is required with rule: penalty, got nothing'
                             % item.key('penalty_h_per_nm'))
        name = item.get('name')
        if name is not None and (not isinstance(name, str) or not name.strip()):
            raise ValueError('%s must be non-empty text, got %r' % (item.key('name'), name))
        path = _path(item.get('file'), item.key('file'), base_dir, 'GeoJSON')
        try:
            out.extend(zone_files.read_zones(path, rule=rule, name=name,
                                             penalty_h_per_nm=penalty))
        except ValueError as exc:
            raise ValueError('%s: %s' % (item.key('file'), exc)) from None
    return tuple(out)


def _check_method(method, zones):
    """Refuse penalty zones with a method that does not price them (never ignore them)."""
    priced = [z for z in zones if z.rule == 'penalty']
    if priced and method != 'fast':
        raise ValueError('solver.method %s does not price penalty zones (zone %r: '
                         'penalty_h_per_nm %g): use solver.method fast, or rule avoid'
                         % (method, priced[0].name, priced[0].penalty_h_per_nm))


def _depth(top, chart, start, goal, ship_model, base_dir):
    """Return ``(Bathymetry or None, required depth m)`` of ``bathymetry``, ship and limits."""
    limits = _Mapping(top.get('limits', {}), 'limits', optional=('min_ukc_m',))
    ukc = limits.number('min_ukc_m', 0.0, at_least=0.0)
    ship = top.get('ship')
    draught = ship.get('draught_m') if isinstance(ship, dict) else None
    value = top.get('bathymetry', 'none')
    if value in (None, 'none'):
        return None, math.nan
    if isinstance(value, str):
        value = {'file': value}
    entry = _Mapping(value, 'bathymetry', required=('file',))
    if draught is None:
        raise ValueError('ship.draught_m is required with a bathymetry file, got nothing')
    draught = _number(draught, 'ship.draught_m', above=0.0)
    squat = 0.0
    if isinstance(ship, dict) and 'block_coefficient' in ship:
        cb = _number(ship['block_coefficient'], 'ship.block_coefficient', above=0.0,
                     at_most=1.0)
        squat = depth.barrass_squat_m(cb, units.ms_to_kn(ship_model.calm_speed_ms))
    path = _path(entry.get('file'), 'bathymetry.file', base_dir, 'NetCDF')
    (x0, y0), (x1, y1) = chart.to_chart(*start), chart.to_chart(*goal)
    pad = 0.5 * math.hypot(x1 - x0, y1 - y0)
    box = bathymetry_file.chart_box_lonlat(chart, min(x0, x1) - pad, max(x0, x1) + pad,
                                           min(y0, y1) - pad, max(y0, y1) + pad)
    return (bathymetry_file.read_bathymetry(path, box=box),
            depth.required_depth_m(draught, ukc, squat))


def _file_entry(path):
    """Return the ``sea`` entry of a forecast file given on the command line (its format read)."""
    path = os.path.abspath(os.fspath(path))
    return {'type': forecast.file_kind(path), 'path': path}


def _forecast_files(sea, base_dir):
    """
    Return ``{role: (path, type, member)}`` of the forecast files a sea names.

    ``type`` is 'grib' or 'netcdf' as the scenario says it; ``member`` an
    int or None.
    """
    files = {}
    for role in ROLES:
        value = sea.get(role)
        if not (isinstance(value, dict) and value.get('type') in FILE_TYPES):
            continue
        entry = _Mapping(value, 'sea.' + role, required=('type', 'path'),
                         optional=() if role == 'wind' else ('member',))
        kind = entry.get('type')
        path = entry.get('path')
        if not isinstance(path, str) or not path.strip():
            raise ValueError('%s must be the path of a %s file, got %r'
                             % (entry.key('path'), FILE_TYPES[kind], path))
        member = entry.get('member')
        if member is not None and (isinstance(member, bool) or not isinstance(member, int)
                                   or member < 0):
            raise ValueError('%s must be a member number (an integer >= 0), got %r'
                             % (entry.key('member'), member))
        path = os.path.expanduser(path.strip())
        if base_dir is not None and not os.path.isabs(path):
            path = os.path.join(base_dir, path)
        files[role] = (path, kind, member)
    return files


def _checked_path(role, entry):
    """Return the path of a forecast entry whose content is the format its type names."""
    path, kind, _ = entry
    found = forecast.file_kind(path)
    if found != kind:
        raise ValueError('sea.%s.type is %r but %s is %s by its content: write type: %s'
                         % (role, kind, path, FILE_TYPES[found], found))
    return path


def _read_forecast(role, path, chart, route, member, fill_cells):
    """
    Return ``(Forecast, opened)`` of one forecast file: filled, and the cells the fill opened.

    ``opened`` a LandMask, or None when nothing was filled.  Read through the
    forecast cache (:mod:`~ship_routing.files.forecast_cache`): a later plan
    of the same file on the same chart and route maps the stored result,
    splines fitted, instead of reading the file again.  ``role`` 'waves',
    'currents' or 'wind' (:func:`ship_routing.files.wind.read_wind`).
    A wave field's entry holds the period's values but not its splines: a
    plan that samples the period fits them then (the same values, bit for
    bit), one that does not never pays for them; once fitted they are
    written to the entry (:func:`_period_splines_kept`), so that a later
    plan maps them instead of fitting them again.
    """
    from ship_routing.files import forecast_cache

    def read():
        if role == 'wind':
            from ship_routing.files.wind import read_wind
            # Wind blows over land too: no sea-over-land fill (cells without data stay out).
            return read_wind(path, chart, route=route, margin_deg=FORECAST_MARGIN_DEG), None
        if role == 'waves':
            # Filled while read: one wave field built, not two (fill_forecast's result).
            fc = forecast.read_waves(path, chart, route=route, margin_deg=FORECAST_MARGIN_DEG,
                                     member=member, sea_over_land_cells=fill_cells)
            if fc.unfilled is None:
                return fc, None
            before = replace(fc, missing=fc.unfilled, unfilled=None)
            return fc, opened_cells('waves', before, fc)
        fc = forecast.read_currents(path, chart, route=route, margin_deg=FORECAST_MARGIN_DEG,
                                    member=member)
        new = fill_forecast('currents', fc, chart, fill_cells)
        return new, (None if new is fc else opened_cells('currents', fc, new))

    fitted = WaveField.SEA_STATE_SPLINES if role == 'waves' else None   # None: all

    def splines(value):
        value[0].field.fit_splines(fitted)

    params = {'route': tuple(float(v) for v in route), 'margin_deg': FORECAST_MARGIN_DEG,
              'member': member, 'sea_over_land_cells': fill_cells, 'splines': fitted}
    fc, cells = forecast_cache.cached(role, path, chart, params, read, splines,
                                      _period_splines_kept if role == 'waves' else None)
    return (fc if fc.source == path else replace(fc, source=path)), cells


def _period_splines_kept(value, again):
    """
    Write a cached wave forecast ``value`` to its entry again once its splines are all fitted.

    ``again(new)`` stores ``new`` (:func:`forecast_cache.cached`'s ``grown``):
    the same forecast and cells, its field with the period's splines too
    (a field moved in time by ``with_times`` gives them back on the stored
    clock).  Once per entry; nothing when they are fitted already.
    """
    fc, cells = value

    def keep(field):
        again((replace(fc, field=field.with_times(fc.field.t)), cells))
    fc.field.when_fitted(keep)


def _read_forecasts(files, chart, start, goal, departure, fill_cells=0):
    """
    Read the forecast files onto the chart for the route's box, on one clock.

    Return ``(forecasts, reference_utc, notes, warnings)``: ``(role, Forecast)``
    pairs (waves and currents each carried ``fill_cells`` over its cells
    without data, :func:`fill_forecast`; the wind as read), the common
    reference (the waves' reference time, else the currents', else the
    wind's; None without files), the readers' notes and a warning per
    forecast the departure lies outside of.
    """
    route = (*start, *goal)
    forecasts, notes, warnings, reference = [], [], [], None
    filled, opened = [], []
    fill_cells = sea_over_land.check_cells(fill_cells)
    for role in ROLES:
        if role in files:
            fc, cells = _read_forecast(role, _checked_path(role, files[role]), chart, route,
                                       files[role][2], fill_cells)
            filled.append((role, fc))
            if cells is not None:
                opened.append(cells)
            reference = fc.reference_utc if reference is None else reference
    forecasts, opened = filled, tuple(opened)
    for role, fc in forecasts:
        first, last = (fc.reference_utc + dt.timedelta(seconds=float(s))
                       for s in (fc.field.t[0], fc.field.t[-1]))
        notes.extend('%s: %s' % (role, note) for note in fc.notes)
        if len(fc.field.t) > 1 and not first <= departure <= last:
            before = departure < first
            warnings.append('%s: the departure %s is %s the forecast (valid %s to %s): '
                            'its %s slab is held' % (role, iso_utc(departure),
                                                     'before' if before else 'after',
                                                     iso_utc(first), iso_utc(last),
                                                     'first' if before else 'last'))
    return forecasts, reference, notes, warnings, opened


# --------------------------------------------------------------------------
# strict reading


class _Mapping:
    """A YAML mapping whose keys are checked against the allowed ones."""

    def __init__(self, data, path, required=(), optional=()):
        label = path or 'the scenario'
        if not isinstance(data, dict):
            raise ValueError('%s must be a mapping, got %r' % (label, data))
        allowed = tuple(required) + tuple(optional)
        for key in data:
            if key not in allowed:
                raise ValueError('%s is not a known key (allowed in %s: %s), got %r: %r'
                                 % (self._join(path, key), label, ', '.join(allowed),
                                    key, data[key]))
        for key in required:
            if key not in data:
                raise ValueError('%s is required, got nothing' % self._join(path, key))
        self.data = data
        self.path = path

    @staticmethod
    def _join(path, key):
        return '%s.%s' % (path, key) if path else str(key)

    def key(self, key):
        """Return the full key path of ``key``."""
        return self._join(self.path, key)

    def get(self, key, default=None):
        """Return the value at ``key`` (``default`` when absent)."""
        return self.data.get(key, default)

    def number(self, key, default=None, **limits):
        """Return the number at ``key`` checked against ``limits`` (see :func:`_number`)."""
        if key not in self.data:
            if default is None:
                raise ValueError('%s is required, got nothing' % self.key(key))
            return float(default)
        return _number(self.data[key], self.key(key), **limits)


def _number(value, path, above=None, at_least=None, at_most=None):
    """Return a finite float; ValueError names ``path`` and the value."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError('%s must be a number, got %r' % (path, value))
    out = float(value)
    if not math.isfinite(out):
        raise ValueError('%s must be finite, got %r' % (path, value))
    if above is not None and not out > above:
        raise ValueError('%s must be > %g, got %r' % (path, above, value))
    if at_least is not None and out < at_least:
        raise ValueError('%s must be >= %g, got %r' % (path, at_least, value))
    if at_most is not None and out > at_most:
        raise ValueError('%s must be <= %g, got %r' % (path, at_most, value))
    return out


def _choice(value, path, choices):
    if value not in choices:
        raise ValueError('%s must be one of %s, got %r' % (path, ', '.join(choices), value))
    return value


def _position(value, path):
    """Return (lat, lon) from {lat, lon} or [lat, lon]."""
    if isinstance(value, (list, tuple)):
        if len(value) != 2:
            raise ValueError('%s must be [lat, lon] or {lat: .., lon: ..}, got %r'
                             % (path, value))
        value = {'lat': value[0], 'lon': value[1]}
    pos = _Mapping(value, path, required=('lat', 'lon'))
    lat = pos.number('lat', at_least=-90.0, at_most=90.0)
    lon = pos.number('lon', at_least=-360.0, at_most=360.0)
    if abs(lat) == 90.0:
        raise ValueError('%s.lat must not be a pole, got %r' % (path, value['lat']))
    return (lat, lon)


def _chart(value, start, goal):
    chart = _Mapping(value, 'chart',
                     optional=('lat0_deg', 'lon0_deg', 'lat1_deg', 'lat2_deg', 'earth'))
    earth = _choice(chart.get('earth', 'sphere'), 'chart.earth', ('sphere', 'wgs84'))
    base = LambertChart.for_route(*start, *goal, earth=earth)
    args = {}
    for key, default in (('lat0_deg', base.lat0_deg), ('lon0_deg', base.lon0_deg),
                         ('lat1_deg', base.lat1_deg), ('lat2_deg', base.lat2_deg)):
        lo, hi = (-360.0, 360.0) if key == 'lon0_deg' else (-89.999999, 89.999999)
        args[key] = chart.number(key, default, at_least=lo, at_most=hi)
    if args['lat1_deg'] + args['lat2_deg'] == 0.0:
        raise ValueError('chart.lat2_deg must not mirror chart.lat1_deg about the equator, '
                         'got %r' % args['lat2_deg'])
    return LambertChart(args['lat0_deg'], args['lon0_deg'], args['lat1_deg'],
                        args['lat2_deg'], earth=earth)


def _ship(value):
    ship = _Mapping(value, 'ship', required=('model',),
                    optional=('c0_kn', 'c1_kn_per_ft', 'c2_kn_per_ft', 'speed_kn',
                              'transition_deg', 'min_speed_kn', 'draught_m',
                              'block_coefficient', 'length_m', 'roll_period_s', 'gm_m',
                              'beam_m', 'waterline_length_m'))
    model = _choice(ship.get('model'), 'ship.model', SHIP_MODELS)
    per_model = {'continuous': ('c0_kn', 'c1_kn_per_ft', 'c2_kn_per_ft'),
                 'constant': ('speed_kn',), 'james': ('transition_deg',)}
    for key in ('c0_kn', 'c1_kn_per_ft', 'c2_kn_per_ft', 'speed_kn', 'transition_deg'):
        if key in ship.data and key not in per_model.get(model, ()):
            raise ValueError('%s does not apply to ship.model %r, got %r'
                             % (ship.key(key), model, ship.data[key]))
    min_speed_ms = units.kn_to_ms(ship.number('min_speed_kn', 0.0, at_least=0.0))
    if model == 'constant':
        return ConstantSpeed(ship.number('speed_kn', above=0.0)), min_speed_ms
    if model == 'james':
        return (JamesSectors(transition_deg=ship.number('transition_deg', 0.0, at_least=0.0,
                                                        at_most=45.0)), min_speed_ms)
    if model == 'continuous':
        c0 = ship.number('c0_kn', above=0.0)
        c1 = ship.number('c1_kn_per_ft')
        c2 = ship.number('c2_kn_per_ft')
        if c1 < abs(c2):
            raise ValueError('ship.c1_kn_per_ft must be >= |ship.c2_kn_per_ft| = %r '
                             '(speed never rises with wave height), got %r' % (abs(c2), c1))
        return ContinuousWaveModel(c0, c1, c2), min_speed_ms
    return ContinuousWaveModel.named(model), min_speed_ms


def _kind(value, path, kinds):
    """Return (kind, mapping) of a sea component given as a name or {type: ...}."""
    if isinstance(value, str) or value is None:
        kind = 'none' if value is None else value
        _choice(kind, path + '.type', kinds)
        if kind != 'none':
            raise ValueError('%s %r needs its parameters: give a mapping with type: %s, got %r'
                             % (path, kind, kind, value))
        return kind, None
    if not isinstance(value, dict):
        raise ValueError('%s must be none or a mapping with a type, got %r' % (path, value))
    if 'type' not in value:
        raise ValueError('%s.type is required (one of %s), got nothing'
                         % (path, ', '.join(kinds)))
    return _choice(value['type'], path + '.type', kinds), value


def _sea_kind(value, path, kinds):
    """
    Return ``(type, mapping)`` of the ``sea.*`` entry ``value`` at ``path``; (None, None) if none.

    A file (read by :func:`_read_forecasts`) gives (None, None) too; ``none``
    takes no key but ``type``.
    """
    kind, data = _kind(value, path, kinds)
    if kind in FILE_TYPES:
        return None, None
    if kind == 'none':
        if data is not None:
            _Mapping(data, path, optional=('type',))
        return None, None
    return kind, data


def _waves(value, chart, start_xy, goal_xy):
    kind, data = _sea_kind(value, 'sea.waves', WAVE_TYPES)
    if kind is None:
        return None
    if kind == 'uniform':
        waves = _Mapping(data, 'sea.waves', required=('type', 'hs_m', 'from_deg'),
                         optional=('period_s',))
        period = waves.number('period_s', above=0.0) if 'period_s' in data else None
        return TrueUniformWaves(chart, waves.number('hs_m', at_least=0.0),
                                waves.number('from_deg', at_least=-360.0, at_most=360.0),
                                period)
    keys = ('w1_nm', 'w2_nm', 'w3_nm', 'decay_x_ft_per_nm', 'decay_y_ft_per_nm',
            'transition_nm')
    waves = _Mapping(data, 'sea.waves', required=('type', 'hmax_ft'), optional=keys)
    params = {'hmax_ft': waves.number('hmax_ft', at_least=0.0)}
    for key in keys:
        if key in data:
            minimum = 0.0 if key.startswith(('decay', 'transition')) else None
            params[key] = waves.number(key, at_least=minimum)
    if params.get('w2_nm', 3600.0) < params.get('w1_nm', 1200.0):
        raise ValueError('sea.waves.w2_nm must be >= sea.waves.w1_nm, got %r'
                         % (params.get('w2_nm', 3600.0),))
    yaw = math.atan2(goal_xy[1] - start_xy[1], goal_xy[0] - start_xy[0])
    from ship_routing.sea.hamilton_sea import HamiltonSea
    return PlacedPattern(HamiltonSea(rotation_deg=math.degrees(yaw), **params), start_xy)


def _wind(value, chart):
    """Return the wind of ``sea.wind`` (None for none or a file, read by _read_forecasts)."""
    kind, data = _sea_kind(value, 'sea.wind', WIND_TYPES)
    if kind is None:
        return None
    wind = _Mapping(data, 'sea.wind', required=('type', 'speed_kn', 'from_deg'))
    return TrueUniformWind(chart, units.kn_to_ms(wind.number('speed_kn', at_least=0.0)),
                           wind.number('from_deg', at_least=-360.0, at_most=360.0))


def _check_wind(value, wind, ship, ship_value):
    """Refuse ``sea.wind`` for a ship that takes no wind (never ignored: motion.why_no_wind)."""
    if wind is None:
        return
    model = ship_value.get('model') if isinstance(ship_value, dict) else None
    why = why_no_wind(ship, model)
    if why is not None:
        kind = value.get('type') if isinstance(value, dict) else value
        raise ValueError('sea.wind (type: %s) needs a ship that takes wind, got: %s'
                         % (kind, why))


def _currents(value, chart):
    kind, data = _sea_kind(value, 'sea.currents', CURRENT_TYPES)
    if kind is None:
        return None
    if kind == 'uniform':
        cur = _Mapping(data, 'sea.currents', required=('type', 'set_deg', 'drift_kn'))
        return TrueUniformCurrent(chart, cur.number('set_deg', at_least=-360.0, at_most=360.0),
                                  units.kn_to_ms(cur.number('drift_kn', at_least=0.0)))
    if kind == 'band':
        cur = _Mapping(data, 'sea.currents',
                       required=('type', 'drift_kn', 'half_width_nm', 'lat', 'lon', 'set_deg'),
                       optional=('profile',))
        lat = cur.number('lat', at_least=-89.999999, at_most=89.999999)
        lon = cur.number('lon', at_least=-360.0, at_most=360.0)
        set_deg = cur.number('set_deg', at_least=-360.0, at_most=360.0)
        profile = _choice(cur.get('profile', 'triangular'), 'sea.currents.profile',
                          ('triangular', 'uniform'))
        return BandCurrent(units.kn_to_ms(cur.number('drift_kn')),
                           units.nm_to_m(cur.number('half_width_nm', above=0.0)),
                           axis_xy=chart.to_chart(lat, lon),
                           axis_yaw=float(chart.true_deg_to_yaw(set_deg, lat, lon)),
                           profile=profile)
    cur = _Mapping(data, 'sea.currents', required=('type', 'shear_kn_per_nm'),
                   optional=('y0_nm', 'u0_kn'))
    return ShearCurrent(units.kn_to_ms(cur.number('shear_kn_per_nm')) / units.nm_to_m(1.0),
                        y0_m=units.nm_to_m(cur.number('y0_nm', 0.0)),
                        u0_ms=units.kn_to_ms(cur.number('u0_kn', 0.0)))
