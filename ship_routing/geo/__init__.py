# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Geometry on the earth: sailings (great circle, rhumb line, Ranta) and the Lambert chart."""
