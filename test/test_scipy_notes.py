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
