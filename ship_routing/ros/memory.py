# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Give freed memory back to the system after a large message or a plan (issue 18).

Decoding a large field (a 1000 x 1000 x 4 cloud is 96 MB) and planning on
it make several temporaries the size of the field; numpy frees them, but
glibc's malloc keeps the freed pages of its heaps and arenas (its mmap
threshold rises to 32 MiB after the first large free, so later arrays of a
few MB come from the heaps), and the node's resident memory stayed at
about twice the field it holds.  ``malloc_trim(0)`` (glibc) returns the
free pages of every arena; elsewhere :func:`trim` does nothing.
"""

import ctypes

try:
    _MALLOC_TRIM = ctypes.CDLL(None).malloc_trim
    _MALLOC_TRIM.argtypes = (ctypes.c_size_t,)
    _MALLOC_TRIM.restype = ctypes.c_int
except (OSError, AttributeError):      # not glibc
    _MALLOC_TRIM = None


def trim():
    """Hand freed heap pages back to the system with glibc's malloc_trim; True if done."""
    if _MALLOC_TRIM is None:
        return False
    _MALLOC_TRIM(0)
    return True


def resident_mb():
    """Return this process' (resident, peak resident) memory, MB (VmRSS, VmHWM; NaN: unknown)."""
    values = {}
    try:
        with open('/proc/self/status') as stream:
            for line in stream:
                if line.startswith(('VmRSS:', 'VmHWM:')):
                    values[line[:5]] = int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return values.get('VmRSS', float('nan')), values.get('VmHWM', float('nan'))
