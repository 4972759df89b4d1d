# Parameters of forecast_publisher: forecast files -> wave_field, current_field, land_mask
# (SPEC §6 layouts, reliable + transient local) on route_planner's planning frame.
# Paths are files on this machine; '' publishes nothing for that field.
# '/**' applies these to the node that loads this file under any namespace and name
# (ros2 launch ... namespace:=ship1, or --ros-args -r __ns:=/ship1).
/**:
  ros__parameters:
    frame_id: map                           # read-only: the planning frame
    chart:
      origin_lat_deg: 45.0                  # read-only: the same chart as route_planner's
      origin_lon_deg: -35.0
      standard_parallels_deg: [30.0, 60.0]
    waves:
      path: ''                              # GRIB2 (NOAA WAVEWATCH III or ECMWF layout)
    currents:
      path: ''                              # NetCDF (Copernicus Marine uo/vo or HYCOM)
    wind:
      path: ''                              # GRIB2 or NetCDF 10 m wind (GFS, ECMWF, ERA5)
    land: builtin                           # builtin: publish land_mask; none: no land_mask
    sea_over_land_cells: 3                  # fill the files' cells without data from the sea
    coastline:
      station_spacing_nm: 60.0              # coastline cell = spacing / 10 (at least 1 km)
    route:
      start_lat_lon_deg: [48.35, -5.45]     # the route box: great circle + margin
      goal_lat_lon_deg: [40.45, -73.75]
    box:
      lonlat_deg: [0.0, 0.0, 0.0, 0.0]      # [lon_min, lon_max, lat_min, lat_max]; 0s: route box
      margin_deg: 5.0
