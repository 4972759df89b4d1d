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
registers as numba does (its small LLVM library loaded from object code
kept once, :func:`initialize_runtime`, instead of compiled at every start),
and the hash secret's, registered by importing ``numba.cpython.hashing``.
The refresh was about 0.3 s of CPU of a plan's 1 s of imports here.  A
kernel not in the cache is compiled by numba's compiler, which refreshes
the target itself (``CompilerBase.__init__``), so compiling is unchanged;
code that drives numba's target context directly (a ufunc's loop wrapper,
:func:`compiler_ready`) must refresh it first.

:func:`install` (run when this module is imported: every module that
defines kernels imports it first) replaces ``load_overload`` where numba's
``Cache`` has the methods it relies on, and leaves numba alone otherwise or
when ``SHIP_ROUTING_NUMBA_FULL_LOAD=1``.  Only this package's kernels load
the light way: any other code's cached kernels in the same process load as
numba loads them.

A cached kernel is fresh only while every source it was compiled from is
unchanged: numba checks the hash of the kernel's own file only, but a kernel
compiles in the kernels and the constants it calls from other modules
(``motion_kernel``'s sea calls ``imo_avoidance.safe_speed``, ``heading``'s
Newton point, ``fields``' splines, ``units``' ``KN_MS``), so an edit of
``imo_avoidance.py`` alone would leave the motion kernel's stale machine
code in use.  :func:`install` therefore stamps this package's kernels with
:func:`sources_digest`: the hash of the kernel's module and of every module
of its package it imports at its top level, transitively (numba resolves a
kernel's globals from those imports); any edit of one of them gives the
kernel a fresh cache (compiled again at its next call).

**A kernel's symbols remembered.**  numba keeps a cached kernel as its
machine code and, for linking it into a kernel compiled later, the LLVM
bitcode of its module; loading it parses that bitcode and walks every
function and global of it to learn the names the kernel defines (what
numba's JIT engine answers lookups from), about 0.1 s of a plan's 15
kernels here, although only compiling a caller needs the parsed module.
While this module's loader runs, a kernel's library is made by
:func:`_unserialize` instead: the defined names come from a memo keyed by
the sha256 of the bitcode (:func:`symbols_path`: computed as numba does
when the kernel is compiled and saved, or the first time a load meets a
bitcode the memo lacks, then stored), and the bitcode is parsed only
if a kernel compiled later links it (:class:`_LinkedOnDemand`).  The same
machine code, the same names.  Where numba's library lacks what that relies
on (:func:`symbols_installable`), the library is made as numba makes it.
"""

import functools
import hashlib
import inspect
import os
import pickle
import sys
import tempfile
import threading
import types

from llvmlite import binding as ll
from numba.core import caching
from numba.core import codegen

#: Set to 1 to load cached kernels as numba does (refreshing its whole target first).
FULL_LOAD_ENV = 'SHIP_ROUTING_NUMBA_FULL_LOAD'

#: Sub-directory of the runtime's cached object code (see :func:`initialize_runtime`).
RUNTIME_SUBDIR = 'ship_routing_nrt'
#: Bump when what :func:`initialize_runtime` stores changes.
RUNTIME_VERSION = 1

#: Where this process' runtime library came from: None (not by us), 'cache' or 'compiled'.
RUNTIME_FROM = None

#: The packages whose cached kernels load the light way.
PACKAGES = ('ship_routing',)

#: Bump when what the symbol memo (:func:`symbols_path`) stores changes.
SYMBOLS_VERSION = 1
#: The memo keeps the symbols of at most this many bitcodes (the newest).
SYMBOLS_MAX = 128

#: How this process learned its kernels' symbols: counts of 'saved' (walked as a
#: compiled kernel was saved, then remembered), 'memo' (a load found them),
#: 'parsed' (a load walked them, then remembered) and 'linked' (a loaded
#: bitcode parsed later, for a kernel compiled that links it).
SYMBOLS = {'saved': 0, 'memo': 0, 'parsed': 0, 'linked': 0}

_NUMBA_LOAD_OVERLOAD = caching.Cache.load_overload
_NUMBA_CACHE_INIT = caching.Cache.__init__
# numba defines it on CPUCodeLibrary; install() replaces it on JITCodeLibrary only.
_NUMBA_UNSERIALIZE = codegen.CPUCodeLibrary.__dict__.get('_unserialize')
_NUMBA_SERIALIZE = codegen.CPUCodeLibrary.__dict__.get('serialize_using_object_code')
_NUMBA_SAVE_OVERLOAD = caching.Cache.save_overload
_LIGHT = threading.local()      # .active while _load_overload loads one of ours
_SAVING = threading.local()     # .active while _save_overload saves one of ours
_MEMO = {}                      # path -> {sha256 of a bitcode: frozenset of names}


def _load_overload(self, sig, target_context):
    """Load ``sig`` from the cache as numba does, with only the runtime's symbols set up."""
    if not _ours(self):
        return _NUMBA_LOAD_OVERLOAD(self, sig, target_context)
    from numba.cpython import hashing  # noqa: F401 - registers the hash secret's symbols
    initialize_runtime(target_context)
    _LIGHT.active = True
    try:
        with self._guard_against_spurious_io_errors():
            return self._load_overload(sig, target_context)
    finally:
        _LIGHT.active = False


def _stamped_init(self, py_func):
    """Set the cache up as numba does; stamp this package's kernels with sources_digest."""
    _NUMBA_CACHE_INIT(self, py_func)
    if not _ours(self):
        return
    path = inspect.getfile(py_func)
    cache_file = getattr(self, '_cache_file', None)
    if path.endswith('.py') and hasattr(cache_file, '_source_stamp'):
        cache_file._source_stamp = _stamp(path, py_func.__module__)


@functools.lru_cache(maxsize=None)
def _stamp(path, module):
    """Return :func:`sources_digest` once per module and process (its kernels share it)."""
    return sources_digest(path, module)


@functools.lru_cache(maxsize=None)
def _module_file(root, name):
    """Return the source file of module ``name`` under ``root`` (a package's __init__), or None."""
    base = os.path.join(root, *name.split('.'))
    for path in (base + '.py', os.path.join(base, '__init__.py')):
        if os.path.isfile(path):
            return path
    return None


@functools.lru_cache(maxsize=None)
def _read(path, mtime_ns, size):
    """Return ``(sha256 of the file, the modules it imports at top level)`` (memoised on stat)."""
    with open(path, 'rb') as f:
        data = f.read()
    return hashlib.sha256(data).hexdigest(), _top_level_imports(data.decode('utf-8', 'replace'))


def _file(path):
    st = os.stat(path)
    return _read(path, st.st_mtime_ns, st.st_size)


def _top_level_imports(text):
    """
    Return the dotted names a module's column-0 imports name (``from a import b``: a, a.b).

    Those make a kernel's globals; a relative import (not used here) is left
    out.  Read up to the first definition (flake8's E402: imports come first).
    """
    found, lines = [], iter(text.splitlines())
    for line in lines:
        if line.startswith(('def ', 'class ', '@')):
            break
        if line.startswith('import '):
            found += [n.split(' as ')[0].strip() for n in line[7:].split('#')[0].split(',')]
        elif line.startswith('from ') and ' import ' in line:
            module, names = line[5:].split(' import ', 1)
            module, names = module.strip(), names.split('#')[0]
            if module.startswith('.'):
                continue
            while names.count('(') > names.count(')'):     # a parenthesized list
                names += ',' + next(lines, ')').split('#')[0]
            found.append(module)
            found += [module + '.' + n.split(' as ')[0].strip()
                      for n in names.replace('(', ',').replace(')', ',').split(',')
                      if n.strip()]
    return tuple(found)


def kernel_sources(path, module):
    """
    Return ``{module name: file}`` of ``module`` (source ``path``) and what it imports.

    The modules of its own top-level package it imports at column 0,
    transitively (a package's ``__init__`` with its modules): the modules a
    kernel of ``module`` can call or read a constant of.
    """
    root = os.path.dirname(os.path.abspath(path))
    for _ in range(module.count('.') + (os.path.basename(path) == '__init__.py')):
        root = os.path.dirname(root)
    top = module.split('.')[0]
    files, todo = {}, [module]
    while todo:
        name = todo.pop()
        if name in files:
            continue
        source = os.path.abspath(path) if name == module else _module_file(root, name)
        if source is None:
            continue                          # a name imported from a module, not a module
        files[name] = source
        todo += [n for n in _file(source)[1] if n.split('.')[0] == top and n not in files]
    return files


def sources_digest(path, module):
    """Return the sha256 (hex) of the sources :func:`kernel_sources` names, by module name."""
    h = hashlib.sha256()
    for name, source in sorted(kernel_sources(path, module).items()):
        h.update(f'{name}\0{_file(source)[0]}\0'.encode())
    return h.hexdigest()


def _runtime_key(codegen):
    """Return the file name of the runtime's object code for this numba, llvmlite and CPU."""
    import llvmlite
    import numba
    text = repr((RUNTIME_VERSION, numba.__version__, llvmlite.__version__, sys.version,
                 codegen.magic_tuple()))
    return 'nrt-%s.pickle' % hashlib.sha256(text.encode()).hexdigest()[:32]


def runtime_cache_dir():
    """Return the directory of the runtime's object code (``NUMBA_CACHE_DIR`` first)."""
    base = os.environ.get('NUMBA_CACHE_DIR')
    if base:
        return os.path.join(base, RUNTIME_SUBDIR)
    from ship_routing.geo.land_raster import cache_dir
    return os.path.join(cache_dir(), RUNTIME_SUBDIR)


def _register_runtime_symbols():
    """Register NRT's C helpers with LLVM as ``rtsys.initialize`` does (before any linking)."""
    from llvmlite import binding as ll
    from numba.core import config
    from numba.core.runtime import _nrt_python as nrt
    if config.NRT_STATS:
        nrt.memsys_enable_stats()
    for py_name, address in nrt.c_helpers.items():
        ll.add_symbol(py_name if py_name.startswith('_') else 'NRT_' + py_name, address)


def _compile_runtime(target_context):
    """Return numba's runtime library compiled as numba does, with its object code kept."""
    from numba.core.runtime import nrtdynmod
    ir_mod, library = nrtdynmod.create_nrt_module(target_context)
    library.enable_object_caching()
    library.add_ir_module(ir_mod)
    library.finalize()
    return library


def initialize_runtime(target_context):
    """
    Initialise numba's runtime (NRT) as ``rtsys.initialize`` does, its library from the cache.

    numba compiles its runtime's few LLVM functions (reference counts, the
    memory-info accessors) at every start: LLVM's optimiser and code
    generator, whose code pages are about 27 MB of a plan's peak resident
    memory, for 0.04 s.  Here the library compiled once is kept as object
    code (:func:`runtime_cache_dir`, keyed by numba's and llvmlite's
    versions, Python's and the CPU's name and features, as numba keys its
    kernels) and loaded the way numba loads a cached kernel.  A missing or
    unreadable file: compiled as numba does, then stored (atomically).
    """
    from numba.core.compiler_lock import global_compiler_lock
    from numba.core.runtime import rtsys
    if rtsys._init:
        return
    codegen = target_context.codegen()
    path = os.path.join(runtime_cache_dir(), _runtime_key(codegen))
    with global_compiler_lock:
        if rtsys._init:
            return
        _register_runtime_symbols()
        library = None
        try:
            with open(path, 'rb') as stream:
                state = pickle.load(stream)
            if isinstance(state, tuple) and len(state) == 3 and state[1] == 'object':
                library = codegen.unserialize_library(state)
        except Exception:               # absent, truncated or foreign: compile it
            library = None
        global RUNTIME_FROM
        RUNTIME_FROM = 'cache'
        if library is None:
            library = _compile_runtime(target_context)
            _store(path, library.serialize_using_object_code())
            RUNTIME_FROM = 'compiled'
        rtsys._library = library
        rtsys._init = True


def _store(path, state):
    """Write ``state`` to ``path`` atomically; silently not where it cannot be written."""
    try:
        os.makedirs(os.path.dirname(path), exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path), suffix='.tmp')
        try:
            with os.fdopen(fd, 'wb') as stream:
                pickle.dump(state, stream, protocol=pickle.HIGHEST_PROTOCOL)
            os.replace(tmp, path)
        except BaseException:
            os.unlink(tmp)
            raise
    except OSError:
        pass


class _LinkedOnDemand(codegen.JITCodeLibrary):
    """A kernel's library loaded from machine code; its bitcode is parsed when linked."""

    def _get_module_for_linking(self):
        bitcode = self.__dict__.pop('_link_bitcode', None)
        if bitcode is not None and self._shared_module is None:
            self._shared_module = ll.parse_bitcode(bitcode)
            SYMBOLS['linked'] += 1
        return super()._get_module_for_linking()


def defined_symbols(module):
    """Return the names an LLVM module defines: numba's own ``_load_defined_symbols`` walk."""
    walk = types.SimpleNamespace(_defined_symbols=set())
    codegen.JitEngine._load_defined_symbols(walk, module)
    return frozenset(walk._defined_symbols)


def symbols_path():
    """Return the file of the symbol memo (beside the runtime's object code)."""
    return os.path.join(runtime_cache_dir(), 'symbols-v%d.pickle' % SYMBOLS_VERSION)


def _valid_memo(data):
    return isinstance(data, dict) and all(
        isinstance(k, str) and isinstance(v, frozenset) and all(isinstance(n, str) for n in v)
        for k, v in data.items())


def _read_memo(path):
    """Return the memo the file ``path`` holds now (empty if absent, truncated or foreign)."""
    try:
        with open(path, 'rb') as stream:
            memo = pickle.load(stream)
    except Exception:               # absent, truncated or foreign: learned again
        return {}
    return memo if _valid_memo(memo) else {}


def _memo(path):
    """Return the memo stored at ``path`` (read once a process)."""
    memo = _MEMO.get(path)
    if memo is None:
        memo = _MEMO[path] = _read_memo(path)
    return memo


def remember(path, digest, names):
    """
    Add ``digest``'s names to the memo at ``path`` and store it (atomically).

    What another process stored meanwhile is kept; of all, the newest
    :data:`SYMBOLS_MAX` stay.
    """
    merged = _read_memo(path)
    merged.update((k, v) for k, v in _memo(path).items() if k not in merged)
    merged.pop(digest, None)
    merged[digest] = names
    for old in list(merged)[:max(0, len(merged) - SYMBOLS_MAX)]:
        del merged[old]
    _MEMO[path] = merged
    _store(path, merged)


def _digest(bitcode):
    return hashlib.sha256(bitcode).hexdigest()


def _learn(bitcode, digest):
    """Return the names ``bitcode``'s module defines and its parsed module; remember them."""
    module = ll.parse_bitcode(bitcode)
    names = defined_symbols(module)
    remember(symbols_path(), digest, names)
    return names, module


def _save_overload(self, sig, data):
    """Save ``sig`` to the cache as numba does; a kernel of ours has its symbols remembered."""
    if not _ours(self):
        return _NUMBA_SAVE_OVERLOAD(self, sig, data)
    _SAVING.active = True
    try:
        return _NUMBA_SAVE_OVERLOAD(self, sig, data)
    finally:
        _SAVING.active = False


def _serialize_using_object_code(self):
    """Return numba's cached state of the library; while saving one of ours, learn its names."""
    state = _NUMBA_SERIALIZE(self)
    if (getattr(_SAVING, 'active', False) and isinstance(state, tuple) and len(state) == 3
            and state[1] == 'object'):
        bitcode = state[2][1]
        _learn(bitcode, _digest(bitcode))
        SYMBOLS['saved'] += 1
    return state


def _unserialize(cls, codegen_, state):
    """
    Make a library from its cached state as numba's ``_unserialize`` does.

    A kernel of ours in object form takes its names from the memo and parses
    its bitcode only when linked; anything else as numba does.
    """
    engine = getattr(codegen_, '_engine', None)
    if not (getattr(_LIGHT, 'active', False) and cls is codegen.JITCodeLibrary
            and isinstance(getattr(engine, '_defined_symbols', None), set)
            and isinstance(state, tuple) and len(state) == 3 and state[1] == 'object'):
        return _NUMBA_UNSERIALIZE.__get__(None, cls)(codegen_, state)
    name, _, (object_code, bitcode) = state
    digest = _digest(bitcode)
    names = _memo(symbols_path()).get(digest)
    library = _LinkedOnDemand(codegen_, name)
    library.enable_object_caching()
    library._set_compiled_object(object_code)
    if names is None:
        names, library._shared_module = _learn(bitcode, digest)
        SYMBOLS['parsed'] += 1
    else:
        library._link_bitcode = bitcode
        SYMBOLS['memo'] += 1
    library._finalize_final_module()
    engine._defined_symbols |= names
    return library


def symbols_installable():
    """Return True if numba's library, JIT engine and cache have what the memo relies on."""
    lib, engine = codegen.JITCodeLibrary, getattr(codegen, 'JitEngine', None)
    own = lib.__dict__.get('_unserialize')
    own_save = lib.__dict__.get('serialize_using_object_code')
    return (isinstance(_NUMBA_UNSERIALIZE, classmethod) and engine is not None
            and callable(_NUMBA_SERIALIZE) and callable(_NUMBA_SAVE_OVERLOAD)
            and (own is None or getattr(own, '__func__', None) is _unserialize)
            and own_save in (None, _serialize_using_object_code)
            and all(callable(getattr(lib, n, None)) for n in (
                'enable_object_caching', '_set_compiled_object', '_finalize_final_module',
                '_get_module_for_linking'))
            and callable(getattr(engine, '_load_defined_symbols', None)))


def _ours(cache):
    """Return True for a kernel of :data:`PACKAGES` (other code's kernels load as numba does)."""
    module = getattr(getattr(cache, '_py_func', None), '__module__', None) or ''
    return any(module == name or module.startswith(name + '.') for name in PACKAGES)


def installable():
    """Return True if numba's Cache has what the light loader calls."""
    return all(callable(getattr(caching.Cache, name, None))
               for name in ('_load_overload', '_guard_against_spurious_io_errors'))


def install():
    """
    Load cached kernels without refreshing numba's target; return True if installed.

    The stamp of this package's kernels (:func:`sources_digest`) is set
    whatever the load: it is what keeps a cache fresh.
    """
    caching.Cache.__init__ = _stamped_init
    if os.environ.get(FULL_LOAD_ENV, '') == '1' or not installable():
        caching.Cache.load_overload = _NUMBA_LOAD_OVERLOAD
        return False
    caching.Cache.load_overload = _load_overload
    if symbols_installable():
        codegen.JITCodeLibrary._unserialize = classmethod(_unserialize)
        codegen.JITCodeLibrary.serialize_using_object_code = _serialize_using_object_code
        caching.Cache.save_overload = _save_overload
    return True


def installed():
    """Return True while cached kernels load without the target's refresh."""
    return caching.Cache.load_overload is _load_overload


def compiler_ready():
    """Refresh numba's CPU target as its compiler does (before driving the target directly)."""
    from numba.core.registry import cpu_target
    cpu_target.target_context.refresh()


install()
