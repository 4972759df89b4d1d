# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The shipped land raster, bit-packed once into the user's cache, read by rows (issue 17).

``global-land-mask`` ships the GLOBE 30-arc-second land/sea raster as a
compressed ``.npz`` (21600 × 43200 booleans, 0.93 GB inflated).  Inflating
it costs seconds on every start; this module does it once: the raster is
streamed out of the package band by band, complemented (the package stores
"is ocean") and packed eight cells to a byte with :func:`numpy.packbits`
(big-endian bit order, rows north to south, 5400 bytes a row: 117 MB), and
written to ``<cache>/land/globe30s-v1.bin``.  Later processes read only
the rows of the cells they look up (:class:`PackedLand`); the pages stay
in the operating system's cache, shared by every process.

The cache directory is ``$SHIP_ROUTING_CACHE_DIR`` when set, else the
user's cache directory (``platformdirs.user_cache_dir('ship_routing')``,
``~/.cache/ship_routing`` on Linux, ``$XDG_CACHE_HOME`` honoured).

File layout: a header of :data:`HEADER_BYTES` (magic, format version,
shape, rows per checksum band, the SHA-256 of the package's ``.npz`` it
was built from, a CRC-32 per band of rows, and the CRC-32 of the header
itself), then the packed rows.  A file is written to a temporary name in
the same directory and renamed over the old one (:func:`os.replace`,
atomic), so a reader never sees half a file.  A header that does not
match (another version or shape, another package raster: stale) or a
band whose checksum does not (a damaged file, checked once per process
for each band looked up) makes the file be rebuilt.  When the cache
cannot be written the caller falls back to streaming the box it needs
(:func:`ship_routing.geo.coastline.read_land`).
"""

import hashlib
import os
import struct
import tempfile
import threading
import zipfile
import zlib

import numpy as np
from numpy.lib import format as npy_format

#: Raster shape (rows north to south from 90°N, columns east from 180°W) and cell (degrees).
NLAT, NLON = 21600, 43200
RASTER_DEG = 1.0 / 120.0
#: Bytes of a packed row.
ROW_BYTES = NLON // 8
#: Rows per checksum band (one degree of latitude).
BAND_ROWS = 120
N_BANDS = NLAT // BAND_ROWS
#: Header size: the packed rows start on a page boundary.
HEADER_BYTES = 4096
MAGIC = b'SRLANDv\x00'
#: Bump when the layout or the packing changes: older files are then rebuilt.
VERSION = 1
FILE_NAME = 'globe30s-v%d.bin' % VERSION
#: Environment variable naming the cache directory (default: platformdirs' user cache).
CACHE_ENV = 'SHIP_ROUTING_CACHE_DIR'
#: Rows inflated at a time while building.
_STREAM_ROWS = 480
_FIXED = struct.Struct('<8sIIII32s')


class LandRasterError(RuntimeError):
    """The package's raster cannot be read (missing, truncated or of another layout)."""


def cache_dir():
    """Return the directory of ship_routing's caches (``$SHIP_ROUTING_CACHE_DIR`` first)."""
    env = os.environ.get(CACHE_ENV)
    if env:
        return env
    import platformdirs
    return platformdirs.user_cache_dir('ship_routing')


def source_digest(npz_path):
    """Return the SHA-256 of the package's ``.npz`` (2.5 MB): what a cache file was built from."""
    digest = hashlib.sha256()
    with open(npz_path, 'rb') as stream:
        for block in iter(lambda: stream.read(1 << 20), b''):
            digest.update(block)
    return digest.digest()


def _header(digest, crcs):
    """Return the :data:`HEADER_BYTES` header of a file with band checksums ``crcs``."""
    body = _FIXED.pack(MAGIC, VERSION, NLAT, NLON, BAND_ROWS, digest)
    body += np.asarray(crcs, dtype='<u4').tobytes()
    body += struct.pack('<I', zlib.crc32(body))
    return body + b'\x00' * (HEADER_BYTES - len(body))


def _parse_header(raw, digest):
    """Return the band checksums of a header, or None when it is damaged or stale."""
    n = _FIXED.size + 4 * N_BANDS
    if len(raw) < HEADER_BYTES or struct.unpack_from('<I', raw, n)[0] != zlib.crc32(raw[:n]):
        return None
    if _FIXED.unpack_from(raw) != (MAGIC, VERSION, NLAT, NLON, BAND_ROWS, digest):
        return None
    return np.frombuffer(raw, dtype='<u4', count=N_BANDS, offset=_FIXED.size).copy()


def build(npz_path, path, digest=None):
    """
    Write the packed raster of the package's ``npz_path`` to ``path`` atomically.

    Streams ``mask.npy`` out of the archive :data:`_STREAM_ROWS` rows at a
    time (tens of MB resident), writes a temporary file beside ``path``
    and renames it over ``path``.  Raises :class:`LandRasterError` for an
    unreadable raster, ``OSError`` when the directory cannot be written.
    """
    digest = source_digest(npz_path) if digest is None else digest
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix='.' + os.path.basename(path) + '.',
                               dir=os.path.dirname(path))
    crcs = np.zeros(N_BANDS, dtype=np.uint32)
    try:
        with os.fdopen(fd, 'wb') as out:
            out.write(b'\x00' * HEADER_BYTES)
            _write_rows(npz_path, out, crcs)
            out.seek(0)
            out.write(_header(digest, crcs))
            out.flush()
            os.fsync(out.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def check_mask_header(stream, path, error):
    """
    Read the ``.npy`` header of global-land-mask's ``mask.npy`` from ``stream``.

    Leaves ``stream`` at the first row; raises ``error`` naming ``path``
    unless the array is C-ordered bool of shape (NLAT, NLON).
    """
    version = npy_format.read_magic(stream)
    read_header = (npy_format.read_array_header_1_0 if version == (1, 0)
                   else npy_format.read_array_header_2_0)
    shape, fortran, dtype = read_header(stream)
    if shape != (NLAT, NLON) or fortran or dtype != np.dtype(bool):
        raise error(f'{path}: mask.npy must be a C-ordered bool array of shape '
                    f'{(NLAT, NLON)}, got {shape} {dtype}')


def _write_rows(npz_path, out, crcs):
    """Stream the package's rows into ``out`` packed, filling the band checksums ``crcs``."""
    try:
        with zipfile.ZipFile(npz_path) as archive, archive.open('mask.npy') as stream:
            check_mask_header(stream, npz_path, LandRasterError)
            for row in range(0, NLAT, _STREAM_ROWS):
                n = min(_STREAM_ROWS, NLAT - row)
                buf = stream.read(n * NLON)
                if len(buf) != n * NLON:
                    raise LandRasterError(f'{npz_path}: mask.npy is truncated at row {row}')
                # The package stores "is ocean": land is its complement.
                ocean = np.frombuffer(buf, dtype=bool).reshape(n, NLON)
                packed = np.packbits(~ocean, axis=1)
                # Each band's CRC-32 runs on across reads (a band may straddle two).
                for b in range(row // BAND_ROWS, (row + n - 1) // BAND_ROWS + 1):
                    lo, hi = max(b * BAND_ROWS, row) - row, min((b + 1) * BAND_ROWS, row + n) - row
                    crcs[b] = zlib.crc32(packed[lo:hi], int(crcs[b]))
                out.write(packed.tobytes())
    except (zipfile.BadZipFile, ValueError) as exc:
        raise LandRasterError(f'{npz_path}: cannot read the land raster: {exc}') from exc


class PackedLand:
    """
    The packed raster of a cache file: :meth:`is_land` at raster cells.

    ``path`` the cache file, ``crcs`` its band checksums (from the header);
    each band is checked against its checksum the first time a cell in it
    is looked up (:class:`LandRasterError` when it does not match).  The
    rows a lookup spans are read from the file (``os.pread``) into a
    temporary block, not mapped: a mapping's faults map whole runs of
    cached pages around each cell looked up (up to a large folio), so a
    box's lookups had kept about 22 MB of the raster resident for 2 MB of
    cells; read, the pages stay in the operating system's cache only.
    """

    def __init__(self, path, crcs):
        self.path = path
        self._crcs = crcs
        self._fd = os.open(path, os.O_RDONLY)
        self._checked = np.zeros(N_BANDS, dtype=bool)

    def __del__(self):
        fd = getattr(self, '_fd', None)
        if fd is not None:
            os.close(fd)

    def _read_rows(self, first, count):
        """Return rows ``first … first + count - 1`` read from the file, (count, ROW_BYTES)."""
        size = count * ROW_BYTES
        raw = os.pread(self._fd, size, HEADER_BYTES + first * ROW_BYTES)
        if len(raw) != size:
            raise LandRasterError(f'{self.path}: rows {first}-{first + count - 1} are '
                                  f'truncated')
        return np.frombuffer(raw, dtype=np.uint8).reshape(count, ROW_BYTES)

    def check_rows(self, row_min, row_max):
        """Verify the checksums of the bands holding rows ``row_min … row_max`` (once each)."""
        for b in range(max(0, row_min // BAND_ROWS), min(N_BANDS, row_max // BAND_ROWS + 1)):
            if self._checked[b]:
                continue
            band = self._read_rows(b * BAND_ROWS, BAND_ROWS)
            if zlib.crc32(band) != int(self._crcs[b]):
                raise LandRasterError(f'{self.path}: rows {b * BAND_ROWS}-'
                                      f'{(b + 1) * BAND_ROWS - 1} fail their checksum')
            self._checked[b] = True

    def is_land(self, rows, cols):
        """Return the land flags of raster cells (integer arrays of one shape, in range)."""
        rows = np.asarray(rows, dtype=np.intp)
        cols = np.asarray(cols, dtype=np.intp)
        if not rows.size:
            return np.zeros(rows.shape, dtype=bool)
        first, last = int(rows.min()), int(rows.max())
        self.check_rows(first, last)
        byte = self._read_rows(first, last - first + 1)[rows - first, cols >> 3]
        return ((byte >> (7 - (cols & 7)).astype(np.uint8)) & 1).astype(bool)


_lock = threading.Lock()
_opened = {}


def _open(path, digest):
    """Return a :class:`PackedLand` of an existing valid file, or None (missing or stale)."""
    try:
        with open(path, 'rb') as stream:
            raw = stream.read(HEADER_BYTES)
            size = os.fstat(stream.fileno()).st_size
    except FileNotFoundError:
        return None
    crcs = _parse_header(raw, digest)
    if crcs is None or size != HEADER_BYTES + NLAT * ROW_BYTES:
        return None
    return PackedLand(path, crcs)


def packed_land(npz_path, directory=None, rebuild=False):
    """
    Return the :class:`PackedLand` of the package raster ``npz_path``, building its cache once.

    ``directory`` the cache directory (default :func:`cache_dir`); the file
    is rebuilt when missing, stale or damaged in its header, or when
    ``rebuild``.  One object per file and process (the node asks for it
    on every new box).  Raises ``OSError`` when the directory cannot be
    written and :class:`LandRasterError` when the package raster is bad.
    """
    path = os.path.join(cache_dir() if directory is None else directory, 'land', FILE_NAME)
    with _lock:
        cached = _opened.get(path)
        if cached is not None and not rebuild:
            return cached
        digest = source_digest(npz_path)
        land = None if rebuild else _open(path, digest)
        if land is None:
            build(npz_path, path, digest)
            land = _open(path, digest)
            if land is None:
                raise LandRasterError(f'{path}: the file just written does not read back')
        _opened[path] = land
        return land
