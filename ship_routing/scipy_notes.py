# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
scipy imported without re-rendering its docstrings nor all of numpy (issue 17: start-up).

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

**numpy's namespace for the array API.**  The same import builds
``scipy._lib.array_api_compat.numpy``, a copy of numpy's namespace: it runs
``from numpy import *`` and reads every name of ``dir(numpy)``, which
imports each submodule numpy itself imports only when asked for (its
``__getattr__``: ``numpy.testing`` with :mod:`unittest`, ``numpy.f2py``,
``numpy.ma``, ``numpy.polynomial``, ``numpy.random``...), about 100 modules
and 0.05-0.1 s of a plan's CPU, none of which the plan uses.  While that
one module runs, :func:`hide_lazy` leaves those not yet imported out of
numpy's ``__all__`` and ``dir()`` (restored right after); the copy is then
given them back lazily (:func:`give_back`: in its ``__all__``, and a module
``__getattr__`` that returns numpy's own on first use), so it has every name
it had, each the same object once asked for.  Not with
``SHIP_ROUTING_SCIPY_NUMPY_COPY=1``, and only where numpy's namespace is a
module whose lazy names it can tell (a name of its ``__all__`` or ``dir()``
not in its ``__dict__``).
"""

import collections
import contextlib
import importlib.abc
import importlib.machinery
import os
import sys

#: Set to 1 to let scipy render its array-API notes into its docstrings (as it does by itself).
NOTES_ENV = 'SHIP_ROUTING_SCIPY_DOC_NOTES'
#: The scipy module whose docstring renderer is replaced.
MODULE = 'scipy._lib._array_api'
#: Set to 1 to let scipy's copy of numpy's namespace import every numpy submodule at once.
COPY_ENV = 'SHIP_ROUTING_SCIPY_NUMPY_COPY'
#: The scipy module that copies numpy's namespace.
COPY_MODULE = 'scipy._lib.array_api_compat.numpy'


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


def lazy_names(numpy):
    """Return the names numpy lists (``__all__``, ``dir()``) but makes only when asked for."""
    names = set(getattr(numpy, '__all__', ())) | set(dir(numpy))
    return sorted(n for n in names if n not in vars(numpy))


@contextlib.contextmanager
def hide_lazy(numpy):
    """
    Within the block, leave numpy's not yet made names out of its ``__all__`` and ``dir()``.

    Yields those names; numpy's ``__all__`` and ``__dir__`` are restored at
    the end (numpy left as it was when it has no ``__all__`` list).
    """
    saved_all = getattr(numpy, '__all__', None)
    if not isinstance(saved_all, list):
        yield []
        return
    hidden = lazy_names(numpy)
    gone = set(hidden)
    had_dir = '__dir__' in vars(numpy)
    saved_dir = vars(numpy).get('__dir__')
    numpy.__all__ = [n for n in saved_all if n not in gone]
    listed = [n for n in dir(numpy) if n not in gone]
    numpy.__dir__ = lambda: list(listed)
    try:
        yield hidden
    finally:
        numpy.__all__ = saved_all
        if had_dir:
            numpy.__dir__ = saved_dir
        else:
            del numpy.__dir__


def give_back(copy, numpy, hidden):
    """Give the namespace ``copy`` numpy's ``hidden`` names back, each made on first use."""
    if not hidden:
        return
    missing = [n for n in hidden if n not in vars(copy)]
    if isinstance(getattr(copy, '__all__', None), list):
        copy.__all__ = sorted(set(copy.__all__) | set(missing))
    previous = vars(copy).get('__getattr__')

    def __getattr__(name):
        if name in missing:
            value = getattr(numpy, name)
            setattr(copy, name, value)
            return value
        if previous is not None:
            return previous(name)
        raise AttributeError(f'module {copy.__name__!r} has no attribute {name!r}')
    copy.__getattr__ = __getattr__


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


class _CopyLoader(_Loader):
    """Run the real loader of :data:`COPY_MODULE` with numpy's lazy names hidden."""

    def exec_module(self, module):
        import numpy
        with hide_lazy(numpy) as hidden:
            self._loader.exec_module(module)
        give_back(module, numpy, hidden)


class _Finder(importlib.abc.MetaPathFinder):
    """One-shot import hook: finds each of ``loaders``' modules as usual, wraps its loader."""

    def __init__(self, loaders):
        self.loaders = dict(loaders)

    def find_spec(self, name, path, target=None):
        wrap = self.loaders.pop(name, None)
        if wrap is None:
            return None
        if not self.loaders:
            _remove_hook()
        spec = importlib.machinery.PathFinder.find_spec(name, path, target)
        if spec is not None and hasattr(spec.loader, 'exec_module'):
            spec.loader = wrap(spec.loader)
        return spec


def _remove_hook():
    sys.meta_path[:] = [f for f in sys.meta_path if not isinstance(f, _Finder)]


def install():
    """
    Skip scipy's docstring notes and its eager copy of numpy's namespace from now on.

    Returns True if the notes are skipped (patched, or hooked until scipy is imported).
    """
    notes, loaders = False, {}
    if os.environ.get(NOTES_ENV, '') != '1':
        module = sys.modules.get(MODULE)
        if module is None:
            loaders[MODULE], notes = _Loader, True
        else:
            notes = patch(module)
    if os.environ.get(COPY_ENV, '') != '1' and COPY_MODULE not in sys.modules:
        loaders[COPY_MODULE] = _CopyLoader
    if loaders and not any(isinstance(f, _Finder) for f in sys.meta_path):
        sys.meta_path.insert(0, _Finder(loaders))
    return notes
