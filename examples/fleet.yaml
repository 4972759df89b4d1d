# A fleet planned against the Ushant-New York forecast (its chart, waves,
# currents, shipped coastline and solver settings): every voyage's ends must
# lie in that forecast's box (the route's box and 5 degrees round it).
# Write the forecast first, then plan them all, serially or on Dask:
#   python examples/make_forecast_files.py
#   ship-routing fleet examples/fleet.yaml --scenario examples/ushant_new_york.yaml \
#       --export-geojson fleet.geojson --export-csv fleet.csv
# The same voyages as CSV: name,from_lat,from_lon,to_lat,to_lon,departure,ship,speed_kn
voyages:
  - name: Atlantic Star
    from: {lat: 48.35, lon: -5.45}      # off Ushant
    to: {lat: 40.45, lon: -73.75}       # the approach to Ambrose Channel
    departure: 2026-01-15T06:00:00Z
    ship: eq13                          # Hamilton's rounded model, 18 kn in calm water
  - name: Western Ocean
    from: {lat: 40.45, lon: -73.75}
    to: {lat: 48.35, lon: -5.45}        # eastbound, the other way
    departure: 2026-01-16T00:00:00Z
    ship: eq12a                         # Hamilton eq. 12a, 18.23 kn in calm water
  - name: Bluenose Trader
    from: {lat: 44.40, lon: -63.30}     # off Halifax
    to: {lat: 38.60, lon: -9.60}        # off Lisbon
    departure: 2026-01-15T12:00:00Z
    ship: {model: constant, speed_kn: 14}
