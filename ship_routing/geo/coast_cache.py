# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The coastline's land cells on a chart grid, kept in the user's cache (issue 17).

Rasterising the shipped coastline onto a plan's chart grid
(:func:`ship_routing.geo.coastline.builtin_land_mask`) projects every cell
centre back to latitude and longitude through PROJ and looks the raster
cell up: 0.1-0.2 s of CPU for the 801 x 401 cells of an ocean crossing,
the same answer for every later plan of the same route on the same chart.
That answer is kept here, bit-packed (:func:`numpy.packbits`, 40 KB for
those cells), in ``<cache>/coast/<key>.bin`` (``<cache>`` being
:func:`ship_routing.geo.land_raster.cache_dir`), and read back instead.

The key is a SHA-256 of everything the cells depend on: the chart (its
class and exact parameters, its PROJ definition), the grid's axes (their
bytes), the package raster (its path, size and modification time), the
source of ship_routing's ``geo`` package (the projection, the lookup and
the raster's packing), the installed numpy and pyproj (each one's
``__init__`` path, size and modification time, which a new version
rewrites) and :data:`VERSION`; anything changed makes another key, never a
stale entry.  An entry is written under a temporary name and renamed into
place (:func:`os.replace`, atomic); one that cannot be read back (another
layout, truncated, another shape) is a miss and the cells are looked up
again; a cache that cannot be written leaves the lookup as it was.  The
least recently used entries beyond :data:`MAX_BYTES` in all are removed, and
the temporaries of writers killed mid-write (:mod:`ship_routing.cache_files`);
``SHIP_ROUTING_COAST_CACHE=0`` turns the cache off.
"""

import contextlib
import hashlib
import os
import struct

import numpy as np

from ship_routing import cache_files

#: Sub-directory of the cache holding the entries.
SUBDIR = 'coast'
#: Bump when an entry's layout or meaning changes: older entries are then never read.
VERSION = 1
#: The most bytes all entries together may take (least recently used removed beyond it).
MAX_BYTES = 256 * 1024 ** 2
#: Libraries whose versions enter the key (they project and index).
LIBRARIES = ('numpy', 'pyproj')
#: Environment variable that turns the cache off when set to 0.
ENABLE_ENV = 'SHIP_ROUTING_COAST_CACHE'
_MAGIC = b'SRCOAST\x01'
_HEAD = struct.Struct('<8sQQ')
_SUFFIX = '.bin'
_code_key = []


def code_key():
    """Return the digest of the ``geo`` package's source and its libraries' versions (once)."""
    if not _code_key:
        folder = os.path.dirname(os.path.abspath(__file__))
        _code_key.append(cache_files.code_digest([folder], LIBRARIES))
    return _code_key[0]


def entry_path(chart, x_axis, y_axis, raster_path):
    """Return the cache file of ``chart``'s grid ``x_axis`` × ``y_axis``'s cells (None: off)."""
    from ship_routing.geo.land_raster import cache_dir
    if os.environ.get(ENABLE_ENV, '1').strip() == '0':
        return None
    axes = hashlib.sha256()
    for axis in (x_axis, y_axis):
        axis = np.ascontiguousarray(axis, dtype='<f8')
        axes.update(struct.pack('<Q', axis.size) + axis.tobytes())
    what = (VERSION, type(chart).__module__, type(chart).__qualname__, repr(chart),
            getattr(chart, 'definition', None), axes.hexdigest(),
            cache_files.file_version(raster_path), code_key())
    key = hashlib.sha256(repr(what).encode('utf-8')).hexdigest()[:40]
    return os.path.join(cache_dir(), SUBDIR, key + _SUFFIX)


def load(path, shape):
    """Return the land cells (bool, ``shape``) of the cache file ``path``, or None (a miss)."""
    if path is None:
        return None
    try:
        with open(path, 'rb') as stream:
            raw = stream.read()
    except OSError:
        return None
    if len(raw) < _HEAD.size:
        return None
    magic, ny, nx = _HEAD.unpack_from(raw)
    count = ny * nx
    if magic != _MAGIC or (ny, nx) != tuple(shape) or len(raw) != _HEAD.size + -(-count // 8):
        return None
    bits = np.frombuffer(raw, dtype=np.uint8, offset=_HEAD.size)
    with contextlib.suppress(OSError):
        os.utime(path)                           # recently used: pruned last
    return np.unpackbits(bits, count=count).astype(bool).reshape(ny, nx)


def store(path, land):
    """Write the land cells ``land`` (2-D bool) to ``path`` atomically; False if it cannot be."""
    if path is None:
        return False
    land = np.asarray(land, dtype=bool)

    def write(stream):
        stream.write(_HEAD.pack(_MAGIC, *land.shape))
        stream.write(np.packbits(land, axis=None).tobytes())
    if not cache_files.write_atomically(path, write, _SUFFIX):
        return False
    prune(os.path.dirname(path))
    return True


def prune(directory, max_bytes=MAX_BYTES):
    """Remove dead writes' temporaries and the least recently used entries beyond ``max_bytes``."""
    cache_files.prune(directory, _SUFFIX, max_bytes=max_bytes)
