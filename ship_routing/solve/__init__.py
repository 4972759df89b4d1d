# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The solvers: route frames and stations, global search, relaxation, Newton, the planner."""
