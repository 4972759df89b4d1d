# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Checks of user-given numbers: the one place that words "must be ..., got ...".

Every check returns the value converted (a float, or a float array) and
raises ``ValueError`` whose message names the parameter and the value, so
that bad input is refused clearly instead of clipped or guessed.
"""

import math

import numpy as np


def finite(name, value):
    """Return ``value`` as a float, refusing what is not a number, NaN and infinities."""
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be a number, got {value!r}') from None
    if not math.isfinite(out):
        raise ValueError(f'{name} must be finite, got {value!r}')
    return out


def positive(name, value):
    """Return ``value`` as a finite float > 0."""
    out = finite(name, value)
    if out <= 0.0:
        raise ValueError(f'{name} must be > 0, got {value!r}')
    return out


def at_least(name, value, minimum):
    """Return ``value`` as a finite float >= ``minimum``."""
    out = finite(name, value)
    if out < minimum:
        raise ValueError(f'{name} must be >= {minimum}, got {value!r}')
    return out


def count(name, value, minimum=1):
    """Return ``value`` as an int >= ``minimum``, refusing booleans and fractions."""
    try:
        whole = isinstance(value, (int, float, np.integer, np.floating)) and \
            not isinstance(value, bool) and int(value) == value
    except (OverflowError, ValueError):
        whole = False
    if not whole or value < minimum:
        raise ValueError(f'{name} must be an integer >= {minimum}, got {value!r}')
    return int(value)


def finite_array(name, value):
    """Return ``value`` as a float array whose every entry is finite."""
    arr = np.asarray(value, dtype=float)
    bad = ~np.isfinite(arr)
    if bad.any():
        raise ValueError(f'{name} must be finite, got {float(arr[bad].flat[0])!r}')
    return arr


def positive_array(name, value):
    """Return ``value`` as a float array whose every entry is finite and > 0."""
    arr = finite_array(name, value)
    bad = arr <= 0.0
    if bad.any():
        raise ValueError(f'{name} must be finite and > 0, got {float(arr[bad].flat[0])!r}')
    return arr
