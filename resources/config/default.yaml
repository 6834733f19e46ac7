# Default configuration of a Parallax run. Every key can be overridden with --config FILE
# or --set key=value; unknown keys are errors. Units are in the key names.
sim:
  seed: 1
  physics_rate_hz: 200
  groundtruth_rate_hz: 50
  start_airborne: false
  drone:
    velocity_time_constant_s: 0.35
    max_acceleration_mps2: 2.5
    max_horizontal_speed_mps: 5.0
    max_vertical_speed_mps: 3.0
    max_yaw_rate_degps: 100      # DJI VirtualStickRange
    command_timeout_s: 0.5       # brake to a hover without commands
    max_command_rate_hz: 25      # DJI virtual stick: 5-25 Hz
    command_latency_s: 0.05
    body_radius_m: 0.2
  sensors:
    telemetry_rate_hz: 10
    velocity_resolution_mps: 0.1
    attitude_resolution_deg: 0.1
    height_resolution_m: 0.1
    velocity_noise_std_mps: 0.03
    attitude_noise_std_deg: 0.05
    height_noise_std_m: 0.03
    camera_rate_hz: 15
    stream_images: true
  camera:
    width_px: 640
    height_px: 480
    diagonal_fov_deg: 82.1       # DJI Mini 3 Pro
    gimbal_pitch_down_deg: 0.0
  render:
    threads: 2
    image_noise_std_dn: 1.5
exploration:
  map:
    resolution_m: 0.1
    max_ray_length_m: 4.5        # FUEL max_ray_length
    min_depth_m: 0.2
    prob_hit: 0.65               # FUEL log-odds parameters
    prob_miss: 0.35
    clamp_min: 0.12
    clamp_max: 0.90
    prob_occupied: 0.80
    pixel_step: 2                # FUEL skip_pixel
  esdf:
    max_distance_m: 2.0
    unknown_is_occupied: false   # optimistic, as FUEL's optimiser
  hgrid:
    cell_size_m: 5.0             # RACER grid_size
    split_free_volume_m3: 3.0
    min_unknown_volume_m3: 4.0
  frontier:
    min_cluster_cells: 100       # FUEL cluster_min
    max_extent_xy_m: 2.0         # FUEL cluster_size_xy
    downsample_m: 0.3
    scan_margin_m: [1.0, 1.0, 0.5]
    min_height_m: 0.2
    covered_fraction: 0.2
  pairs:
    mode: combined               # uniform | line | combined (paper: combined)
    evaluation: heuristic        # heuristic | overlap | none
    reconstructability:          # the paper's parameters
      k1: 32
      k3: 8
      alpha_min_rad: 0.39269908169872414   # pi / 8
      alpha_max_rad: 1.0471975511965976    # pi / 3
      d_max_m: 3.5
    ring_min_radius_m: 1.0
    ring_max_radius_m: 2.5
    ring_count: 4
    ring_step_deg: 15
    height_offsets_m: [0.0, 0.4]
    yaw_offsets_deg: [-15, 0, 15]
    line_offsets_m: [1.0, 1.5, 2.0, 2.5]
    line_step_m: 0.3
    line_extension_m: 2.5
    min_baseline_m: 0.3
    max_baseline_m: 2.5
    clearance_m: 0.45
    unknown_clearance_m: 0.21
    min_height_m: 0.5
    ceiling_margin_m: 0.3
    max_range_m: 4.5
    fov_margin_deg: 5
    min_visible_fraction: 0.25
    min_visible_cells: 4
    min_score: 0.02
    max_candidates: 60
    pairs_kept: 5
