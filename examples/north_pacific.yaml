# A winter crossing of the North Pacific: off Yokohama to off the Strait of
# Juan de Fuca, Ranta's positions (SPEC §2.3: 35°00'N 140°30'E to
# 46°20'N 124°30'W, great circle 4113.3 n mi, initial course 047.6°T).
# A Hamilton storm pattern (SPEC §5) lies along the great circle, its head
# seas just north of the track, and the North Pacific Current sets east
# along 42°N.  Plan it with:
#   ship-routing plan examples/north_pacific.yaml
name: Yokohama to Juan de Fuca
departure: 2026-01-15T00:00:00Z
from: {lat: 35.0, lon: 140.5}
to: {lat: 46.333333, lon: -124.5}
chart:
  earth: sphere            # the navigator's sphere, 1 n mi = 1'
ship:
  model: eq13              # Hamilton's rounded continuous model, 18 kn in calm water
sea:
  waves:
    type: hamilton
    hmax_ft: 20
    w1_nm: 1000            # the storm's central region along the track
    w2_nm: 3000
  currents:
    type: band
    drift_kn: 0.8
    half_width_nm: 240
    lat: 42.0
    lon: 180.0
    set_deg: 90
solver:
  case: 2
  spacing_nm: 60
  method: fast
