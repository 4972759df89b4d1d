# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Keep-out zones: GeoJSON polygons the route must not enter (issue #21).

A zone is a GeoJSON ``Polygon`` or ``MultiPolygon`` (RFC 7946: longitude,
latitude in degrees; an edge is straight in longitude and latitude).  Read
by :func:`read_zones` from a file or a parsed mapping (a
``FeatureCollection``, a ``Feature`` or a bare geometry); each feature is
one :class:`Zone`, named by its ``name`` property (else the file's stem and
the feature's index), kept out of (``rule: avoid``, the default) or crossed
at a price (``penalty_h_per_nm``): the caller's rule for every feature, or
each feature's own ``rule`` and ``penalty_h_per_nm`` properties.

**Across the antimeridian.**  RFC 7946 splits such a polygon into a
MultiPolygon at ±180°; that works as it is.  A ring written with
longitudes past 180° (e.g. 178 … 182) or jumping across it (178 … −178) is
unwrapped, vertex after vertex, onto one side (consecutive vertices less
than 180° apart in longitude).  A ring that goes round a pole is refused.

**On the chart** a zone is drawn by densifying its edges in longitude and
latitude (:data:`DENSIFY_DEG`) and projecting the vertices
(:meth:`Zone.on_chart`); :func:`zones_mask` rasterises the zones on the
planner's chart cells as land is, a cell blocked where its box meets a zone
(shapely ``intersects``, so a zone narrower than a cell still blocks it):
the planner's exact leg-against-cell check (``segments_hit``) then keeps
every leg out of the zone itself.  :class:`ZoneMask` is a
:class:`~ship_routing.sea.fields.LandMask` that also names the zones a
point lies in, exactly (:meth:`ZoneMask.zones_at`).
"""

import json
import math
import os

import numpy as np
import shapely
from ship_routing.sea.fields import LandMask
from ship_routing.validation import positive

#: Largest edge (degrees of longitude or latitude) between vertices projected onto the chart.
DENSIFY_DEG = 0.05
#: Rules a zone may carry: kept out of, or crossed at a price (sea/zone_penalty.py).
RULES = ('avoid', 'penalty')
#: The most cells of a grid one zone may be rasterised over.
MAX_ZONE_CELLS = 4_000_000


class Zone:
    """
    One zone: ``name``, ``geometry`` (shapely, lon/lat degrees, unwrapped), ``rule``.

    ``rule`` 'avoid' (keep out) or 'penalty' (crossed at ``penalty_h_per_nm``
    hours per n mi sailed inside).  :meth:`contains` says exactly whether
    positions lie in it (any longitude convention); :meth:`on_chart` draws
    it on a chart.
    """

    def __init__(self, name, geometry, rule='avoid', penalty_h_per_nm=None):
        if not isinstance(name, str) or not name.strip():
            raise ValueError(f'zone name must be non-empty text, got {name!r}')
        self.name = name.strip()
        if rule not in RULES:
            raise ValueError(f'zone {self.name!r}: rule must be one of {list(RULES)}, '
                             f'got {rule!r}')
        self.rule = rule
        if (rule == 'penalty') != (penalty_h_per_nm is not None):
            raise ValueError(f'zone {self.name!r}: penalty_h_per_nm goes with rule penalty '
                             f'(and only with it), got rule {rule!r} and {penalty_h_per_nm!r}')
        self.penalty_h_per_nm = None if penalty_h_per_nm is None else positive(
            f'zone {self.name!r} penalty_h_per_nm', penalty_h_per_nm)
        if not isinstance(geometry, (shapely.Polygon, shapely.MultiPolygon)) or \
                geometry.is_empty:
            raise ValueError(f'zone {self.name!r}: geometry must be a Polygon or '
                             f'MultiPolygon, got {getattr(geometry, "geom_type", geometry)!r}')
        if not geometry.is_valid:
            raise ValueError(f'zone {self.name!r}: geometry is not a valid polygon: '
                             f'{shapely.is_valid_reason(geometry)}')
        self.geometry = geometry
        shapely.prepare(self.geometry)

    def __repr__(self):
        return f'Zone({self.name!r}, bounds={tuple(round(b, 6) for b in self.bounds)})'

    @property
    def bounds(self):
        """Return ``(lon_min, lat_min, lon_max, lat_max)`` of the (unwrapped) geometry."""
        return tuple(float(b) for b in self.geometry.bounds)

    def contains(self, lat, lon):
        """Return True where (lat, lon) degrees lies inside the zone or on its boundary."""
        lat, lon = np.broadcast_arrays(np.asarray(lat, dtype=float),
                                       np.asarray(lon, dtype=float))
        lo, hi = self.bounds[0], self.bounds[2]
        out = np.zeros(lat.shape, dtype=bool)
        # The same position at every longitude the unwrapped geometry may use.
        base = np.mod(lon + 180.0, 360.0) - 180.0
        for turn in range(int(math.floor((lo + 180.0) / 360.0)),
                          int(math.floor((hi + 180.0) / 360.0)) + 1):
            shifted = base + 360.0 * turn
            out |= shapely.intersects_xy(self.geometry, shifted, lat)
        return out

    def on_chart(self, chart, densify_deg=DENSIFY_DEG):
        """Return the zone in chart metres (edges densified every ``densify_deg``, projected)."""
        dense = shapely.segmentize(self.geometry, positive('densify_deg', densify_deg))

        def project(lonlat):
            x, y = chart.to_chart(lonlat[:, 1], lonlat[:, 0])
            return np.column_stack((np.asarray(x, dtype=float), np.asarray(y, dtype=float)))

        out = shapely.transform(dense, project)
        if not out.is_valid:
            out = shapely.make_valid(out)
        return out


def _unwrap_ring(ring, where):
    """Return a ring's (lon, lat) vertices with longitudes unwrapped onto one side."""
    try:
        arr = np.asarray(ring, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f'{where} must be a list of [lon, lat] positions, got {ring!r}') \
            from None
    if arr.ndim != 2 or arr.shape[0] < 4 or arr.shape[1] < 2:
        raise ValueError(f'{where} must hold at least 4 [lon, lat] positions, got {ring!r}')
    arr = arr[:, :2]
    if not np.isfinite(arr).all():
        raise ValueError(f'{where} must hold finite numbers, got {ring!r}')
    lat = arr[:, 1]
    if np.any(np.abs(lat) > 90.0):
        raise ValueError(f'{where}: latitude must be within [-90, 90], got '
                         f'{float(lat[np.abs(lat) > 90.0][0])!r}')
    lon = np.degrees(np.unwrap(np.radians(arr[:, 0])))
    lon += arr[0, 0] - lon[0]
    if abs(lon[-1] - lon[0]) > 1e-9:
        raise ValueError(f'{where} goes round a pole (its longitudes do not close: '
                         f'{lon[0]!r} to {lon[-1]!r}); split it into polygons that do not')
    return np.column_stack((lon, lat))


def _polygon(rings, where):
    """Return a shapely Polygon from GeoJSON rings (exterior first), holes beside the shell."""
    if not isinstance(rings, (list, tuple)) or not rings:
        raise ValueError(f'{where} must be a list of linear rings, got {rings!r}')
    shell = _unwrap_ring(rings[0], where + '[0]')
    holes = []
    for k, ring in enumerate(rings[1:], start=1):
        hole = _unwrap_ring(ring, f'{where}[{k}]')
        hole[:, 0] += 360.0 * round((shell[:, 0].mean() - hole[:, 0].mean()) / 360.0)
        holes.append(hole)
    return shapely.Polygon(shell, holes)


def _geometry(geometry, where):
    """Return the shapely geometry of a GeoJSON Polygon or MultiPolygon mapping."""
    if not isinstance(geometry, dict) or 'type' not in geometry:
        raise ValueError(f'{where} must be a GeoJSON geometry with a type, got {geometry!r}')
    kind = geometry['type']
    coords = geometry.get('coordinates')
    if kind == 'Polygon':
        return _polygon(coords, where + '.coordinates')
    if kind == 'MultiPolygon':
        if not isinstance(coords, (list, tuple)) or not coords:
            raise ValueError(f'{where}.coordinates must be a list of polygons, got {coords!r}')
        parts = [_polygon(p, f'{where}.coordinates[{k}]') for k, p in enumerate(coords)]
        return shapely.MultiPolygon(parts)
    raise ValueError(f'{where}.type must be Polygon or MultiPolygon, got {kind!r}')


def _feature_rule(props, where, rule, penalty_h_per_nm):
    """
    Return ``(rule, penalty_h_per_nm)`` of one feature: the caller's, else its properties'.

    A feature's ``rule`` property ('avoid' or 'penalty') and
    ``penalty_h_per_nm`` property (a number > 0; alone it means rule
    'penalty') say how it is treated when the caller gives neither; a
    property that contradicts what the caller gives is refused, not ignored.
    """
    own_rule = props.get('rule')
    own_penalty = props.get('penalty_h_per_nm')
    if own_rule is not None and own_rule not in RULES:
        raise ValueError(f'{where}.properties.rule must be one of {list(RULES)}, '
                         f'got {own_rule!r}')
    if own_penalty is not None:
        if isinstance(own_penalty, bool) or not isinstance(own_penalty, (int, float)) or \
                not math.isfinite(own_penalty) or own_penalty <= 0.0:
            raise ValueError(f'{where}.properties.penalty_h_per_nm must be a finite number '
                             f'> 0, got {own_penalty!r}')
        own_penalty = float(own_penalty)
    if own_rule is None and own_penalty is not None:
        own_rule = 'penalty'
    if rule is None and penalty_h_per_nm is None:
        return own_rule or 'avoid', own_penalty
    rule = rule or 'penalty'
    if (own_rule is not None and own_rule != rule) or \
            (own_penalty is not None and own_penalty != penalty_h_per_nm):
        raise ValueError(f'{where}.properties say rule {own_rule!r}, penalty_h_per_nm '
                         f'{own_penalty!r}, but the zone is given rule {rule!r}, '
                         f'penalty_h_per_nm {penalty_h_per_nm!r}: give one or the other')
    return rule, penalty_h_per_nm


def read_zones(source, rule=None, name=None, penalty_h_per_nm=None):
    """
    Return the :class:`Zone` tuple of a GeoJSON file (path) or parsed mapping.

    ``rule`` (and ``penalty_h_per_nm``) apply to every zone; without them
    each feature's ``rule`` and ``penalty_h_per_nm`` properties decide
    (default 'avoid', :func:`_feature_rule`).  ``name`` names the zone of a
    single-feature source (else each feature's ``name`` property, else
    ``<stem>#<index>``).  Bad content raises ValueError naming the source
    and the member.
    """
    if isinstance(source, (str, os.PathLike)):
        label = os.fspath(source)
        stem = os.path.splitext(os.path.basename(label))[0]
        try:
            with open(source, encoding='utf-8') as handle:
                data = json.load(handle)
        except OSError as exc:
            raise ValueError(f'zone file {label!r} cannot be read: {exc}') from None
        except json.JSONDecodeError as exc:
            raise ValueError(f'zone file {label!r} is not valid JSON: {exc}') from None
    else:
        data, label, stem = source, '<geojson>', 'zone'
    if not isinstance(data, dict) or 'type' not in data:
        raise ValueError(f'{label} must be a GeoJSON object with a type, got {data!r}')
    if data['type'] == 'FeatureCollection':
        features = data.get('features')
        if not isinstance(features, list) or not features:
            raise ValueError(f'{label}.features must be a non-empty list, got {features!r}')
    elif data['type'] == 'Feature':
        features = [data]
    else:
        features = [{'type': 'Feature', 'geometry': data, 'properties': {}}]
    if name is not None and len(features) != 1:
        raise ValueError(f'{label}: name {name!r} given for {len(features)} features '
                         f'(name them by their name property instead)')
    zones = []
    for k, feature in enumerate(features):
        where = f'{label}.features[{k}]'
        if not isinstance(feature, dict):
            raise ValueError(f'{where} must be a GeoJSON Feature, got {feature!r}')
        props = feature.get('properties') or {}
        if not isinstance(props, dict):
            raise ValueError(f'{where}.properties must be a mapping, got {props!r}')
        zone_name = name if name is not None else props.get('name', f'{stem}#{k}')
        zone_rule, penalty = _feature_rule(props, where, rule, penalty_h_per_nm)
        zones.append(Zone(str(zone_name), _geometry(feature.get('geometry'),
                                                    where + '.geometry'), zone_rule,
                          penalty))
    return tuple(zones)


class ZoneMask(LandMask):
    """
    The cells of a chart grid that meet a keep-out zone, as land (``zones`` the zones).

    A :class:`~ship_routing.sea.fields.LandMask`: the planner treats the
    zones exactly as land.  ``chart`` the chart the cells are on.
    """

    def __init__(self, x, y, land, zones, chart):
        super().__init__(x, y, land)
        self.zones = tuple(zones)
        self.chart = chart

    def __repr__(self):
        return (f'ZoneMask({", ".join(repr(z.name) for z in self.zones)}; '
                f'shape={self.land.shape}, blocked_cells={int(self.land.sum())})')

    def zones_at(self, x, y):
        """Return the names of the zones the chart point (x, y) lies in (exact, not the cells)."""
        lat, lon = self.chart.to_geographic(float(x), float(y))
        return [z.name for z in self.zones if bool(z.contains(lat, lon))]


def _cell_edges(axis):
    """Return the cell edges of cell-centre axis ``axis`` (as LandMask draws them)."""
    return LandMask._edges(np.asarray(axis, dtype=float))


def zones_mask(zones, chart, x, y, densify_deg=DENSIFY_DEG):
    """
    Return the :class:`ZoneMask` of ``zones`` on the chart cells with centres ``x``, ``y``.

    A cell is blocked where its box (the cell edges of
    :class:`~ship_routing.sea.fields.LandMask`) intersects a zone drawn on
    the chart (:meth:`Zone.on_chart`); zones of rule 'penalty' block
    nothing (they are priced, :mod:`ship_routing.sea.zone_penalty`).  A zone meeting more than
    :data:`MAX_ZONE_CELLS` cells of its bounding box is refused (a cell far
    finer than the zone).
    """
    zones = tuple(zones)
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    blocked = np.zeros((y.size, x.size), dtype=bool)
    xe, ye = _cell_edges(x), _cell_edges(y)
    for zone in zones:
        if zone.rule != 'avoid':
            continue
        shape = zone.on_chart(chart, densify_deg)
        shapely.prepare(shape)
        bx0, by0, bx1, by1 = shape.bounds
        i0 = max(0, int(np.searchsorted(xe, bx0, side='right')) - 1)
        i1 = min(x.size, int(np.searchsorted(xe, bx1, side='left')))
        j0 = max(0, int(np.searchsorted(ye, by0, side='right')) - 1)
        j1 = min(y.size, int(np.searchsorted(ye, by1, side='left')))
        if i1 <= i0 or j1 <= j0:
            continue                                # off this grid
        if (i1 - i0) * (j1 - j0) > MAX_ZONE_CELLS:
            raise ValueError(f'zone {zone.name!r} covers {(i1 - i0) * (j1 - j0)} cells of '
                             f'the grid, more than MAX_ZONE_CELLS = {MAX_ZONE_CELLS}')
        gx0, gy0 = np.meshgrid(xe[i0:i1], ye[j0:j1])
        gx1, gy1 = np.meshgrid(xe[i0 + 1:i1 + 1], ye[j0 + 1:j1 + 1])
        boxes = shapely.box(gx0, gy0, gx1, gy1)
        blocked[j0:j1, i0:i1] |= shapely.intersects(shape, boxes)
    return ZoneMask(x, y, blocked, [z for z in zones if z.rule == 'avoid'], chart)
