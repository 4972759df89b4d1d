# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The shared input checks: each names the parameter and the value it refuses."""

import math

import numpy as np
import pytest
from ship_routing import validation as v


def test_finite_accepts_numbers_and_numeric_text():
    """Numbers (and what float() reads) pass through as floats."""
    assert v.finite('x', 3) == 3.0 and isinstance(v.finite('x', 3), float)
    assert v.finite('x', '2.5') == 2.5


@pytest.mark.parametrize('check, value, words', [
    (v.finite, 'abc', "x must be a number, got 'abc'"),
    (v.finite, None, 'x must be a number, got None'),
    (v.finite, math.nan, 'x must be finite, got nan'),
    (v.finite, -math.inf, 'x must be finite, got -inf'),
    (v.positive, 0.0, 'x must be > 0, got 0.0'),
    (v.positive, -1, 'x must be > 0, got -1'),
])
def test_scalar_checks_name_parameter_and_value(check, value, words):
    """The message is exactly 'NAME must be ..., got VALUE'."""
    with pytest.raises(ValueError) as err:
        check('x', value)
    assert str(err.value) == words


def test_at_least_is_inclusive():
    """at_least accepts the minimum itself and refuses just below it."""
    assert v.at_least('h', 0.0, 0.0) == 0.0
    with pytest.raises(ValueError, match=r'h must be >= 0.0, got -1e-09'):
        v.at_least('h', -1e-9, 0.0)


def test_array_checks_report_the_first_bad_entry():
    """Arrays pass whole, or the first offending entry is named."""
    np.testing.assert_array_equal(v.finite_array('a', [1, 2]), [1.0, 2.0])
    with pytest.raises(ValueError, match=r'a must be finite, got inf'):
        v.finite_array('a', [1.0, math.inf, math.nan])
    with pytest.raises(ValueError, match=r'b must be finite and > 0, got 0.0'):
        v.positive_array('b', [[1.0, 0.0]])


def test_count_accepts_whole_numbers_only():
    """Counts are 3 or 3.0; booleans, fractions, text and values below the minimum are refused."""
    assert v.count('n', 3) == 3 and v.count('n', 3.0, minimum=3) == 3
    for bad in (True, 2.5, '4', math.nan, 0):
        with pytest.raises(ValueError, match=r'n must be an integer >= 1, got'):
            v.count('n', bad)
    with pytest.raises(ValueError, match=r'n must be an integer >= 2, got 1'):
        v.count('n', 1, minimum=2)
