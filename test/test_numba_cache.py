# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""numba's cached kernels loaded without its compiler, and compiling unchanged (issue 17)."""

import json
import os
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
    assert len(files) == 1 and files[0].startswith('nrt-') and files[0].endswith('.pickle')
    path = folder / files[0]
    second, _ = _run(tmp_path, 'int32')
    assert second['runtime'] == 'cache' and second['int_total'] == 10
    for damage in (path.read_bytes()[:100], b'not a pickle'):
        path.write_bytes(damage)
        out, _ = _run(tmp_path, 'int64')
        assert out['runtime'] == 'compiled'
        assert os.listdir(folder) == files and path.stat().st_size > 1000
        again, _ = _run(tmp_path, 'int64')
        assert again['runtime'] == 'cache'
    for out in (first, second, out, again):
        assert out['grow'] == [0.0, 2.0, 4.0, float(out['hash'])]
