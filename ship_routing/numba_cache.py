# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
numba's cached kernels loaded without setting up its compiler (issue 17).

numba loads a kernel from its on-disk cache (``cache=True``) through
``numba.core.caching.Cache.load_overload``, which first refreshes the CPU
target: it imports and registers every typing and lowering implementation
numba has (about 60 modules: its NumPy, linalg, random, typed containers,
cffi...), which compiling needs and loading machine code does not: that
needs numba's runtime (NRT) symbols, which :func:`install`'s loader
registers as numba does, and the hash secret's, registered by importing
``numba.cpython.hashing``.  The refresh was about 0.3 s of CPU of a plan's
1 s of imports here.  A kernel not in the cache is compiled by numba's
compiler, which refreshes the target itself (``CompilerBase.__init__``), so
compiling is unchanged; code that drives numba's target context directly
(a ufunc's loop wrapper, :func:`compiler_ready`) must refresh it first.

:func:`install` (run when this module is imported: every module that
defines kernels imports it first) replaces ``load_overload`` where numba's
``Cache`` has the methods it relies on, and leaves numba alone otherwise or
when ``SHIP_ROUTING_NUMBA_FULL_LOAD=1``.  Only this package's kernels load
the light way: any other code's cached kernels in the same process load as
numba loads them.
"""

import os

from numba.core import caching

#: Set to 1 to load cached kernels as numba does (refreshing its whole target first).
FULL_LOAD_ENV = 'SHIP_ROUTING_NUMBA_FULL_LOAD'

#: The packages whose cached kernels load the light way.
PACKAGES = ('ship_routing',)

_NUMBA_LOAD_OVERLOAD = caching.Cache.load_overload


def _load_overload(self, sig, target_context):
    """Load ``sig`` from the cache as numba does, with only the runtime's symbols set up."""
    if not _ours(self):
        return _NUMBA_LOAD_OVERLOAD(self, sig, target_context)
    from numba.core.runtime import rtsys
    from numba.cpython import hashing  # noqa: F401 - registers the hash secret's symbols
    rtsys.initialize(target_context)
    with self._guard_against_spurious_io_errors():
        return self._load_overload(sig, target_context)


def _ours(cache):
    """Return True for a kernel of :data:`PACKAGES` (other code's kernels load as numba does)."""
    module = getattr(getattr(cache, '_py_func', None), '__module__', None) or ''
    return any(module == name or module.startswith(name + '.') for name in PACKAGES)


def installable():
    """Return True if numba's Cache has what the light loader calls."""
    return all(callable(getattr(caching.Cache, name, None))
               for name in ('_load_overload', '_guard_against_spurious_io_errors'))


def install():
    """Load cached kernels without refreshing numba's target; return True if installed."""
    if os.environ.get(FULL_LOAD_ENV, '') == '1' or not installable():
        caching.Cache.load_overload = _NUMBA_LOAD_OVERLOAD
        return False
    caching.Cache.load_overload = _load_overload
    return True


def installed():
    """Return True while cached kernels load without the target's refresh."""
    return caching.Cache.load_overload is _load_overload


def compiler_ready():
    """Refresh numba's CPU target as its compiler does (before driving the target directly)."""
    from numba.core.registry import cpu_target
    cpu_target.target_context.refresh()


install()
