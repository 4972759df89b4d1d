# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Warm the caches once after an install, so that the first real plan starts warm (issue 17).

``python -m ship_routing.warm_up`` (``make venv`` runs it) plans a short
crossing off Ushant from a small WAVEWATCH III-style GRIB2 file and a
Copernicus Marine-style NetCDF file written to a temporary directory, with
the shipped coastline, as ``ship-routing plan`` does.  That compiles every
numba kernel such a plan calls into numba's on-disk cache (``cache=True``:
next to the package, or the user's cache directory when that is not
writable; ``NUMBA_CACHE_DIR`` overrides) and builds the packed land raster
(:mod:`ship_routing.geo.land_raster`, the user's cache directory).  The
forecast cache is left alone (the files are temporary).  Without it the
first plan after an install compiles the kernels itself (about 10 s of CPU).
It also writes the package's bytecode (:func:`compile_bytecode`), as pip does
for a package it installs but not for an editable one: where Python may not
write ``__pycache__`` itself (``PYTHONDONTWRITEBYTECODE``, a read-only
install) every plan would otherwise compile ship_routing's modules from
source (about 0.15 s of a warm plan).
Before anything imports numba it releases the page cache of the
environment's large shared libraries (:func:`release_library_pages`).
It prints what it did and how long it took; run it again after upgrading
numba or the package (numba recompiles what changed, the rest is loaded).
"""

import compileall
import contextlib
import datetime as dt
import os
import sys
import sysconfig
import tempfile
import time

import numpy as np

SCENARIO = """name: warm-up off Ushant
departure: 2026-01-15T06:00:00Z
from: {lat: 48.35, lon: -5.45}
to: {lat: 47.0, lon: -9.5}
chart: {earth: sphere}
ship: {model: eq13}
sea:
  waves: {type: grib, path: waves.grib2}
  currents: {type: netcdf, path: currents.nc}
land: builtin
solver: {case: 2, spacing_nm: 30, method: fast}
"""


def write_files(folder):
    """Write the warm-up's forecast files (land at the French coast missing) to ``folder``."""
    from ship_routing.files import forecast_writer as fw
    ref = dt.datetime(2026, 1, 15, tzinfo=dt.timezone.utc)
    lat = np.arange(55.0, 39.99, -0.5)
    lon = np.arange(-20.0, 0.01, 0.5)
    steps = (0, 12, 24, 36, 48)
    shape = (len(steps), lat.size, lon.size)
    hs = 2.5 + 0.05 * np.arange(lon.size) + 0.1 * np.arange(len(steps))[:, None, None]
    hs = np.broadcast_to(hs, shape).copy()
    land = (lat[:, None] < 49.0) & (lon[None, :] > -4.5)
    hs[:, land] = np.nan
    fw.write_grib_waves(os.path.join(folder, 'waves.grib2'), lat, lon, steps,
                        {'hs': hs, 'dir': np.full(shape, 280.0), 'tp': np.full(shape, 10.0)},
                        ref)
    times = [ref + dt.timedelta(hours=h) for h in (0, 24, 48)]
    u = np.full((len(times), 2, lat.size, lon.size), 0.1)
    u[:, :, land] = np.nan
    fw.write_netcdf_currents(os.path.join(folder, 'currents.nc'), lat, lon, times, u, -u)


def warm_ship():
    """
    Compile the ship file's kernels: a STAWAVE-2 and Blendermann ship's speed at a power.

    And the priced sea's direct pricing (a fuel plan's joint search in a wind).
    """
    from ship_routing.sea import fields, motion
    from ship_routing.solve.fuel_route import PricedSea
    from ship_routing.sea.added_resistance import Stawave2
    from ship_routing.sea.performance import PowerSetting, ShipPerformance
    from ship_routing.sea.wind_resistance import BlendermannWind
    ship = ShipPerformance([[10.0, 1275.0], [25.0, 30000.0]], 30000.0, 170.0, 'HFO', 0.7,
                           waves=Stawave2(230.0, 32.2, 10.8, 0.651),
                           wind=BlendermannWind('container_loaded', 740.0, 3900.0))
    setting = PowerSetting(ship, 30000.0, tp_s=10.0)
    setting.speed(np.full(2, 3.0), 0.0, 9.0, 10.0, 1.0)
    PricedSea(motion.Sea(setting, wind=fields.UniformWind(-5.0, 0.0)), ship, 0.5, 0.5,
              30000.0, 10.0).made_good(np.zeros(2), np.zeros(2), 0.0)
    warm_schedule(ship)


def warm_schedule(ship):
    """
    Compile the speed schedule's kernels and the joint route's (a ship file's fuel plan).

    A fuel schedule with an RTA (its legs' prices, minima and limits, the
    power limit crossed) in waves, a cross current and wind, with and
    without an IMO avoid rule; importing the joint route's module compiles
    its kernel (an explicit signature).
    """
    from ship_routing.sea import adverse_weather, fields, imo_avoidance
    from ship_routing.sea.motion import Sea
    from ship_routing.sea.performance import PowerSetting
    from ship_routing.solve import fuel_route, speed_schedule  # noqa: F401 - compiles
    model = PowerSetting(ship, 20000.0, tp_s=10.0)
    sea = Sea(model, waves=fields.UniformWaves(4.0, 0.3, tp_s=9.0),
              currents=fields.UniformCurrent(0.3, 0.4), wind=fields.UniformWind(-8.0, 3.0))
    xy = np.column_stack([np.linspace(0.0, 4e5, 5), np.zeros(5)])
    rules = imo_avoidance.SafetyRules({'surf_riding': 'avoid'},
                                      adverse_weather.ShipParticulars(230.0))
    for avoidance in (None, rules.limit(model)):
        speed_schedule.schedule(ship, sea, xy, required_s=4e5 / 8.0, max_power_kw=20000.0,
                                wave_period_s=10.0, avoidance=avoidance)


#: The package's folder, whose modules :func:`compile_bytecode` compiles.
PACKAGE = os.path.dirname(os.path.abspath(__file__))


def compile_bytecode(package=PACKAGE):
    """
    Write the bytecode of every module under ``package`` (:mod:`compileall`, as pip installs).

    Return True if every module compiled, False if one did not or the
    folder is not writable (then Python compiles at import, as before).
    Modules whose bytecode is up to date are left alone.
    """
    if not os.access(package, os.W_OK):
        return False
    return bool(compileall.compile_dir(package, quiet=1))


#: The smallest shared library whose page cache :func:`release_library_pages` releases.
LARGE_LIBRARY_BYTES = 16 * 2 ** 20


def _site_folders():
    """Return the environment's installation folders (platlib and purelib, once each)."""
    paths = sysconfig.get_paths()
    return sorted({paths['platlib'], paths['purelib']})


def release_library_pages(folders=None, min_bytes=LARGE_LIBRARY_BYTES):
    """
    Release the page cache of the large shared libraries installed under ``folders``.

    pip writes a wheel's files in large chunks, and a kernel whose page
    cache holds such writes in large folios (this machine's, Linux 7.3 on
    ext4) maps a whole folio into every process that touches one byte of
    it: numba's LLVM library (``libllvmlite.so``, 179 MB) then counts 97 MB
    in the resident memory of each process that imports numba, against
    50 MB once its pages are read back as the process touches them (after
    a reboot, or this).  Each file ``*.so`` / ``*.so.N`` of at least
    ``min_bytes`` under ``folders`` (default the environment's site
    packages) is written back (:func:`os.fsync`) and its cached pages
    dropped (``posix_fadvise(POSIX_FADV_DONTNEED)``); the files are not
    changed, and pages a running process maps stay.  Return the paths
    released; a file that cannot be opened or advised is left as it is.
    """
    if not hasattr(os, 'posix_fadvise'):
        return []
    released = []
    for folder in _site_folders() if folders is None else folders:
        for root, _, names in os.walk(folder):
            for name in names:
                if not (name.endswith('.so') or '.so.' in name):
                    continue
                path = os.path.join(root, name)
                try:
                    if os.path.islink(path) or os.path.getsize(path) < min_bytes:
                        continue
                    fd = os.open(path, os.O_RDONLY)
                    try:
                        os.fsync(fd)
                        os.posix_fadvise(fd, 0, 0, os.POSIX_FADV_DONTNEED)
                    finally:
                        os.close(fd)
                except OSError:
                    continue
                released.append(path)
    return sorted(released)


def main(argv=None, out=None):
    """Warm numba's cache and the land raster; return 0 (1 if the plan failed)."""
    out = out or sys.stdout
    start = time.perf_counter()
    released = release_library_pages()               # before numba maps its library
    from ship_routing import cli
    from ship_routing.files import forecast_cache
    compiled = compile_bytecode()
    saved = os.environ.get(forecast_cache.ENABLE_ENV)
    os.environ[forecast_cache.ENABLE_ENV] = '0'
    try:
        with tempfile.TemporaryDirectory(prefix='ship_routing_warm_up_') as folder:
            write_files(folder)
            path = os.path.join(folder, 'warm_up.yaml')
            with open(path, 'w', encoding='utf-8') as stream:
                stream.write(SCENARIO)
            with open(os.devnull, 'w') as sink, contextlib.redirect_stdout(sink):
                code = cli.main(['plan', path], out=sink)
        warm_ship()
        # Kernels this short plan does not call: the ufunc of a sea without currents, a
        # corridor that turns more than 50 degrees from its chord, a frame's nearest samples
        # of a few points, and Hamilton's synthetic sea (the North Pacific example's).
        from ship_routing.sea import heading
        from ship_routing.sea.hamilton_sea import HamiltonSea
        from ship_routing.solve import corridor
        heading._still_water_speed()
        corridor.load_kernels()
        HamiltonSea(20.0).sample(np.zeros(2), np.zeros(2))
    finally:
        if saved is None:
            os.environ.pop(forecast_cache.ENABLE_ENV, None)
        else:
            os.environ[forecast_cache.ENABLE_ENV] = saved
    import numba
    where = numba.config.CACHE_DIR or 'next to the package'
    out.write('ship_routing warm-up: numba kernels compiled and cached (%s), land raster '
              'built, bytecode %s, page cache of %d large libraries released, in %.1f s\n'
              % (where, 'written' if compiled else 'not written (Python compiles at import)',
                 len(released), time.perf_counter() - start))
    return 0 if code == 0 else 1


if __name__ == '__main__':
    sys.exit(main())
