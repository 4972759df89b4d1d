# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""scipy imported without its docstrings' array-API notes, and otherwise as it is (issue 17)."""

import json
import os
import subprocess
import sys
import textwrap
import types

from conftest import PACKAGE_ROOT
import pytest
from ship_routing import scipy_notes

RUN = textwrap.dedent("""
    import json
    import numpy as np
    import ship_routing
    from ship_routing import scipy_notes
    from scipy import ndimage
    from scipy._lib import _array_api
    doc = ndimage.gaussian_filter1d.__doc__
    print(json.dumps({
        'patched': scipy_notes.patched(),
        'note': 'Array API Standard Support' in doc,
        'summary': doc.lstrip().splitlines()[0],
        'parameters': 'sigma : scalar' in doc,
        'in_table': ndimage.gaussian_filter1d in _array_api.xp_capabilities_table,
        'values': ndimage.gaussian_filter1d(np.arange(7.0) ** 2, 1.3).tolist()}))
""")


def _run(env_extra=None):
    env = dict(os.environ, PYTHONPATH=str(PACKAGE_ROOT))
    env.pop(scipy_notes.NOTES_ENV, None)
    env.update(env_extra or {})
    done = subprocess.run([sys.executable, '-c', RUN], env=env, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_scipy_after_ship_routing_keeps_its_docstrings_unrendered_and_its_results():
    """
    The note is left out; the docstring, the capabilities table and the values are scipy's.

    With SHIP_ROUTING_SCIPY_DOC_NOTES=1 scipy renders the note itself, and
    the filtered values are the same bit for bit.
    """
    lean = _run()
    full = _run({scipy_notes.NOTES_ENV: '1'})
    assert lean['patched'] and not full['patched']
    assert not lean['note'] and full['note']
    for out in (lean, full):
        assert out['summary'] == '1-D Gaussian filter.' and out['parameters']
        assert out['in_table']
    assert lean['values'] == full['values']


def test_a_scipy_without_the_renderer_is_left_alone():
    """patch() changes nothing in a module lacking FunctionDoc or xp_capabilities."""
    for names in ((), ('FunctionDoc',), ('xp_capabilities',)):
        module = types.SimpleNamespace(**{n: object for n in names})
        assert not scipy_notes.installable(module) and not scipy_notes.patch(module)
        assert all(getattr(module, n) is object for n in names)
    module = types.SimpleNamespace(FunctionDoc=object, xp_capabilities=object)
    assert scipy_notes.patch(module) and module.FunctionDoc is scipy_notes.UnchangedDoc


def test_the_stand_in_renders_the_docstring_as_given():
    """The decorator's steps (a section appended, the signature line cut) keep the docstring."""
    def func():
        pass
    func.__doc__ = 'Do it.\n\n    Notes\n    -----\n    Kept.\n    '
    doc = scipy_notes.UnchangedDoc(func)
    doc['Notes'].append('dropped')
    assert str(doc).split('\n', 1)[1] == func.__doc__
    assert str(scipy_notes.UnchangedDoc(lambda: None)) == '\n'


# --------------------------------------------------------------------------
# scipy's copy of numpy's namespace, with numpy's lazy submodules left lazy

COPY_RUN = textwrap.dedent("""
    import hashlib, json, sys
    import numpy
    import ship_routing
    import scipy.linalg, scipy.ndimage
    loaded = sorted(m for m in ('numpy.f2py', 'numpy.testing', 'numpy.ma', 'unittest')
                    if m in sys.modules)
    copy = sys.modules['scipy._lib.array_api_compat.numpy']
    skip = {'__getattr__', '__builtins__', '__spec__', '__loader__', '__cached__', '__file__'}
    names = sorted((set(vars(copy)) | set(copy.__all__)) - skip)
    described = [(n, type(getattr(copy, n)).__name__, getattr(getattr(copy, n), '__name__', None))
                 for n in names]
    print(json.dumps({'loaded': loaded, 'all': sorted(copy.__all__),
                      'names': hashlib.sha256(repr(described).encode()).hexdigest(),
                      'same': copy.testing is numpy.testing and copy.f2py is numpy.f2py,
                      'numpy_all': len(numpy.__all__), 'numpy_dir': len(dir(numpy))}))
""")


def _copy_run(env_extra=None):
    env = dict(os.environ, PYTHONPATH=str(PACKAGE_ROOT))
    env.pop(scipy_notes.COPY_ENV, None)
    env.update(env_extra or {})
    done = subprocess.run([sys.executable, '-c', COPY_RUN], env=env, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_scipy_copies_numpys_namespace_without_importing_its_lazy_submodules():
    """
    numpy.f2py, numpy.testing (unittest), numpy.ma are not imported; the copy has every name.

    With SHIP_ROUTING_SCIPY_NUMPY_COPY=1 scipy imports them all (the probe can
    fail); the copy's names, their types and their values' names are the same.
    """
    lean = _copy_run()
    full = _copy_run({scipy_notes.COPY_ENV: '1'})
    assert lean['loaded'] == []
    assert full['loaded'] == ['numpy.f2py', 'numpy.ma', 'numpy.testing', 'unittest']
    assert lean['all'] == full['all'] and {'testing', 'f2py', 'ma'} <= set(lean['all'])
    assert lean['names'] == full['names']
    assert lean['same'] and full['same']               # numpy's own modules, once asked for
    assert (lean['numpy_all'], lean['numpy_dir']) == (full['numpy_all'], full['numpy_dir'])


def _lazy_module():
    """Return a module with names ``eager`` and ``lazy`` (made by its __getattr__) and a log."""
    made = []
    module = types.ModuleType('fake_numpy')
    module.eager = 1
    module.__all__ = ['eager', 'lazy']

    def __getattr__(name):
        if name == 'lazy':
            made.append(name)
            return 'made'
        raise AttributeError(name)
    module.__getattr__ = __getattr__
    module.__dir__ = lambda: ['eager', 'lazy', '__getattr__']
    return module, made


def test_hide_lazy_hides_then_restores_and_give_back_makes_on_first_use():
    module, made = _lazy_module()
    saved_dir = module.__dir__
    assert scipy_notes.lazy_names(module) == ['lazy']
    with scipy_notes.hide_lazy(module) as hidden:
        assert hidden == ['lazy']
        assert module.__all__ == ['eager'] and 'lazy' not in dir(module)
        copy = types.ModuleType('copy')
        copy.eager = module.eager
        copy.__all__ = ['eager']
    assert module.__all__ == ['eager', 'lazy'] and module.__dir__ is saved_dir
    assert made == []                                   # nothing made while hidden
    scipy_notes.give_back(copy, module, hidden)
    assert copy.__all__ == ['eager', 'lazy'] and made == []
    assert copy.lazy == 'made' and made == ['lazy']
    assert copy.lazy == 'made' and made == ['lazy']     # kept: made once
    with pytest.raises(AttributeError):
        copy.other


def test_hide_lazy_leaves_a_module_without_an_all_list_alone():
    module = types.SimpleNamespace(__all__=('a',), a=1)
    with scipy_notes.hide_lazy(module) as hidden:
        assert hidden == [] and module.__all__ == ('a',)
