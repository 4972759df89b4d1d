# Parameters of the synthetic_sea node: the Hamilton benchmark sea of SPEC §5
# and an analytic current, published on wave_field / current_field (SPEC §6).
# python -m ship_routing.ros.synthetic_sea --ros-args --params-file config/synthetic_sea.yaml
#
# valid_time fixed so that ETAs are reproducible; empty = the clock at start-up.
# '/**' applies these to the node that loads this file under any namespace and name
# (ros2 launch ... namespace:=ship1, or --ros-args -r __ns:=/ship1).
/**:
  ros__parameters:
    # Planning chart frame of the published fields. (read-only)
    frame_id: map
    # Valid time of the first slab (header.stamp), ISO 8601 UTC such as 2026-01-15T00:00:00Z;
    # empty = the clock at start-up.
    valid_time: '2026-01-15T00:00:00Z'
    # Republish rate; 0 = publish once (transient local) and again after every parameter change.
    # (read-only)
    publish_rate_hz: 0.0
    sea:
      # Hamilton sea: largest wave height Hmax (ft), SPEC §5.
      hmax_ft: 20.0
      # Hamilton sea: x where the central region begins (n mi).
      w1_nm: 1200.0
      # Hamilton sea: x where the central region ends (n mi).
      w2_nm: 3600.0
      # Hamilton sea: y of the circulation segment (n mi).
      w3_nm: -1.0
      # Hamilton sea: decay of H outside the central region (ft per n mi).
      decay_x_ft_per_nm: 0.03
      # Hamilton sea: decay of H away from y = W3 (ft per n mi).
      decay_y_ft_per_nm: 0.06
      # Hamilton sea: width of the head/following transition band centred on y = W3 (n mi).
      transition_nm: 2.0
      # Hamilton sea: rotation of the pattern about the origin (deg, counter-clockwise).
      rotation_deg: 0.0
    grid:
      # First cell centre in x (n mi).
      x_min_nm: 0.0
      # Last cell centre in x (n mi).
      x_max_nm: 4800.0
      # First cell centre in y (n mi).
      y_min_nm: -1200.0
      # Last cell centre in y (n mi).
      y_max_nm: 1200.0
      # Cells along x (evenly spaced from x_min to x_max).
      nx: 81
      # Cells along y (evenly spaced from y_min to y_max).
      ny: 41
    forecast:
      # Forecast slabs (nt) in each message.
      slabs: 1
      # Time between slabs (h).
      interval_h: 6.0
      # Change of Hmax from one slab to the next (ft); a slab never goes below 0.
      hmax_step_ft: 0.0
    current:
      # Current to publish on current_field (none: nothing). One of: none, uniform, shear, band.
      type: none
      # Uniform current toward +x (kn).
      u_kn: 0.0
      # Uniform current toward +y (kn).
      v_kn: 0.0
      # Shear current: du/dy (kn per n mi), u = u0 + shear·(y − y0), v = 0.
      shear_kn_per_nm: 0.0
      # Shear current: y where u = u0 (n mi).
      y0_nm: 0.0
      # Shear current: u at y0 (kn).
      u0_kn: 0.0
      # Band current: drift on the axis (kn; negative = against the axis direction).
      drift_kn: 2.0
      # Band current: half width (n mi).
      half_width_nm: 200.0
      # Band current: a point of the axis, x (n mi).
      axis_x_nm: 0.0
      # Band current: a point of the axis, y (n mi).
      axis_y_nm: 300.0
      # Band current: direction the water flows along the axis (degrees true; 90 = east).
      axis_true_deg: 90.0
      # Band current: profile across the band. One of: triangular, uniform.
      profile: triangular
    wind:
      # Wind to publish on wind_field (none: nothing; uniform: wind.speed_kn from
      # wind.from_true_deg everywhere). One of: none, uniform.
      type: none
      # Uniform wind: true wind speed at 10 m (kn).
      speed_kn: 0.0
      # Uniform wind: direction the wind comes FROM (degrees true, on the frame whose y axis
      # is north; 90 = from the east).
      from_true_deg: 90.0
