# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The ``route_planner`` node: fields and goals in, a minimum-time ``nav_msgs/Path`` out.

A thin layer (SPEC §6): messages become fields through
:mod:`ship_routing.ros.conversions`, :func:`ship_routing.ros.planning.plan`
solves Case 2 (waves and currents together, SPEC §3) and the route goes back
out as messages.  Inputs: ``wave_field``, ``current_field`` (PointCloud2),
``land_mask`` (OccupancyGrid), ``goal_pose``, ``start_pose`` (PoseStamped)
and the ``plan_route`` service (nav_msgs/srv/GetPlan).  Outputs:
``planned_path``, ``great_circle_path``, ``route_markers`` and
``/diagnostics``.

With a goal and a wave field present, every new field (or goal, or
parameter change) asks the planning thread for a replan; requests that
arrive while it solves are coalesced into one replan.  A service request is
solved in its own callback and its answer is also published.  A message that
cannot be used is refused with a log line and an ERROR diagnostic; the node
keeps its last good plan on ``planned_path`` (transient local).

Run: ``python -m ship_routing.ros.route_planner --ros-args --params-file
config/route_planner.yaml`` (or ``ros2 run ship_routing route_planner``).
"""

import math
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid
from nav_msgs.msg import Path
from nav_msgs.srv import GetPlan
from rcl_interfaces.msg import SetParametersResult
import rclpy
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import ExternalShutdownException
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from sensor_msgs.msg import PointCloud2
from ship_routing.geo import chart as charts
from ship_routing.ros import conversions as cv
from ship_routing.ros import params as prm
from ship_routing.ros import planning
from ship_routing.ros.errors import ErrorCode
from ship_routing.ros.errors import MessageError
from ship_routing.units import kn_to_ms
from ship_routing.units import m_to_nm
from ship_routing.units import nm_to_m
from ship_routing.units import s_to_h
from visualization_msgs.msg import MarkerArray

#: QoS of the latched inputs and outputs (SPEC §6): reliable, transient local, depth 1.
LATCHED_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: QoS of the pose inputs (SPEC §6): reliable, volatile, depth 10.
POSE_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)

#: The diagnostic values SPEC §6 documents, in order (more follow them).
DIAGNOSTIC_KEYS = ('travel_time_h', 'great_circle_time_h', 'time_saved_h', 'distance_nm',
                   'max_displacement_nm', 'sweeps', 'solve_ms', 'converged', 'error_code',
                   'error_msg')

#: Where each input topic's newest accepted message is kept.
_SLOTS = {'wave_field': '_waves', 'current_field': '_currents', 'land_mask': '_land'}

PARAMETERS = (
    prm.Spec('frame_id', 'map', 'Planning chart frame (REP-103/105): fields, poses and paths '
             'must carry it.', read_only=True),
    prm.Spec('chart.projection', 'lambert', "Chart of the frame: 'lambert' (SPEC §2.1 secant "
             'Lambert conformal: legs are timed over true distances, chart length / scale '
             "factor, and degrees true include the meridian convergence) or 'flat' (frame "
             'metres are true metres and y is north everywhere).',
             choices=('lambert', 'flat'), read_only=True),
    prm.Spec('chart.origin_lat_deg', 45.0, 'Latitude of the chart origin (deg).', -89.0, 89.0,
             read_only=True),
    prm.Spec('chart.origin_lon_deg', -35.0, 'Longitude of the chart origin (deg).',
             -180.0, 180.0, read_only=True),
    prm.Spec('chart.standard_parallels_deg', [30.0, 60.0], 'Standard parallels of the '
             'Lambert chart (deg).', read_only=True),
    prm.Spec('ship.model', 'continuous', 'Ship speed model (SPEC §2.1): continuous uses '
             'ship.continuous_kn_ft, james ship.james_kn_ft, constant ship.calm_speed_kn; '
             "eq11..eq13 are Hamilton's named coefficients.", choices=planning.SHIP_MODELS),
    prm.Spec('ship.continuous_kn_ft', [18.0, 0.30, 0.15], 'Continuous model '
             'V = c0 − (c1 + c2·cos(rel))·H: [c0 kn, c1 kn/ft, c2 kn/ft].'),
    prm.Spec('ship.james_kn_ft', [18.29, 0.529, 17.90, 0.276, 18.50, 0.168], "James' sectors: "
             '[head c0 kn, c1 kn/ft, beam c0, c1, following c0, c1].'),
    prm.Spec('ship.james_transition_deg', 0.0, "Width of the linear blend between James' "
             'sectors (deg).', 0.0, 45.0),
    prm.Spec('ship.calm_speed_kn', 18.0, "Speed of the 'constant' model (kn).", 0.1, 60.0),
    prm.Spec('solver.case', 2, "Hamilton's case: 1 = speed by position (judged along the "
             'chord), 2 = by position and heading (SPEC §2.1, §3).', 1, 2),
    prm.Spec('solver.method', 'fast', 'fast (default): the banded-Newton planner with its '
             'global first estimate, keeping the best of all its starts (great circle, '
             "Fales, lattice search, both sides); relaxation: Hamilton's relaxation from the "
             "great circle (and Fales' start), the thesis' reference.",
             choices=('fast', 'relaxation')),
    prm.Spec('solver.station_spacing_nm', 60.0, 'Longest leg D between stations (n mi).',
             0.1, 2000.0),
    prm.Spec('solver.tolerance_nm', 0.001, 'Converged when the largest change of a sweep '
             'is below this (n mi).', 1e-6, 100.0),
    prm.Spec('solver.max_sweeps', 3000, 'Sweep limit of each relaxation start.', 1, 1000000),
    prm.Spec('solver.use_fales', True, "With a current, also start from Fales' estimate of "
             'where to join or cross it (SPEC §2.2) and keep the faster route.'),
    prm.Spec('limits.max_significant_wave_height_m', 15.0, 'Hard limit: water with a higher '
             'significant wave height is not navigable (m).', 0.0, 100.0),
    prm.Spec('limits.min_speed_kn', 1.0, 'Hard limit: through-water speeds at or below this '
             'are not navigable (kn).', 0.0, 60.0),
    prm.Spec('departure_time', '', 'Departure: ISO 8601 UTC (2026-01-15T06:00:00Z), '
             "'now' (the node's clock) or empty (the valid time of the wave field)."),
    prm.Spec('replan_on_field', True, 'Replan when a new field, goal or parameter arrives '
             '(with a goal and a wave field present).'),
    prm.Spec('default_start_xy_m', [0.0, 0.0], 'Start (frame metres) used until a '
             'start_pose arrives.'),
    prm.Spec('land_mask.unknown_is_land', False, 'Treat unknown (-1) land_mask cells as land.'),
    prm.Spec('markers.label_every', 5, 'Label every n-th waypoint (and the last).', 1, 10000),
    prm.Spec('markers.scale_m', 20000.0, 'Line width and text height of the markers (m).',
             1.0, 1.0e7),
    prm.Spec('diagnostics_period_s', 1.0, 'Period of the /diagnostics status (s).', 0.05,
             60.0, read_only=True),
)


def check_parameters(p):
    """
    Return why the parameter values ``p`` (a dict) cannot be used, or '' if they can.

    Checks what the descriptors cannot: choices, array lengths, finite
    coefficients that make a ship, and a readable departure time.
    """
    specs = {spec.name: spec for spec in PARAMETERS}
    for name, value in p.items():
        reason = prm.refusal(specs[name], value)
        if reason:
            return reason
    for name in ('ship.continuous_kn_ft', 'ship.james_kn_ft', 'default_start_xy_m',
                 'chart.standard_parallels_deg'):
        values = list(p[name])
        if not all(math.isfinite(v) for v in values):
            return f'{name} must be finite, got {values}'
    if len(p['default_start_xy_m']) != 2:
        return f'default_start_xy_m must be [x, y], got {list(p["default_start_xy_m"])}'
    if len(p['chart.standard_parallels_deg']) != 2:
        return ('chart.standard_parallels_deg must be [lat1, lat2], got '
                f'{list(p["chart.standard_parallels_deg"])}')
    try:
        planning.make_ship(p['ship.model'], p['ship.continuous_kn_ft'], p['ship.james_kn_ft'],
                           p['ship.james_transition_deg'], p['ship.calm_speed_kn'])
        text = p['departure_time'].strip()
        if text not in ('', 'now'):
            cv.parse_utc(text)
    except ValueError as err:
        return str(err)
    return ''


class RoutePlanner(Node):
    """The route planner node (see the module docstring)."""

    def __init__(self, **kwargs):
        super().__init__('route_planner', **kwargs)
        self._specs = prm.declare(self, PARAMETERS)
        p = prm.values(self, self._specs)
        reason = check_parameters(p)
        if reason:
            raise ValueError(f'invalid parameters: {reason}')
        self.add_on_set_parameters_callback(self._on_set)
        self.add_post_set_parameters_callback(self._after_set)
        self._frame = p['frame_id']
        self._chart = None
        self._scale_cache = (None, None)
        if p['chart.projection'] == 'lambert':
            lat1, lat2 = p['chart.standard_parallels_deg']
            self._chart = charts.LambertChart(p['chart.origin_lat_deg'],
                                              p['chart.origin_lon_deg'], lat1, lat2)

        self._lock = threading.Lock()        # guards the inputs and the status below
        self._solve_lock = threading.Lock()  # one solve at a time
        self._waves = None                   # (WaveField, stamp_ns, receipt monotonic s)
        self._currents = None                # (CurrentField, stamp_ns, receipt)
        self._land = None                    # (LandMask, stamp_ns, receipt)
        self._goal_xy = None
        self._start_xy = tuple(p['default_start_xy_m'])
        self._newest_input = 0.0             # receipt of the newest accepted input
        self._plan_inputs = -1.0             # receipt of the newest input of the last plan
        self._values = {key: math.nan for key in DIAGNOSTIC_KEYS}
        self._values.update(sweeps=0, converged=False)
        self._plan = None
        self._error = (ErrorCode.NONE, '', '')  # code, reason, source
        self._warning = ''
        self._decode_ms = {}                 # source -> ms to decode its newest message

        inputs = MutuallyExclusiveCallbackGroup()
        self._path_pub = self.create_publisher(Path, 'planned_path', LATCHED_QOS)
        self._gc_pub = self.create_publisher(Path, 'great_circle_path', LATCHED_QOS)
        self._marker_pub = self.create_publisher(MarkerArray, 'route_markers', LATCHED_QOS)
        self._diag_pub = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.create_subscription(PointCloud2, 'wave_field', self._on_wave_field, LATCHED_QOS,
                                 callback_group=inputs)
        self.create_subscription(PointCloud2, 'current_field', self._on_current_field,
                                 LATCHED_QOS, callback_group=inputs)
        self.create_subscription(OccupancyGrid, 'land_mask', self._on_land_mask, LATCHED_QOS,
                                 callback_group=inputs)
        self.create_subscription(PoseStamped, 'goal_pose', self._on_goal, POSE_QOS,
                                 callback_group=inputs)
        self.create_subscription(PoseStamped, 'start_pose', self._on_start, POSE_QOS,
                                 callback_group=inputs)
        self.create_service(GetPlan, 'plan_route', self._on_plan_route,
                            callback_group=ReentrantCallbackGroup())
        self.create_timer(p['diagnostics_period_s'], self.publish_diagnostics,
                          callback_group=MutuallyExclusiveCallbackGroup())

        self._wake = threading.Event()
        self._stop = threading.Event()
        self._worker = threading.Thread(target=self._replan_loop, name='replan', daemon=True)
        self._worker.start()
        self.get_logger().info(f'planning in frame {self._frame!r}; waiting for wave_field')

    # --- parameters ---------------------------------------------------------

    def _on_set(self, changed):
        p = prm.values(self, self._specs)
        for param in changed:
            if param.name in p:
                p[param.name] = param.value
        reason = check_parameters(p)
        if reason:
            self.get_logger().warning(f'parameter change refused: {reason}')
        return SetParametersResult(successful=not reason, reason=reason)

    def _after_set(self, changed):
        self._request_replan()

    def _settings(self):
        p = prm.values(self, self._specs)
        ship = planning.make_ship(p['ship.model'], p['ship.continuous_kn_ft'],
                                  p['ship.james_kn_ft'], p['ship.james_transition_deg'],
                                  p['ship.calm_speed_kn'])
        settings = planning.Settings(
            case=p['solver.case'], spacing_m=nm_to_m(p['solver.station_spacing_nm']),
            tol_m=nm_to_m(p['solver.tolerance_nm']), max_sweeps=p['solver.max_sweeps'],
            max_hs_m=p['limits.max_significant_wave_height_m'],
            min_speed_ms=kn_to_ms(p['limits.min_speed_kn']), use_fales=p['solver.use_fales'],
            method=p['solver.method'])
        return ship, settings, p

    # --- inputs -------------------------------------------------------------

    def _refuse(self, err, source):
        """Log and report a refused message or request; the last good plan stays."""
        code = getattr(err, 'code', ErrorCode.UNKNOWN)
        self.get_logger().error(f'{source} refused ({int(code)} {code.name}): {err}')
        with self._lock:
            self._error = (code, str(err), source)
            self._values.update(error_code=int(code), error_msg=str(err))
        self.publish_diagnostics()

    def _accept(self, source):
        """Clear an error that the last message on ``source`` caused."""
        with self._lock:
            if self._error[2] == source:
                self._error = (ErrorCode.NONE, '', '')
                self._values.update(error_code=0, error_msg='')

    def _on_field(self, msg, source, decode):
        receipt = time.monotonic()
        try:
            field, stamp = decode(msg)
            decode_ms = (time.monotonic() - receipt) * 1e3
        except MessageError as err:
            self._refuse(err, source)
            return
        except Exception as err:  # noqa: B902 - a message must never kill the node
            self._refuse(MessageError(ErrorCode.UNKNOWN, f'{source}: {err!r}'), source)
            return
        with self._lock:
            setattr(self, _SLOTS[source], (field, stamp, receipt))
            self._newest_input = receipt
            self._decode_ms[source] = decode_ms
        self._accept(source)
        self._request_replan()

    def _on_wave_field(self, msg):
        self._on_field(msg, 'wave_field', lambda m: cv.cloud_to_wave_field(m, self._frame))

    def _on_current_field(self, msg):
        self._on_field(msg, 'current_field',
                       lambda m: cv.cloud_to_current_field(m, self._frame))

    def _on_land_mask(self, msg):
        unknown = self.get_parameter('land_mask.unknown_is_land').value
        self._on_field(msg, 'land_mask',
                       lambda m: cv.grid_to_land_mask(m, self._frame, unknown))

    def _on_goal(self, msg):
        try:
            goal = cv.pose_xy(msg, self._frame, 'goal_pose')
        except MessageError as err:
            self._refuse(err, 'goal_pose')
            return
        with self._lock:
            self._goal_xy = goal
            self._newest_input = time.monotonic()
        self._accept('goal_pose')
        self._request_replan()

    def _on_start(self, msg):
        try:
            start = cv.pose_xy(msg, self._frame, 'start_pose')
        except MessageError as err:
            self._refuse(err, 'start_pose')
            return
        with self._lock:
            self._start_xy = start
        self._accept('start_pose')

    def _on_plan_route(self, request, response):
        try:
            start = cv.pose_xy(request.start, self._frame, 'plan_route start')
            goal = cv.pose_xy(request.goal, self._frame, 'plan_route goal')
        except MessageError as err:
            self._refuse(err, 'plan_route')
            response.plan = self._empty_path()
            return response
        path = self.plan_now('plan_route', start, goal)
        response.plan = self._empty_path() if path is None else path
        return response

    # --- planning -----------------------------------------------------------

    def _request_replan(self):
        if self.get_parameter('replan_on_field').value:
            self._wake.set()

    def _replan_loop(self):
        while not self._stop.is_set():
            if not self._wake.wait(timeout=0.25):
                continue
            self._wake.clear()
            with self._lock:
                ready = self._waves is not None and self._goal_xy is not None
            if ready:
                self.plan_now('replan')

    def _chart_scale(self, wave_field):
        """Return the chart's scale factor over ``wave_field`` (computed once per field)."""
        if self._scale_cache[0] is not wave_field:
            self._scale_cache = (wave_field, planning.chart_scale_for(self._chart, wave_field))
        return self._scale_cache[1]

    def _empty_path(self):
        path = Path()
        path.header.frame_id = self._frame
        path.header.stamp = self.get_clock().now().to_msg()
        return path

    def _departure_ns(self, text, wave_stamp_ns):
        text = text.strip()
        if text == '':
            return wave_stamp_ns
        if text == 'now':
            return self.get_clock().now().nanoseconds
        return cv.parse_utc(text)

    def _true_heading(self):
        chart = self._chart
        if chart is None:
            return None

        def true_deg(yaw, x, y):
            lat, lon = chart.to_geographic(x, y)
            return chart.yaw_to_true_deg(yaw, lat, lon)
        return true_deg

    def plan_now(self, source, start_xy=None, goal_xy=None):
        """
        Plan with the newest inputs, publish and return the path (None if it failed).

        ``start_xy``/``goal_xy`` (a service request) replace the active ones
        when the plan succeeds.  Never raises: failures are refused with the
        error code of SPEC §6.
        """
        with self._solve_lock:
            self._wake.clear()
            with self._lock:
                waves, currents, land = self._waves, self._currents, self._land
                start = self._start_xy if start_xy is None else start_xy
                goal = self._goal_xy if goal_xy is None else goal_xy
                newest = self._newest_input
            try:
                if waves is None:
                    raise MessageError(ErrorCode.NO_WAVE_FIELD, 'no wave_field received yet')
                ship, settings, p = self._settings()
                wave_field, wave_stamp, _ = waves
                departure_ns = self._departure_ns(p['departure_time'], wave_stamp)
                current_field = None
                if currents is not None:
                    current_field = planning.shift_times(currents[0],
                                                         (currents[1] - wave_stamp) * 1e-9)
                result = planning.plan(ship, wave_field, start, goal, settings,
                                       currents=current_field,
                                       land=None if land is None else land[0],
                                       departure_time_s=(departure_ns - wave_stamp) * 1e-9,
                                       chart_scale=self._chart_scale(wave_field))
                route = result.route
                path = cv.route_to_path(route, self._frame, departure_ns)
                gc_xy, gc_eta, gc_heading = planning.great_circle_arrays(result.great_circle)
                gc_path = cv.arrays_to_path(gc_xy, gc_eta, gc_heading, self._frame,
                                            departure_ns)
                markers = cv.route_markers(path, p['markers.label_every'],
                                           scale_m=p['markers.scale_m'],
                                           true_heading=self._true_heading())
            except MessageError as err:
                self._refuse(err, source)
                return None
            except Exception as err:  # noqa: B902 - the node must keep running
                self._refuse(MessageError(ErrorCode.UNKNOWN, f'planning failed: {err!r}'),
                             source)
                return None
            self._path_pub.publish(path)
            self._gc_pub.publish(gc_path)
            self._marker_pub.publish(markers)
            published = time.monotonic()
            latency = (published - waves[2]) * 1e3 if source == 'replan' else math.nan
            values = {
                'travel_time_h': s_to_h(route.travel_time_s),
                'great_circle_time_h': s_to_h(route.great_circle_time_s),
                'time_saved_h': s_to_h(route.great_circle_time_s - route.travel_time_s),
                'distance_nm': m_to_nm(route.distance_m),
                'max_displacement_nm': m_to_nm(route.max_displacement_m),
                'sweeps': int(route.sweeps),
                'solve_ms': result.solve_s * 1e3,
                'converged': bool(route.converged),
                'error_code': 0,
                'error_msg': '',
                'start_estimate': result.start,
                'fales_time_h': s_to_h(result.fales_time_s),
                'fales_note': result.fales_note,
                'field_to_path_ms': latency,
                'departure_utc': cv.ns_to_utc(departure_ns).isoformat(),
                'waypoints': len(path.poses),
                'solver_message': route.message,
            }
            warning = ''
            if not route.converged:
                warning = 'solver did not converge: ' + route.message
            elif result.held_forecast:
                warning = 'the voyage outlasts the forecast: its last slab was held'
            with self._lock:
                self._values = values
                self._plan = path
                self._plan_inputs = newest
                self._error = (ErrorCode.NONE, '', '')
                self._warning = warning
                if start_xy is not None:
                    self._start_xy, self._goal_xy = start_xy, goal_xy
            self.get_logger().info(
                f'{source}: {len(path.poses)} waypoints, {values["travel_time_h"]:.2f} h '
                f'(great circle {values["great_circle_time_h"]:.2f} h), {route.sweeps} sweeps '
                f'in {values["solve_ms"]:.0f} ms from the {result.start} start')
            self.publish_diagnostics()
            return path

    # --- diagnostics ----------------------------------------------------------

    def diagnostic_status(self):
        """Return the DiagnosticStatus of SPEC §6: OK, WARN or ERROR with the values."""
        with self._lock:
            values = dict(self._values)
            code, reason, source = self._error
            stale = self._plan is not None and self._newest_input > self._plan_inputs
            plan, warning = self._plan, self._warning
            waves, goal = self._waves, self._goal_xy
            inputs = {'has_wave_field': waves is not None,
                      'has_current_field': self._currents is not None,
                      'has_land_mask': self._land is not None,
                      'wave_decode_ms': self._decode_ms.get('wave_field', math.nan)}
        values.update(error_code=int(code), error_msg=reason, **inputs)
        if code != ErrorCode.NONE:
            level = DiagnosticStatus.ERROR
            message = reason if reason.startswith(source) else f'{source}: {reason}'
        elif plan is None:
            level = DiagnosticStatus.WARN
            message = ('waiting for wave_field' if waves is None
                       else 'waiting for a goal (goal_pose or plan_route)' if goal is None
                       else 'planning')
        elif warning:
            level, message = DiagnosticStatus.WARN, warning
        elif stale:
            level, message = DiagnosticStatus.WARN, 'plan older than the newest input'
        else:
            level, message = DiagnosticStatus.OK, 'route planned'
        name = self.get_name()
        return cv.diagnostic_status(f'{name}: route', name, level, message, values)

    def publish_diagnostics(self):
        """Publish the status on /diagnostics."""
        msg = DiagnosticArray(status=[self.diagnostic_status()])
        msg.header.stamp = self.get_clock().now().to_msg()
        self._diag_pub.publish(msg)

    def shutdown(self):
        """Stop the planning thread (call before destroy_node)."""
        self._stop.set()
        self._wake.set()
        self._worker.join(timeout=5.0)


def main(args=None):
    """Run the route_planner node on a multi-threaded executor until interrupted."""
    rclpy.init(args=args)
    node = None
    executor = MultiThreadedExecutor(num_threads=4)
    try:
        node = RoutePlanner()
        executor.add_node(node)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        executor.shutdown(timeout_sec=1.0)
        if node is not None:
            node.shutdown()
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
