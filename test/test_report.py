# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Presentation: positions as navigators write them, tables, JSON."""

import json
import math

import numpy as np
import pytest
from ship_routing.files import report


@pytest.mark.parametrize('lat, lon, text', [
    (35.0, 140.5, "35°00.0'N 140°30.0'E"),
    (46.0 + 20.0 / 60.0, -124.5, "46°20.0'N 124°30.0'W"),
    (45.0, -35.0, "45°00.0'N 035°00.0'W"),
    (-8.999999, 190.0, "09°00.0'S 170°00.0'W"),   # minutes round up into a degree; wrap
    (0.0, 0.0, "00°00.0'N 000°00.0'E"),
])
def test_position_text(lat, lon, text):
    """Degrees and minutes to 0.1', two-digit latitude, three-digit longitude in ±180°."""
    assert report.position_text(lat, lon) == text


def test_dash_missing_and_table_alignment():
    """Missing values print '-', text columns align left and numbers right."""
    fmt = report.dash_missing('.1f')
    assert fmt(None) == '-' and fmt(math.nan) == '-' and fmt(2.25) == '2.2'
    table = report.format_table([{'a': 'x', 'b': 1.5}, {'a': 'long', 'b': 10.0}],
                                [('a', 'name', 's'), ('b', 'kn', '.1f')])
    assert table.split('\n') == ['name    kn', '----  ----', 'x      1.5', 'long  10.0']


def test_json_makes_numpy_plain_and_infinities_null():
    """to_json gives plain lists and numbers; inf and NaN become null (valid JSON)."""
    out = json.loads(report.to_json({'a': np.array([1.0, 2.0]), 'b': math.inf,
                                     'c': np.float64(3.5), 'd': [np.int64(2)]}))
    assert out == {'a': [1.0, 2.0], 'b': None, 'c': 3.5, 'd': [2]}
