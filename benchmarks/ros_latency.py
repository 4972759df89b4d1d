# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Latency of the route_planner node from a 500×500 wave field to the published path.

Starts ``route_planner`` as a subprocess in a ROS domain of its own on
loopback, gives it a goal, then publishes Hamilton's sea (SPEC §5) as a
``wave_field`` again and again (a new stamp each time, so each is a new
field and a new departure) and times, per run:

* ``end_to_end_ms``: from this process publishing the field to it receiving
  the ``planned_path`` (serialisation and DDS transport of the field
  included);
* ``field_to_path_ms``: the node's own measure, from its wave_field callback
  receiving the message to publishing the path (``/diagnostics``);
* ``decode_ms`` (PointCloud2 -> validated field) and ``solve_ms`` (the
  solver) within it.

Prints a table and the medians.  Usage::

    python benchmarks/ros_latency.py [--runs 5] [--nx 500] [--ny 500]
"""

import argparse
import os
import statistics
import sys
import tempfile
import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
import numpy as np
from sensor_msgs.msg import PointCloud2
from ship_routing.ros import conversions as cv
from ship_routing.ros import launcher as h
from ship_routing.ros import route_planner as rp
from ship_routing.sea import hamilton_sea
from ship_routing.units import nm_to_m

VALID_NS = cv.parse_utc('2026-01-15T00:00:00Z')


def parse_args(argv=None):
    """Return the command-line options."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--runs', type=int, default=5, help='timed runs (default 5)')
    parser.add_argument('--nx', type=int, default=500, help='grid cells along x')
    parser.add_argument('--ny', type=int, default=500, help='grid cells along y')
    parser.add_argument('--hmax-ft', type=float, default=20.0, help='Hmax of the sea (ft)')
    parser.add_argument('--transition-nm', type=float, default=2.0,
                        help='head/following transition band of the sea (n mi)')
    parser.add_argument('--tolerance-nm', type=float, default=0.001,
                        help='solver tolerance (n mi)')
    parser.add_argument('--timeout', type=float, default=300.0, help='seconds per run')
    return parser.parse_args(argv)


def main(argv=None):
    """Run the benchmark and print the table."""
    args = parse_args(argv)
    x = np.linspace(0.0, nm_to_m(4800.0), args.nx)
    y = np.linspace(nm_to_m(-1200.0), nm_to_m(1200.0), args.ny)
    sea = hamilton_sea.HamiltonSea(args.hmax_ft, transition_nm=args.transition_nm)
    waves = sea.to_wave_field(x, y)
    cloud = cv.wave_field_to_cloud(waves, 'map', VALID_NS)
    print(f'wave_field {args.nx}x{args.ny}: {len(cloud.data) / 1e6:.1f} MB, '
          f'{args.runs} runs, solver tolerance {args.tolerance_nm} n mi')
    domain = h.domain_id(77)
    log_dir = tempfile.mkdtemp(prefix='ros_latency_')
    os.environ.update(ROS_LOG_DIR=log_dir)
    params = {'solver.tolerance_nm': args.tolerance_nm, 'land.builtin': 'false'}
    rows = []
    with h.running(lambda: h.NodeProcess(h.ROUTE_PLANNER, domain, log_dir, params)) as procs:
        client = h.Client(domain, 'ros_latency')
        try:
            paths = client.subscribe(Path, 'planned_path', rp.LATCHED_QOS)
            diags = client.subscribe(DiagnosticArray, '/diagnostics', 10)
            wave_pub = client.node.create_publisher(PointCloud2, 'wave_field', rp.LATCHED_QOS)
            goal_pub = client.node.create_publisher(PoseStamped, 'goal_pose', rp.POSE_QOS)
            if not h.wait_until(lambda: wave_pub.get_subscription_count() > 0
                                and goal_pub.get_subscription_count() > 0, 60.0):
                raise SystemExit('route_planner did not come up:\n' + procs[0].log())
            goal = PoseStamped()
            goal.header.frame_id = 'map'
            goal.pose.position.x = nm_to_m(4800.0)
            goal_pub.publish(goal)
            for run in range(args.runs + 1):  # run 0 warms up
                stamp = VALID_NS + run * 10 ** 9
                cloud.header.stamp = cv.ns_to_stamp(stamp)
                began = time.monotonic()
                wave_pub.publish(cloud)
                path = client.wait_for_message(
                    paths, lambda m, s=stamp: cv.stamp_to_ns(m.header.stamp) == s, args.timeout)
                end_to_end = (time.monotonic() - began) * 1e3
                if path is None:
                    raise SystemExit(f'no path within {args.timeout} s:\n' + procs[0].log())
                status = client.wait_for_message(
                    diags, lambda m, s=stamp: _departure(m) == cv.ns_to_utc(s).isoformat(),
                    30.0)
                values = {kv.key: kv.value for kv in status.status[0].values}
                if run:
                    rows.append((run, end_to_end, float(values['field_to_path_ms']),
                                 float(values['wave_decode_ms']), float(values['solve_ms']),
                                 int(values['sweeps']), values['converged']))
        finally:
            client.close()
    print(f'{"run":>3} {"end_to_end_ms":>14} {"field_to_path_ms":>17} {"decode_ms":>10} '
          f'{"solve_ms":>9} {"sweeps":>7} {"converged":>9}')
    for row in rows:
        print(f'{row[0]:>3} {row[1]:>14.0f} {row[2]:>17.0f} {row[3]:>10.0f} {row[4]:>9.0f} '
              f'{row[5]:>7} {row[6]:>9}')
    medians = [statistics.median(r[k] for r in rows) for k in (1, 2, 3, 4)]
    print(f'{"med":>3} {medians[0]:>14.0f} {medians[1]:>17.0f} {medians[2]:>10.0f} '
          f'{medians[3]:>9.0f}')
    return 0


def _departure(msg):
    for status in msg.status:
        for kv in status.values:
            if kv.key == 'departure_utc':
                return kv.value
    return None


if __name__ == '__main__':
    sys.exit(main())
