# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
route_planner underway: the ship's fix in, steering out, replans on the planning thread.

Issue #19 items 1 and 3 (SPEC §10).  :class:`UnderwayLink` is owned by the
``route_planner`` node; it holds the ``fix`` (sensor_msgs/NavSatFix) and
``odom`` (nav_msgs/Odometry, planning frame) subscriptions, the
``heading_to_steer`` (std_msgs/Float64, REP-103 chart yaw) and
``next_waypoint`` (geometry_msgs/PoseStamped stamped with its ETA)
publishers and the solver's :class:`~ship_routing.solve.underway.Underway`.

* **Time.** A fix's header stamp (the node's clock when it is zero; sim time
  when ``use_sim_time``) is the ship's time; on the solver's clock it is
  ``t = stamp − epoch`` in seconds, the epoch being the wave field stamp of
  the voyage's first plan (a newer forecast is shifted onto it).
* **At a fix** (subscription thread, cheap): steer on the current route
  (:meth:`Underway.steer`), publish the heading, the next waypoint, the
  remaining route on ``planned_path`` (stamps from the fix) and the
  diagnostics, and check the replan triggers (:meth:`Underway.reasons`);
  when some hold, the node's planning thread is woken.
* **On the planning thread** (:meth:`step`): the first fix is planned from
  (``Planner.plan``) and the voyage begins; a triggered replan runs
  :meth:`Underway.replan` on a copy of the voyage, adopted when it is done
  (fixes keep being steered meanwhile).  Each is bounded by
  ``solver.timeout_s`` (and stops when the node does): a first plan that
  runs out is refused 207 TIMEOUT, a replan keeps the route.  A new goal,
  ship or solver parameter, or land mask starts a fresh voyage from the
  latest fix; a new wave or current field is a new forecast (its id bumped).
* **Arrival**: once the ship's along-track projection passes the goal the
  voyage is over: ``arrived`` (std_msgs/Bool, latched) turns True, the
  heading holds the last leg's course (it never turns back to the goal,
  which would circle it) and nothing is replanned; a fresh voyage (a new
  goal) turns it False again.
* **Headings true** (diagnostics ``heading_to_steer_true_deg``): the chart
  yaw as a navigator's true heading at the ship, with the chart's meridian
  convergence γ there (:meth:`~ship_routing.geo.chart.LambertChart.yaw_to_true_deg`:
  (90° − yaw + γ) mod 360°); on the flat chart (90° − yaw) mod 360°.
* **The odometry's twist** is not used to steer or to time: the ship's state
  is its position and time (SPEC §10), the remaining route is timed by the
  forecast's speed made good (SPEC §3.1), and a measured velocity mixes the
  forecast's error with the ship's own (yaw, speed loss).  It is reported
  (``observed_sog_kn``, the speed over ground it holds) beside the
  forecast's ``planned_sog_kn`` on the course steered, for the stack to
  judge the forecast.

A bad fix is refused with its topic and value (log and diagnostics); the
voyage and its last steering stay.
"""

import copy
import math
import threading

import numpy as np

from ship_routing.ros import conversions as cv
from ship_routing.ros import params as prm
from ship_routing.ros import planning
from ship_routing.ros.errors import ErrorCode
from ship_routing.ros.errors import MessageError
from ship_routing.solve import underway as uw
from ship_routing.solve.errors import PlanningError
from ship_routing.solve.planner import PlanCancelled
from ship_routing.units import m_to_nm
from ship_routing.units import ms_to_kn
from ship_routing.units import s_to_h
from ship_routing.units import yaw_to_true_deg

#: The ``underway.*`` parameters (the solver's UnderwaySettings.nautical).
PARAMETERS = (
    prm.Spec('underway.replan_period_h', 6.0, 'Replan underway after this much voyage time '
             'since the last replan (h).', 0.01, 10000.0),
    prm.Spec('underway.max_cross_track_nm', 10.0, 'Replan when the cross-track error exceeds '
             'this (n mi).', 0.001, 10000.0),
    prm.Spec('underway.max_eta_drift_min', 60.0, 'Replan when the ETA at the goal as sailed '
             'from the fix drifts by more than this from the last plan (min).', 0.01, 1.0e6),
    prm.Spec('underway.min_gain_min', 15.0, 'A replanned route replaces the current one only '
             'if faster by more than this (min; hysteresis).', 0.0, 1.0e6),
    prm.Spec('underway.min_interval_min', 60.0, 'Least time between two replans for a '
             'lasting condition: cross-track, ETA drift, not navigable (min).', 0.01, 1.0e6),
)

#: The diagnostic values the link adds to the node's status.
DIAGNOSTIC_KEYS = ('cross_track_error_nm', 'distance_to_go_nm', 'time_to_go_h', 'eta_goal',
                   'heading_to_steer_true_deg', 'planned_sog_kn', 'observed_sog_kn',
                   'arrived', 'last_replan_reason', 'replan_switched', 'replans',
                   'fix_source', 'fix_stamp_ns')

#: The solver parameters whose change starts a fresh voyage from the latest fix.
_VOYAGE_PREFIXES = ('ship.', 'solver.', 'limits.')


def settings_from(p):
    """Return the :class:`~ship_routing.solve.underway.UnderwaySettings` of parameters ``p``."""
    return uw.UnderwaySettings.nautical(
        replan_period_h=p['underway.replan_period_h'],
        max_cross_track_nm=p['underway.max_cross_track_nm'],
        max_eta_drift_min=p['underway.max_eta_drift_min'],
        min_gain_min=p['underway.min_gain_min'],
        min_interval_min=p['underway.min_interval_min'])


def odom_xy(msg, frame_id):
    """Return the chart (x, y) of a nav_msgs/Odometry (its pose, in the planning frame)."""
    if msg.header.frame_id != frame_id:
        raise MessageError(ErrorCode.FRAME_MISMATCH, f'odom: header.frame_id must be '
                           f'{frame_id!r}, got {msg.header.frame_id!r}')
    p = msg.pose.pose.position
    if not (math.isfinite(p.x) and math.isfinite(p.y)):
        raise MessageError(ErrorCode.INVALID_POSE, f'odom: position must be finite, got '
                           f'({cv.num(p.x)}, {cv.num(p.y)})')
    return float(p.x), float(p.y)


def fix_time_s(stamp_ns, epoch_ns):
    """Return a fix's time on the solver's clock: ``(stamp − epoch)`` in s."""
    return (int(stamp_ns) - int(epoch_ns)) * 1e-9


def remaining_path(st, t, stamp_ns, frame_id):
    """
    Return the remaining route from the ship as a nav_msgs/Path stamped from the fix.

    ``header.stamp`` the fix, each pose's stamp its ETA (``stamp + eta − t``),
    the orientation the heading to steer on the leg leaving it.
    """
    eta = np.asarray(st.remaining_eta_s, dtype=float) - float(t)
    return cv.arrays_to_path(st.remaining_xy, eta, st.remaining_heading, frame_id, stamp_ns)


def next_waypoint_pose(st, t, stamp_ns, frame_id):
    """Return the next waypoint as a PoseStamped stamped with its ETA (the fix's if unknown)."""
    eta_ns = stamp_ns
    yaw = st.course
    if st.remaining_eta_s is not None and np.isfinite(st.remaining_eta_s[1]):
        eta_ns = stamp_ns + cv.seconds_to_ns(float(st.remaining_eta_s[1]) - float(t))
        yaw = float(st.remaining_heading[1])
    pose = cv.xy_to_pose(st.next_waypoint_xy, frame_id, eta_ns)
    pose.pose.orientation = cv.yaw_to_quaternion(yaw)
    return pose


def true_heading_deg(yaw, xy, chart):
    """
    Return a chart yaw (rad) at chart ``xy`` as degrees true in [0, 360) (SPEC §6).

    On a Lambert chart the meridian convergence γ at ``xy`` is added
    ((90° − yaw + γ) mod 360°: grid north is true γ east of the central
    meridian); ``chart`` None (the flat chart, y north) gives (90° − yaw) mod 360°.
    """
    if chart is None:
        return float(yaw_to_true_deg(yaw))
    lat, lon = chart.to_geographic(float(xy[0]), float(xy[1]))
    return float(chart.yaw_to_true_deg(float(yaw), lat, lon))


def steering_values(st, t, epoch_ns, record, chart=None):
    """Return the diagnostic values (nautical, UTC) of a steering and the last replan."""
    eta_goal = ''
    if math.isfinite(st.eta_s):
        eta_goal = cv.ns_to_utc(int(epoch_ns) + cv.seconds_to_ns(st.eta_s)).isoformat()
    return {
        'cross_track_error_nm': m_to_nm(st.position.cross_track_m),
        'distance_to_go_nm': m_to_nm(st.position.distance_to_go_m),
        'time_to_go_h': s_to_h(st.time_to_go_s),
        'eta_goal': eta_goal,
        'heading_to_steer_true_deg': true_heading_deg(st.heading, st.remaining_xy[0], chart),
        'planned_sog_kn': ms_to_kn(st.ground_speed_ms),
        'arrived': bool(st.position.arrived),
        'last_replan_reason': '' if record is None else ','.join(record.reasons),
        'replan_switched': False if record is None else bool(record.switched),
    }


class UnderwayLink:
    """
    The underway half of route_planner (module docstring); one per node.

    ``node`` the RoutePlanner; it reads the node's held inputs
    (``_waves``, ``_currents``, ``_land``, ``_goal_xy``), settings
    (``_settings()``), built-in land (``builtin_land``) and reports through
    ``_report``/``_accept``/``publish_diagnostics``.
    """

    def __init__(self, node):
        self._node = node
        self._lock = threading.Lock()     # the voyage, the latest fix, the pending replan
        self.reset()

    def reset(self):
        """Forget the voyage and the fixes (a fresh node)."""
        with self._lock:
            self._fix = None                # (xy, stamp_ns, source)
            self._voyage = None             # (key, Underway, Planner)
            self._issue = None              # (ForecastIssue, id, inputs key)
            self._epoch_ns = None
            self._forecast = 0
            self._pending = ()              # triggers waiting for the planning thread
            self._running = False
            self._record = None             # the last Replan
            self._values = {key: math.nan for key in DIAGNOSTIC_KEYS}
            self._values.update(eta_goal='', last_replan_reason='', replan_switched=False,
                                replans=0, fix_source='', fix_stamp_ns=0, arrived=False)
            self._arrived = None            # the last value published on 'arrived'

    # --- topics -------------------------------------------------------------

    def create(self, callback_group, pose_qos, latched_qos):
        """Create the subscriptions and publishers; return them as the node's entities."""
        from nav_msgs.msg import Odometry
        from geometry_msgs.msg import PoseStamped
        from sensor_msgs.msg import NavSatFix
        from std_msgs.msg import Bool
        from std_msgs.msg import Float64
        node = self._node
        self.reset()
        self._float64, self._bool = Float64, Bool
        self._heading_pub = node.create_publisher(Float64, 'heading_to_steer', pose_qos)
        self._waypoint_pub = node.create_publisher(PoseStamped, 'next_waypoint', pose_qos)
        self._arrived_pub = node.create_publisher(Bool, 'arrived', latched_qos)
        subs = [node.create_subscription(NavSatFix, 'fix', self.on_fix, pose_qos,
                                         callback_group=callback_group),
                node.create_subscription(Odometry, 'odom', self.on_odom, pose_qos,
                                         callback_group=callback_group)]
        return ([('publisher', self._heading_pub), ('publisher', self._waypoint_pub),
                 ('publisher', self._arrived_pub)]
                + [('subscription', s) for s in subs])

    def values(self):
        """Return the diagnostic values of the voyage (:data:`DIAGNOSTIC_KEYS`)."""
        with self._lock:
            return dict(self._values)

    def on_fix(self, msg):
        """Take a sensor_msgs/NavSatFix: the ship's position now (refused with a reason)."""
        try:
            xy = self._node._fix_xy(msg, 'fix')
        except PlanningError as err:
            self._node._refuse(err, 'fix')
            return
        self.fix(xy, cv.stamp_to_ns(msg.header.stamp), 'fix')

    def on_odom(self, msg):
        """Take a nav_msgs/Odometry in the planning frame: the ship's position now."""
        try:
            xy = odom_xy(msg, self._node._frame)
            cv.check_on_chart(xy[0], xy[1], self._node._chart, 'odom', ErrorCode.INVALID_POSE)
        except PlanningError as err:
            self._node._refuse(err, 'odom')
            return
        v = msg.twist.twist.linear
        sog = math.hypot(v.x, v.y)       # the same in the child frame as in the parent's
        with self._lock:
            self._values['observed_sog_kn'] = ms_to_kn(sog) if math.isfinite(sog) else math.nan
        self.fix(xy, cv.stamp_to_ns(msg.header.stamp), 'odom')

    # --- at a fix -----------------------------------------------------------

    def fix(self, xy, stamp_ns, source):
        """Take the ship's position ``xy`` (chart m) at ``stamp_ns``: steer now; never raises."""
        node = self._node
        try:
            if stamp_ns == 0:
                stamp_ns = node.get_clock().now().nanoseconds
            cv.check_stamp(stamp_ns, source, ErrorCode.INVALID_POSE)
            with self._lock:
                last = self._fix
                if last is not None and source != last[2] and stamp_ns <= last[1]:
                    return                   # the other topic's fix is as new or newer
                if last is not None and stamp_ns < last[1]:
                    raise MessageError(ErrorCode.INVALID_POSE, f'{source}: header.stamp '
                                       f'{stamp_ns} ns is before the last fix {last[1]} ns')
                self._fix = (tuple(xy), int(stamp_ns), source)
                self._values['fix_source'] = source
                first = self._voyage is None
            node._accept(source)
            if first:
                node._wake.set()            # the planning thread plans from this fix
                return
            self._steer_and_publish()
        except PlanningError as err:
            node._refuse(err, source)
        except Exception as err:  # noqa: B902 - a message must never kill the node
            node._refuse(MessageError(ErrorCode.UNKNOWN, f'{source}: {str(err)[:200]}'),
                         source)

    def _steer_and_publish(self):
        node = self._node
        p = {spec.name: node.get_parameter(spec.name).value for spec in PARAMETERS}
        with self._lock:
            if self._voyage is None or self._fix is None or self._issue is None:
                return
            xy, stamp_ns, _ = self._fix
            voyage = self._voyage[1]
            issue, forecast, _ = self._issue
            voyage.settings = settings_from(p)
            t = fix_time_s(stamp_ns, self._epoch_ns)
            st = voyage.steer(voyage.sea(issue), np.asarray(xy, dtype=float), t)
            near = st.position.distance_to_go_m <= voyage.planner.settings.spacing_m
            reasons = () if (near or self._running or self._pending) else \
                voyage.reasons(st, t, forecast)
            if reasons:
                self._pending = reasons
            self._values.update(steering_values(st, t, self._epoch_ns, self._record,
                                                node._chart), fix_stamp_ns=int(stamp_ns))
            arrived = bool(st.position.arrived)
            changed = arrived != self._arrived
            self._arrived = arrived
        if reasons:
            node._wake.set()
        frame = node._frame
        path = remaining_path(st, t, stamp_ns, frame) if st.remaining_eta_s is not None \
            else None
        waypoint = next_waypoint_pose(st, t, stamp_ns, frame)
        with node._pub_lock:
            if not node._configured or not node.context.ok():
                return
            if changed:                     # before the heading: a lock-stepped simulator
                self._arrived_pub.publish(self._bool(data=arrived))   # stops on it
            self._heading_pub.publish(self._float64(data=float(st.heading)))
            self._waypoint_pub.publish(waypoint)
            if path is not None:
                node._path_pub.publish(path)
        node.publish_diagnostics()

    # --- on the planning thread ---------------------------------------------

    def step(self):
        """
        Plan or replan underway on the node's planning thread; return True if a fix is in.

        Until the first fix it returns False (the node plans from the
        departure as before).  Never raises: failures are refused (the
        voyage and its route stay).
        """
        with self._lock:
            if self._fix is None:
                return False
        try:
            self._step()
        except PlanningError as err:
            self._node._refuse(err, 'underway')
        except Exception as err:  # noqa: B902 - the planning thread must keep running
            self._node._refuse(MessageError(ErrorCode.UNKNOWN, f'underway: {str(err)[:200]}'),
                               'underway')
        finally:
            with self._lock:
                self._running = False
        return True

    def _inputs(self):
        """Return (issue, key of the voyage, planner) of the node's held inputs."""
        node = self._node
        with node._lock:
            waves, currents, land, goal = node._waves, node._currents, node._land, node._goal_xy
        if waves is None or goal is None:
            raise MessageError(ErrorCode.NO_WAVE_FIELD, 'underway: no wave_field or no goal')
        with node._lock:
            wind = getattr(node, '_wind', None)
        if wind is not None:
            # The underway replans carry waves and currents only: refused, never ignored.
            raise MessageError(ErrorCode.INVALID_WIND_FIELD, 'underway: a wind_field is held, '
                               'and the underway replans plan in waves and currents only')
        ship, settings, p = node._settings()
        wave_field, wave_stamp, _, scale = waves
        land_mask = None if land is None else land[0]
        if land_mask is None and p['land.builtin'] and node._chart is not None:
            land_mask = node.builtin_land(wave_field, settings.spacing_m)
        # The held field is filled sea over land at receipt: the coast guard where it opened.
        land_mask = node.guarded(land_mask, node.held_prepared(wave_field))
        key = (tuple(goal), id(land_mask), tuple(sorted(
            (k, str(v)) for k, v in p.items() if k.startswith(_VOYAGE_PREFIXES))))
        with self._lock:
            epoch = self._epoch_ns if self._voyage is not None and \
                self._voyage[0] == key else wave_stamp
            held = self._issue
        fields_key = (waves, currents, epoch)
        if held is not None and held[2][0] is waves and held[2][1] is currents \
                and held[2][2] == epoch:
            issue, forecast = held[0], held[1]
        else:
            shifted = planning.shift_times(wave_field, (wave_stamp - epoch) * 1e-9)
            current_field = None if currents is None else planning.shift_times(
                currents[0], (currents[1] - epoch) * 1e-9)
            issue = uw.ForecastIssue((wave_stamp - epoch) * 1e-9, shifted, current_field)
            forecast = self._forecast + 1
        planner = uw.Planner(ship, tuple(goal), settings, land_mask, scale,
                             timeout_s=float(p['solver.timeout_s']))
        return issue, forecast, fields_key, key, epoch, planner, p

    def _step(self):
        issue, forecast, fields_key, key, epoch, planner, p = self._inputs()
        with self._lock:
            self._issue = (issue, forecast, fields_key)
            self._forecast = forecast
            xy, stamp_ns, _ = self._fix
            fresh = self._voyage is None or self._voyage[0] != key
            reasons, self._pending = self._pending, ()
            current = None if fresh else self._voyage[1]
            self._running = bool(reasons) or fresh
            if current is not None:
                working = copy.copy(current)
                working.replans = list(current.replans)
        t = fix_time_s(stamp_ns, epoch)
        settings = settings_from(p)
        logger = self._node.get_logger()
        if fresh:
            try:
                plan = planner.plan(issue, xy, t, cancel=self._node._stop.is_set)
            except PlanCancelled:
                raise MessageError(ErrorCode.TIMEOUT, f'underway: no plan from the fix within '
                                   f'solver.timeout_s {cv.num(planner.timeout_s)} s (or the '
                                   'node stopped)') from None
            if not math.isfinite(plan.route.travel_time_s):
                raise MessageError(ErrorCode.NO_VALID_PATH, 'underway: the plan from the fix '
                                   'is not navigable: ' + plan.route.message)
            voyage = uw.Underway(planner, plan.route, t, settings, forecast=forecast)
            with self._lock:
                self._voyage, self._epoch_ns, self._record = (key, voyage, planner), epoch, None
                self._arrived = None        # published again (False) at the next steering
            logger.info(f'underway: planned from the fix at t = {t:.0f} s, '
                        f'{s_to_h(plan.route.travel_time_s):.2f} h to go')
        elif reasons:
            working.settings = settings
            record = working.replan(issue, forecast, np.asarray(xy, dtype=float), t, reasons,
                                    cancel=self._node._stop.is_set)
            with self._lock:
                if self._voyage is not None and self._voyage[1] is current:
                    if not record.switched:
                        working.leg = current.leg
                    self._voyage = (key, working, planner)
                self._record = record
                self._values.update(last_replan_reason=','.join(record.reasons),
                                    replan_switched=bool(record.switched),
                                    replans=len(working.replans))
            logger.info(f'underway replan ({", ".join(record.reasons)}) at t = {t:.0f} s: '
                        f'{record.message}')
        else:
            return
        self._node._accept('underway')   # a plan or replan went through: clear its error
        self._steer_and_publish()
