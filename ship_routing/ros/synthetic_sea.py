# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The ``synthetic_sea`` node: Hamilton's benchmark sea and analytic currents as fields.

Publishes the SPEC §5 sea (:class:`ship_routing.sea.hamilton_sea.HamiltonSea`) on
``wave_field`` and, optionally, a uniform, linear-shear or Fales-style band
current (:mod:`ship_routing.sea.fields`) on ``current_field`` and, optionally, a
uniform 10 m wind on ``wind_field`` (``x y t u v``, issue #20), sampled on one
regular chart grid in the planning frame (SPEC §6 layout), with one or more
forecast slabs.  All topics are reliable and transient local, so a planner
that starts later still gets the last fields; ``publish_rate_hz = 0``
publishes once (and again whenever a parameter changes).

Run: ``python -m ship_routing.ros.synthetic_sea --ros-args --params-file
config/synthetic_sea.yaml`` (or ``ros2 run ship_routing synthetic_sea``).
"""

import sys
import time

import numpy as np
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from sensor_msgs.msg import PointCloud2
from ship_routing.ros import conversions as cv
from ship_routing.ros import dds_profile
from ship_routing.ros import lifetime
from ship_routing.ros import params as prm
from ship_routing.sea import fields
from ship_routing.sea import hamilton_sea
from ship_routing.units import h_to_s
from ship_routing.units import kn_to_ms
from ship_routing.units import nm_to_m
from ship_routing.units import true_deg_to_yaw

#: QoS of the field topics (SPEC §6): reliable, transient local, depth 1.
FIELD_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.TRANSIENT_LOCAL)

CURRENT_TYPES = ('none', 'uniform', 'shear', 'band')
WIND_TYPES = ('none', 'uniform')

PARAMETERS = (
    prm.Spec('frame_id', 'map', 'Planning chart frame of the published fields.',
             read_only=True),
    prm.Spec('valid_time', '', 'Valid time of the first slab (header.stamp), ISO 8601 UTC '
             'such as 2026-01-15T00:00:00Z; empty = the clock at start-up.'),
    prm.Spec('publish_rate_hz', 0.0, 'Republish rate; 0 = publish once (transient local) '
             'and again after every parameter change.', 0.0, 10.0, read_only=True),
    prm.Spec('sea.hmax_ft', 20.0, 'Hamilton sea: largest wave height Hmax (ft), SPEC §5.',
             0.0, 60.0),
    prm.Spec('sea.w1_nm', 1200.0, 'Hamilton sea: x where the central region begins (n mi).',
             -1.0e5, 1.0e5),
    prm.Spec('sea.w2_nm', 3600.0, 'Hamilton sea: x where the central region ends (n mi).',
             -1.0e5, 1.0e5),
    prm.Spec('sea.w3_nm', -1.0, 'Hamilton sea: y of the circulation segment (n mi).',
             -1.0e5, 1.0e5),
    prm.Spec('sea.decay_x_ft_per_nm', 0.03, 'Hamilton sea: decay of H outside the central '
             'region (ft per n mi).', 0.0, 10.0),
    prm.Spec('sea.decay_y_ft_per_nm', 0.06, 'Hamilton sea: decay of H away from y = W3 '
             '(ft per n mi).', 0.0, 10.0),
    prm.Spec('sea.transition_nm', 2.0, 'Hamilton sea: width of the head/following '
             'transition band centred on y = W3 (n mi).', 0.0, 1000.0),
    prm.Spec('sea.rotation_deg', 0.0, 'Hamilton sea: rotation of the pattern about the '
             'origin (deg, counter-clockwise).', -360.0, 360.0),
    prm.Spec('grid.x_min_nm', 0.0, 'First cell centre in x (n mi).', -1.0e5, 1.0e5),
    prm.Spec('grid.x_max_nm', 4800.0, 'Last cell centre in x (n mi).', -1.0e5, 1.0e5),
    prm.Spec('grid.y_min_nm', -1200.0, 'First cell centre in y (n mi).', -1.0e5, 1.0e5),
    prm.Spec('grid.y_max_nm', 1200.0, 'Last cell centre in y (n mi).', -1.0e5, 1.0e5),
    prm.Spec('grid.nx', 81, 'Cells along x (evenly spaced from x_min to x_max).', 2, 5000),
    prm.Spec('grid.ny', 41, 'Cells along y (evenly spaced from y_min to y_max).', 2, 5000),
    prm.Spec('forecast.slabs', 1, 'Forecast slabs (nt) in each message.', 1, 100),
    prm.Spec('forecast.interval_h', 6.0, 'Time between slabs (h).', 0.01, 240.0),
    prm.Spec('forecast.hmax_step_ft', 0.0, 'Change of Hmax from one slab to the next (ft); '
             'a slab never goes below 0.', -60.0, 60.0),
    prm.Spec('current.type', 'none', 'Current to publish on current_field (none: nothing).',
             choices=CURRENT_TYPES),
    prm.Spec('current.u_kn', 0.0, 'Uniform current toward +x (kn).', -20.0, 20.0),
    prm.Spec('current.v_kn', 0.0, 'Uniform current toward +y (kn).', -20.0, 20.0),
    prm.Spec('current.shear_kn_per_nm', 0.0, 'Shear current: du/dy (kn per n mi), '
             'u = u0 + shear·(y − y0), v = 0.', -1.0, 1.0),
    prm.Spec('current.y0_nm', 0.0, 'Shear current: y where u = u0 (n mi).', -1.0e5, 1.0e5),
    prm.Spec('current.u0_kn', 0.0, 'Shear current: u at y0 (kn).', -20.0, 20.0),
    prm.Spec('current.drift_kn', 2.0, 'Band current: drift on the axis (kn; negative = '
             'against the axis direction).', -20.0, 20.0),
    prm.Spec('current.half_width_nm', 200.0, 'Band current: half width (n mi).', 0.1, 1.0e5),
    prm.Spec('current.axis_x_nm', 0.0, 'Band current: a point of the axis, x (n mi).',
             -1.0e5, 1.0e5),
    prm.Spec('current.axis_y_nm', 300.0, 'Band current: a point of the axis, y (n mi).',
             -1.0e5, 1.0e5),
    prm.Spec('current.axis_true_deg', 90.0, 'Band current: direction the water flows along '
             'the axis (degrees true; 90 = east).', 0.0, 360.0),
    prm.Spec('current.profile', 'triangular', 'Band current: profile across the band.',
             choices=('triangular', 'uniform')),
    prm.Spec('wind.type', 'none', 'Wind to publish on wind_field (none: nothing; uniform: '
             'wind.speed_kn from wind.from_true_deg everywhere).', choices=WIND_TYPES),
    prm.Spec('wind.speed_kn', 0.0, 'Uniform wind: true wind speed at 10 m (kn).', 0.0, 200.0),
    prm.Spec('wind.from_true_deg', 90.0, 'Uniform wind: direction the wind comes FROM '
             '(degrees true, on the frame whose y axis is north; 90 = from the east).',
             0.0, 360.0),
)


def grid_axes(p):
    """Return the cell-centre axes ``(x, y)`` in metres of parameter dict ``p``."""
    x = np.linspace(nm_to_m(p['grid.x_min_nm']), nm_to_m(p['grid.x_max_nm']), p['grid.nx'])
    y = np.linspace(nm_to_m(p['grid.y_min_nm']), nm_to_m(p['grid.y_max_nm']), p['grid.ny'])
    if not (x[1] > x[0] and y[1] > y[0]):
        raise ValueError(f'grid.x_max_nm/grid.y_max_nm must exceed the minimum, got '
                         f'x [{p["grid.x_min_nm"]}, {p["grid.x_max_nm"]}], '
                         f'y [{p["grid.y_min_nm"]}, {p["grid.y_max_nm"]}] n mi')
    return x, y


def analytic_current(p):
    """Return the analytic current of parameter dict ``p``, or None for 'none'."""
    kind = p['current.type']
    if kind == 'none':
        return None
    if kind == 'uniform':
        return fields.UniformCurrent(kn_to_ms(p['current.u_kn']), kn_to_ms(p['current.v_kn']))
    if kind == 'shear':
        return fields.ShearCurrent(kn_to_ms(p['current.shear_kn_per_nm']) / nm_to_m(1.0),
                                   y0_m=nm_to_m(p['current.y0_nm']),
                                   u0_ms=kn_to_ms(p['current.u0_kn']))
    if kind == 'band':
        return fields.BandCurrent(kn_to_ms(p['current.drift_kn']),
                                  nm_to_m(p['current.half_width_nm']),
                                  axis_xy=(nm_to_m(p['current.axis_x_nm']),
                                           nm_to_m(p['current.axis_y_nm'])),
                                  axis_yaw=true_deg_to_yaw(p['current.axis_true_deg']),
                                  profile=p['current.profile'])
    raise ValueError(f'current.type must be one of {list(CURRENT_TYPES)}, got {kind!r}')


def build_wind(p, nt=None):
    """
    Return the :class:`~ship_routing.sea.fields.WindField` of parameter dict ``p``, or None.

    ``wind.type`` uniform: ``wind.speed_kn`` from ``wind.from_true_deg``, so the
    air moves toward the yaw of ``from + 180°`` (frame axes); steady over the
    ``forecast.slabs`` slabs of the waves.
    """
    if p['wind.type'] == 'none':
        return None
    if p['wind.type'] != 'uniform':
        raise ValueError(f'wind.type must be one of {list(WIND_TYPES)}, got {p["wind.type"]!r}')
    x, y = grid_axes(p)
    nt = int(p['forecast.slabs']) if nt is None else nt
    t = np.arange(nt) * h_to_s(p['forecast.interval_h'])
    toward = true_deg_to_yaw(p['wind.from_true_deg'] + 180.0)
    speed = kn_to_ms(p['wind.speed_kn'])
    shape = (nt, y.size, x.size)
    return fields.WindField(x, y, np.full(shape, speed * np.cos(toward)),
                            np.full(shape, speed * np.sin(toward)), t=t)


def hamilton(p, hmax_ft):
    """Return the :class:`~ship_routing.sea.hamilton_sea.HamiltonSea` of parameter dict ``p``."""
    return hamilton_sea.HamiltonSea(hmax_ft, w1_nm=p['sea.w1_nm'], w2_nm=p['sea.w2_nm'],
                                    w3_nm=p['sea.w3_nm'],
                                    decay_x_ft_per_nm=p['sea.decay_x_ft_per_nm'],
                                    decay_y_ft_per_nm=p['sea.decay_y_ft_per_nm'],
                                    rotation_deg=p['sea.rotation_deg'],
                                    transition_nm=p['sea.transition_nm'])


def build_fields(p):
    """
    Return ``(WaveField, CurrentField or None)`` of parameter dict ``p``.

    Slab k has Hmax = ``sea.hmax_ft + k·forecast.hmax_step_ft`` (at least 0)
    at ``t = k·forecast.interval_h``; the current is steady (repeated).
    """
    x, y = grid_axes(p)
    nt = int(p['forecast.slabs'])
    t = np.arange(nt) * h_to_s(p['forecast.interval_h'])
    slabs = []
    for k in range(nt):
        hmax = max(0.0, p['sea.hmax_ft'] + k * p['forecast.hmax_step_ft'])
        slabs.append(hamilton(p, hmax).to_wave_field(x, y))
    tp = None if slabs[0].tp is None else np.concatenate([s.tp for s in slabs])
    waves = fields.WaveField(x, y, np.concatenate([s.hs for s in slabs]),
                             np.concatenate([s.dir_x for s in slabs]),
                             np.concatenate([s.dir_y for s in slabs]), tp=tp, t=t)
    current = analytic_current(p)
    if current is None:
        return waves, None
    one = current.to_current_field(x, y)
    currents = fields.CurrentField(x, y, np.repeat(one.u, nt, axis=0),
                                   np.repeat(one.v, nt, axis=0), t=t)
    return waves, currents


def valid_time_ns(text, now_ns):
    """Return the valid time (ns since the epoch) of ``valid_time``; '' = ``now_ns``."""
    return now_ns if not str(text).strip() else cv.parse_utc(text)


class SyntheticSea(Node):
    """Publish the benchmark sea and a current on ``wave_field`` / ``current_field``."""

    def __init__(self, **kwargs):
        super().__init__('synthetic_sea', **kwargs)
        self._specs = prm.declare(self, PARAMETERS)
        self._start_ns = self.get_clock().now().nanoseconds
        self._wave_pub = self.create_publisher(PointCloud2, 'wave_field', FIELD_QOS)
        # Created with the first current: a planner waits for a latched field whose
        # publisher exists, so none is offered without a current.
        self._current_pub = None
        self._wind_pub = None                # (likewise for the wind)
        self._messages = self._build(prm.values(self, self._specs))
        self.add_on_set_parameters_callback(self._on_set)
        self.add_post_set_parameters_callback(self._after_set)
        self.publish()
        rate = self.get_parameter('publish_rate_hz').value
        if rate > 0.0:
            self.create_timer(1.0 / rate, self.publish)

    def _build(self, p):
        began = time.perf_counter()
        waves, currents = build_fields(p)
        wind = build_wind(p)
        stamp = valid_time_ns(p['valid_time'], self._start_ns)
        frame = p['frame_id']
        msgs = (cv.wave_field_to_cloud(waves, frame, stamp),
                None if currents is None else cv.current_field_to_cloud(currents, frame, stamp),
                None if wind is None else cv.wind_field_to_cloud(wind, frame, stamp))
        self.get_logger().info(
            f'sea Hmax {p["sea.hmax_ft"]} ft on {waves.shape[2]}x{waves.shape[1]} cells, '
            f'{waves.shape[0]} slab(s), current {p["current.type"]}, wind {p["wind.type"]} '
            f'({time.perf_counter() - began:.2f} s)')
        return msgs

    def _on_set(self, changed):
        p = prm.values(self, self._specs)
        for param in changed:
            spec = self._specs.get(param.name)
            if spec is None:
                continue
            reason = prm.refusal(spec, param.value)
            if reason:
                return SetParametersResult(successful=False, reason=reason)
            p[param.name] = param.value
        try:
            valid_time_ns(p['valid_time'], 0)
            x, y = grid_axes(p)
            hamilton(p, p['sea.hmax_ft'])
            analytic_current(p)
            build_wind(p, nt=1)
            if x.size * y.size * p['forecast.slabs'] > 50_000_000:
                raise ValueError('grid.nx*grid.ny*forecast.slabs must be <= 5e7 points')
        except ValueError as err:
            return SetParametersResult(successful=False, reason=str(err))
        return SetParametersResult(successful=True)

    def _after_set(self, changed):
        try:
            self._messages = self._build(prm.values(self, self._specs))
        except ValueError as err:
            self.get_logger().error(f'cannot build the sea: {err}')
            return
        self.publish()

    def publish(self):
        """Publish the wave field and, when there are, the current and wind fields."""
        waves, currents, wind = self._messages
        self._wave_pub.publish(waves)
        if currents is not None:
            if self._current_pub is None:
                self._current_pub = self.create_publisher(PointCloud2, 'current_field',
                                                          FIELD_QOS)
            self._current_pub.publish(currents)
        if wind is not None:
            if self._wind_pub is None:
                self._wind_pub = self.create_publisher(PointCloud2, 'wind_field', FIELD_QOS)
            self._wind_pub.publish(wind)


def main(args=None):
    """Run the synthetic_sea node until SIGINT or SIGTERM; exit 0 with no traceback."""
    dds_profile.use_shipped_profile()   # announced every 0.5 s: late joiners match at once
    return lifetime.run('synthetic_sea', SyntheticSea, args)


if __name__ == '__main__':
    sys.exit(main())
