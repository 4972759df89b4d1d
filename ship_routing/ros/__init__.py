# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The ROS 2 layer: the only part of ship_routing that imports rclpy.

``conversions`` turns messages into solver arrays and back, ``errors`` holds
the error codes of SPEC §6, ``planning`` glues the solver together without
ROS, and ``route_planner`` / ``synthetic_sea`` are the nodes.
"""
