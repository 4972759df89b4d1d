# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""An active route_planner in the test's own process, and a wave field put in it (node tests)."""

import contextlib
import time


@contextlib.contextmanager
def active_planner(offset, parameters):
    """
    Yield an active RoutePlanner on its own context and ROS domain (``launcher.domain_id``).

    ``parameters`` a dict of parameter overrides.  Called directly by the
    tests (no executor); shut down, destroyed and its context ended after.
    """
    import rclpy
    from rclpy.parameter import Parameter
    from ship_routing.ros import launcher
    from ship_routing.ros import route_planner as rp
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=launcher.domain_id(offset))
    planner = rp.RoutePlanner(context=context, parameter_overrides=[
        Parameter(name, value=value) for name, value in parameters.items()])
    try:
        planner.trigger_configure()
        planner.trigger_activate()
        yield planner
    finally:
        planner.shutdown()
        planner.destroy_node()
        rclpy.try_shutdown(context=context)


def give_waves(node, field, stamp_ns, scale=None):
    """Put a decoded field in the node as _on_field does (no replan asked)."""
    with node._lock:
        node._waves = (field, stamp_ns, time.monotonic(), scale)
        node._seen.add('wave_field')
