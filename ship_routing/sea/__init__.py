# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The sea and the ship: speed models, fields, the Hamilton sea, speed made good, currents."""
