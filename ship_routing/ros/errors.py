# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Error codes of the route planner (SPEC §6) as the ROS layer raises them.

Codes 0 and 200-208 are those of Nav2's ``ComputePathToPose`` action; the
250s are this project's own for missing or invalid inputs.
"""

from ship_routing.solve.errors import ErrorCode, PlanningError

__all__ = ['ErrorCode', 'MessageError']


class MessageError(PlanningError):
    """
    A message or request that cannot be used, with the error code that says why.

    A :class:`~ship_routing.solve.errors.PlanningError` (so a ``ValueError``):
    callers that only know the solver's conventions still catch it; ``code``
    is an :class:`ErrorCode` (defined once, in :mod:`ship_routing.solve.errors`).
    """
