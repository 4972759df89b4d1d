# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""numba's cached kernels loaded without its compiler, and compiling unchanged (issue 17)."""

import json
import os
import pickle
import subprocess
import sys
import textwrap

from conftest import PACKAGE_ROOT
from ship_routing import numba_cache

KERNELS = textwrap.dedent("""
    import numba
    import numpy as np
    from ship_routing import numba_cache  # noqa: F401


    @numba.njit(cache=True)
    def grow(a):
        out = np.empty(a.size + 1)        # allocates: numba's runtime (NRT)
        out[:-1] = 2.0 * a
        out[-1] = hash(3.5)               # hashes: the hash secret's symbols
        return out


    @numba.njit(cache=True)
    def total(a):
        return a.sum()


    @numba.njit
    def grown_sum(a):                     # not cached: compiled in each process, grow linked in
        return grow(a).sum()
""")

RUN = textwrap.dedent("""
    import json, os, sys
    import numpy as np
    import kernels
    from ship_routing import numba_cache
    if os.environ.get('LIST_KERNELS', '1') == '1':
        numba_cache.PACKAGES += ('kernels',)     # the light load is for listed packages only
    out = {'installed': numba_cache.installed(),
           'grow': kernels.grow(np.arange(3.0)).tolist(), 'hash': hash(3.5),
           'total': float(kernels.total(np.arange(4.0))),
           'refreshed': 'numba.misc.cffiimpl' in sys.modules,
           'runtime': numba_cache.RUNTIME_FROM}
    # A signature not in the cache (each run its own dtype).
    out['int_total'] = int(kernels.total(np.arange(5, dtype=os.environ['NEW_DTYPE'])))
    out['refreshed_after'] = 'numba.misc.cffiimpl' in sys.modules
    out['grown_sum'] = float(kernels.grown_sum(np.arange(3.0)))
    out['symbols'] = dict(numba_cache.SYMBOLS)
    # grow's names as numba's own walk of its (now parsed) module takes them.
    import types
    from numba.core import codegen
    from numba.core.registry import cpu_target
    library = next(iter(kernels.grow.overloads.values())).library
    walk = types.SimpleNamespace(_defined_symbols=set())
    codegen.JitEngine._load_defined_symbols(walk, library._get_module_for_linking())
    memo = numba_cache._memo(numba_cache.symbols_path())
    out['grow_names'] = len(walk._defined_symbols)
    out['grow_names_in_memo'] = walk._defined_symbols in list(memo.values())
    out['grow_names_defined'] = (
        walk._defined_symbols <= cpu_target.target_context.codegen()._engine._defined_symbols)
    from ship_routing.sea import heading, speed_models
    model = speed_models.ContinuousWaveModel(18.0, 0.3, 0.15)
    out['still'] = heading.still_water_speed(
        model, np.array([0.0, 3.0]), np.array([1.0, 1.0]), np.array([0.0, 0.0]), 0.0).tolist()
    print(json.dumps(out))
""")


def _run(tmp_path, dtype, env_extra=None):
    path = os.pathsep.join([str(tmp_path), str(PACKAGE_ROOT)])
    env = dict(os.environ, NEW_DTYPE=dtype, PYTHONPATH=path,
               NUMBA_CACHE_DIR=str(tmp_path / 'numba'), NUMBA_DEBUG_CACHE='1')
    env.pop(numba_cache.FULL_LOAD_ENV, None)
    env.update(env_extra or {})
    done = subprocess.run([sys.executable, '-c', RUN], env=env, capture_output=True, text=True,
                          timeout=300, cwd=str(tmp_path))
    assert done.returncode == 0, done.stderr[-3000:]
    lines = done.stdout.strip().splitlines()
    return json.loads(lines[-1]), '\n'.join(lines[:-1])


def test_a_cached_kernel_loads_without_the_compiler_and_a_new_signature_still_compiles(
        tmp_path):
    """
    The second process loads grow and total from the cache: the same answers, no save.

    grow allocates and hashes (its runtime and hash symbols resolve); numba's
    lowering registries (numba.misc.cffiimpl among them) are not imported by the
    loads, but are once an int32 total is compiled, which then answers 10.
    The still-water ufunc is built after light loads and gives eq. 11 in
    head seas: 18 kn calm, 18 − (0.3 + 0.15)·H kn at H = 3 m (in feet).
    """
    (tmp_path / 'kernels.py').write_text(KERNELS, encoding='utf-8')
    first, log1 = _run(tmp_path, 'int64')
    assert 'data saved' in log1
    second, log2 = _run(tmp_path, 'int32')
    for out in (first, second):
        assert out['installed']
        assert out['grow'] == [0.0, 2.0, 4.0, float(out['hash'])]
        assert out['total'] == 6.0 and out['int_total'] == 10
        kn = 1852.0 / 3600.0
        assert abs(out['still'][0] - 18.0 * kn) < 1e-12
        assert abs(out['still'][1] - (18.0 - (0.3 + 0.15) * 3.0 / 0.3048) * kn) < 1e-9
    assert 'data loaded from' in log2 and 'kernels.grow' in log2
    saved = [line for line in log2.splitlines() if 'data saved' in line]
    assert all('kernels.total' in line for line in saved) and len(saved) == 1, saved
    assert not second['refreshed'] and second['refreshed_after']


def test_full_load_on_request_or_when_numba_lacks_the_methods(tmp_path, monkeypatch):
    """SHIP_ROUTING_NUMBA_FULL_LOAD=1 loads as numba does; so does a numba without the methods."""
    (tmp_path / 'kernels.py').write_text(KERNELS, encoding='utf-8')
    _run(tmp_path, 'int64')
    out, _ = _run(tmp_path, 'int64', {numba_cache.FULL_LOAD_ENV: '1'})
    assert not out['installed'] and out['refreshed']
    assert out['grow'][:3] == [0.0, 2.0, 4.0]
    assert numba_cache.installable() and numba_cache.installed()
    from numba.core import caching
    monkeypatch.delattr(caching.Cache, '_guard_against_spurious_io_errors')
    try:
        assert not numba_cache.installable()
        assert not numba_cache.install() and not numba_cache.installed()
    finally:
        monkeypatch.undo()
        assert numba_cache.install()


def test_another_packages_cached_kernels_load_as_numba_loads_them(tmp_path):
    """A cached kernel of a module outside numba_cache.PACKAGES refreshes numba's target."""
    (tmp_path / 'kernels.py').write_text(KERNELS, encoding='utf-8')
    _run(tmp_path, 'int64')
    out, log = _run(tmp_path, 'int64', {'LIST_KERNELS': '0'})
    assert out['installed'] and 'data loaded from' in log
    assert out['refreshed'] and out['grow'] == [0.0, 2.0, 4.0, float(out['hash'])]


INNER = textwrap.dedent("""
    import numba

    STEP = {step}


    @numba.njit(cache=True)
    def step(x):
        return x + STEP
""")

OUTER = textwrap.dedent("""
    import numba
    from ship_routing import inner
    from ship_routing import numba_cache  # noqa: F401


    @numba.njit(cache=True)
    def twice(x):
        return inner.step(inner.step(x))
""")

CALL_OUTER = textwrap.dedent("""
    import os
    from numba.core import caching
    from ship_routing import numba_cache
    if os.environ.get('NUMBA_ONLY') == '1':       # numba's own stamp: the kernel's file only
        caching.Cache.__init__ = numba_cache._NUMBA_CACHE_INIT
    from ship_routing import outer
    print(outer.twice(1.0))
""")


def _package(tmp_path):
    """Write a package ``ship_routing`` of numba_cache and two kernel modules; return its root."""
    root = tmp_path / 'tree'
    (root / 'ship_routing').mkdir(parents=True)
    (root / 'ship_routing' / '__init__.py').write_text('', encoding='utf-8')
    (root / 'ship_routing' / 'numba_cache.py').write_bytes(
        (PACKAGE_ROOT / 'ship_routing' / 'numba_cache.py').read_bytes())
    (root / 'ship_routing' / 'outer.py').write_text(OUTER, encoding='utf-8')
    return root


def _twice(root, numba_only=False):
    env = dict(os.environ, PYTHONPATH=str(root), NUMBA_CACHE_DIR=str(root.parent / 'numba'),
               NUMBA_ONLY='1' if numba_only else '0')
    env.pop(numba_cache.FULL_LOAD_ENV, None)
    done = subprocess.run([sys.executable, '-c', CALL_OUTER], env=env, capture_output=True,
                          text=True, timeout=300, cwd=str(root.parent))
    assert done.returncode == 0, done.stderr[-3000:]
    return float(done.stdout.split()[-1])


def test_a_kernel_compiles_again_when_a_module_it_calls_changes(tmp_path):
    """
    outer.twice calls inner.step (both cached): 1 + 2·STEP, fresh after inner.py changes.

    numba's own stamp (the hash of outer.py only) keeps the stale machine code
    (the control: 1 + 2·1 after STEP became 2); the package's stamp
    (numba_cache.sources_digest, inner.py in it) compiles it again: 1 + 2·2.
    """
    root = _package(tmp_path)
    inner = root / 'ship_routing' / 'inner.py'
    inner.write_text(INNER.format(step=1.0), encoding='utf-8')
    assert _twice(root, numba_only=True) == 3.0
    inner.write_text(INNER.format(step=2.0), encoding='utf-8')
    assert _twice(root, numba_only=True) == 3.0          # stale: what the stamp is for
    assert _twice(root) == 5.0
    inner.write_text(INNER.format(step=1.0), encoding='utf-8')
    assert _twice(root) == 3.0
    assert _twice(root) == 3.0                            # and loaded again, unchanged


def _digest(root, module):
    return numba_cache.sources_digest(str(root / (module.replace('.', '/') + '.py')), module)


def test_the_digest_covers_the_modules_a_kernel_module_imports(tmp_path):
    """A copy of the package gives the same digest; an edit of what the kernel imports, another."""
    copy = tmp_path / 'copy'
    for source in (PACKAGE_ROOT / 'ship_routing').rglob('*.py'):
        target = copy / source.relative_to(PACKAGE_ROOT)
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(source.read_bytes())
    kernel = 'ship_routing.sea.motion_kernel'
    assert _digest(copy, kernel) == _digest(PACKAGE_ROOT, kernel)   # not the tree's place
    names = numba_cache.kernel_sources(str(copy / 'ship_routing/sea/motion_kernel.py'), kernel)
    assert {'ship_routing.sea.imo_avoidance', 'ship_routing.sea.heading',
            'ship_routing.sea.fields', 'ship_routing.units', kernel} <= set(names)
    assert not any(n.startswith(('ship_routing.ros', 'ship_routing.files')) for n in names)
    before = {m: _digest(copy, m) for m in (kernel, 'ship_routing.sea.imo_avoidance')}

    def edit(module):
        path = copy / (module.replace('.', '/') + '.py')
        path.write_text(path.read_text(encoding='utf-8') + '\n# edited\n', encoding='utf-8')
    edit('ship_routing.ros.route_planner')                   # no kernel imports it
    assert {m: _digest(copy, m) for m in before} == before
    edit(kernel)                                               # imo_avoidance does not import it
    assert _digest(copy, 'ship_routing.sea.imo_avoidance') == before[
        'ship_routing.sea.imo_avoidance']
    changed = _digest(copy, kernel)
    assert changed != before[kernel]
    edit('ship_routing.sea.imo_avoidance')                    # what the motion kernel inlines
    assert _digest(copy, kernel) != changed
    changed = _digest(copy, kernel)
    edit('ship_routing.units')                                 # KN_MS, compiled in as a constant
    assert _digest(copy, kernel) != changed


def test_every_cached_kernel_of_the_package_carries_the_digest():
    """Each cache=True kernel of the solver modules is stamped by its module's digest."""
    import importlib
    from numba.core import caching
    stamped = 0
    for name in ('sea.fields', 'sea.hamilton_sea', 'sea.heading', 'sea.imo_avoidance',
                 'sea.motion_kernel', 'sea.performance_kernel', 'solve.corridor',
                 'solve.fuel_route', 'solve.graph', 'sea.legs_kernel'):
        module = importlib.import_module('ship_routing.' + name)
        # Imported before its kernels are made, whatever was imported first in the process.
        assert vars(module).get('numba_cache') is numba_cache, name
        digest = numba_cache.sources_digest(module.__file__, module.__name__)
        for value in vars(module).values():
            cache = getattr(value, '_cache', None)
            if isinstance(cache, caching.Cache) and value.py_func.__module__ == module.__name__:
                assert cache._cache_file._source_stamp == digest, (name, value)
                stamped += 1
    assert stamped >= 40


def test_the_runtime_library_is_compiled_once_then_loaded_and_a_bad_file_compiled_again(
        tmp_path):
    """
    The runtime (NRT) library is compiled by the first process and kept as object code.

    The second loads it (and still compiles a new signature against it); a
    truncated file, then a foreign one, are compiled again and replaced.  grow
    allocates and returns an array (the runtime's reference counts): [0, 2, 4, hash].
    """
    (tmp_path / 'kernels.py').write_text(KERNELS, encoding='utf-8')
    folder = tmp_path / 'numba' / numba_cache.RUNTIME_SUBDIR
    first, _ = _run(tmp_path, 'int64')
    assert first['runtime'] == 'compiled'
    files = os.listdir(folder)
    files = [f for f in files if f.startswith('nrt-')]
    assert len(files) == 1 and files[0].endswith('.pickle')
    path = folder / files[0]
    second, _ = _run(tmp_path, 'int32')
    assert second['runtime'] == 'cache' and second['int_total'] == 10
    for damage in (path.read_bytes()[:100], b'not a pickle'):
        path.write_bytes(damage)
        out, _ = _run(tmp_path, 'int64')
        assert out['runtime'] == 'compiled'
        assert [f for f in os.listdir(folder) if f.startswith('nrt-')] == files
        assert path.stat().st_size > 1000
        again, _ = _run(tmp_path, 'int64')
        assert again['runtime'] == 'cache'
    for out in (first, second, out, again):
        assert out['grow'] == [0.0, 2.0, 4.0, float(out['hash'])]


def test_a_loaded_kernels_symbols_come_from_the_memo_and_its_bitcode_is_parsed_when_linked(
        tmp_path):
    """
    The names a loaded kernel defines: numba's walk once, then the memo; the same answers.

    First process: grow and total (float64 and int64) compiled, their names
    walked as they are saved, the memo stored.  Second: all three loaded
    from the memo, no bitcode parsed until grown_sum (compiled there) links
    grow's: the names are those numba's own walk of it takes, all defined in
    the JIT engine.  grown_sum = 0 + 2 + 4 + hash(3.5).  A damaged memo:
    each load walks its bitcode and the memo is stored again, then found.
    """
    (tmp_path / 'kernels.py').write_text(KERNELS, encoding='utf-8')
    first, _ = _run(tmp_path, 'int64')
    second, _ = _run(tmp_path, 'int64')
    assert first['symbols'] == {'saved': 3, 'memo': 0, 'parsed': 0, 'linked': 0}
    assert second['symbols'] == {'saved': 0, 'memo': 3, 'parsed': 0, 'linked': 1}
    for out in (first, second):
        assert out['grown_sum'] == 6.0 + float(out['hash'])
        assert out['grow'] == [0.0, 2.0, 4.0, float(out['hash'])] and out['int_total'] == 10
        assert out['grow_names'] >= 2 and out['grow_names_in_memo'] and out['grow_names_defined']
    memo = tmp_path / 'numba' / numba_cache.RUNTIME_SUBDIR / 'symbols-v1.pickle'
    for damage in (memo.read_bytes()[:50], b'not a pickle', pickle.dumps({'a': ['b']})):
        memo.write_bytes(damage)
        again, _ = _run(tmp_path, 'int64')
        assert again['symbols'] == {'saved': 0, 'memo': 0, 'parsed': 3, 'linked': 0}
        assert again['grown_sum'] == 6.0 + float(again['hash']) and again['grow_names_in_memo']
        found, _ = _run(tmp_path, 'int64')
        assert found['symbols'] == {'saved': 0, 'memo': 3, 'parsed': 0, 'linked': 1}
    out, _ = _run(tmp_path, 'int64', {numba_cache.FULL_LOAD_ENV: '1'})
    assert out['symbols'] == {'saved': 0, 'memo': 0, 'parsed': 0, 'linked': 0}
    assert out['grown_sum'] == 6.0 + float(out['hash'])


def test_the_memo_keeps_what_others_stored_and_only_the_newest(tmp_path, monkeypatch):
    """The memo merges with the file as it is now, puts the new entry last, keeps SYMBOLS_MAX."""
    monkeypatch.setenv('NUMBA_CACHE_DIR', str(tmp_path))
    monkeypatch.setattr(numba_cache, 'SYMBOLS_MAX', 3)
    monkeypatch.setattr(numba_cache, '_MEMO', {})
    path = numba_cache.symbols_path()
    assert path == str(tmp_path / numba_cache.RUNTIME_SUBDIR / 'symbols-v1.pickle')
    numba_cache.remember(path, 'd1', frozenset({'f1'}))
    # Another process adds d2 meanwhile.
    with open(path, 'rb') as stream:
        theirs = pickle.load(stream)
    theirs['d2'] = frozenset({'f2'})
    with open(path, 'wb') as stream:
        pickle.dump(theirs, stream)
    numba_cache.remember(path, 'd3', frozenset({'f3'}))
    with open(path, 'rb') as stream:
        assert list(pickle.load(stream)) == ['d1', 'd2', 'd3']
    numba_cache.remember(path, 'd1', frozenset({'f1', 'g1'}))
    numba_cache.remember(path, 'd4', frozenset({'f4'}))
    with open(path, 'rb') as stream:
        stored = pickle.load(stream)
    assert list(stored) == ['d3', 'd1', 'd4'] and stored['d1'] == frozenset({'f1', 'g1'})
    monkeypatch.setattr(numba_cache, '_MEMO', {})
    assert numba_cache._memo(path) == stored
