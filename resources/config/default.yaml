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
