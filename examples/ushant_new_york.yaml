# A winter crossing of the North Atlantic with land at both ends: off Ushant
# (the Western Approaches to the Channel) to the approach to New York
# (Ambrose), planned through forecast files and the shipped coastline.
# Nothing is downloaded here: write a realistic forecast first (a storm
# crossing the ocean, WAVEWATCH III GRIB2 layout; a Gulf-Stream-like jet,
# Copernicus Marine NetCDF layout), then plan:
#   python examples/make_forecast_files.py
#   ship-routing plan examples/ushant_new_york.yaml --plot crossing.png
# With real files: --waves FILE.grib2 --currents FILE.nc (see the README).
name: Ushant to New York
departure: 2026-01-15T06:00:00Z
from: {lat: 48.35, lon: -5.45}     # 10 n mi west of Ushant
to: {lat: 40.45, lon: -73.75}      # the approach to Ambrose Channel
chart:
  earth: sphere
ship:
  model: eq13                      # 18 kn in calm water, Hamilton's rounded model
sea:
  waves: {type: grib, path: forecast/ww3_north_atlantic.grib2}
  currents: {type: netcdf, path: forecast/cmems_north_atlantic.nc}
land: builtin                      # the shipped coastline (global-land-mask)
solver:
  case: 2
  spacing_nm: 30
  method: fast
