# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
A forecast file read onto the chart, kept in the user's cache (issue 17).

Reading a forecast file for a plan (decoding, cropping, resampling onto the
chart, the sea-over-land fill) and fitting its cubic splines take most of a
second and allocate several copies of the field; a later plan of the same
file on the same chart reads the finished field back instead.  An entry
holds what the reader returned (the :class:`~ship_routing.files.forecast.Forecast`,
its field's values *and* the splines' coefficients a planner samples, the
cells a fill opened), as a pickle whose arrays are stored out of band
(protocol 5) in the same file, 64-byte aligned, and mapped back
(:mod:`mmap`) rather than read: only the pages a plan touches are ever
loaded, so a warm plan's memory holds the part of the field the route
crosses, not all of it.  A value that was read-only is mapped read-only; a
writeable one copy-on-write (``ACCESS_COPY``): the arrays have the types
and flags they had, and the same values bit for bit.

``<cache>/forecasts/<key>.fc``, ``<cache>`` being
:func:`ship_routing.geo.land_raster.cache_dir`.  The key is a SHA-256 of:
the file's absolute path, size, and BLAKE2b digest of its whole content
(a file rewritten, even with its old modification time, is another file;
the digest is remembered while the file's stat is unchanged, :func:`file_digest`);
the reader's role and arguments (the route's ends, the margin, the
member, the sea-over-land cells); the chart (its class and exact
parameters); the source of ship_routing's ``files``, ``geo`` and ``sea``
packages and the libraries that read and resample (:data:`LIBRARIES`:
each one's installed ``__init__`` path, size and modification time, which a
new version rewrites); and :data:`VERSION`.  Anything else changed makes
another key, never a stale entry.  An entry is written under a temporary
name and renamed into place (:func:`os.replace`, atomic), at once or, within
:func:`written_behind` (``ship-routing plan``), by a thread while the plan is
solved, the block waiting for it at its end.  What a value gains later is
written to its entry the same way (``cached``'s ``grown``: the wave period's
splines, fitted at a plan's first sample of it, for the plans after).  The
least recently used beyond :data:`MAX_BYTES` in all are removed, and so are
temporaries a process killed mid-write left
(:func:`ship_routing.cache_files.stale_temporary`: its writer, named in the
file's name, no longer runs on this host, or it has not been written to for
an hour).  A file that
cannot be read back (truncated, another layout) is ignored and the
forecast read again; when the cache cannot be written, the forecast is read
as without one, silently; ``SHIP_ROUTING_FORECAST_CACHE=0`` turns the
cache off.  Entries are pickles: they are read only from the
user's own cache directory, as cfgrib's indexes are.
"""

import contextlib
import hashlib
import mmap
import os
import pickle
import struct
import threading
import time

from ship_routing import cache_files

#: Sub-directory of the cache holding the entries.
SUBDIR = 'forecasts'
#: Bump when an entry's layout or meaning changes: older entries are then never read.
VERSION = 1
#: The most bytes all entries together may take (least recently used removed beyond it).
MAX_BYTES = 4 * 1024 ** 3
#: Libraries whose versions enter the key (they decode, crop or resample).
LIBRARIES = ('numpy', 'scipy', 'pyproj', 'eccodes', 'netCDF4', 'cfgrib', 'xarray')
#: ship_routing's packages whose source enters the key.
CODE_PACKAGES = ('files', 'geo', 'sea')
#: Environment variable that turns the cache off when set to 0.
ENABLE_ENV = 'SHIP_ROUTING_FORECAST_CACHE'
#: Sub-directory of the cache remembering files' digests (:func:`file_digest`), how many.
DIGESTS = 'digests'
MAX_DIGESTS = 1000
#: A file changed less than this many seconds before it is hashed: its digest is not kept.
RACY_S = 2.0
_MAGIC = b'SRFC\x00\x00\x00\x01'
_HEAD = struct.Struct('<8sQ')
_ALIGN = 64
_SUFFIX = '.fc'
_code_key = []
#: The entries being written in the background ((path, thread)), or None (written at once).
_behind = None


def content_digest(path):
    """Return the BLAKE2b digest (hex) of a file's whole content."""
    digest = hashlib.blake2b(digest_size=32)
    with open(path, 'rb') as stream:
        for block in iter(lambda: stream.read(1 << 20), b''):
            digest.update(block)
    return digest.hexdigest()


def file_digest(path):
    """
    Return :func:`content_digest` of a file, remembered while the file is unchanged.

    Hashing a forecast's whole content (17 MB for the Ushant files) is a
    tenth of a second of CPU of a warm plan.  The digest is kept in
    ``<cache>/digests/`` with the file's device, inode, size,
    modification and change times (``st_ctime``, which every write of the
    file, and every ``utime`` that resets its modification time, moves on
    and no user can set back), and reused while all five are the same.  As
    git does for its index, a file changed less than :data:`RACY_S` before
    it is hashed is not remembered: a rewrite within the same tick of the
    file system's clock could keep every stamp.
    """
    path = os.path.abspath(os.fspath(path))
    stat = os.stat(path)
    stamp = '%d %d %d %d %d' % (stat.st_dev, stat.st_ino, stat.st_size, stat.st_mtime_ns,
                                stat.st_ctime_ns)
    memo = _digest_path(path)
    with contextlib.suppress(OSError, UnicodeDecodeError):
        with open(memo, encoding='ascii') as stream:
            kept = stream.read().split('\n')
        if len(kept) == 3 and kept[0] == stamp and len(kept[1]) == 64 and kept[2] == '':
            return kept[1]
    digest = content_digest(path)
    if time.time_ns() - stat.st_ctime_ns > RACY_S * 1e9:
        _write_text(memo, '%s\n%s\n' % (stamp, digest))
    return digest


def _digest_path(path):
    """Return the file remembering the digest of the file at absolute ``path``."""
    from ship_routing.geo.land_raster import cache_dir
    name = hashlib.sha256(path.encode('utf-8', 'surrogateescape')).hexdigest()[:40]
    return os.path.join(cache_dir(), DIGESTS, name + '.txt')


def _write_text(final, text):
    """Write ``text`` to ``final`` atomically, silently not where it cannot be."""
    if cache_files.write_atomically(final, lambda stream: stream.write(text.encode('ascii')),
                                    '.txt'):
        prune(os.path.dirname(final), max_files=MAX_DIGESTS, suffix='.txt')


def code_key():
    """Return the digest of ship_routing's reading code and its libraries' versions."""
    if not _code_key:
        root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        _code_key.append(cache_files.code_digest(
            [os.path.join(root, package) for package in CODE_PACKAGES], LIBRARIES))
    return _code_key[0]


def entry_key(role, path, chart, params):
    """
    Return the key of the entry of forecast ``path`` read as ``role`` onto ``chart``.

    ``params`` a dict of everything else the reading depends on (plain values).
    """
    path = os.path.abspath(os.fspath(path))
    what = (VERSION, role, path, os.path.getsize(path), file_digest(path),
            type(chart).__module__, type(chart).__qualname__, repr(chart),
            getattr(chart, 'definition', None), sorted(params.items()), code_key())
    return hashlib.sha256(repr(what).encode('utf-8')).hexdigest()[:40]


def entry_path(key, directory=None):
    """Return the cache file of ``key``."""
    from ship_routing.geo.land_raster import cache_dir
    return os.path.join(directory or os.path.join(cache_dir(), SUBDIR), key + _SUFFIX)


def cached(role, path, chart, params, compute, prepare=None, grown=None):
    """
    Return ``compute()`` for forecast ``path``: from the cache when an entry matches.

    ``compute`` reads the file (any picklable value of arrays and plain
    objects); ``prepare(value)``, when given, runs on a fresh value before it
    is stored (e.g. fitting the splines a planner will sample, so that they
    are stored too).  ``grown(value, again)``, when given, runs on the value
    returned (fresh or from the entry) when the cache is on; ``again(new)``
    then writes ``new`` to the same entry as the first write did (for what a
    value gains after it is returned: the wave period's splines, fitted at a
    first sample).  Errors of ``compute`` propagate and nothing is stored.
    Inside :func:`written_behind` an entry is written by a thread while the
    caller goes on.
    """
    try:
        if os.environ.get(ENABLE_ENV, '1').strip() == '0':
            raise OSError('the forecast cache is off')
        final = entry_path(entry_key(role, path, chart, params))
    except OSError:
        final = None                             # no cache: computed, not stored
    else:
        _wait(final)                             # this process' own entry, being written
        value = load(final)
        if value is not None:
            with contextlib.suppress(OSError):
                os.utime(final)                  # recently used: pruned last
            if grown is not None:
                grown(value, lambda new: _put(final, new))
            return value
    value = compute()
    if prepare is not None:
        prepare(value)
    if final is not None:
        _put(final, value)
        if grown is not None:
            grown(value, lambda new: _put(final, new))
    return value


def _put(final, value):
    """Store ``value`` as entry ``final``: at once, or by a thread inside written_behind."""
    if _behind is None:
        store(final, value)
        return
    _wait(final)                                 # an earlier write of it first
    job = _serialised(value)
    thread = threading.Thread(target=_write, args=(final,) + job, daemon=False,
                              name='ship_routing forecast cache')
    thread.start()
    _behind.append((final, thread))


@contextlib.contextmanager
def written_behind():
    """
    Within the block, :func:`cached` writes new entries in the background; then wait for them.

    A new entry's value is pickled at once (its arrays by reference: they
    are not written to after), then written under its temporary name and
    renamed into place by a thread, while the caller goes on (the command
    line's ``plan`` solves meanwhile); the block ends once every entry it
    started is in place (or found unwritable), so nothing returns before the
    cache is consistent.  A lookup of an entry being written waits for it.
    """
    global _behind
    outer, _behind = _behind, []
    try:
        yield
    finally:
        started, _behind = _behind, outer
        for _, thread in started:
            thread.join()


def _wait(final):
    """Wait for the background writes of entry ``final`` (none outside written_behind)."""
    for path, thread in list(_behind or ()):
        if path == final:
            thread.join()


def store(final, value):
    """Write ``value`` to the cache file ``final`` (atomically); False if it cannot be."""
    return _write(final, *_serialised(value))


def _serialised(value):
    """Return (head, buffers, table, start, length): an entry's layout, arrays by reference."""
    buffers = []
    payload = pickle.dumps(value, protocol=5, buffer_callback=buffers.append)
    views = [b.raw() for b in buffers]
    table, offset = [], 0
    for view, buf in zip(views, buffers):
        offset = -(-offset // _ALIGN) * _ALIGN
        table.append((offset, view.nbytes, memoryview(buf).readonly))
        offset += view.nbytes
    head = pickle.dumps((payload, table), protocol=5)
    start = -(-(_HEAD.size + len(head)) // _ALIGN) * _ALIGN
    return head, views, table, start, start + offset


def _write(final, head, views, table, start, length):
    """Write a :func:`_serialised` entry to ``final`` (atomically); False if it cannot be."""
    def write(stream):
        stream.write(_HEAD.pack(_MAGIC, len(head)))
        stream.write(head)
        for (off, _, _), view in zip(table, views):
            stream.seek(start + off)
            stream.write(view)
        stream.truncate(length)
    if not cache_files.write_atomically(final, write, _SUFFIX):
        return False
    prune(os.path.dirname(final))
    return True


def load(final):
    """Return the value of the cache file ``final``, or None if absent or unreadable."""
    try:
        with open(final, 'rb') as stream:
            magic, size = _HEAD.unpack(stream.read(_HEAD.size))
            if magic != _MAGIC:
                return None
            payload, table = pickle.loads(stream.read(size))
            start = -(-(_HEAD.size + size) // _ALIGN) * _ALIGN
            length = os.fstat(stream.fileno()).st_size
            if any(start + off + n > length for off, n, _ in table):
                return None                          # truncated
            maps = {}
            buffers = []
            for off, n, readonly in table:
                if n == 0:
                    buffers.append(bytearray() if not readonly else b'')
                    continue
                if readonly not in maps:
                    access = mmap.ACCESS_READ if readonly else mmap.ACCESS_COPY
                    maps[readonly] = memoryview(mmap.mmap(stream.fileno(), length,
                                                          access=access))
                buffers.append(maps[readonly][start + off:start + off + n])
        return pickle.loads(payload, buffers=buffers)
    except Exception:  # noqa: B902 -- any unreadable entry is a miss: the file is read again
        return None


def prune(directory, max_bytes=MAX_BYTES, max_files=None, suffix=_SUFFIX):
    """Remove dead writes' temporaries and the least recently used entries (:mod:`cache_files`)."""
    cache_files.prune(directory, suffix, max_bytes=max_bytes, max_files=max_files)
