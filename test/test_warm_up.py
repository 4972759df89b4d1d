# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The install's warm-up: one plan from small forecast files with the coastline (issue 17)."""

import io
import os

from ship_routing import warm_up
from ship_routing.files import forecast_cache
from ship_routing.geo import land_raster


def test_the_warm_up_plans_builds_the_land_raster_and_leaves_no_forecast_entry(
        tmp_path, monkeypatch):
    monkeypatch.setenv(land_raster.CACHE_ENV, str(tmp_path))
    monkeypatch.setenv(forecast_cache.ENABLE_ENV, '1')
    out = io.StringIO()
    assert warm_up.main(out=out) == 0
    assert out.getvalue().startswith('ship_routing warm-up: numba kernels compiled')
    assert (tmp_path / 'land' / land_raster.FILE_NAME).is_file()
    assert not (tmp_path / forecast_cache.SUBDIR).exists()     # temporary files: not kept
    assert os.environ[forecast_cache.ENABLE_ENV] == '1'         # restored


def test_the_warm_up_files_hold_a_coast_without_data(tmp_path):
    """The fill and the land mask's kernels run too: the files miss the French coast."""
    from ship_routing.files import forecast
    from ship_routing.geo.chart import LambertChart
    warm_up.write_files(str(tmp_path))
    chart = LambertChart(48.0, -7.0)
    waves = forecast.read_waves(tmp_path / 'waves.grib2', chart, route=(48.35, -5.45, 47, -9.5))
    currents = forecast.read_currents(tmp_path / 'currents.nc', chart,
                                      route=(48.35, -5.45, 47, -9.5))
    assert waves.missing.land.any() and currents.missing.land.any()
    assert not waves.missing.land.all()
    assert waves.field.t.size == 5 and currents.field.t.size == 3


def test_the_bytecode_is_written_even_where_python_would_not_and_then_read(
        tmp_path, monkeypatch):
    """An editable install under PYTHONDONTWRITEBYTECODE reads bytecode after the warm-up."""
    import importlib
    import importlib._bootstrap_external as external
    import sys
    package = tmp_path / 'warm_pkg'
    package.mkdir()
    (package / '__init__.py').write_text('')
    (package / 'leg.py').write_text('DISTANCE_NM = 3438.0\n')
    monkeypatch.setattr(sys, 'dont_write_bytecode', True)
    assert warm_up.compile_bytecode(str(package))
    assert os.path.isfile(importlib.util.cache_from_source(str(package / 'leg.py')))
    compiled = []
    source_to_code = external.SourceLoader.source_to_code

    def counting(self, data, path, *args, **kwargs):
        compiled.append(path)
        return source_to_code(self, data, path, *args, **kwargs)
    monkeypatch.setattr(external.SourceLoader, 'source_to_code', counting)
    monkeypatch.syspath_prepend(str(tmp_path))
    leg = importlib.import_module('warm_pkg.leg')
    assert leg.DISTANCE_NM == 3438.0
    assert compiled == []                       # read from the bytecode, not compiled
    for name in ('warm_pkg.leg', 'warm_pkg'):
        sys.modules.pop(name)


def test_no_bytecode_is_written_where_the_package_is_not_writable(tmp_path, monkeypatch):
    (tmp_path / 'leg.py').write_text('X = 1\n')
    monkeypatch.setattr(warm_up.os, 'access', lambda path, mode: False)
    assert not warm_up.compile_bytecode(str(tmp_path))
    assert not (tmp_path / '__pycache__').exists()


def _library_tree(tmp_path):
    """Return a site folder with large and small shared objects, a link and other files."""
    site = tmp_path / 'site'
    (site / 'pkg' / 'lib').mkdir(parents=True)
    size = warm_up.LARGE_LIBRARY_BYTES
    for name, n in (('pkg/lib/libbig.so', size), ('pkg/lib/libbig.so.25.9', size + 1),
                    ('pkg/small.so', size - 1), ('pkg/data.bin', 2 * size),
                    ('pkg/libso.txt', 2 * size)):
        with open(site / name, 'wb') as stream:
            stream.truncate(n)                       # sparse: no disk is written
    os.symlink(site / 'pkg' / 'lib' / 'libbig.so', site / 'pkg' / 'liblink.so')
    return site


def test_the_large_libraries_page_cache_is_written_back_and_dropped(tmp_path, monkeypatch):
    site = _library_tree(tmp_path)
    calls = []
    real_fsync = os.fsync
    monkeypatch.setattr(os, 'fsync', lambda fd: calls.append(('fsync', os.fstat(fd).st_size))
                        or real_fsync(fd))
    monkeypatch.setattr(os, 'posix_fadvise', lambda fd, offset, length, advice: calls.append(
        ('fadvise', os.fstat(fd).st_size, offset, length, advice)))
    released = warm_up.release_library_pages([str(site)])
    big = warm_up.LARGE_LIBRARY_BYTES
    assert released == [str(site / 'pkg' / 'lib' / 'libbig.so'),
                        str(site / 'pkg' / 'lib' / 'libbig.so.25.9')]
    # Each file written back, then the whole of it (offset 0, length 0: to its end) dropped.
    assert sorted(calls) == sorted([('fsync', big), ('fadvise', big, 0, 0,
                                                     os.POSIX_FADV_DONTNEED),
                                    ('fsync', big + 1), ('fadvise', big + 1, 0, 0,
                                                         os.POSIX_FADV_DONTNEED)])
    assert os.path.getsize(site / 'pkg' / 'lib' / 'libbig.so') == big     # unchanged


def test_a_library_that_cannot_be_advised_is_left_and_the_rest_released(tmp_path, monkeypatch):
    site = _library_tree(tmp_path)
    refused = str(site / 'pkg' / 'lib' / 'libbig.so')
    real_open = os.open

    def opening(path, flags, *rest):
        if str(path) == refused:
            raise PermissionError(13, 'Permission denied', path)
        return real_open(path, flags, *rest)
    monkeypatch.setattr(os, 'open', opening)
    assert warm_up.release_library_pages([str(site)]) == [refused + '.25.9']
    monkeypatch.delattr(os, 'posix_fadvise')
    assert warm_up.release_library_pages([str(site)]) == []      # no such call here: nothing


def test_the_default_folders_are_the_environment_s_site_packages():
    """Where pip installs into this environment: one of the site module's own folders."""
    import site
    assert set(warm_up._site_folders()) & set(site.getsitepackages())


def test_main_releases_the_default_folders_before_numba_is_imported():
    """A fresh interpreter: the release runs first in main, with llvmlite not yet mapped."""
    import subprocess
    import sys
    code = ('import sys\n'
            'from ship_routing import warm_up\n'
            'def release(folders=None):\n'
            '    print(folders is None, "llvmlite" in sys.modules, "numba" in sys.modules)\n'
            '    raise SystemExit(0)\n'
            'warm_up.release_library_pages = release\n'
            'warm_up.main()\n')
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                         timeout=120, check=True).stdout
    assert out.split() == ['True', 'False', 'False']
