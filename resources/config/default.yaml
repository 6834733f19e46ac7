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
    velocity_bias_x_mps: 0        # a constant error of the drone's velocity estimate (tests of loop closure)
    velocity_bias_y_mps: 0
    attitude_noise_std_deg: 0.05
    height_noise_std_m: 0.03
    camera_rate_hz: 15
    stream_images: true
    stream_scale: 0.5             # the live stream (VIO) at half the stills' resolution
  camera:
    width_px: 640
    height_px: 480
    diagonal_fov_deg: 82.1       # DJI Mini 3 Pro
    gimbal_pitch_down_deg: 0.0
  render:
    threads: 2
    image_noise_std_dn: 1.5
exploration:
  rebuild_region_m: 1.0          # a map rebuild (loop closure) propagates changes closer than this together
  rebuild_keeps_free: true       # ... and keeps free the space the corrected inputs leave unknown
  map:
    resolution_m: 0.1
    max_ray_length_m: 4.5        # FUEL max_ray_length
    min_depth_m: 0.2
    prob_hit: 0.65               # FUEL log-odds parameters
    prob_miss: 0.45             # weaker than a hit (FUEL: 0.35): grazing rays must not carve thin surfaces away
    prob_miss_occupied: 0.49     # a miss on a voxel once occupied: a thin plate seen edge-on stays (docs/exploration.md)
    free_requires_whole_voxel_seen: true  # an unknown voxel becomes free only if no part of it in view hides behind a nearer surface
    seen_tolerance_m: 0.05       # ... an octant centre up to 0.05 m + 2 % of the depth behind the surface counts as seen
    seen_tolerance_relative: 0.02
    seen_window_px: 2            # ... behind the farthest depth within 2 px (the rays' spacing)
    hit_nudge_m: 0.001           # a hit on a voxel face counts in the voxel behind it (the surface's)
    clamp_min: 0.12
    clamp_max: 0.90
    prob_occupied: 0.80
    pixel_step: 2                # FUEL skip_pixel
  esdf:
    max_distance_m: 2.0
    unknown_is_occupied: false   # optimistic, as FUEL's optimiser
    min_occupied_neighbours: 0   # fewer occupied neighbours: a speckle, no obstacle (--depth pairs sets perception.min_occupied_neighbours)
  # Fit each depth image to the map's surfaces before inserting it (core/map/depth_alignment.h):
  # on estimated poses, the odometry's drift and the pair's scale error put surfaces seen
  # again beside their first mapping.
  alignment:
    enabled: false
    estimate_scale: true         # the pair's baseline length is the odometry's
    estimate_height: true
    estimate_yaw: true
    pixel_stride: 8              # every 8th pixel in both directions
    max_depth_m: 4.5             # the map's ray length
    match_distance_m: 0.3        # farther from every mapped surface: a new surface, not a match
    huber_m: 0.05
    point_sigma_m: 0.05          # a point's error against the map: voxels, depth noise
    effective_points: 50         # the fit weighs as this many independent points (neighbours share errors)
    iterations: 8
    prior_position_sigma_m: 0.1  # the odometry's error the fit may take out
    prior_yaw_sigma_rad: 0.01   # the yaw is read
    prior_scale_sigma: 0.03
    min_matches: 400             # less overlap with the map: inserted as estimated
    max_correction_m: 0.3        # a larger move is refused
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
    resample_reach_m: 3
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
    lattice_step_m: 0.25           # combined mode: lattice fallback when the rings find no pair (0 = off)
    lattice_height_offsets_m: [-0.4, 0.0, 0.4, 0.8]
    line_offsets_m: [1.0, 1.5, 2.0, 2.5]
    line_step_m: 0.3
    line_extension_m: 2.5
    line_height_offsets_m: [0.0]        # lines at these heights from the frontier's centre
    line_yaw_towards_frontier: false    # true: yaw as close to the frontier as the flight direction allows (false: bisector)
    line_min_score: 0.02                # a line pair below it sends the frontier to uniform sampling
    min_baseline_m: 0.3
    max_baseline_m: 2.5
    clearance_m: 0.45
    unknown_clearance_m: 0.3
    min_height_m: 0.5
    ceiling_margin_m: 0.3
    max_range_m: 4.5
    fov_margin_deg: 5
    min_visible_fraction: 0.25
    min_visible_cells: 4
    min_score: 0.02
    max_candidates: 60
    pairs_kept: 5
# One drone's exploration agent (core/mission/exploration_agent.h): state machine,
# controller, and the planner (tour, refinement, yaw-aware A*, trajectory optimisation).
agent:
  capture_position_tolerance_m: 0.15
  capture_yaw_tolerance_rad: 0.1
  capture_speed_tolerance_mps: 0.15
  capture_timeout_s: 3
  initial_pair_min_height_m: 0.35
  traversed_radius_m: 0.5
  body_clearance_radius_m: 0.3
  body_mark_spacing_m: 0.2
  body_solid_radius_m: 0.15        # even occupied voxels this close to the body become free (stray depth)
  rebuild_map_on_loop_closure: true  # an odometry loop closure rebuilds the map with corrected poses (single drone)
  replan_period_s: 1.5
  safety_check_rate_hz: 10
  separation_yield_horizon_s: 2   # a path committed later than this drone's stops it only this soon
  max_failures_per_frontier: 3
  max_pairs_per_frontier: 3
  revisit_radius_m: 0.5           # ... or at frontiers this close facing the same way (a changed frontier gets a new id); 0: by id only
  revisit_max_normal_angle_deg: 45
  max_escapes_in_a_row: 3         # ways out of a blocked start without a plan between (planner.escape)
  retry_delay_s: 0.5
  retry_min_move_m: 0.2          # alone, a failed plan is retried only on new depth or from a start this far away (0: always)
  max_return_attempts: 3
  max_return_waits: 60
  return_goal_radius_m: 0.6
  wait_for_work_s: 2
  max_stranded_s: 30
  periodic_pair_spacing_m: 0
  depth_for_both_views: false
  still_timeout_s: 5             # a pair's view waits this long for its full-size still from the link (then: no image)
  max_open_dormant_cells: 200    # before ending, a dormant frontier with more cells in the open is looked at; one left: not complete
  approach_back_s: 2             # a way reachable only if seen again (pose_margin): fly to this long before its narrow part
  retrace_step_m: 6              # no way home: back along the flown track this far per step (narrow planner); 0: off
  blind_turn_after_s: 2          # flown pose_margin.max_blind_m with tracking lost: hover, turn to the surfaces, hop, fly back, ...
  max_blind_wait_s: 12           # ... and after this go on with the margins the blind flight widened
  look_around:                 # vertical pairs on every side of the drone (docs/exploration.md)
    at_take_off: true          # after the take-off pair
    when_stranded: true        # where every frontier left keeps failing, once per place
    headings: 6
    vertical_baseline_m: 0.45  # inside the take-off column (radius traversed_radius_m)
    min_height_m: 0.3          # above the take-off spot (the body on the ground)
    place_radius_m: 1
    turn_timeout_s: 6
  narrow_passage:              # a way the normal clearances close, seen again from close by (docs/exploration.md)
    enabled: true
    max_speed_mps: 0.3
    clearance_reduction_m: 0.08  # of the 0.4 m: the tracking share at full speed
    max_length_m: 3            # only the way through a passage at hand
  pose_margin:                 # on estimated poses: the drift since each surface was seen (docs/exploration.md)
    enabled: false             # the mission turns it on for --odometry vio (perception.pose_margin: per_surface)
    fresh_m: 0.05              # a surface seen just now
    growth_per_m: 0.02         # per metre flown since it was seen
    growth_per_s: 0.0005       # ... and per second
    max_m: 0.25                # the cap, and surfaces this drone has no stamp for
    blind_growth_per_m: 0.1    # per metre flown without good tracking, on every surface
    max_blind_m: 1             # then the drone stops and recovers
  controller:
    rate_hz: 10
    position_gain: 1
    velocity_integral_gain: 1
    integral_limit_mps: 0.3
    response_time_s: 0.35      # the drone's velocity response: lag and delay (docs/exploration.md)
    response_delay_s: 0.1      # command latency 0.05 + the readings' age
    yaw_gain: 1.5
    max_horizontal_speed_mps: 1
    max_vertical_speed_mps: 0.5
    max_yaw_rate_radps: 0.9
    velocity_resolution_mps: 0.1
    yaw_rate_resolution_degps: 0.1
    keep_motion_in_view: true  # feedback may not push the drone out of its view (docs/exploration.md)
    in_view_half_angle_rad: 0.52
    in_view_free_speed_mps: 0.12
  planner:
    cost:
      max_velocity_mps: 1
      max_yaw_rate_radps: 0.9
      intermediate_yaw: true
      motion_consistency_weight: 1.5
    tour:
      exact_max_nodes: 13
      time_budget_ms: 500         # a guard against a hang only: the iteration cap binds (a wall-clock stop would make runs depend on the machine's load)
      max_iterations: 400
      work_budget: 70000
      seed: 1
    window_frontiers: 7
    window_radius_m: 5
    max_targets_tried: 4
    step_expansion_budget: 15000 # in-view A* expansions per planning step over all targets (0: none; docs/benchmarks.md)
    trajectory:
      mode: astar                # astar (the paper), constrained, baseline (FUEL)
      limits:
        max_velocity_mps: 1
        max_vertical_velocity_mps: 0.5
        max_acceleration_mps2: 0.8
        max_yaw_rate_radps: 0.9
      control_point_spacing_m: 0.35
      dense_spacing_m: 0.1
      relaxed_face_motion_min_m: 1.5  # longer relaxed plans turn in place, fly facing the motion, turn
      heading_lookahead_m: 0.8
      planning_speed_fraction: 0.7
      smoothness_position_weight: 5
      smoothness_yaw_weight: 2.5
      clearance_weight: 10
      clearance_m: 0.6
      feasibility_weight: 2
      fov_weight: 10
      fov_speed_scale_mps: 0.2
      separation_weight: 10        # fleet: lambda_sw, d_sw and the time window (docs/fleet.md)
      separation_m: 1.5
      separation_window_s: 2
      separation_window_step_s: 0.5
      yaw_waypoint_weight: 0.3
      look_ahead_s: 2
      relax_time_s: 1
      max_iterations: 600         # cost evaluations
      lbfgs_memory: 20            # correction pairs (0: NLopt's default, one per evaluation: slow)
      max_time_ms: 1000           # a guard against a hang only: the evaluation cap binds
      astar:
        resolution_m: 0.2
        yaw_bins: 32
        max_yaw_bins_per_step: 3
        half_fov_rad: 0.608
        fov_margin_rad: 0.087
        clearance_m: 0.4
        unknown_clearance_m: 0.25
        start_clearance_m: 0.25
        start_relief_radius_m: 0.6
        start_relief_tolerance_m: 0.02
        yaw_weight_m_per_rad: 0.3
        goal_yaw_tolerance_rad: 0.2
        max_expansions: 100000
        heuristic_weight: 2
        heuristic_margin_m: 1.5
        heuristic_max_cells: 300000
        free_space_radius_m: 6.0    # turning's free-space cost-to-go, exact this close to the goal
        free_space_margin_m: 1.0
        unreachable_probe_after: 2000   # expansions before the states that reach the goal are enumerated (again at 2x, 4x, ...) ...
        unreachable_probe_states: 30000 # ... up to as many as expanded, at most this: a closed set without the start proves no path
        approach_probe_states: 2000     # the same enumeration before any search, up to this many
        max_climb_ratio: 1
    check:
      min_clearance_m: 0.4        # body 0.2 + one voxel + 0.1 tracking
      start_relief_m: 0.6         # over the first 0.6 m the start's own clearance may hold ...
      start_relief_tolerance_m: 0.02
      start_relief_floor_m: 0.25  # ... but never less than the body 0.2 + 0.05
      unknown_clearance_m: 0.2
      relaxed_unknown_clearance_m: 0.25  # <= astar.unknown_clearance_m: the relaxed search's margin
      sample_period_s: 0.05
      limit_tolerance: 1.05
      fov_min_speed_mps: 0.15
      half_fov_rad: 0.608
      min_separation_m: 1.25     # the fleet's 1 m plus both drones' tracking error
    escape:                      # a drone no search can start from (closer to the map than the relief) backs away
      enabled: true
      max_distance_m: 1          # to the nearest point with the full clearance, on a straight line ...
      step_m: 0.05
      horizontal_directions: 16  # ... level, 45 deg up or down, or straight up or down
      clearance_tolerance_m: 0.02  # ... that never comes closer to the map than the start less this
# Several drones (--uavs N): the base node (docs/fleet.md).
fleet:
  assignment_period_s: 1
  handover_after_s: 10         # a paused or silent drone keeps its cells this long
  silent_after_s: 1            # no telemetry for this long: the link is gone
  cell_speed_mps: 1
  keep_bonus_s: 5
  min_cell_demand_m3: 0.5
  assignment:
    capacity_slack: 0.25
    overload_penalty_per_m3: 10
    max_perturbations: 150
    acceptance_margin: 0.02
    seed: 1
# The distributed baseline (--fleet racer): pairwise interactions over a simulated radio.
racer:
  interaction_period_s: 2
  path_share_period_s: 0.5
  cell_speed_mps: 1
  min_cell_demand_m3: 0.5
  assignment:
    capacity_slack: 0.25
    overload_penalty_per_m3: 10
    max_perturbations: 150
    acceptance_margin: 0.02
    seed: 1
  channel:
    latency_s: 0.05
    bandwidth_bytes_per_s: 4000000
    loss_probability: 0.02
    seed: 1
# Noise of the oracle estimators (depth and poses read from the simulator).
oracle:
  depth:
    relative_noise: 0
    no_return_is_free: true
  odometry:
    position_noise_m: 0
    yaw_noise_rad: 0
# The real estimators (core/perception): depth from viewpoint pairs (--depth pairs).
perception:
  # --odometry vio: the VIO drifts against surfaces mapped minutes earlier (docs/exploration.md,
  # "Clearance on estimated poses")
  pose_margin: per_surface     # per_surface: agent.pose_margin in the planner, pose_error_margin_m in the sampler; fixed: pose_error_margin_m everywhere
  pose_error_margin_m: 0.15
  stream_pair_spacing_m: 0.5   # --depth pairs: stream frames this far apart also form pairs (0 = planned pairs only)
  min_occupied_neighbours: 2   # --depth pairs: exploration.esdf.min_occupied_neighbours (a stray point is a speckle, no obstacle)
  pair_depth:
    preset: medium               # DIS optical flow preset: ultrafast, fast, medium
    forward_backward_max_px: 1
    max_reprojection_px: 1
    min_triangulation_angle_deg: 1.5
    min_depth_m: 0.3
    max_depth_m: 8
    reweighting_iterations: 3
    prior_depth_m: 3
    threads: 2
    sky:                       # sky pixels become free rays (docs/perception.md, "Sky")
      enabled: true
      min_elevation_deg: 3     # above the horizon
      max_gradient: 3          # grey levels per pixel after a 5 x 5 blur
      min_brightness: 0.45
      min_blue_excess: 0.05    # 0 for an overcast sky
      min_region_px: 400       # connected to the top edge of the image
    far_free: true             # textured pixels too far to triangulate become free rays
    far_free_min_m: 5          # when their depth lower bound exceeds this (>= the map's max ray)
    far_parallax_margin_px: 1
    far_min_baseline_m: 0.1
    far_min_gradient: 2        # grey levels per pixel: only where the flow follows texture
    edge_window_px: 2          # depth discontinuities: no estimate where the +-2 px window spans ...
    edge_max_relative_range: 0.1  # ... more than 10 % of the depth (flying pixels between a jamb and the wall behind)
    baseline:                  # the baseline's direction from the correspondences (docs/perception.md)
      enabled: true            # the stream pairs' direction error costs depth (docs/benchmarks.md)
      sample_step_px: 4
      min_correspondences: 500
      iterations: 5
      robust_px: 1             # Huber, distance to the epipolar line
      max_correction_deg: 15   # larger: a failure, the odometry's direction stays
      max_eigenvalue_ratio: 0.1  # smallest / middle eigenvalue above this: no direction stands out
      rotation_sigma_deg: 0    # > 0: the relative rotation is refined too, under a prior of this sigma (0: held)
      effective_votes: 200     # the votes weigh as this many independent ones against that prior
  depth_pool:                  # every drone's depth requests run here (pairs of several drones at once)
    threads: 2
    result_latency_s: 0        # > 0: results come this much mission time later (the work overlaps the flight)
  vio:                         # --odometry vio (docs/perception.md); pixels of the 320 x 240 stream
    tracker:
      max_features: 150
      redetect_below: 0.8      # detect new corners when fewer than 80 % are left
      min_distance_px: 12
      quality_level: 0.01
      window_px: 15
      pyramid_levels: 3
      max_forward_backward_px: 1
      ransac_threshold_px: 1
      border_px: 5
      descriptor_patch_px: 25  # ORB patch for recognising a corner again (relocalisation)
    relocalisation:            # landmarks recognised again after a turn (docs/perception.md)
      enabled: true
      search_radius_px: 12     # around the landmark's projection
      max_hamming: 50          # of 256 bits
      ratio: 0.8               # best against second best track
      min_matches: 4           # per keyframe
      max_view_angle_deg: 30
      max_distance_ratio: 1.5
      max_dormant: 3000        # landmarks kept outside the window for recognition (0: none)
      min_dormant_parallax_deg: 5  # ... only when seen under this angle (depth known well)
      anchor_recovered: true   # a recovered landmark stays fixed
    loop_closure:              # a place seen long ago recognised: the drift since taken out (docs/perception.md)
      enabled: false           # off: on identical flights it made the estimate worse (docs/benchmarks.md)
      min_age_s: 30            # landmarks out of the window this long (younger: relocalisation's)
      search_radius_px: 60     # around the landmark's projection
      min_inliers: 12          # agreeing on one camera centre
      min_inlier_share: 0.5    # of the descriptor matches
      min_shift_m: 0.05        # smaller: left to the window solve
      max_shift_m: 2           # larger: a wrong place
      min_interval_s: 5
    window_keyframes: 12
    keyframe_parallax_px: 5      # median, rotation taken out
    keyframe_max_interval_s: 3    # hovering adds no keyframes without parallax before this
    keyframe_min_interval_s: 0.1
    keyframe_min_shared_tracks: 50
    reprojection_sigma_px: 1
    robust_loss_px: 2
    # the readings integrated over dt: sqrt((rw*sqrt(dt))^2 + (bias*dt)^2) + floor (docs/perception.md)
    velocity_random_walk_m_per_sqrt_s: 0.015
    velocity_bias_mps: 0.005
    displacement_sigma_floor_m: 0.003
    yaw_sigma_deg: 0.2
    height_sigma_m: 0.1
    min_triangulation_angle_deg: 1.5
    min_depth_m: 0.3
    max_depth_m: 40
    max_reprojection_px: 3
    max_iterations: 10
    frame_max_iterations: 5
    good_min_landmarks: 25
    degraded_min_landmarks: 8
    lost_after_s: 2
    mature_observations: 3     # refined from this many views: kept as a fixed point after they leave
    consistency_gate_sigma: 4  # a solve moving the newest pose more than 4 sigma of the readings is refused
    frame_history: 1024        # frames whose poses a pair can still ask for (68 s)
    keep_trace: false          # true: the mission writes vio_trace.csv (per frame: prediction, solve, landmarks)
  # --odometry vio: each keyframe's landmarks registered to the map, the horizontal offset that
  # fits them carried as a correction of every estimate (docs/perception.md, "Held to the map")
  map_anchor:
    enabled: false                   # measured: helps against a true map, hurts on its own (docs/perception.md)
    drift_sigma_m_per_sqrt_s: 0.02   # how fast the VIO's horizontal drift may grow
    min_interval_s: 1                # between registrations
    max_range_m: 6                   # farther landmarks are left out (their depth error)
    gate_sigma: 3                    # innovation gate
    max_step_m: 0.05                 # the largest change of the offset in one update
    keep_trace: false                # true: the mission writes map_anchor.csv (one row per registration)
    fit:                             # map::alignPointsToMap on the landmarks
      enabled: true
      estimate_scale: false
      estimate_height: false         # the barometer holds it
      estimate_yaw: false            # the compass holds it
      pixel_stride: 8                # (images only)
      max_depth_m: 6
      match_distance_m: 0.4
      huber_m: 0.1
      point_sigma_m: 0.1
      effective_points: 10
      iterations: 8
      prior_position_sigma_m: 0.5
      prior_yaw_sigma_rad: 0.01
      prior_scale_sigma: 0.03
      min_matches: 12
      max_correction_m: 0.5
# How a mission is scored against the scene (docs/metrics.md).
evaluation:
  surface_points_per_m2: 400
  fov_min_speed_mps: 0.15
  explored_curve_period_s: 5
  # --depth shadow: the oracle's depth flies, the pair estimator's builds a second, scored map
  # (map_shadow in summary.json). Each pose source: estimated | truth.
  shadow_depth:
    pair_geometry: estimated   # the pair's relative pose it is triangulated with
    insertion: estimated       # the reference view's pose it is inserted with
    align_to_map: false        # fit each image to the shadow map first (exploration.alignment's parameters)
# The mission's log, mission.mcap (docs/metrics.md, "The mission's log").
recording:
  pose_period_s: 0.04          # simulated time between a drone's recorded poses (25 Hz)
  still_jpeg_quality: 90       # 1..100: the pairs' views as the depth estimator saw them (JPEG)
  depth_cloud_stride_px: 8     # 1..64: a depth's point cloud keeps every n-th pixel of every n-th row
  scene_period_s: 1.0          # simulated s between plans, pairs and telemetry in the log
  map_period_s: 10.0           # simulated s between the occupied voxels and frontier cells in the log (the largest)
  file:
    compression: zstd          # none | zstd
    zstd_level: 3              # 1 (fast) .. 19
    chunk_max_age_s: 1         # wall time a message may wait in memory: what a kill -9 can lose
    chunk_max_kib: 1024        # a chunk this large (uncompressed) is written at once
    sync_each_chunk: true      # fdatasync after each chunk, so that a power cut loses no more
