# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Why a plan failed (SPEC §6), defined in this one place for the solver, the node and the CLI.

Codes 0 and 200-208 are those of Nav2's ``ComputePathToPose`` action; the
250s are this project's own for missing or invalid inputs.
"""

import enum


class ErrorCode(enum.IntEnum):
    """Why a plan failed or an input was refused (published in ``/diagnostics``)."""

    NONE = 0
    UNKNOWN = 200
    START_OUTSIDE_MAP = 203
    GOAL_OUTSIDE_MAP = 204
    START_OCCUPIED = 205
    GOAL_OCCUPIED = 206
    TIMEOUT = 207
    NO_VALID_PATH = 208
    NO_WAVE_FIELD = 250
    INVALID_WAVE_FIELD = 251
    INVALID_CURRENT_FIELD = 252
    INVALID_LAND_MASK = 253
    FRAME_MISMATCH = 254
    INVALID_POSE = 255
    NOT_ACTIVE = 256
    INVALID_WIND_FIELD = 257


class PlanningError(ValueError):
    """
    A request that cannot be planned, with the :class:`ErrorCode` that says why.

    A ``ValueError`` subclass, so callers that only know the solver's
    conventions still catch it; ``code`` is an :class:`ErrorCode`; ``route``
    the :class:`~ship_routing.solve.route.Route` the solver ended on, when
    it found one that cannot be sailed (208), for reports that say why.
    """

    def __init__(self, code, message, route=None):
        super().__init__(message)
        self.code = ErrorCode(code)
        self.route = route
