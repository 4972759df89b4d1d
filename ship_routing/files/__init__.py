# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Files and reports: scenarios, exports, tables and plots."""
