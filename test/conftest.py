# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Shared pytest configuration: the package root and where lint looks."""

import pathlib

import pytest

#: The package root (the folder holding package.xml and setup.py).
PACKAGE_ROOT = pathlib.Path(__file__).resolve().parent.parent

#: The Python sources the lint tests check, relative to PACKAGE_ROOT.
LINT_PATHS = [p for p in ('ship_routing', 'test', 'benchmarks', 'scripts', 'setup.py')
              if (PACKAGE_ROOT / p).exists()]


@pytest.fixture
def bisections(monkeypatch):
    """Count, per call of ``motion._bisect`` (the heading solve's fallback), its pending points."""
    from ship_routing.sea import motion
    calls = []
    original = motion._bisect

    def spy(*args):
        calls.append(int(args[4].sum()))
        return original(*args)
    monkeypatch.setattr(motion, '_bisect', spy)
    return calls
