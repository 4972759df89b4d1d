# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Cache files written atomically, and pruned (issue 17: the forecast and coastline caches).

An entry is written to a hidden temporary in its folder, named after its
writer (``.<pid>@<host>.…``), then renamed over the entry (:func:`os.replace`,
atomic on POSIX): a reader sees the old entry or the new, never a part.  A
writer killed between the two leaves its temporary; :func:`prune` removes it
once that writer no longer runs on this host, or once nothing has written to
it for :data:`STALE_TEMPORARY_S` (a writer on another host, a reused pid, a
name without a writer), never this process' own.  Then it removes the least
recently modified entries beyond a size or a count.
"""

import contextlib
import hashlib
import importlib.util
import os
import socket
import tempfile
import time

#: A temporary untouched this long is no writer's (an entry is written in seconds).
STALE_TEMPORARY_S = 3600.0


def temporary_prefix():
    """Return the prefix of this process' temporaries: ``.<pid>@<host>.`` (hidden)."""
    return f'.{os.getpid()}@{socket.gethostname()}.'


def _writer(name, suffix):
    """Return (pid, host) of the temporary ``name``'s writer, or None if it names none."""
    head, _, _ = name[1:-len(suffix)].rpartition('.')     # drop mkstemp's random part
    pid, at, host = head.partition('@')
    return (int(pid), host) if at and pid.isdigit() else None


def _running(pid):
    """Return whether process ``pid`` runs on this host (a zombie counts as ended)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:                        # another user's: it runs
        return True
    with contextlib.suppress(OSError):
        with open(f'/proc/{pid}/stat', 'rb') as stream:
            return stream.read().rpartition(b')')[2].split()[0] != b'Z'
    return True


def stale_temporary(name, mtime_s, suffix, now_s=None):
    """
    Return whether ``name`` (in a cache folder, modified at ``mtime_s``) is a dead write's.

    A temporary (hidden, ending in ``suffix``) is stale when its writer, named in
    it (``.<pid>@<host>.…``), no longer runs on this host, or when nothing
    has written to it for :data:`STALE_TEMPORARY_S`; never this process' own.
    """
    if not (name.startswith('.') and name.endswith(suffix)):
        return False
    writer = _writer(name, suffix)
    if writer is not None and writer[1] == socket.gethostname():
        if writer[0] == os.getpid():
            return False
        if not _running(writer[0]):
            return True
    now_s = time.time() if now_s is None else now_s
    return now_s - mtime_s > STALE_TEMPORARY_S


def write_atomically(final, write, suffix, mode='wb'):
    """
    Write ``final`` through ``write(stream)`` on a temporary, renamed over it when done.

    Return True, or False where it cannot be written (the folder is made if
    missing; a failed write leaves no temporary).
    """
    tmp = None
    try:
        directory = os.path.dirname(final)
        os.makedirs(directory, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=temporary_prefix(), suffix=suffix, dir=directory)
        with os.fdopen(fd, mode) as stream:
            write(stream)
        os.replace(tmp, final)
        tmp = None
        return True
    except OSError:
        return False
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)


def prune(directory, suffix, max_bytes=None, max_files=None):
    """
    Remove dead writes' temporaries, then the least recently modified entries beyond the bounds.

    Entries (not hidden, ending in ``suffix``) are kept newest first while
    they total at most ``max_bytes`` and number at most ``max_files`` (None:
    no bound).
    """
    with contextlib.suppress(OSError):
        now_s = time.time()
        for entry in os.scandir(directory):
            with contextlib.suppress(OSError):
                if stale_temporary(entry.name, entry.stat().st_mtime, suffix, now_s):
                    os.unlink(entry.path)
        entries = [e for e in os.scandir(directory)
                   if e.name.endswith(suffix) and not e.name.startswith('.')]
        stats = sorted(((e.stat().st_mtime_ns, e.stat().st_size, e.path) for e in entries),
                       reverse=True)
        total = 0
        for count, (_, size, path) in enumerate(stats, 1):
            total += size
            if (max_bytes is not None and total > max_bytes) or \
                    (max_files is not None and count > max_files):
                with contextlib.suppress(OSError):
                    os.unlink(path)


def file_version(path):
    """Return ``(path, size, mtime_ns)`` of a file, or None when it cannot be seen."""
    try:
        stat = os.stat(path)
    except (OSError, TypeError, ValueError):
        return None
    return path, stat.st_size, stat.st_mtime_ns


def code_digest(folders, libraries):
    """
    Return the SHA-256 of the ``.py`` sources in ``folders`` and of ``libraries``' installs.

    A library counts by where it is installed and that file's size and time
    (:func:`file_version`): a new version rewrites it.  The key of a cache
    whose entries these computed.
    """
    digest = hashlib.sha256()
    for folder in folders:
        for name in sorted(os.listdir(folder)):
            if name.endswith('.py'):
                digest.update(name.encode('utf-8') + b'\0')
                with open(os.path.join(folder, name), 'rb') as stream:
                    digest.update(stream.read())
    for library in libraries:
        try:
            origin = importlib.util.find_spec(library).origin
        except (AttributeError, ImportError, ValueError):
            origin = None
        digest.update(repr((library, file_version(origin))).encode('utf-8'))
    return digest.hexdigest()
