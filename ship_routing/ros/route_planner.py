# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The ``route_planner`` node: fields and goals in, a minimum-time ``nav_msgs/Path`` out.

A thin layer (SPEC §6): messages become fields through
:mod:`ship_routing.ros.conversions`, :func:`ship_routing.ros.planning.plan`
solves Case 2 (waves and currents together, SPEC §3) and the route goes back
out as messages.  Inputs: ``wave_field``, ``current_field``, ``wind_field``
(PointCloud2; the wind only for a ``ship.file`` ship with a wind model, any
other ship refuses to plan with it: never ignored),
``land_mask`` (OccupancyGrid), ``goal_pose``, ``start_pose`` (PoseStamped,
received from volatile and from latched publishers), ``goal_fix``,
``start_fix`` (sensor_msgs/NavSatFix: latitude and longitude, converted with
the chart parameters), the ``plan_route`` service (nav_msgs/srv/GetPlan)
and, where nav2_msgs is installed, Nav2's ``compute_path_to_pose`` action
(:mod:`ship_routing.ros.nav2_action`).  An end point in a land cell (a
harbour) is moved to the nearest navigable cell within 30 n mi, with a
warning, as the command line does.
With ``land.builtin`` (default) and no ``land_mask`` message, the shipped
coastline (:mod:`ship_routing.geo.coastline`) is rasterised over the wave
field's box on the chart, cached per box; a ``land_mask`` message overrides
it.  When it arrives (not at its first plan), the wave field is carried
``sea_over_land_cells`` cells over its cells without data next to the sea
(:mod:`ship_routing.sea.sea_over_land`), so that a wave model's coarse
land-sea mask does not block water the coastline calls navigable, and its
splines, and a current field's, are fitted then too.  Only the filled field is held
(:mod:`ship_routing.ros.received_waves`).
Outputs: ``planned_path``, ``great_circle_path``, ``route_markers``,
``route_speed_through_water`` (std_msgs/Float64MultiArray: the speed through
water, m/s, on the leg leaving each pose; empty without ``ship.file``) and
``/diagnostics``.  With ``ship.file`` every plan (replans and requests) is
planned for ``objective`` by ``arrive_by`` or within ``eta_window``
(:mod:`ship_routing.ros.objective_params`); its fuel, CO₂, mean speed and
power join the diagnostics.

A managed (lifecycle) node: with ``autostart`` (default) it configures and
activates itself; otherwise a lifecycle manager drives it.  Configuring
creates the topics and the service; only an active node plans: ``plan_route``
answers 256 NOT_ACTIVE while inactive, and while active waits at most
``startup_wait_s`` for the latched fields whose publishers are present.

With a goal and a wave field present, every new field (or goal, or
parameter change) asks the planning thread for a replan.  A new goal,
request or parameter cancels a running replan (its question changed); a new
field cancels it once (the next replan then finishes, so a steady field
stream still yields plans).  ``solver.timeout_s`` bounds every solve
(207 TIMEOUT).  A service request is solved beside the replan (never behind
it) and its answer is also published.  Every message is checked for
plausibility when it arrives (the limits of :mod:`conversions`, and
``limits.max_current_speed_kn``, ``limits.max_wind_speed_kn``,
``limits.max_field_wave_height_m``) and
refused there with its topic and the offending value; the node keeps its
last good plan on ``planned_path`` (transient local).

Run: ``python -m ship_routing.ros.route_planner --ros-args --params-file
config/route_planner.yaml`` (or ``ros2 launch ship_routing bringup.launch.py``).
"""

import dataclasses
import inspect
import math
import os
import sys
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid
from nav_msgs.msg import Path
from nav_msgs.srv import GetPlan
import numpy as np
from rcl_interfaces.msg import SetParametersResult
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.executors import MultiThreadedExecutor
from rclpy.lifecycle import LifecycleNode
from rclpy.lifecycle import TransitionCallbackReturn
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from sensor_msgs.msg import NavSatFix
from sensor_msgs.msg import PointCloud2
from ship_routing import blas_threads
from ship_routing.geo import coastline
from ship_routing.ros import conversions as cv
from ship_routing.ros import dds_profile
from ship_routing.ros import hazard_params
from ship_routing.ros import lifetime
from ship_routing.ros import memory
from ship_routing.ros import nav2_action
from ship_routing.ros import navsat
from ship_routing.ros import objective_params
from ship_routing.ros import params as prm
from ship_routing.ros import planning
from ship_routing.ros import received_waves
from ship_routing.ros import safety_params
from ship_routing.ros import underway_link
from ship_routing.ros import warm_plan
from ship_routing.ros.errors import ErrorCode
from ship_routing.ros.errors import MessageError
from ship_routing.sea import fields
from ship_routing.sea import hazards as hazard_masks
from ship_routing.sea import sea_over_land
from ship_routing.sea.motion import why_no_wind
from ship_routing.solve import planner as solve_planner
from ship_routing.solve import safety_report
from ship_routing.solve.errors import PlanningError
from ship_routing.units import kn_to_ms
from ship_routing.units import m_to_nm
from ship_routing.units import nm_to_m
from ship_routing.units import s_to_h
from std_msgs.msg import Float64MultiArray
from std_msgs.msg import MultiArrayDimension
from visualization_msgs.msg import Marker
from visualization_msgs.msg import MarkerArray

#: QoS of the latched inputs and outputs (SPEC §6): reliable, transient local, depth 1.
LATCHED_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: Least time between two published waypoints' ETAs (ns): stamps read as float seconds
#: (2**-22 s resolution near 2**31 s) must still increase.
MIN_ETA_STEP_NS = 1000
#: QoS of the pose inputs (SPEC §6): reliable, volatile, depth 10.
POSE_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)

#: The diagnostic values SPEC §6 documents, in order (more follow them).
DIAGNOSTIC_KEYS = ('travel_time_h', 'great_circle_time_h', 'time_saved_h', 'distance_nm',
                   'max_displacement_nm', 'sweeps', 'solve_ms', 'converged', 'error_code',
                   'error_msg')

#: Where each input topic's newest accepted message is kept.
_SLOTS = {'wave_field': '_waves', 'current_field': '_currents', 'wind_field': '_wind',
          'land_mask': '_land'}
#: The fields held on the wave field's clock, and the code that refuses each.
_CLOCKED = {'current_field': ErrorCode.INVALID_CURRENT_FIELD,
            'wind_field': ErrorCode.INVALID_WIND_FIELD}
#: Inputs whose arrival lets a running replan be cancelled once (not every time).
_FIELDS = frozenset(_SLOTS)

#: Whether the planning pipeline takes ``cancel`` (a callable returning True to stop).
PLAN_TAKES_CANCEL = 'cancel' in inspect.signature(
    getattr(planning, 'pipeline', planning).plan).parameters
#: What the solver raises when ``cancel`` returned True.
PlanCancelled = getattr(solve_planner, 'PlanCancelled', None)
#: plan_route while the node is not active (lifecycle): this node's own code.
NOT_ACTIVE = int(getattr(ErrorCode, 'NOT_ACTIVE', 256))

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
    prm.Spec('autostart', True, 'Configure and activate at start-up (false: wait for a '
             'lifecycle manager).', read_only=True),
    prm.Spec('startup_wait_s', 5.0, 'How long plan_route waits for the latched fields whose '
             'publishers are present before it answers without them (s).', 0.0, 600.0),
    prm.Spec('solver.timeout_s', 30.0, 'Longest solve: a solve still running after this '
             'is cancelled and answers 207 TIMEOUT (s).', 0.01, 3600.0),
    prm.Spec('solver.max_graph_nodes', solve_planner.DEFAULT_MAX_GRAPH_NODES, 'Most lattice '
             'nodes of the global search (its spacing grows to fit them): bounds its memory.',
             100, 1000000),
    prm.Spec('solver.max_stations', solve_planner.DEFAULT_MAX_STATIONS, 'Most stations of a '
             'route: a plan needing more (chord / solver.station_spacing_nm) is refused 208, '
             'a corridor needing more is not polished: bounds the memory of a solve.',
             2, 100000),
    prm.Spec('limits.max_current_speed_kn', 15.0, 'Plausibility at the door: a '
             'current_field with a faster cell is refused (kn).', 0.0, 100.0),
    prm.Spec('limits.max_wind_speed_kn', 200.0, 'Plausibility at the door: a wind_field '
             'with a faster cell (10 m wind) is refused (kn).', 0.0, 400.0),
    prm.Spec('limits.max_field_wave_height_m', 30.0, 'Plausibility at the door: a '
             'wave_field with a higher hs is refused (m).', 0.0, 100.0),
    prm.Spec('standing_goal.enabled', False, 'Plan to standing_goal.xy_m from activation '
             '(a goal that survives restarts) until a goal_pose arrives.'),
    prm.Spec('standing_goal.xy_m', [0.0, 0.0], 'The standing goal (frame metres).'),
    prm.Spec('land.builtin', True, 'Without a land_mask message, plan round the shipped '
             'coastline (global-land-mask) rasterised over the wave field box on the chart '
             '(cell: solver.station_spacing_nm / 10, at least 1 km); a land_mask message '
             'overrides it. Needs chart.projection lambert.'),
    prm.Spec('sea_over_land_cells', sea_over_land.DEFAULT_CELLS, 'Before planning, carry the '
             'wave_field over its cells without data (NaN hs) next to the sea, up to this many '
             'field cells (sea-over-land fill: the mean of the valid neighbours, '
             'ship_routing.sea.sea_over_land), so that land comes from the coastline or the '
             'land_mask alone; 0: off.', 0, sea_over_land.MAX_CELLS),
)
PARAMETERS += (
    prm.Spec('zones', '', 'Keep-out and penalty zones (issue #21): a GeoJSON file path, or '
             "GeoJSON text starting with '{': Polygon / MultiPolygon features named by their "
             'name property (across the antimeridian split or unwrapped); kept out of, or, '
             "where a feature's properties give penalty_h_per_nm (rule: penalty), crossed "
             'at that many hours per n mi inside (solver.method fast only); a start or goal '
             'inside a keep-out zone is refused with its name. Empty: none. Needs '
             'chart.projection lambert.'),
    prm.Spec('bathymetry', '', 'A bathymetry file (GEBCO-style NetCDF elevation(lat, lon), '
             'or a CF depth grid): water shallower than ship.draught_m + limits.min_ukc_m is '
             'not navigable. Empty: the coastline alone decides. Needs chart.projection '
             'lambert.'),
    prm.Spec('ship.draught_m', 0.0, 'Draught (m), needed with bathymetry (0: not given).',
             0.0, 50.0),
    prm.Spec('limits.min_ukc_m', 0.0, 'Least under-keel clearance over ship.draught_m with '
             'bathymetry (m).', 0.0, 100.0),
)
PARAMETERS += underway_link.PARAMETERS   # issue #19: underway.* (ros/underway_link.py)
PARAMETERS += safety_params.PARAMETERS   # issue #21: safety.*, ship particulars (IMO)
PARAMETERS += objective_params.PARAMETERS   # issue #20: ship.file, objective, arrive_by, ...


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
                 'chart.standard_parallels_deg', 'standing_goal.xy_m'):
        values = list(p[name])
        if not all(math.isfinite(v) for v in values):
            return f'{name} must be finite, got {values}'
    for name in ('default_start_xy_m', 'standing_goal.xy_m'):
        if len(p[name]) != 2:
            return f'{name} must be [x, y], got {list(p[name])}'
        if any(abs(v) > cv.MAX_CHART_M for v in p[name]):
            return f'{name} must be within ±{cv.MAX_CHART_M:.6g} m, got {list(p[name])}'
    if len(p['chart.standard_parallels_deg']) != 2:
        return ('chart.standard_parallels_deg must be [lat1, lat2], got '
                f'{list(p["chart.standard_parallels_deg"])}')
    try:
        sea_over_land.check_cells(p['sea_over_land_cells'])
        planning.make_ship(p['ship.model'], p['ship.continuous_kn_ft'], p['ship.james_kn_ft'],
                           p['ship.james_transition_deg'], p['ship.calm_speed_kn'])
        safety_rules(p)
        reason = objective_params.check(p)
        if reason:
            return reason
        text = p['departure_time'].strip()
        if text not in ('', 'now'):
            ns = cv.parse_utc(text)
            if not 0 <= ns // 10 ** 9 <= cv.MAX_STAMP_S:
                return f'departure_time must be within [0, {cv.MAX_STAMP_S}] s, got {text!r}'
    except ValueError as err:
        return str(err)
    return hazard_params.check(p, planning.chart_from(p))


def safety_rules(p):
    """Return the IMO rules of the parameters ``p`` (None when all are off; ValueError)."""
    return safety_params.rules(p)


def guarded_land(land_mask, given, filled):
    """
    Return ``land_mask`` with the coastline's one-cell margin where the fill opened the waves.

    The cells whose ``hs`` was NaN in the ``given`` wave field and is not in
    the ``filled`` one (:func:`ship_routing.sea.sea_over_land.coast_guard`),
    as ``ship-routing plan`` does.
    """
    was = np.isnan(given.hs).any(axis=0)
    now = np.isnan(filled.hs).any(axis=0)
    return guard_land(land_mask, fields.LandMask(given.x, given.y, was & ~now))


def guard_land(land_mask, opened):
    """Return ``land_mask`` with the coast guard over the ``opened`` cells (a LandMask or None)."""
    if land_mask is None or opened is None:
        return land_mask
    guard = sea_over_land.coast_guard(land_mask, [opened])
    return land_mask if guard is None else hazard_masks.combine(land_mask, [guard])


def speed_array(speeds):
    """
    Return ``route_speed_through_water``: the speed through water (m/s) per pose of the path.

    A std_msgs/Float64MultiArray with one dimension labelled 'pose' (the
    leg leaving each pose; the last repeats the final leg's); empty without
    a ship file.
    """
    msg = Float64MultiArray()
    msg.layout.dim = [MultiArrayDimension(label='pose', size=len(speeds), stride=len(speeds))]
    msg.data = [float(v) for v in speeds]
    return msg


class _Cancelled(Exception):
    """A solve stopped because its question changed (not an error to report)."""


class Job:
    """
    One solve: the generation of its inputs, its deadline and why it may stop.

    Called with no arguments it is the ``cancel`` callable of
    :func:`planning.plan`: True once the node stops, the job is cancelled
    (its question changed), its deadline (``solver.timeout_s``) passed, or a
    newer field arrived and the job may be pre-empted by fields.
    """

    def __init__(self, kind, generation, timeout_s, stop, field_preemptible=True):
        self.kind = kind
        self.generation = generation
        self.timeout_s = float(timeout_s)
        self.deadline = time.monotonic() + self.timeout_s
        self.field_preemptible = field_preemptible
        self._stop = stop
        self._cancelled = threading.Event()
        self._newer_field = threading.Event()

    def cancel(self):
        """Cancel: the answer is no longer wanted."""
        self._cancelled.set()

    def newer_field(self):
        """Note that a newer field arrived (stops the solve if field-pre-emptible)."""
        self._newer_field.set()

    @property
    def cancelled(self):
        """Return True if the answer is no longer wanted (cancelled or stopping)."""
        return self._cancelled.is_set() or self._stop.is_set()

    @property
    def field_preempted(self):
        """Return True if a newer field pre-empts this solve."""
        return self.field_preemptible and self._newer_field.is_set()

    def timed_out(self):
        """Return True once the deadline has passed."""
        return time.monotonic() > self.deadline

    def __call__(self):
        """Return True when the solve should stop."""
        return self.cancelled or self.field_preempted or self.timed_out()


class RoutePlanner(LifecycleNode):
    """The route planner node (see the module docstring)."""

    def __init__(self, **kwargs):
        super().__init__('route_planner', **kwargs)
        self._specs, p = prm.declare_checked(self, PARAMETERS, check_parameters)
        self.add_on_set_parameters_callback(self._on_set)
        self.add_post_set_parameters_callback(self._after_set)
        self._frame = p['frame_id']
        self._chart = planning.chart_from(p)

        self._lock = threading.Lock()        # guards the inputs and the status below
        self._pub_lock = threading.Lock()    # one publication at a time
        self._stop = threading.Event()
        self._wake = threading.Event()
        self._warm_stop = threading.Event()  # set: the miniature plan stops (warm_plan)
        self._warm = None                    # its thread
        self._active = False
        self._configured = False
        self._activated_at = math.inf
        self._entities = []                  # what configure created (cleanup destroys)
        self._solves = threading.BoundedSemaphore(2)  # service solves running at once
        self._coast_lock = threading.Lock()  # one rasterisation of the coastline at a time
        self._coast = (None, None)           # (box key, LandMask) of the built-in coastline
        self._fill_lock = threading.Lock()
        self._refilled = (None, None)        # ((held field, cells), its Prepared at other cells)
        self._guarded = (None, None)         # ((land, Prepared), the land with its coast guard)
        self._underway = underway_link.UnderwayLink(self)   # issue #19: fix in, steering out
        self._hazards = hazard_params.HazardCache(self._chart)   # issue #21: zones, depth
        self._param_refusal = ''             # why the last parameter change was refused
        self._reset_inputs(p)
        self._worker = threading.Thread(target=self._replan_loop, name='replan', daemon=True)
        self._worker.start()

    def _reset_inputs(self, p):
        with self._lock:
            self._waves = None               # (WaveField filled, stamp_ns, receipt, chart scale)
            self._prepared = None            # its received_waves.Prepared (fill, opened cells)
            self._currents = None            # (CurrentField, stamp_ns, receipt)
            self._wind = None                # (WindField, stamp_ns, receipt)
            self._land = None                # (LandMask, stamp_ns, receipt)
            self._seen = set()               # topics that delivered a message (good or bad)
            self._goal_xy = None
            self._goal_msg = None            # (topic, stamp_ns, xy) of the last goal
            self._goal_src = None            # the input the goal came from (for refusals)
            if p['standing_goal.enabled']:
                self._goal_xy = tuple(p['standing_goal.xy_m'])
                self._goal_src = 'standing_goal.xy_m'
            self._start_xy = tuple(p['default_start_xy_m'])
            self._start_src = 'default_start_xy_m'
            self._shown = None               # (path, great circle, markers) last published
            self._generation = 0             # bumped by every accepted input
            self._published_generation = -1
            self._replan_job = None
            self._newest_input = 0.0         # receipt of the newest accepted input
            self._plan_inputs = -1.0         # receipt of the newest input of the last plan
            self._values = {key: math.nan for key in DIAGNOSTIC_KEYS}
            self._values.update(sweeps=0, converged=False)
            self._plan = None
            self._error = (ErrorCode.NONE, '', '')  # code, reason, source
            self._warning = ''
            self._decode_ms = {}             # source -> ms to decode its newest message
            self._end_note = ''              # end points moved off land by the newest solve

    # --- lifecycle ----------------------------------------------------------

    def on_configure(self, state):
        """Create the topics, the service, the diagnostics timer (SPEC §6); build the kernels."""
        inputs = MutuallyExclusiveCallbackGroup()
        period = self.get_parameter('diagnostics_period_s').value
        self._path_pub = self.create_publisher(Path, 'planned_path', LATCHED_QOS)
        self._gc_pub = self.create_publisher(Path, 'great_circle_path', LATCHED_QOS)
        self._marker_pub = self.create_publisher(MarkerArray, 'route_markers', LATCHED_QOS)
        self._speed_pub = self.create_publisher(Float64MultiArray, 'route_speed_through_water',
                                                LATCHED_QOS)
        self._diag_pub = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        subs = [self._subscribe_field(PointCloud2, 'wave_field', self._on_wave_field, inputs),
                self._subscribe_field(PointCloud2, 'current_field', self._on_current_field,
                                      inputs),
                self._subscribe_field(PointCloud2, 'wind_field', self._on_wind_field, inputs),
                self._subscribe_field(OccupancyGrid, 'land_mask', self._on_land_mask, inputs)]
        # Poses from volatile publishers (RViz) and from latched ones (a goal that
        # outlives a restart of this node): a latched subscription matches only the latter.
        # A volatile publisher does not match the latched subscription: not worth a warning.
        quiet = SubscriptionEventCallbacks(incompatible_qos=lambda event: None)
        for qos, events in ((POSE_QOS, None), (LATCHED_QOS, quiet)):
            subs.append(self.create_subscription(PoseStamped, 'goal_pose', self._on_goal, qos,
                                                 callback_group=inputs,
                                                 event_callbacks=events))
            subs.append(self.create_subscription(PoseStamped, 'start_pose', self._on_start,
                                                 qos, callback_group=inputs,
                                                 event_callbacks=events))
            subs.append(self.create_subscription(NavSatFix, 'goal_fix', self._on_goal_fix,
                                                 qos, callback_group=inputs,
                                                 event_callbacks=events))
            subs.append(self.create_subscription(NavSatFix, 'start_fix', self._on_start_fix,
                                                 qos, callback_group=inputs,
                                                 event_callbacks=events))
        service = self.create_service(GetPlan, 'plan_route', self._on_plan_route,
                                      callback_group=ReentrantCallbackGroup())
        timer = self.create_timer(period, self.publish_diagnostics,
                                  callback_group=MutuallyExclusiveCallbackGroup())
        self._entities = [('publisher', pub) for pub in (self._path_pub, self._gc_pub,
                                                         self._marker_pub, self._diag_pub,
                                                         self._speed_pub)]
        self._entities += [('subscription', sub) for sub in subs]
        self._entities += [('service', service), ('timer', timer)]
        action = nav2_action.create_server(self, self._on_compute_path_to_pose,
                                           ReentrantCallbackGroup())
        if action is not None:   # nav2_msgs is installed: Nav2's planner-server action too
            self._entities.append(('action_server', action))
        self._entities += self._underway.create(inputs, POSE_QOS, LATCHED_QOS)   # issue #19
        # numba's ufunc wrappers are built now, not in the first solve (past its deadline).
        planning.prepare_kernels()
        # The first plan's kernels load while its fields are on their way (warm_plan).
        self._warm_stop.clear()
        self._warm = threading.Thread(target=self._warm_kernels, name='warm_plan', daemon=True)
        self._warm.start()
        self._configured = True
        self.get_logger().info(f'configured: planning in frame {self._frame!r}')
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state):
        """Start planning: replans run and plan_route is served; the last plan is shown again."""
        with self._lock:
            self._active = True
            self._activated_at = time.monotonic()
            shown = self._shown
        if shown is not None:
            self._show(*shown)
        self.get_logger().info('active: waiting for wave_field' if self._waves is None
                               else 'active')
        self._wake.set()
        return TransitionCallbackReturn.SUCCESS

    def on_deactivate(self, state):
        """
        Stop planning: a running replan is cancelled, plan_route answers 256.

        The latched outputs are cleared (an empty ``planned_path`` and
        ``great_circle_path``, markers deleted), so that a subscriber arriving
        while the node is inactive is not served the old plan as if it were
        current; the plan is kept and shown again on activation.
        """
        with self._lock:
            self._active = False
            job = self._replan_job
        if job is not None:
            job.cancel()
        empty = self._empty_path()
        self._show(empty, empty, MarkerArray(markers=[Marker(action=Marker.DELETEALL)]),
                   speed_array([]))
        self.get_logger().info('inactive')
        return TransitionCallbackReturn.SUCCESS

    def on_cleanup(self, state):
        """Destroy what configure created and forget every input."""
        self._warm_stop.set()
        self._destroy_entities()
        self._reset_inputs(prm.values(self, self._specs))
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state):
        """Stop the planning thread and destroy the topics."""
        self.shutdown()
        self._destroy_entities()
        return TransitionCallbackReturn.SUCCESS

    def _show(self, path, gc_path, markers, speeds=None):
        """Publish a plan's latched outputs (once configured, while the context lives)."""
        with self._pub_lock:
            if not self._configured or not self.context.ok():
                return
            try:
                self._path_pub.publish(path)
                self._gc_pub.publish(gc_path)
                self._marker_pub.publish(markers)
                if speeds is not None:
                    self._speed_pub.publish(speeds)
            except Exception:  # noqa: B902 - the context may end during shutdown
                if not self.context.ok():
                    return
                raise

    def _destroy_entities(self):
        with self._pub_lock:
            self._configured = False
            entities, self._entities = self._entities, []
            for kind, entity in entities:
                if kind == 'action_server':
                    entity.destroy()
                else:
                    getattr(self, f'destroy_{kind}')(entity)

    def _state_label(self):
        return self._state_machine.current_state[1]

    # --- parameters ---------------------------------------------------------

    def _on_set(self, changed):
        p = prm.values(self, self._specs)
        for param in changed:
            if param.name in p:
                p[param.name] = param.value
        reason = check_parameters(p)
        if reason:
            self.get_logger().warning(f'parameter change refused: {reason}')
        with self._lock:
            self._param_refusal = reason     # diagnostics' parameter_refused until one passes
        return SetParametersResult(successful=not reason, reason=reason)

    def _after_set(self, changed):
        names = {param.name for param in changed}
        if names & {'standing_goal.enabled', 'standing_goal.xy_m'}:
            p = prm.values(self, self._specs)
            if p['standing_goal.enabled']:
                with self._lock:
                    self._goal_xy = tuple(p['standing_goal.xy_m'])
                    self._goal_src = 'standing_goal.xy_m'
        self._new_input(None)
        self._request_replan()

    def _settings(self):
        p = prm.values(self, self._specs)
        ship = planning.make_ship(p['ship.model'], p['ship.continuous_kn_ft'],
                                  p['ship.james_kn_ft'], p['ship.james_transition_deg'],
                                  p['ship.calm_speed_kn'])
        if p['ship.file'].strip():
            # The ship file at its power limit (underway plans, safety values); a plan's own
            # voyage is settled at its departure (_solve).
            with self._lock:
                waves, start, goal = self._waves, self._start_xy, self._goal_xy
            try:
                ship = objective_params.power_setting(p, None if waves is None else waves[0],
                                                      start, start if goal is None else goal)
            except ValueError as err:
                raise MessageError(ErrorCode.NO_VALID_PATH, f'ship.file: {err}') from None
        rules = safety_rules(p)
        if rules is not None:
            ship = rules.limit(ship)            # avoid: a hard constraint of every solver
        settings = planning.Settings(
            case=p['solver.case'], spacing_m=nm_to_m(p['solver.station_spacing_nm']),
            tol_m=nm_to_m(p['solver.tolerance_nm']), max_sweeps=p['solver.max_sweeps'],
            max_hs_m=p['limits.max_significant_wave_height_m'],
            min_speed_ms=kn_to_ms(p['limits.min_speed_kn']), use_fales=p['solver.use_fales'],
            method=p['solver.method'], max_graph_nodes=p['solver.max_graph_nodes'],
            max_stations=p['solver.max_stations'])
        return ship, settings, p

    # --- inputs -------------------------------------------------------------

    def _refuse(self, err, source):
        """Log and report a refused message or request; the last good plan stays."""
        code = getattr(err, 'code', ErrorCode.UNKNOWN)
        self._report(int(code), code.name, str(err), source)

    def _report(self, code, name, reason, source):
        self.get_logger().error(f'{source} refused ({code} {name}): {reason}')
        with self._lock:
            self._error = (code, reason, source)
            self._values.update(error_code=code, error_msg=reason)
        self.publish_diagnostics()

    def _accept(self, source):
        """Clear an error whose cause went away: the last message on ``source`` was good."""
        with self._lock:
            code, _, where = self._error
            if where == source or (source == 'wave_field' and code == ErrorCode.NO_WAVE_FIELD):
                self._error = (ErrorCode.NONE, '', '')
                self._values.update(error_code=0, error_msg='')

    def _new_input(self, source, receipt=None):
        """
        Count an accepted input; pre-empt the running replan whose question it changes.

        ``receipt`` (monotonic s) is when its message arrived (default now): the
        replan it triggers measures ``field_to_path_ms`` from it, decoding included.
        """
        with self._lock:
            self._generation += 1
            self._newest_input = time.monotonic() if receipt is None else receipt
            job = self._replan_job
        if job is None:
            return
        if source in _FIELDS:
            job.newer_field()
        else:
            job.cancel()

    def _door(self, field, stamp, source):
        """Check a decoded field against the plausibility limits (issue #9); return extras."""
        code = {'wave_field': ErrorCode.INVALID_WAVE_FIELD,
                'current_field': ErrorCode.INVALID_CURRENT_FIELD,
                'wind_field': ErrorCode.INVALID_WIND_FIELD,
                'land_mask': ErrorCode.INVALID_LAND_MASK}[source]
        cv.check_stamp(stamp, source, code)
        if source != 'land_mask':
            cv.check_time_axis(field.t, source, code)
        cv.check_box_on_chart((field.x[0], field.x[-1]), (field.y[0], field.y[-1]),
                              self._chart, source, code)
        if source == 'wave_field':
            cv.check_wave_values(field, self.get_parameter(
                'limits.max_field_wave_height_m').value)
            try:
                return planning.chart_scale_for(self._chart, field)
            except Exception as err:  # noqa: B902 - PROJ may raise its own errors
                raise MessageError(code, f'{source}: grid extent outside the valid domain of the '
                                   f'chart ({str(err)[:80]})') from None
        if source == 'current_field':
            cv.check_current_values(field, kn_to_ms(self.get_parameter(
                'limits.max_current_speed_kn').value))
        if source == 'wind_field':
            cv.check_wind_values(field, kn_to_ms(self.get_parameter(
                'limits.max_wind_speed_kn').value))
        return None

    def _same_clock(self, waves, other, source='current_field'):
        """Raise MessageError unless a current's (wind's) slabs increase on the waves' clock."""
        if waves is None or other is None:
            return
        code = _CLOCKED[source]
        shift = (other[1] - waves[1]) * 1e-9
        if abs(shift) > cv.MAX_FORECAST_S:
            raise MessageError(code, f'{source}: header.stamp is {cv.num(shift)} s from the '
                               f'wave_field stamp, more than {cv.MAX_FORECAST_S} s')
        t = other[0].t + shift
        if t.size > 1 and not np.all(np.diff(t) > 0.0):
            raise MessageError(code, f'{source}: slab times collapse on the wave_field clock')

    def _prepare(self, field, source):
        """
        Make a field accepted at the door ready to plan on, at receipt; return (field, prepared).

        A wave field is filled sea over land (``sea_over_land_cells``) and
        every field's splines are fitted now, not at the first plan; the
        received wave field is not kept (:mod:`received_waves`).
        """
        if source == 'wave_field':
            prepared = received_waves.prepare(field, self.get_parameter(
                'sea_over_land_cells').value, consume=True)   # the decoder's own arrays
            return prepared.field, prepared
        if source in ('current_field', 'wind_field'):
            field.fit_splines()
        return field, None

    def _on_field(self, msg, source, decode, release=False):
        """
        Take a field message: decode, check, prepare and hold it; ask for a replan.

        ``release``: the message is the subscription's own; its data is
        emptied once decoded (:func:`conversions.release_data`), so that only
        the decoded field lives on while it is prepared (the subscription's
        callbacks pass True; a caller that keeps the message, False).
        """
        receipt = time.monotonic()
        if source == 'wave_field':
            self._warm_stop.set()   # its plan is next: the miniature one gives way (warm_plan)
        with self._lock:
            self._seen.add(source)
        try:
            field, stamp = decode(msg)
            if release:
                cv.release_data(msg)    # the field holds its own copy of the values
                memory.trim()           # and the take's and the decode's freed pages go back
            extra = self._door(field, stamp, source)
            decode_ms = (time.monotonic() - receipt) * 1e3
            field, prepared = self._prepare(field, source)
            entry = (field, stamp, receipt, extra)
            with self._lock:
                waves, held = self._waves, {'current_field': self._currents,
                                            'wind_field': self._wind}
            if source in _CLOCKED:
                self._same_clock(waves, entry, source)
        except PlanningError as err:
            self._refuse(err, source)
            return
        except Exception as err:  # noqa: B902 - a message must never kill the node
            self._refuse(MessageError(ErrorCode.UNKNOWN, f'{source}: {str(err)[:200]}'), source)
            return
        dropped = {}
        if source == 'wave_field':
            for other, value in held.items():
                try:
                    self._same_clock(entry, value, other)
                except PlanningError as err:
                    dropped[other] = str(err)
        with self._lock:
            setattr(self, _SLOTS[source], entry)
            if source == 'wave_field':
                self._prepared = prepared
            for other in dropped:
                setattr(self, _SLOTS[other], None)
            self._decode_ms[source] = decode_ms
        for other, why in dropped.items():
            self.get_logger().warning(f'the held {other} is dropped: {why}')
        del field, entry, prepared
        memory.trim()    # the decode's and the fill's temporaries (several times the field)
        ready_ms = (time.monotonic() - receipt) * 1e3
        rss, peak = memory.resident_mb()
        self.get_logger().info(f'{source}: decoded in {decode_ms:.0f} ms, ready to plan in '
                               f'{ready_ms:.0f} ms (resident {rss:.0f} MB, peak {peak:.0f} MB)')
        self._accept(source)
        self._new_input(source, receipt)
        self._request_replan()

    def _on_wave_field(self, msg, release=False):
        self._on_field(msg, 'wave_field', lambda m: cv.cloud_to_wave_field(m, self._frame),
                       release)

    def _on_current_field(self, msg, release=False):
        self._on_field(msg, 'current_field',
                       lambda m: cv.cloud_to_current_field(m, self._frame), release)

    def _on_wind_field(self, msg, release=False):
        self._on_field(msg, 'wind_field', lambda m: cv.cloud_to_wind_field(m, self._frame),
                       release)

    def _on_land_mask(self, msg, release=False):
        unknown = self.get_parameter('land_mask.unknown_is_land').value
        self._on_field(msg, 'land_mask',
                       lambda m: cv.grid_to_land_mask(m, self._frame, unknown), release)

    def _subscribe_field(self, msg_type, topic, take, group):
        """Subscribe ``take`` (one of the four above) to a latched field topic; it releases."""
        return self.create_subscription(msg_type, topic, lambda msg: take(msg, release=True),
                                        LATCHED_QOS, callback_group=group)

    def _position(self, msg, what):
        """Return the (x, y) of a pose checked at the door (frame, finite, on the chart)."""
        xy = cv.pose_xy(msg, self._frame, what)
        cv.check_on_chart(xy[0], xy[1], self._chart, what, ErrorCode.INVALID_POSE)
        return xy

    def _on_goal(self, msg):
        try:
            goal = self._position(msg, 'goal_pose')
        except PlanningError as err:
            self._refuse(err, 'goal_pose')
            return
        self._set_goal(goal, cv.stamp_to_ns(msg.header.stamp), 'goal_pose')

    def _set_goal(self, goal, stamp_ns, source):
        key = (source, stamp_ns, goal)
        with self._lock:
            repeated = key == self._goal_msg   # the same goal from both subscriptions
            self._goal_msg = key
            self._goal_xy = goal
            self._goal_src = source
        self._accept(source)
        if not repeated:
            self._new_input(source)
            self._request_replan()

    def _on_start(self, msg):
        try:
            start = self._position(msg, 'start_pose')
        except PlanningError as err:
            self._refuse(err, 'start_pose')
            return
        with self._lock:
            self._start_xy = start
            self._start_src = 'start_pose'
        self._accept('start_pose')

    def _fix_xy(self, msg, what):
        """
        Return the chart (x, y) of a NavSatFix checked at the door.

        Refused (INVALID_POSE) with the topic and value: a status of NO_FIX
        or one NavSatStatus does not define (STATUS_UNKNOWN is taken with a
        warning, :mod:`navsat`), a non-finite or out-of-range latitude or
        longitude, a flat chart (no place on the earth), or a position off
        the chart's valid domain.
        """
        code = ErrorCode.INVALID_POSE
        warning = navsat.check_status(msg.status.status, what)
        lat, lon = float(msg.latitude), float(msg.longitude)
        if not (math.isfinite(lat) and math.isfinite(lon)):
            raise MessageError(code, f'{what}: latitude and longitude must be finite, got '
                               f'({cv.num(lat)}, {cv.num(lon)}) deg')
        if abs(lat) > cv.MAX_LAT_DEG or abs(lon) > 360.0:
            raise MessageError(code, f'{what}: latitude must be within ±{cv.num(cv.MAX_LAT_DEG)}'
                               f' deg and longitude within ±360 deg, got ({cv.num(lat)}, '
                               f'{cv.num(lon)}) deg')
        if self._chart is None:
            raise MessageError(code, f'{what}: a fix needs chart.projection lambert (the '
                               'flat chart has no place on the earth)')
        x, y = self._chart.to_chart(lat, lon)
        x, y = float(x), float(y)
        cv.check_on_chart(x, y, self._chart, what, code)
        if warning:
            self.get_logger().warning(warning, throttle_duration_sec=60.0)
        return x, y

    def _on_goal_fix(self, msg):
        try:
            goal = self._fix_xy(msg, 'goal_fix')
        except PlanningError as err:
            self._refuse(err, 'goal_fix')
            return
        self._set_goal(goal, cv.stamp_to_ns(msg.header.stamp), 'goal_fix')

    def _on_start_fix(self, msg):
        try:
            start = self._fix_xy(msg, 'start_fix')
        except PlanningError as err:
            self._refuse(err, 'start_fix')
            return
        with self._lock:
            self._start_xy = start
            self._start_src = 'start_fix'
        self._accept('start_fix')

    def builtin_land(self, wave_field, spacing_m):
        """
        Return the shipped coastline over the wave field's box on the chart (a LandMask).

        Cell :func:`~ship_routing.geo.coastline.cell_for_spacing` of the
        station spacing, widened to at most ``coastline.MAX_CELLS`` cells;
        computed once per box and cell.  Raises MessageError (253) when the
        coastline cannot be loaded.
        """
        x0, x1 = float(wave_field.x[0]), float(wave_field.x[-1])
        y0, y1 = float(wave_field.y[0]), float(wave_field.y[-1])
        cell = coastline.cell_for_spacing(spacing_m)
        key = (x0, x1, y0, y1, cell)
        with self._coast_lock:
            if self._coast[0] == key:
                return self._coast[1]
            x, y = coastline.box_axes(x0, x1, y0, y1, spacing_m)
            nx, ny, cell = x.size, y.size, float(x[1] - x[0])
            began = time.monotonic()
            try:
                mask = coastline.builtin_land_mask(self._chart, x, y)
            except (coastline.CoastlineError, ValueError) as err:
                raise MessageError(ErrorCode.INVALID_LAND_MASK, f'land.builtin: {err}') \
                    from None
            self._coast = (key, mask)
        self.get_logger().info(f'land.builtin: the shipped coastline on {nx}x{ny} cells of '
                               f'{cv.num(cell)} m in {time.monotonic() - began:.2f} s')
        return mask

    def prepared_waves(self, field, prepared, cells):
        """
        Return the held wave ``field``'s :class:`received_waves.Prepared` filled ``cells`` cells.

        ``prepared`` the one made at receipt; when ``sea_over_land_cells``
        changed since, the received values refilled (or a field put in
        without one, prepared now), cached while the field is held.
        """
        if prepared is not None and prepared.field is field and prepared.cells == cells:
            return prepared
        with self._fill_lock:
            key, made = self._refilled
            if key is not None and key[0] is field and key[1] == cells:
                return made
        if prepared is not None and prepared.field is field:
            made = received_waves.refill(prepared, cells)
        else:
            made = received_waves.prepare(field, cells)
        with self._fill_lock:
            self._refilled = ((field, cells), made)
        return made

    def guarded(self, land_mask, prepared):
        """
        Return ``land_mask`` with the coast guard where ``prepared``'s fill opened the waves.

        The same object for the same land and field (cached: the underway
        link keys its voyage by the land's identity).
        """
        if land_mask is None or prepared is None or prepared.opened is None:
            return land_mask
        with self._fill_lock:
            key, made = self._guarded
            if key is not None and key[0] is land_mask and key[1] is prepared:
                return made
        made = guard_land(land_mask, prepared.opened)
        with self._fill_lock:
            self._guarded = ((land_mask, prepared), made)
        return made

    def held_prepared(self, wave_field):
        """Return the Prepared of the held ``wave_field`` (made at receipt), or None."""
        with self._lock:
            prepared = self._prepared
        return prepared if prepared is not None and prepared.field is wave_field else None

    def inputs_ready(self):
        """
        Return True once the wave field is in and no latched field is still on its way.

        A field is on its way while its topic has a publisher but delivered
        nothing yet, for at most ``startup_wait_s`` after activation.
        """
        with self._lock:
            if self._waves is None:
                return False
            seen, since = set(self._seen), time.monotonic() - self._activated_at
        if since > self.get_parameter('startup_wait_s').value:
            return True
        return all(source in seen or self.count_publishers(source) == 0
                   for source in ('current_field', 'wind_field', 'land_mask'))

    def _on_plan_route(self, request, response, source='plan_route', cancelled=None):
        """
        Answer a GetPlan request (``source`` names the caller in refusals).

        The ``compute_path_to_pose`` action calls it too, with ``cancelled``
        (returns True once its goal is to be canceled).
        """
        response.plan = self._empty_path()
        if not self._active:
            self._report(NOT_ACTIVE, 'NOT_ACTIVE', f'{source}: the node is '
                         f'{self._state_label()}, not active', source)
            return response
        try:
            if request.start.header.frame_id == '':
                with self._lock:
                    start = self._start_xy   # an empty start: the current start
                    start_src = self._start_src
            else:
                start = self._position(request.start, f'{source} start')
                start_src = f'the {source} request'
            goal = self._position(request.goal, f'{source} goal')
            tolerance = float(request.tolerance)
            if not (math.isfinite(tolerance) and tolerance >= 0.0):
                raise MessageError(ErrorCode.INVALID_POSE, f'{source} tolerance must be '
                                   f'finite and >= 0 m, got {cv.num(tolerance)}')
            tolerance = min(tolerance, cv.MAX_CHART_M)
        except PlanningError as err:
            self._refuse(err, source)
            return response
        wait_s = self.get_parameter('startup_wait_s').value
        deadline = time.monotonic() + wait_s
        while not self.inputs_ready() and time.monotonic() < deadline:
            if self._stop.wait(0.02):
                return response
        with self._lock:
            missing = self._waves is None
        if missing:
            self._refuse(MessageError(ErrorCode.NO_WAVE_FIELD, 'no wave_field received '
                                      f'within startup_wait_s {cv.num(wait_s)} s'),
                         source)
            return response
        path = self._serve(start, goal, source, cancelled, tolerance, start_src)
        if path is not None:
            response.plan = path
        return response

    def _serve(self, start, goal, source='plan_route', cancelled=None, tolerance_m=0.0,
               start_src=None):
        """
        Solve a request beside the replan thread; answer within solver.timeout_s.

        ``tolerance_m`` (GetPlan's): a goal that is not navigable is moved to the
        nearest navigable one within it, as Nav2's planners do.
        """
        timeout = self.get_parameter('solver.timeout_s').value
        with self._lock:
            job = Job(source, self._generation, timeout, self._stop,
                      field_preemptible=False)
            stale = self._replan_job
        if stale is not None:
            stale.cancel()   # this request makes the running replan obsolete
        box = {}
        done = threading.Event()

        def solve():
            try:
                box['path'] = self._run(job, source, start, goal, tolerance_m, start_src)
            finally:
                self._solves.release()
                done.set()
        path = None
        if not self._solves.acquire(timeout=timeout):
            self._timed_out(job, source)
        else:
            threading.Thread(target=solve, name='plan_route', daemon=True).start()
            while not done.wait(min(0.05, max(0.0, job.deadline - time.monotonic()))):
                if time.monotonic() >= job.deadline or (cancelled is not None and cancelled()):
                    break
            if done.is_set() or 'path' in box:
                path = box.get('path')
            elif cancelled is not None and cancelled():
                job.cancel()   # the caller gave up: no answer, and no refusal to report
            else:
                self._timed_out(job, source)
        if path is None and stale is not None:
            self._request_replan()   # the cancelled replan is still wanted
        return path

    def compute_path(self, goal, cancelled=lambda: False, feedback=lambda: None):
        """
        Answer a ComputePathToPose goal as plan_route does; return a nav2_action.Outcome.

        ``goal`` has ``goal``, ``start``, ``use_start`` (:mod:`nav2_action`);
        ``feedback()`` is called when the solve starts, ``cancelled()`` is
        polled while it runs (True: the solve stops and the outcome is
        canceled).  A refusal carries its code and reason.
        """
        began = time.monotonic()
        source = nav2_action.NAME
        request = GetPlan.Request()
        start = nav2_action.start_pose(goal)
        if start is not None:
            request.start = start    # else an empty start: the current one
        request.goal = goal.goal
        feedback()
        path = self._on_plan_route(request, GetPlan.Response(), source, cancelled).plan
        elapsed = time.monotonic() - began
        if cancelled():
            return nav2_action.Outcome(self._empty_path(), int(ErrorCode.NONE), 'canceled',
                                       elapsed, canceled=True)
        if path.poses:
            return nav2_action.Outcome(path, int(ErrorCode.NONE), '', elapsed)
        with self._lock:
            code, reason, where = self._error
        if where != source or code == ErrorCode.NONE:
            code, reason = int(ErrorCode.UNKNOWN), f'{source}: no plan'
        return nav2_action.Outcome(path, int(code), reason, elapsed)

    def _on_compute_path_to_pose(self, goal_handle):
        outcome = self.compute_path(
            goal_handle.request, cancelled=lambda: goal_handle.is_cancel_requested,
            feedback=lambda: goal_handle.publish_feedback(nav2_action.ACTION.Feedback()))
        nav2_action.finish(goal_handle, outcome)
        return nav2_action.fill_result(nav2_action.ACTION.Result(), outcome)

    def _timed_out(self, job, source):
        job.cancel()
        self._refuse(MessageError(ErrorCode.TIMEOUT, f'{source}: no plan within '
                                  f'solver.timeout_s {cv.num(job.timeout_s)} s'), source)

    # --- planning -----------------------------------------------------------

    def _request_replan(self):
        if self.get_parameter('replan_on_field').value:
            self._wake.set()

    def _replan_loop(self):
        try:
            self._replan_forever()
        except Exception:  # noqa: B902 - rclpy's SIGINT handler ends the context first
            if self.context.ok() and not self._stop.is_set():
                raise

    def _replan_forever(self):
        field_preemptible = True
        pending = False   # a replan waits for inputs_ready (latched fields on their way)
        while not self._stop.is_set():
            if not self._wake.wait(timeout=0.25) and not pending:
                continue
            self._wake.clear()
            if self._stop.is_set():
                break
            pending = False
            if not self._active or self._goal_xy is None:
                continue
            if not self.inputs_ready():
                pending = self._waves is not None
                continue
            if self._underway.step():   # issue #19: a fix is in: plan and replan underway
                continue
            with self._lock:
                job = Job('replan', self._generation,
                          self.get_parameter('solver.timeout_s').value, self._stop,
                          field_preemptible)
                self._replan_job = job
            try:
                self._run(job, 'replan')
            finally:
                with self._lock:
                    if self._replan_job is job:
                        self._replan_job = None
            # A replan a field pre-empted is followed by one that may finish.
            field_preemptible = not job.field_preempted

    def _empty_path(self):
        path = Path()
        path.header.frame_id = self._frame
        path.header.stamp = self.get_clock().now().to_msg()
        return path

    def _departure_ns(self, text, wave_stamp_ns):
        text = text.strip()
        if text == '':
            return wave_stamp_ns
        departure = self.get_clock().now().nanoseconds if text == 'now' else cv.parse_utc(text)
        if abs(departure - wave_stamp_ns) > cv.MAX_FORECAST_S * 10 ** 9:
            raise MessageError(ErrorCode.NO_VALID_PATH, f'departure_time {text!r} is more '
                               f'than {cv.MAX_FORECAST_S} s from the wave_field valid time')
        return departure

    def _true_heading(self):
        chart = self._chart
        if chart is None:
            return None

        def true_deg(yaw, x, y):
            lat, lon = chart.to_geographic(x, y)
            return chart.yaw_to_true_deg(yaw, lat, lon)
        return true_deg

    def _warm_kernels(self):
        """Plan warm_plan's miniature sea (its own thread): the first plan's kernels loaded."""
        began = time.monotonic()
        try:
            ship, settings, p = self._settings()
            warm_plan.run(ship, settings, p['sea_over_land_cells'], stop=self._warm_stop.is_set)
        except (warm_plan.Stopped, PlanningError) as err:
            # A plan began (it loads what it needs), or the settings need the fields first.
            self.get_logger().debug(f'warm_plan: stopped after {time.monotonic() - began:.2f} s'
                                    f' ({type(err).__name__})')
            return
        except Exception as err:  # noqa: B902 - a miniature plan must never fail the node
            self.get_logger().warning(f'warm_plan: the miniature plan failed ({str(err)[:200]});'
                                      ' the first plan loads its kernels itself')
            return
        self.get_logger().debug(f"warm_plan: the first plan's kernels loaded in "
                                f'{time.monotonic() - began:.2f} s')

    def _solve(self, job, inputs, tolerance_m=0.0):
        """Return the plan's products for ``inputs``; raise MessageError or _Cancelled."""
        self._warm_stop.set()               # a real plan: the miniature one gives way
        waves, prepared, currents, wind, land, start, goal = inputs
        if waves is None:
            raise MessageError(ErrorCode.NO_WAVE_FIELD, 'no wave_field received yet')
        ship, settings, p = self._settings()
        held, wave_stamp, _, scale = waves
        prepared = self.prepared_waves(held, prepared, p['sea_over_land_cells'])
        wave_field = prepared.field
        departure_ns = self._departure_ns(p['departure_time'], wave_stamp)
        departure_s = (departure_ns - wave_stamp) * 1e-9
        current_field = None
        if currents is not None:
            current_field = planning.shift_times(currents[0], (currents[1] - wave_stamp) * 1e-9)
        wind_field = None
        if wind is not None:
            wind_field = planning.shift_times(wind[0], (wind[1] - wave_stamp) * 1e-9)
        land_mask = None if land is None else land[0]
        if land_mask is None and p['land.builtin'] and self._chart is not None:
            land_mask = self.builtin_land(wave_field, settings.spacing_m)
        land_mask = self.guarded(land_mask, prepared)
        start, goal = self._off_land(start, goal, land_mask)
        if tolerance_m > 0.0:
            # GetPlan's tolerance, as Nav2 honours it: the nearest navigable goal within it.
            goal, moved = planning.nearest_goal(goal, tolerance_m, wave_field, current_field,
                                                land_mask, settings.max_hs_m, departure_s,
                                                wind_field)
            if moved > 0.0:
                self.get_logger().warning(
                    f'plan_route: the goal is not navigable; planning to the nearest navigable '
                    f'goal {cv.num(moved)} m away, within the tolerance '
                    f'{cv.num(tolerance_m)} m')
        # The end points against the unlimited sea first: the height limit's own reason.
        planning.check_end_points(start, goal, wave_field, current_field, land_mask,
                                  settings.max_hs_m, departure_s, wind=wind_field)
        kwargs = {'cancel': job} if PLAN_TAKES_CANCEL else {}
        try:
            hazards = self._hazards.masks(p, wave_field, settings.spacing_m)
            penalty = self._hazards.penalty(p)
        except ValueError as err:
            raise MessageError(ErrorCode.NO_VALID_PATH, str(err)) from None
        if hazards:
            kwargs['hazards'] = hazards      # zones and shallow water, as land (issue #21)
        if penalty is not None:
            kwargs['penalty'] = penalty      # zones crossed at a price (issue #21)
        try:
            voyage = objective_params.voyage(p, wave_field, start, goal, departure_s,
                                             departure_ns)
            if voyage is not None:
                rules = safety_rules(p)
                if rules is not None and rules.avoided:
                    voyage = dataclasses.replace(voyage, safety=rules)   # its speeds keep out
                ship = voyage.ship_at(voyage.power_limit_kw)
        except ValueError as err:
            raise MessageError(ErrorCode.NO_VALID_PATH, f'ship.file / objective: {err}') \
                from None
        if voyage is not None:
            kwargs['voyage'] = voyage        # issue #20: the ship file's objective and speeds
        if wind_field is not None:
            why = why_no_wind(ship, None if voyage is not None else p['ship.model'])
            if why is not None:          # never ignored: a ship that takes no wind refuses it
                raise MessageError(ErrorCode.INVALID_WIND_FIELD,
                                   f'wind_field: {why}, or stop publishing wind_field')
            kwargs['wind'] = wind_field
        try:
            result = planning.plan(ship, wave_field, start, goal, settings,
                                   currents=current_field, land=land_mask,
                                   departure_time_s=departure_s, chart_scale=scale, **kwargs)
        except Exception as err:  # noqa: B902 - PlanCancelled, whatever its base class
            if PlanCancelled is None or not isinstance(err, PlanCancelled):
                raise
            if job.timed_out() and not job.cancelled:
                raise MessageError(ErrorCode.TIMEOUT, 'solve cancelled after '
                                   f'solver.timeout_s {cv.num(job.timeout_s)} s') from None
            raise _Cancelled() from None
        if job.cancelled:
            raise _Cancelled()
        if job.timed_out():
            raise MessageError(ErrorCode.TIMEOUT, f'solve took {cv.num(result.solve_s)} s, '
                               f'longer than solver.timeout_s {cv.num(job.timeout_s)} s')
        route = result.route
        eta = np.asarray(route.eta_s, dtype=float)
        if not (np.all(np.isfinite(eta)) and np.all(np.diff(eta) > 0.0)):
            raise MessageError(ErrorCode.NO_VALID_PATH, 'the solver ETAs are not finite '
                               'and strictly increasing: ' + route.message)
        path = cv.route_to_path(route, self._frame, departure_ns)
        stamps = np.array([cv.stamp_to_ns(p.header.stamp) for p in path.poses], dtype=np.int64)
        if not np.all(np.diff(stamps) >= MIN_ETA_STEP_NS):
            # Legs sailed in less than a microsecond (an arbitrary field of metre cells): a
            # stamp read as float seconds (resolution about 0.24 us today) would not increase.
            k = int(np.flatnonzero(np.diff(stamps) < MIN_ETA_STEP_NS)[0])
            raise MessageError(ErrorCode.NO_VALID_PATH, f'waypoints {k} and {k + 1} are less '
                               f'than {MIN_ETA_STEP_NS} ns apart in time '
                               f'({cv.num(eta[k + 1] - eta[k])} s): the path cannot carry '
                               'increasing ETAs')
        gc_eta = np.asarray(result.great_circle.eta_s, dtype=float)
        if math.isfinite(route.great_circle_time_s) and np.all(np.isfinite(gc_eta)):
            gc_xy, gc_eta, gc_heading = planning.great_circle_arrays(result.great_circle)
            gc_path = cv.arrays_to_path(gc_xy, gc_eta, gc_heading, self._frame, departure_ns)
        else:
            # Not navigable as sailed (land, no data, a hard limit): no great circle to show,
            # rather than one with ETAs the diagnostics contradict.
            gc_path = cv.arrays_to_path(np.zeros((0, 2)), [], [], self._frame, departure_ns)
        markers = cv.route_markers(path, p['markers.label_every'], scale_m=p['markers.scale_m'],
                                   true_heading=self._true_heading())
        safety = safety_report.plan_values(ship, wave_field, route, safety_rules(p),
                                           current_field, land_mask, settings.min_speed_ms,
                                           scale, penalty, wind_field)
        safety.update(objective_params.diagnostic_values(route, voyage, departure_ns))
        speeds = speed_array(objective_params.speed_per_pose(route))
        return result, path, gc_path, markers, departure_ns, goal, safety, speeds

    def _off_land(self, start, goal, land):
        """
        Return the end points with one in a land cell (a harbour) moved to the sea.

        As the command line does (:func:`planning.off_land`, at most
        ``planning.MAX_END_MOVE_NM``); each move is a warning (logged once
        per end point, and on the diagnostics while the plan stands).
        """
        ends, notes = [], []
        for label, xy in (('start', start), ('goal', goal)):
            moved, dist = planning.off_land(xy, land)
            ends.append(moved)
            if dist > 0.0:
                notes.append(f'{label} ({cv.num(xy[0])}, {cv.num(xy[1])}) m lies in a land cell '
                             f'(e.g. a harbour): moved {m_to_nm(dist):.1f} n mi to the nearest '
                             f'navigable cell ({cv.num(moved[0])}, {cv.num(moved[1])}) m')
        note = '; '.join(notes)
        with self._lock:
            repeated, self._end_note = note == self._end_note, note
        if note and not repeated:
            self.get_logger().warning(note)
        return ends[0], ends[1]

    def _run(self, job, source, start_xy=None, goal_xy=None, tolerance_m=0.0, start_src=None):
        """Plan as :meth:`_plan_once` does, then give the solve's freed memory back."""
        try:
            return self._plan_once(job, source, start_xy, goal_xy, tolerance_m, start_src)
        finally:
            memory.trim()

    def _plan_once(self, job, source, start_xy=None, goal_xy=None, tolerance_m=0.0,
                   start_src=None):
        """
        Plan with the newest inputs, publish and return the path (None if none).

        ``start_xy``/``goal_xy`` (a service request) replace the active ones
        when the plan succeeds (the goal as moved within ``tolerance_m``).
        Never raises: failures are refused with the error code of SPEC §6 and
        the inputs that caused them, unless the job was cancelled (then silent).
        """
        with self._lock:
            waves, currents, land = self._waves, self._currents, self._land
            wind, prepared = self._wind, self._prepared
            start = self._start_xy if start_xy is None else start_xy
            goal = self._goal_xy if goal_xy is None else goal_xy
            sources = (self._start_src if start_xy is None
                       else start_src or 'the plan_route request',
                       self._goal_src if goal_xy is None else 'the plan_route request')
            newest = self._newest_input
        try:
            result, path, gc_path, markers, departure_ns, goal, safety, speeds = self._solve(
                job, (waves, prepared, currents, wind, land, start, goal), tolerance_m)
        except _Cancelled:
            return None
        except PlanningError as err:
            if not job.cancelled:
                self._refuse(MessageError(err.code, str(err) + self._inputs_named(
                    err.code, sources, waves, currents, land, wind)), source)
            return None
        except Exception as err:  # noqa: B902 - the node must keep running
            if not job.cancelled:
                self._refuse(MessageError(ErrorCode.UNKNOWN, f'planning failed: '
                                          f'{str(err)[:200]}'), source)
            return None
        route = result.route
        with self._pub_lock:
            if job.cancelled or not self._configured or not self.context.ok():
                return None
            if job.generation >= self._published_generation:
                try:
                    self._path_pub.publish(path)
                    self._gc_pub.publish(gc_path)
                    self._marker_pub.publish(markers)
                    self._speed_pub.publish(speeds)
                except Exception:  # noqa: B902 - the context may end during shutdown
                    if self._stop.is_set() or not self.context.ok():
                        return None
                    raise
                self._published_generation = job.generation
        published = time.monotonic()
        # From the input that triggered the replan (the newest accepted one), not the field.
        latency = (published - newest) * 1e3 if source == 'replan' and newest > 0 else math.nan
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
            'great_circle_note': '' if gc_path.poses else
            'the great circle is not navigable as sailed: no great_circle_path',
            **safety,
        }
        warning = ''
        if not route.converged:
            warning = 'solver did not converge: ' + route.message
        elif result.held_forecast:
            warning = 'the voyage outlasts the forecast: its last slab was held'
        elif route.warnings:
            warning = '; '.join(route.warnings)
        warning = warning or self._end_note
        with self._lock:
            self._values = values
            self._plan = path
            self._shown = (path, gc_path, markers, speeds)
            self._plan_inputs = newest
            self._error = (ErrorCode.NONE, '', '')
            self._warning = warning
            if start_xy is not None:
                self._start_xy, self._goal_xy = start_xy, goal
                self._start_src, self._goal_src = sources
        self.get_logger().info(
            f'{source}: {len(path.poses)} waypoints, {values["travel_time_h"]:.2f} h '
            f'(great circle {values["great_circle_time_h"]:.2f} h), {route.sweeps} sweeps '
            f'in {values["solve_ms"]:.0f} ms from the {result.start} start')
        self.publish_diagnostics()
        return path

    def _inputs_named(self, code, sources, waves, currents, land, wind=None):
        """Return ' (…)': the inputs behind a refusal of code 203-208 (start, goal, fields)."""
        start, goal = sources
        if code in (ErrorCode.START_OUTSIDE_MAP, ErrorCode.START_OCCUPIED):
            return f' (start from {start})'
        if code in (ErrorCode.GOAL_OUTSIDE_MAP, ErrorCode.GOAL_OCCUPIED):
            return f' (goal from {goal})'
        if code not in (ErrorCode.TIMEOUT, ErrorCode.NO_VALID_PATH):
            return ''
        named = [f'start from {start}', f'goal from {goal}']
        for topic, entry in (('wave_field', waves), ('current_field', currents),
                             ('wind_field', wind), ('land_mask', land)):
            if entry is not None:
                named.append(f'{topic} of {cv.ns_to_utc(entry[1]):%Y-%m-%dT%H:%MZ}')
        if land is None and self.get_parameter('land.builtin').value and \
                self._chart is not None:
            named.append('the built-in coastline')
        return ' (' + ', '.join(named) + ')'

    def plan_now(self, source='replan', start_xy=None, goal_xy=None):
        """Plan now in this thread (no timeout beyond solver.timeout_s); return the path."""
        with self._lock:
            job = Job(source, self._generation, self.get_parameter('solver.timeout_s').value,
                      self._stop, field_preemptible=False)
        return self._run(job, source, start_xy, goal_xy)

    # --- diagnostics ----------------------------------------------------------

    def diagnostic_status(self):
        """Return the DiagnosticStatus of SPEC §6: OK, WARN or ERROR with the values."""
        with self._lock:
            values = dict(self._values)
            code, reason, source = self._error
            stale = self._plan is not None and self._newest_input > self._plan_inputs
            plan, warning = self._plan, self._warning
            waves, goal, active = self._waves, self._goal_xy, self._active
            refused = self._param_refusal
            inputs = {'has_wave_field': waves is not None,
                      'has_current_field': self._currents is not None,
                      'has_wind_field': self._wind is not None,
                      'has_land_mask': self._land is not None,
                      'wave_decode_ms': self._decode_ms.get('wave_field', math.nan),
                      'lifecycle_state': self._state_label()}
        values.update(error_code=int(code), error_msg=reason, parameter_refused=refused,
                      **inputs)
        values.update(self._underway.values())   # issue #19: cross-track, to go, replans
        if code != ErrorCode.NONE:
            level = DiagnosticStatus.ERROR
            message = reason if reason.startswith(source) else f'{source}: {reason}'
        elif not active:
            level = DiagnosticStatus.WARN
            message = (f'{inputs["lifecycle_state"]}: planned_path is empty until activated'
                       + ('' if plan is None else ' (the last plan is kept)'))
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
        name = self.get_fully_qualified_name()   # two ships in two namespaces differ
        return cv.diagnostic_status(f'{name}: route', name, level, message, values)

    def publish_diagnostics(self):
        """Publish the status on /diagnostics (once configured, while the context lives)."""
        msg = DiagnosticArray(status=[self.diagnostic_status()])
        msg.header.stamp = self.get_clock().now().to_msg()
        with self._pub_lock:
            if not self._configured or self._stop.is_set() or not self.context.ok():
                return
            try:
                self._diag_pub.publish(msg)
            except Exception:  # noqa: B902 - the context may end during shutdown
                if not self.context.ok():
                    return
                raise

    def shutdown(self):
        """Stop the planning thread and cancel running solves (call before destroy_node)."""
        self._stop.set()
        self._wake.set()
        self._warm_stop.set()
        if self._worker is not threading.current_thread():
            self._worker.join(timeout=2.0)
        if self._warm is not None and self._warm is not threading.current_thread():
            self._warm.join(timeout=2.0)

    def busy(self):
        """Return True while a solve thread still runs (the solver could not be cancelled)."""
        return self._worker.is_alive() or any(
            t.name == 'plan_route' and t.is_alive() for t in threading.enumerate())


def _autostart(node):
    if node.get_parameter('autostart').value:
        node.trigger_configure()
        node.trigger_activate()


def main(args=None):
    """Run the route_planner node until SIGINT or SIGTERM; exit 0 with no traceback."""
    state = {}
    dds_profile.use_shipped_profile()   # readers free a taken message (before rclpy.init)
    blas_threads.limit()                # its spinning workers would take the plan's cores

    def stop(node):
        node.shutdown()
        state['busy'] = node.busy()
    status = lifetime.run('route_planner', RoutePlanner, args,
                          executor=lambda: MultiThreadedExecutor(num_threads=4),
                          start=_autostart, stop=stop)
    if state.get('busy'):
        # A solve that cannot be cancelled must not hold the process: nothing is left to do.
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)
    return status


if __name__ == '__main__':
    sys.exit(main())
