# Parameters of the route_planner node (SPEC §6).
# python -m ship_routing.ros.route_planner --ros-args --params-file config/route_planner.yaml
# (or: ros2 run ship_routing route_planner --ros-args --params-file ...).
# Units are in the names where they are not SI; angles in messages are radians.
# '/**' applies these to the node that loads this file under any namespace and name
# (ros2 launch ... namespace:=ship1, or --ros-args -r __ns:=/ship1).
/**:
  ros__parameters:
    # Planning chart frame (REP-103/105): fields, poses and paths must carry it. (read-only)
    frame_id: map
    chart:
      # Chart of the frame: 'lambert' (SPEC §2.1 secant Lambert conformal: legs are timed over
      # true distances, chart length / scale factor, and degrees true include the meridian
      # convergence) or 'flat' (frame metres are true metres and y is north everywhere).
      # One of: lambert, flat. (read-only)
      projection: lambert
      # Latitude of the chart origin (deg). (read-only)
      origin_lat_deg: 45.0
      # Longitude of the chart origin (deg). (read-only)
      origin_lon_deg: -35.0
      # Standard parallels of the Lambert chart (deg). (read-only)
      standard_parallels_deg: [30.0, 60.0]
    ship:
      # Length between perpendiculars (m; 0: not given), needed by the safety.* rules.
      length_m: 0.0
      # Natural roll period T_R (s; 0: not given), needed by safety.synchronous_rolling and
      # safety.parametric_rolling; without it estimated from gm_m, beam_m and draught_m (IS
      # Code 2008 Part A 2.3.4: T_R = 2·C·B/√GM).
      roll_period_s: 0.0
      # Metacentric height GM (m; 0: not given), beam B (m) and waterline length (m; 0:
      # length_m), to estimate roll_period_s.
      gm_m: 0.0
      beam_m: 0.0
      waterline_length_m: 0.0
      # Ship speed model (SPEC §2.1): continuous uses ship.continuous_kn_ft, james
      # ship.james_kn_ft, constant ship.calm_speed_kn; eq11..eq13 are Hamilton's named
      # coefficients. One of: continuous, james, constant, eq11, eq12a, eq12b, eq13.
      model: continuous
      # Continuous model V = c0 − (c1 + c2·cos(rel))·H: [c0 kn, c1 kn/ft, c2 kn/ft].
      continuous_kn_ft: [18.0, 0.3, 0.15]
      # James' sectors: [head c0 kn, c1 kn/ft, beam c0, c1, following c0, c1].
      james_kn_ft: [18.29, 0.529, 17.9, 0.276, 18.5, 0.168]
      # Width of the linear blend between James' sectors (deg).
      james_transition_deg: 0.0
      # Speed of the 'constant' model (kn).
      calm_speed_kn: 18.0
      # Draught (m), needed with bathymetry (0: not given).
      draught_m: 0.0
      # A YAML ship file (issue #20: calm_power_kw, mcr_kw, sfoc_g_per_kwh, fuel, particulars;
      # absolute or relative to the working directory): the ship is its speed-power-fuel
      # model at ship.power_kw, planned for objective. Empty: ship.model.
      file: ''
      # Power limit with ship.file (kW; 0: the file's mcr_kw).
      power_kw: 0.0
      # The voyage's wave period T_p for the file's added resistance (s; 0: the wave_field's
      # tp, the median along the chord at the ship's calm-water speed).
      wave_period_s: 0.0
    solver:
      # Hamilton's case: 1 = speed by position (judged along the chord), 2 = by position and
      # heading (SPEC §2.1, §3).
      case: 2
      # fast (default): the banded-Newton planner with its global first estimate, keeping the
      # best of all its starts (great circle, Fales, lattice search, both sides); relaxation:
      # Hamilton's relaxation from the great circle (and Fales' start), the thesis' reference.
      # One of: fast, relaxation.
      method: fast
      # Longest leg D between stations (n mi).
      station_spacing_nm: 60.0
      # Converged when the largest change of a sweep is below this (n mi).
      tolerance_nm: 0.001
      # Sweep limit of each relaxation start.
      max_sweeps: 3000
      # With a current, also start from Fales' estimate of where to join or cross it (SPEC §2.2)
      # and keep the faster route.
      use_fales: true
      # Longest solve: a solve still running after this is cancelled and answers 207 TIMEOUT
      # (s).
      timeout_s: 30.0
      # Most lattice nodes of the global search (its spacing grows to fit them): bounds its
      # memory.
      max_graph_nodes: 40000
      # Most stations of a route: a plan needing more (chord / station_spacing_nm) is refused
      # 208, a corridor needing more is not polished: bounds the memory of a solve.
      max_stations: 5000
    safety:
      # IMO MSC.1/Circ.1228: off, warn (listed on /diagnostics per waypoint) or avoid (never
      # sailed: the ship slows or turns). One of: off, warn, avoid.
      surf_riding: 'off'
      high_wave_attack: 'off'
      synchronous_rolling: 'off'
      parametric_rolling: 'off'
      # No safety.* rule at or below this significant wave height (m).
      min_hs_m: 0.0
      # The circular's numbers and what its "nearly" means (the scenario's safety keys):
      # surf-riding above factor·√L/cos(180° − α) kn within sector_deg of following seas;
      # successive high waves where λ > length_ratio·L, Hs > height_ratio·L and T_E/T_W in
      # the band; |T_E/T_R − 1| < synchronous; |T_E/(T_R/2) − 1| < parametric within
      # parametric_sector_deg of head or following seas.
      surf_riding_factor: 1.8
      surf_sector_deg: 45.0
      high_wave_length_ratio: 0.8
      high_wave_height_ratio: 0.04
      high_wave_band: [1.8, 3.0]
      synchronous: 0.1
      parametric: 0.1
      parametric_sector_deg: 45.0
    limits:
      # Hard limit: water with a higher significant wave height is not navigable (m).
      max_significant_wave_height_m: 15.0
      # Hard limit: through-water speeds at or below this are not navigable (kn).
      min_speed_kn: 1.0
      # Plausibility at the door: a current_field with a faster cell is refused (kn).
      max_current_speed_kn: 15.0
      # Plausibility at the door: a wind_field with a faster cell (10 m wind) is refused (kn).
      max_wind_speed_kn: 200.0
      # Plausibility at the door: a wave_field with a higher hs is refused (m).
      max_field_wave_height_m: 30.0
      # Least under-keel clearance over ship.draught_m with bathymetry (m).
      min_ukc_m: 0.0
    # Departure: ISO 8601 UTC (2026-01-15T06:00:00Z), 'now' (the node's clock) or empty (the
    # valid time of the wave field).
    departure_time: ''
    # Replan when a new field, goal or parameter arrives (with a goal and a wave field present).
    replan_on_field: true
    # Start (frame metres) used until a start_pose arrives.
    default_start_xy_m: [0.0, 0.0]
    land_mask:
      # Treat unknown (-1) land_mask cells as land.
      unknown_is_land: false
    markers:
      # Label every n-th waypoint (and the last).
      label_every: 5
      # Line width and text height of the markers (m).
      scale_m: 20000.0
    # Period of the /diagnostics status (s). (read-only)
    diagnostics_period_s: 1.0
    # Configure and activate at start-up (false: wait for a lifecycle manager). (read-only)
    autostart: true
    # How long plan_route waits for the latched fields whose publishers are present before it
    # answers without them (s).
    startup_wait_s: 5.0
    standing_goal:
      # Plan to standing_goal.xy_m from activation (a goal that survives restarts) until a
      # goal_pose arrives.
      enabled: false
      # The standing goal (frame metres).
      xy_m: [0.0, 0.0]
    land:
      # Without a land_mask message, plan round the shipped coastline (global-land-mask)
      # rasterised over the wave field box on the chart (cell: solver.station_spacing_nm / 10,
      # at least 1 km); a land_mask message overrides it. Needs chart.projection lambert.
      # (The bringup launch turns it off for the synthetic sea, which is not on the earth.)
      builtin: true
    # Before planning, carry the wave_field over its cells without data (NaN hs) next to the
    # sea, up to this many field cells (sea-over-land fill: the mean of the valid neighbours),
    # so that land comes from the coastline or the land_mask alone; 0: off.
    sea_over_land_cells: 3
    # Keep-out zones (issue #21): a GeoJSON file path, or GeoJSON text starting with '{':
    # Polygon / MultiPolygon features named by their name property; a start or goal inside
    # one is refused with its name. A feature whose properties give penalty_h_per_nm (rule:
    # penalty) is crossed at that many hours per n mi inside instead (solver.method fast).
    # Empty: none. Needs chart.projection lambert.
    zones: ''
    # A bathymetry file (GEBCO-style NetCDF elevation(lat, lon), or a CF depth grid): water
    # shallower than ship.draught_m + limits.min_ukc_m is not navigable. Empty: none.
    bathymetry: ''
    # With ship.file: time (least time at ship.power_kw), fuel (least fuel arriving by
    # arrive_by or eta_window) or cost (cost.charter_usd_per_day * time + cost.fuel_usd_per_t
    # * fuel). One of: time, fuel, cost.
    objective: time
    # Required time of arrival, ISO 8601 UTC (e.g. 2026-01-25T06:00:00Z); empty: none. Needs
    # ship.file.
    arrive_by: ''
    # Arrival window [EARLIEST, LATEST] ISO 8601 UTC, instead of arrive_by: by LATEST, and no
    # earlier than EARLIEST (slowing for least fuel, or waiting); ['', '']: none.
    eta_window: ['', '']
    cost:
      # Charter rate (USD/day; 0: not given) for objective cost.
      charter_usd_per_day: 0.0
      # Fuel price (USD/t; 0: not given) for objective cost.
      fuel_usd_per_t: 0.0
    underway:
      # Replanning underway once fixes arrive on fix/odom (issue #19, ros/underway_link.py).
      # Replan after this much voyage time since the last replan (h).
      replan_period_h: 6.0
      # Replan when the cross-track error exceeds this (n mi).
      max_cross_track_nm: 10.0
      # Replan when the ETA at the goal as sailed from the fix drifts by more than this (min).
      max_eta_drift_min: 60.0
      # A replanned route replaces the current one only if faster by more than this (min).
      min_gain_min: 15.0
      # Least time between two replans for a lasting condition (min).
      min_interval_min: 60.0
