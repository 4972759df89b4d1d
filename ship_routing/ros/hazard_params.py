# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The route planner's keep-out zones and depth, from parameters (issue #21).

``zones`` is GeoJSON (a file path, or the GeoJSON text itself when it starts
with ``{``): Polygon and MultiPolygon features (across the antimeridian as
:mod:`ship_routing.geo.zones` reads them), each named by its ``name``
property, kept out of (``rule: avoid``, the default) or crossed at a price
when its properties say ``penalty_h_per_nm`` (``rule: penalty``), as a
scenario's zones: each leg pays that many hours per n mi sailed inside in
the objective of ``solver.method`` fast (:mod:`ship_routing.sea.zone_penalty`);
another method with a penalty zone is refused when set, naming both.
``bathymetry`` a NetCDF file (:mod:`ship_routing.files.bathymetry`) with
``ship.draught_m`` and ``limits.min_ukc_m``.  Parameters rather than a
topic: zones and charts change with a voyage's orders, not at a sensor's
rate, and a latched parameter is checked (and refused) as a whole when it is
set, with the node's other parameters.

:func:`check` says why values cannot be used ('' when they can; the file is
read once per path and modification time); :class:`HazardCache` rasterises
them on the wave field's box at the coastline's cell (cached per box) into
the masks the pipeline keeps out of (``pipeline.plan(hazards=...)``), which
also refuses a start or goal inside a zone with its name, and
:meth:`HazardCache.penalty` draws the penalty zones on the chart
(``pipeline.plan(penalty=...)``).
"""

import functools
import os
import threading

from ship_routing.files import bathymetry as bathymetry_file
from ship_routing.geo import coastline
from ship_routing.sea import depth

#: The parameters this module reads.
NAMES = ('zones', 'bathymetry', 'ship.draught_m', 'limits.min_ukc_m', 'solver.method')


def file_stamp(path):
    """Return a parameter's file's modification time (ns; None if unreadable): its cache key."""
    try:
        return os.stat(path).st_mtime_ns
    except OSError:
        return None


@functools.lru_cache(maxsize=8)
def _zones(text, stamp):
    source = text
    if text.lstrip().startswith('{'):
        import json
        try:
            source = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ValueError(f'zones is not valid GeoJSON text: {exc}') from None
    from ship_routing.geo import zones as zone_files      # shapely: only with zones
    zones = zone_files.read_zones(source)
    return tuple(z for z in zones)


def read_zones(text):
    """Return the keep-out zones of the ``zones`` parameter (a tuple; empty for '')."""
    text = text.strip()
    if not text:
        return ()
    try:
        return _zones(text, None if text.startswith('{') else file_stamp(text))
    except ValueError as exc:
        raise ValueError(f'zones: {exc}') from None


@functools.lru_cache(maxsize=4)
def _grid(path, stamp):
    return bathymetry_file.read_grid(path)


def bathymetry_grid(path):
    """Return the :class:`~ship_routing.files.bathymetry.BathymetryGrid` of ``bathymetry``."""
    try:
        return _grid(path, file_stamp(path))
    except ValueError as exc:
        raise ValueError(f'bathymetry: {exc}') from None


def check(p, chart):
    """Return why the zones and depth parameters of ``p`` cannot be used, or ''."""
    zones, bathymetry = p['zones'].strip(), p['bathymetry'].strip()
    if (zones or bathymetry) and chart is None:
        return ('zones and bathymetry need chart.projection lambert (they are in latitude '
                f'and longitude), got {p["chart.projection"]!r}')
    try:
        priced = [z for z in read_zones(zones) if z.rule == 'penalty']
        method = p.get('solver.method', 'fast')
        if priced and method != 'fast':
            return (f'solver.method {method} does not price penalty zones (zone '
                    f'{priced[0].name!r}: penalty_h_per_nm {priced[0].penalty_h_per_nm:g}): '
                    'use solver.method fast, or rule avoid')
        if bathymetry:
            if not p['ship.draught_m'] > 0.0:
                return ('ship.draught_m must be > 0 with a bathymetry file, got '
                        f'{p["ship.draught_m"]!r}')
            bathymetry_grid(bathymetry)
    except ValueError as err:
        return str(err)
    return ''


class HazardCache:
    """The masks of the zones and the shallow water on a wave field's box, cached per box."""

    def __init__(self, chart):
        self.chart = chart
        self._lock = threading.Lock()
        self._key, self._masks = None, ()
        self._penalty_key, self._penalty = None, None

    def penalty(self, p):
        """
        Return the penalty zones of ``p['zones']`` on the chart, or None (cached per text).

        A :class:`~ship_routing.sea.zone_penalty.ZonePenalty` of the zones
        whose rule is 'penalty'; ValueError names ``zones``.
        """
        text = p['zones'].strip()
        key = (text, None if text.startswith('{') else file_stamp(text))
        with self._lock:
            if key == self._penalty_key:
                return self._penalty
        priced = [z for z in read_zones(text) if z.rule == 'penalty']
        out = None
        if priced:
            from ship_routing.sea.zone_penalty import ZonePenalty
            try:
                out = ZonePenalty.from_zones(priced, self.chart)
            except ValueError as exc:
                raise ValueError(f'zones: {exc}') from None
        with self._lock:
            self._penalty_key, self._penalty = key, out
        return out

    def masks(self, p, wave_field, spacing_m):
        """
        Return the hazard masks of parameters ``p`` over the field's box (a tuple, maybe empty).

        On the coastline's cells (:func:`~ship_routing.geo.coastline.box_axes`
        of the station spacing): a ZoneMask of the zones, a ShallowMask of
        the bathymetry read over the box under draught + UKC.  Raises
        ValueError naming the parameter when they cannot be used.
        """
        zones_text, path = p['zones'].strip(), p['bathymetry'].strip()
        if not zones_text and not path:
            return ()
        x0, x1 = float(wave_field.x[0]), float(wave_field.x[-1])
        y0, y1 = float(wave_field.y[0]), float(wave_field.y[-1])
        required = depth.required_depth_m(p['ship.draught_m'], p['limits.min_ukc_m']) \
            if path else None
        key = (zones_text, path, None if not path else file_stamp(path), required, x0, x1, y0, y1,
               float(spacing_m))
        with self._lock:
            if key == self._key:
                return self._masks
        x, y = coastline.box_axes(x0, x1, y0, y1, spacing_m)
        out = []
        zones = read_zones(zones_text)
        if zones:
            from ship_routing.geo import zones as zone_files
            out.append(zone_files.zones_mask(zones, self.chart, x, y))
        if path:
            box = bathymetry_file.chart_box_lonlat(self.chart, x0, x1, y0, y1)
            try:
                bathy = bathymetry_file.read_bathymetry(path, box=box)
            except ValueError as exc:
                raise ValueError(f'bathymetry: {exc}') from None
            out.append(depth.shallow_mask(bathy, self.chart, x, y, required))
        with self._lock:
            self._key, self._masks = key, tuple(out)
        return self._masks
