# Issue 10: the drive as built (deadband, saturation, encoder quantisation, wheel-shell slip,
# latencies; components/sim/PLATFORMS.md) against sim ideal_drive: true (+ the controller's old
# envelope_share 0.8), the paper's six platforms, lab + tactical, figure-8, seed 1, 60 s = 24 runs.
#   peral experiment config/experiments/drive_effects.yaml --out out/drive_effects --jobs 2
experiment:
  name: drive_effects
  description: 'Paper platforms, lab + tactical, figure-8, seed 1, 60 s: drive as
    built vs ideal_drive (main f8d7ce7 equivalent)'
  stack: stack.yaml
  energy_baseline: sphere_off
  duration_s: 60
  seeds:
  - 1
  reference:
    resolution: 0.1
    tolerance: 0.1
  roi:
    kind: path
    radius: 1.5
  metrics:
    detection_radius: 0.75
    divergence_ate_m: 2.0
worlds:
- name: lab
  label: Lab
  file: ../worlds/lab.yaml
  start:
  - -2.5
  - -1.6
  - 0
- name: tactical
  label: Tactical centre
  file: ../worlds/tactical.yaml
  start:
  - 0.0
  - -1.5
  - 0
  target:
  - 3.2
  - 2.8
  - 0.15
platforms:
- name: wheeled_fixed
  label: Wheeled + fixed LiDAR
  overrides:
    sim:
      platform: wheeled
    controller:
      excitation: 'off'
    odometry:
      initial_pose:
      - ${start_x}
      - ${start_y}
      - 0.207
      - 0.0
      - 0.0
      - ${start_yaw_rad}
      pivot_in_lidar:
      - 0.0
      - 0.0
      - -0.082
- label: Wheeled + fixed LiDAR (ideal drive)
  name: wheeled_fixed_ideal
  overrides:
    controller:
      excitation: 'off'
      envelope_share: 0.8
    odometry:
      initial_pose:
      - ${start_x}
      - ${start_y}
      - 0.207
      - 0.0
      - 0.0
      - ${start_yaw_rad}
      pivot_in_lidar:
      - 0.0
      - 0.0
      - -0.082
    sim:
      platform: wheeled
      ideal_drive: true
- name: static_tilt
  label: Static tilt 10 deg
  overrides:
    sim:
      platform: static_tilt
      tilt_deg: 10
    controller:
      excitation: 'off'
    odometry:
      initial_pose:
      - ${start_x}
      - ${start_y}
      - 0.207
      - 0.0
      - 0.0
      - ${start_yaw_rad}
      pivot_in_lidar:
      - 0.0
      - 0.0
      - -0.082
- label: Static tilt 10 deg (ideal drive)
  name: static_tilt_ideal
  overrides:
    controller:
      excitation: 'off'
      envelope_share: 0.8
    odometry:
      initial_pose:
      - ${start_x}
      - ${start_y}
      - 0.207
      - 0.0
      - 0.0
      - ${start_yaw_rad}
      pivot_in_lidar:
      - 0.0
      - 0.0
      - -0.082
    sim:
      platform: static_tilt
      tilt_deg: 10
      ideal_drive: true
- name: rotating
  label: Rotating LiDAR
  overrides:
    sim:
      platform: rotating
      rotate_axis:
      - 1
      - 0
      - 0
      rotate_rate: 1.0
    ingest:
      mount_axis:
      - 1
      - 0
      - 0
      mount_rate: 1.0
    controller:
      excitation: 'off'
    odometry:
      initial_pose:
      - ${start_x}
      - ${start_y}
      - 0.7
      - 0.0
      - 0.0
      - ${start_yaw_rad}
      pivot_in_lidar:
      - 0.0
      - 0.0
      - -0.4
- label: Rotating LiDAR (ideal drive)
  name: rotating_ideal
  overrides:
    controller:
      excitation: 'off'
      envelope_share: 0.8
    ingest:
      mount_axis:
      - 1
      - 0
      - 0
      mount_rate: 1.0
    odometry:
      initial_pose:
      - ${start_x}
      - ${start_y}
      - 0.7
      - 0.0
      - 0.0
      - ${start_yaw_rad}
      pivot_in_lidar:
      - 0.0
      - 0.0
      - -0.4
    sim:
      platform: rotating
      rotate_axis:
      - 1
      - 0
      - 0
      rotate_rate: 1.0
      ideal_drive: true
- name: sphere_off
  label: Sphere, excitation off
  overrides:
    sim:
      platform: sphere
    controller:
      excitation: 'off'
- label: Sphere, excitation off (ideal drive)
  name: sphere_off_ideal
  overrides:
    controller:
      excitation: 'off'
      envelope_share: 0.8
    sim:
      platform: sphere
      ideal_drive: true
- name: peral_fixed
  label: PERAL fixed
  overrides:
    sim:
      platform: sphere
    controller:
      excitation: fixed
- label: PERAL fixed (ideal drive)
  name: peral_fixed_ideal
  overrides:
    controller:
      excitation: fixed
      envelope_share: 0.8
    sim:
      platform: sphere
      ideal_drive: true
- name: peral_adaptive
  label: PERAL adaptive
  overrides:
    sim:
      platform: sphere
    controller:
      excitation: adaptive
- label: PERAL adaptive (ideal drive)
  name: peral_adaptive_ideal
  overrides:
    controller:
      excitation: adaptive
      envelope_share: 0.8
    sim:
      platform: sphere
      ideal_drive: true
trajectories:
- name: figure8
  label: Figure-8
  overrides:
    planner:
      shape: figure8
      laps: 12
