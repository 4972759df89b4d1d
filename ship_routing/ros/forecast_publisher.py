# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The ``forecast_publisher`` node: forecast files and the shipped coastline as fields (issue #8).

Reads a wave forecast (``waves.path``, :func:`ship_routing.files.forecast.read_waves`),
a current forecast (``currents.path``,
:func:`~ship_routing.files.forecast.read_currents`) and a 10 m wind forecast
(``wind.path``, :func:`ship_routing.files.wind.read_wind`), each GRIB2 or NetCDF as
its content tells (the formats of the README's table), cropped to the route box
(``box.lonlat_deg``, or the great circle from ``route.start_lat_lon_deg`` to
``route.goal_lat_lon_deg``) plus ``box.margin_deg``, resampled onto the
planning chart (the same ``chart.*`` parameters as ``route_planner``, so both
nodes share the frame), and publishes them on ``wave_field``,
``current_field`` and ``wind_field`` (SPEC §6 layouts; ``wind_field`` as
``current_field``, ``x y t u v``, README) and, with ``land: builtin``, the shipped
coastline rasterised over the wave field's box plus the forecasts' cells
without data (after ``sea_over_land_cells`` cells of them are filled from
the sea, :func:`ship_routing.files.scenario.fill_forecast`) on
``land_mask`` (nav_msgs/OccupancyGrid, 0 sea, 100 land).
All are reliable, transient local, depth 1; a topic is offered only
once it has something to carry (``land: none`` offers no ``land_mask``, and
``route_planner`` then uses its own ``land.builtin``).

Clock (SPEC §6): ``header.stamp`` is the valid time of the first slab (the
forecast's reference time + its first step), ``t`` seconds after it.

A parameter change naming a new file (or box, chart cell, land choice)
reads everything again in a worker thread and republishes.  A bad file
(missing, truncated, wrong variable, wrong units, no overlap with the box)
is refused with an ERROR status on ``/diagnostics`` naming the file and the
problem; nothing is republished, so the last good fields stay latched.

Run: ``ros2 run ship_routing forecast_publisher --ros-args -p waves.path:=WW3.grib2
-p currents.path:=CMEMS.nc`` (or ``python -m ship_routing.ros.forecast_publisher``).
"""

import math
import sys
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
from nav_msgs.msg import OccupancyGrid
import numpy as np
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from sensor_msgs.msg import PointCloud2
from ship_routing.files import forecast
from ship_routing.files import scenario
from ship_routing.geo import chart as charts
from ship_routing.geo import coastline
from ship_routing.ros import conversions as cv
from ship_routing.ros import dds_profile
from ship_routing.ros import lifetime
from ship_routing.ros import params as prm
from ship_routing.sea import fields
from ship_routing.sea import sea_over_land
from ship_routing.units import nm_to_m

#: QoS of the published fields (SPEC §6): reliable, transient local, depth 1.
FIELD_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.TRANSIENT_LOCAL)
LAND_CHOICES = ('builtin', 'none')
_NS = 1_000_000_000

PARAMETERS = (
    prm.Spec('frame_id', 'map', 'Planning chart frame of the published fields.',
             read_only=True),
    prm.Spec('chart.origin_lat_deg', 45.0, 'Latitude of the chart origin (deg), as '
             "route_planner's.", -89.0, 89.0, read_only=True),
    prm.Spec('chart.origin_lon_deg', -35.0, 'Longitude of the chart origin (deg), as '
             "route_planner's.", -180.0, 180.0, read_only=True),
    prm.Spec('chart.standard_parallels_deg', [30.0, 60.0], 'Standard parallels of the '
             "Lambert chart (deg), as route_planner's.", read_only=True),
    prm.Spec('waves.path', '', 'Wave forecast, GRIB2 or NetCDF (WAVEWATCH III, ECMWF, '
             "Copernicus Marine, ERA5); '' = none."),
    prm.Spec('currents.path', '', 'Current forecast, NetCDF or GRIB2 (Copernicus Marine, '
             "HYCOM, ECMWF); '' = none."),
    prm.Spec('wind.path', '', '10 m wind forecast, GRIB2 or NetCDF u10/v10 (NOAA GFS, ECMWF, '
             "ERA5); '' = none."),
    prm.Spec('land', 'builtin', 'builtin: publish land_mask (the shipped coastline plus the '
             'forecast cells without data); none: no land_mask.', choices=LAND_CHOICES),
    prm.Spec('sea_over_land_cells', sea_over_land.DEFAULT_CELLS, 'Carry each forecast over '
             'its cells without data next to the sea, up to this many cells, before publishing '
             '(sea-over-land fill, ship_routing.sea.sea_over_land); the cells filled leave the '
             'land_mask; 0: off.', 0, sea_over_land.MAX_CELLS),
    prm.Spec('coastline.station_spacing_nm', 60.0, 'Station spacing the coastline raster '
             'is fit for: cell = spacing / 10, at least 1 km (n mi).', 0.1, 2000.0),
    prm.Spec('route.start_lat_lon_deg', [48.35, -5.45], 'Departure [lat, lon] (deg): with the '
             'goal it gives the route box (great circle plus box.margin_deg).'),
    prm.Spec('route.goal_lat_lon_deg', [40.45, -73.75], 'Arrival [lat, lon] (deg).'),
    prm.Spec('box.lonlat_deg', [0.0, 0.0, 0.0, 0.0], 'Box [lon_min, lon_max, lat_min, '
             'lat_max] (deg) to crop to instead of the route box; all zero = the route box.'),
    prm.Spec('box.margin_deg', 5.0, 'Margin added on every side of the box (deg).', 0.0, 90.0),
    prm.Spec('diagnostics_period_s', 1.0, 'Period of the /diagnostics status (s).', 0.05,
             60.0, read_only=True),
)

#: Parameters whose change asks for a new reading.
_RELOAD = frozenset(spec.name for spec in PARAMETERS) - {'frame_id', 'diagnostics_period_s'}
#: The forecast roles read, in this order (the first read gives the land grid), their topic
#: and message.
_TOPICS = (('waves', 'wave_field', cv.wave_field_to_cloud),
           ('currents', 'current_field', cv.current_field_to_cloud),
           ('wind', 'wind_field', cv.wind_field_to_cloud))


def check_parameters(p):
    """Return why the parameter values ``p`` (a dict) cannot be used, or '' if they can."""
    specs = {spec.name: spec for spec in PARAMETERS}
    for name, value in p.items():
        reason = prm.refusal(specs[name], value)
        if reason:
            return reason
    for name, size in (('chart.standard_parallels_deg', 2), ('route.start_lat_lon_deg', 2),
                       ('route.goal_lat_lon_deg', 2), ('box.lonlat_deg', 4)):
        values = list(p[name])
        if len(values) != size or not all(math.isfinite(v) for v in values):
            return f'{name} must be {size} finite numbers, got {values}'
    for name in ('route.start_lat_lon_deg', 'route.goal_lat_lon_deg'):
        lat, lon = p[name]
        if abs(lat) > cv.MAX_LAT_DEG or abs(lon) > 360.0:
            return (f'{name} must have |lat| <= {cv.MAX_LAT_DEG} and |lon| <= 360 deg, '
                    f'got {list(p[name])}')
    box = list(p['box.lonlat_deg'])
    if any(box):
        lon_min, lon_max, lat_min, lat_max = box
        if not (-90.0 <= lat_min < lat_max <= 90.0 and lon_min < lon_max <= lon_min + 360.0):
            return ('box.lonlat_deg must have lat_min < lat_max and lon_min < lon_max <= '
                    f'lon_min + 360, got {box}')
    try:
        sea_over_land.check_cells(p['sea_over_land_cells'])
        make_chart(p)
    except ValueError as err:
        return str(err)
    return ''


def make_chart(p):
    """Return the planning chart of parameter dict ``p`` (as route_planner builds it)."""
    lat1, lat2 = p['chart.standard_parallels_deg']
    return charts.LambertChart(p['chart.origin_lat_deg'], p['chart.origin_lon_deg'], lat1, lat2)


def crop_kwargs(p):
    """Return the box keywords of read_waves/read_currents for parameter dict ``p``."""
    box = [float(v) for v in p['box.lonlat_deg']]
    if any(box):
        return {'box_lonlat': tuple(box), 'margin_deg': p['box.margin_deg']}
    return {'route': tuple(p['route.start_lat_lon_deg']) + tuple(p['route.goal_lat_lon_deg']),
            'margin_deg': p['box.margin_deg']}


def first_valid_ns(fc):
    """Return the valid time of a forecast's first slab (ns since the epoch)."""
    ref_ns = cv.parse_utc(fc.reference_utc.isoformat())
    return ref_ns + cv.seconds_to_ns(fc.field.t[0])


def on_first_slab(field):
    """Return ``field`` with its times counted from its first slab (t[0] = 0)."""
    t = np.asarray(field.t, dtype=float) - float(field.t[0])
    if isinstance(field, (fields.CurrentField, fields.WindField)):
        return type(field)(field.x, field.y, field.u, field.v, t=t)
    return fields.WaveField(field.x, field.y, field.hs, field.dir_x, field.dir_y,
                            tp=field.tp, t=t)


def land_grid(chart, base, spacing_m, no_data=(), opened=()):
    """
    Return the land of a field's box on the chart: a LandMask of square cells.

    The shipped coastline (:func:`~ship_routing.geo.coastline.builtin_land_mask`)
    on cells of :func:`~ship_routing.geo.coastline.cell_for_spacing`
    (widened to at most ``coastline.MAX_CELLS``) from the field's first
    cell centre over its box, plus every cell whose centre is in a mask of
    ``no_data`` (the forecasts' cells without data), plus the coastline's
    one-cell margin in the cells ``opened`` by the sea-over-land fill
    (:func:`~ship_routing.sea.sea_over_land.coast_guard`).
    """
    x, y = coastline.box_axes(float(base.x[0]), float(base.x[-1]), float(base.y[0]),
                              float(base.y[-1]), spacing_m)
    mask = coastline.builtin_land_mask(chart, x, y)
    land = mask.land.copy()
    guard = sea_over_land.coast_guard(mask, opened)
    if guard is not None:
        land |= guard.land
    gx, gy = np.meshgrid(mask.x, mask.y)
    for gap in no_data:
        land |= np.asarray(gap.is_land(gx, gy), dtype=bool)
    return fields.LandMask(mask.x, mask.y, land)


def read_all(p, chart):
    """
    Read the files of parameter dict ``p``; return ``(messages, summary)``.

    ``messages`` maps 'wave_field', 'current_field', 'wind_field', 'land_mask' to the
    messages to publish (absent: nothing to publish on that topic);
    ``summary`` the diagnostic values.  Raises ForecastError (a bad file,
    naming it) or CoastlineError.
    """
    frame = p['frame_id']
    box = crop_kwargs(p)
    msgs, summary, gaps, opened = {}, {}, [], []
    base = None
    for role, topic, to_cloud in _TOPICS:
        if not p[role + '.path']:
            continue
        if role == 'wind':
            from ship_routing.files.wind import read_wind
            fc = read_wind(p['wind.path'], chart, **box)    # not filled sea over land
        else:
            read = forecast.read_waves if role == 'waves' else forecast.read_currents
            raw = read(p[role + '.path'], chart, **box)
            fc = scenario.fill_forecast(role, raw, chart, p['sea_over_land_cells'])
            opened.append(scenario.opened_cells(role, raw, fc))
        stamp = first_valid_ns(fc)
        base = fc.field if base is None else base        # the land grid's: the first read
        msgs[topic] = to_cloud(on_first_slab(fc.field), frame, stamp)
        gaps.append(scenario.no_data_mask(role, fc))
        summary.update({f'{role}_valid_utc': cv.ns_to_utc(stamp).isoformat(),
                        f'{role}_slabs': len(fc.field.t),
                        f'{role}_grid': f'{len(fc.field.x)}x{len(fc.field.y)}',
                        f'{role}_variables': ', '.join(f'{k}={v}'
                                                       for k, v in fc.variables.items())})
    if p['land'] == 'builtin' and base is not None:
        mask = land_grid(chart, base, nm_to_m(p['coastline.station_spacing_nm']), gaps,
                         opened)
        stamp = min(cv.stamp_to_ns(m.header.stamp) for m in msgs.values())
        msgs['land_mask'] = cv.land_mask_to_grid(mask, frame, stamp)
        summary.update(land_grid=f'{len(mask.x)}x{len(mask.y)}',
                       land_cell_m=float(mask.x[1] - mask.x[0]),
                       land_cells=int(mask.land.sum()))
    return msgs, summary


class ForecastPublisher(Node):
    """Publish forecast files and the coastline on the planning frame (module docstring)."""

    def __init__(self, **kwargs):
        super().__init__('forecast_publisher', **kwargs)
        self._specs, p = prm.declare_checked(self, PARAMETERS, check_parameters)
        self._chart = make_chart(p)
        self._lock = threading.Lock()
        self._field_pubs = {}
        self._status = (DiagnosticStatus.WARN, 'reading the forecast files', {})
        self._loads = 0
        self._stop = threading.Event()
        self._wake = threading.Event()
        self._diag_pub = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.add_on_set_parameters_callback(self._on_set)
        self.add_post_set_parameters_callback(self._after_set)
        self.create_timer(p['diagnostics_period_s'], self.publish_diagnostics)
        self._worker = threading.Thread(target=self._loop, name='forecast', daemon=True)
        self._wake.set()
        self._worker.start()

    def _on_set(self, changed):
        p = prm.values(self, self._specs)
        for param in changed:
            if param.name in p:
                p[param.name] = param.value
        reason = check_parameters(p)
        return SetParametersResult(successful=not reason, reason=reason)

    def _after_set(self, changed):
        if any(param.name in _RELOAD for param in changed):
            self._wake.set()

    def _loop(self):
        while not self._stop.is_set():
            if not self._wake.wait(timeout=0.25):
                continue
            self._wake.clear()
            if not self._stop.is_set():
                self.load()

    def load(self):
        """Read the files and publish them; on a bad file report it and publish nothing."""
        p = prm.values(self, self._specs)
        began = time.monotonic()
        files = ', '.join(f'{k} {p[k]!r}' for k in ('waves.path', 'currents.path', 'wind.path')
                          if p[k])
        try:
            msgs, summary = read_all(p, self._chart)
        except (forecast.ForecastError, coastline.CoastlineError, ValueError, OSError) as err:
            self._refuse(str(err))
            return False
        except Exception as err:  # noqa: B902 - a file must never kill the node
            self._refuse(f'{files}: {type(err).__name__}: {str(err)[:200]}')
            return False
        if not msgs:
            self._set_status(DiagnosticStatus.WARN, 'no forecast file named (waves.path, '
                             'currents.path, wind.path)', {})
            return False
        for topic in ('wave_field', 'current_field', 'wind_field', 'land_mask'):
            if topic not in msgs:
                continue
            if topic not in self._field_pubs:
                kind = OccupancyGrid if topic == 'land_mask' else PointCloud2
                self._field_pubs[topic] = self.create_publisher(kind, topic, FIELD_QOS)
            self._field_pubs[topic].publish(msgs[topic])
        self._loads += 1
        summary.update(load_s=time.monotonic() - began, loads=self._loads,
                       waves_path=p['waves.path'], currents_path=p['currents.path'],
                       wind_path=p['wind.path'],
                       topics=', '.join(sorted(msgs)))
        self.get_logger().info(f'published {", ".join(sorted(msgs))} from {files} in '
                               f'{summary["load_s"]:.2f} s')
        self._set_status(DiagnosticStatus.OK, 'forecast published', summary)
        return True

    def _refuse(self, reason):
        reason = reason[:400]
        self.get_logger().error(f'forecast refused: {reason}')
        with self._lock:
            values = dict(self._status[2])
        values['error_msg'] = reason
        self._set_status(DiagnosticStatus.ERROR, reason, values)

    def _set_status(self, level, message, values):
        with self._lock:
            self._status = (level, message, values)
        self.publish_diagnostics()

    def diagnostic_status(self):
        """Return the DiagnosticStatus: OK (published), WARN (nothing yet) or ERROR (refused)."""
        with self._lock:
            level, message, values = self._status
            values = dict(values)
        values.setdefault('error_msg', '')
        if level != DiagnosticStatus.ERROR:
            values['error_msg'] = ''
        name = self.get_fully_qualified_name()   # two ships in two namespaces differ
        return cv.diagnostic_status(f'{name}: forecast', name, level, message, values)

    def publish_diagnostics(self):
        """Publish the status on /diagnostics."""
        if self._stop.is_set() or not self.context.ok():
            return
        msg = DiagnosticArray(status=[self.diagnostic_status()])
        msg.header.stamp = self.get_clock().now().to_msg()
        try:
            self._diag_pub.publish(msg)
        except Exception:  # noqa: B902 - the context may end during shutdown
            if self.context.ok():
                raise

    def shutdown(self):
        """Stop the reading thread (call before destroy_node)."""
        self._stop.set()
        self._wake.set()
        self._worker.join(timeout=5.0)


def main(args=None):
    """Run the forecast_publisher node until SIGINT or SIGTERM; exit 0 with no traceback."""
    dds_profile.use_shipped_profile()   # announced every 0.5 s: late joiners match at once
    return lifetime.run('forecast_publisher', ForecastPublisher, args,
                        stop=ForecastPublisher.shutdown)


if __name__ == '__main__':
    sys.exit(main())
