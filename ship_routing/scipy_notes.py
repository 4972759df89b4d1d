# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
scipy imported without re-rendering its docstrings (issue 17: a plan's start-up).

scipy (1.15 and later) decorates most public functions of ``ndimage``,
``special``, ``interpolate``, ``optimize``, ``linalg``... with
``scipy._lib._array_api.xp_capabilities``, which records the function's
array-API capabilities in a table (for scipy's own tests) and appends a note
on them to its docstring: it parses the whole docstring with numpydoc's
``FunctionDoc`` and renders it again, about 400 functions in a plan's
imports, 0.3-0.45 s of CPU of the 0.6 s scipy takes to import here (the
functions themselves are untouched).

:func:`install` (run when ``ship_routing`` is imported) makes the decorator
keep each docstring as it is, unparsed and without that note, by giving it a
``FunctionDoc`` that returns the docstring unchanged; the capabilities table
and the functions are as scipy makes them.  It acts once
``scipy._lib._array_api`` is imported (a one-shot import hook until then, so
a process that never imports scipy pays nothing), only where that module
has the ``FunctionDoc`` and ``xp_capabilities`` it relies on, and not at
all with ``SHIP_ROUTING_SCIPY_DOC_NOTES=1``.  Functions decorated before it
acts (scipy imported before ``ship_routing``) keep their notes.
"""

import collections
import importlib.abc
import importlib.machinery
import os
import sys

#: Set to 1 to let scipy render its array-API notes into its docstrings (as it does by itself).
NOTES_ENV = 'SHIP_ROUTING_SCIPY_DOC_NOTES'
#: The scipy module whose docstring renderer is replaced.
MODULE = 'scipy._lib._array_api'


class UnchangedDoc:
    """Stand-in for numpydoc's ``FunctionDoc``: the docstring as given, sections ignored."""

    def __init__(self, func, *args, **kwargs):
        self._doc = getattr(func, '__doc__', None) or ''
        self._sections = collections.defaultdict(list)

    def __getitem__(self, key):
        """Return the (discarded) list of section ``key``."""
        return self._sections[key]

    def __str__(self):
        """Return a blank signature line and the docstring, as the decorator expects."""
        return '\n' + self._doc


def installable(module):
    """Return True if ``module`` has the renderer and decorator that :func:`patch` relies on."""
    return (callable(getattr(module, 'FunctionDoc', None))
            and callable(getattr(module, 'xp_capabilities', None)))


def patch(module):
    """Give ``module``'s decorator the unchanged docstrings; return True if patched."""
    if not installable(module):
        return False
    module.FunctionDoc = UnchangedDoc
    return True


def patched():
    """Return True if scipy's array-API module is imported and renders no notes."""
    module = sys.modules.get(MODULE)
    return module is not None and getattr(module, 'FunctionDoc', None) is UnchangedDoc


class _Loader(importlib.abc.Loader):
    """Run the real loader of :data:`MODULE`, then :func:`patch` the module."""

    def __init__(self, loader):
        self._loader = loader

    def create_module(self, spec):
        return self._loader.create_module(spec)

    def exec_module(self, module):
        self._loader.exec_module(module)
        patch(module)


class _Finder(importlib.abc.MetaPathFinder):
    """One-shot import hook: finds :data:`MODULE` as usual and wraps its loader."""

    def find_spec(self, name, path, target=None):
        if name != MODULE:
            return None
        _remove_hook()
        spec = importlib.machinery.PathFinder.find_spec(name, path, target)
        if spec is not None and hasattr(spec.loader, 'exec_module'):
            spec.loader = _Loader(spec.loader)
        return spec


def _remove_hook():
    sys.meta_path[:] = [f for f in sys.meta_path if not isinstance(f, _Finder)]


def install():
    """Skip scipy's docstring notes from now on; return True if patched or hooked."""
    if os.environ.get(NOTES_ENV, '') == '1':
        return False
    module = sys.modules.get(MODULE)
    if module is not None:
        return patch(module)
    if not any(isinstance(f, _Finder) for f in sys.meta_path):
        sys.meta_path.insert(0, _Finder())
    return True
