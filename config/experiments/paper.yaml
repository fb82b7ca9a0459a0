# The paper's comparison (Table I): six platforms x three worlds x three trajectories x three
# seeds = 162 lockstep runs of the whole stack.
#   peral experiment config/experiments/paper.yaml --out out/paper --jobs 2
# Each run keeps moving for its whole 60 s (laps: 12 outlasts every shape at 0.5 m/s; the
# corridor's 0.6 m circle takes 7.5 s a lap), so no platform is scored on a map made while parked.
experiment:
  name: paper
  description: >-
    Wheeled + fixed horizontal LiDAR, static tilt, rotating LiDAR, sphere without excitation,
    PERAL (fixed excitation) and PERAL (adaptive) in the lab, corridor and tactical centre,
    tracking figure-8, circle and oval references at 0.5 m/s.
  stack: stack.yaml
  energy_baseline: sphere_off
  duration_s: 60
  seeds: [1, 2, 3]
  # Survey reference at 0.1 m evaluation voxels; a map voxel within 0.1 m of a survey point
  # counts (robust to grid alignment: a perfect map shifted 1 cm keeps >= 98 %).
  reference: {resolution: 0.1, tolerance: 0.1}
  # Region of interest, declared before running: discs of D = 1.5 m around the planned path.
  # Why: a 60 s run maps the robot's surroundings, not the whole building, and 1.5 m is the
  # floor blind disc of a horizontal MID360 at ~0.19 m (h / tan 7 deg = 1.55 m): inside it is
  # where passive excitation should matter. Whole-reference completeness is reported too, and
  # summary.md plots completeness against D from 0.5 m to the room size (roi_sweep_<world>.png).
  roi: {kind: path, radius: 1.5}
  metrics: {detection_radius: 0.75, divergence_ate_m: 2.0}
worlds:
  - name: lab
    label: Lab
    file: ../worlds/lab.yaml
    start: [-2.5, -1.6, 0]
    starts: {oval: [-1.5, -1.85, 0]}      # the 4 m oval along the south strip (passes under the island desk)
  - name: corridor
    label: Corridor
    file: ../worlds/corridor.yaml
    start: [2.0, 0.0, 0]
    starts: {circle: [3.0, -0.6, 0], oval: [4.0, -0.6, 0]}
    # 2 m wide: shrink the shapes so they stay between the walls
    overrides: {planner: {figure8_diameter: 0.8, circle_radius: 0.6, oval_width: 1.2, oval_length: 6.0}}
  - name: tactical
    label: Tactical centre
    file: ../worlds/tactical.yaml
    start: [0.0, -1.5, 0]
    target: [3.2, 2.8, 0.15]
platforms:
  # Odometry starts at each platform's LiDAR height at rest (`peral world info lab --platform all`,
  # components/sim/PLATFORMS.md); stack.yaml carries the sphere's (0.172 m, pivot -0.047).
  - name: wheeled_fixed
    label: Wheeled + fixed LiDAR
    overrides:
      sim: {platform: wheeled}
      controller: {excitation: "off"}
      odometry: {initial_pose: ["${start_x}", "${start_y}", 0.207, 0.0, 0.0, "${start_yaw_rad}"], pivot_in_lidar: [0.0, 0.0, -0.082]}
  - name: static_tilt
    label: Static tilt 10 deg
    overrides:
      sim: {platform: static_tilt, tilt_deg: 10}
      controller: {excitation: "off"}
      odometry: {initial_pose: ["${start_x}", "${start_y}", 0.207, 0.0, 0.0, "${start_yaw_rad}"], pivot_in_lidar: [0.0, 0.0, -0.082]}

  - name: rotating
    label: Rotating LiDAR
    # Encoder model: the ingest de-rotates the points into the fixed mount frame (IMU on the base);
    # mount_axis/mount_rate must equal the sim's rotate_axis/rotate_rate.
    overrides:
      sim: {platform: rotating, rotate_axis: [1, 0, 0], rotate_rate: 1.0}
      ingest: {mount_axis: [1, 0, 0], mount_rate: 1.0}
      controller: {excitation: "off"}
      odometry: {initial_pose: ["${start_x}", "${start_y}", 0.70, 0.0, 0.0, "${start_yaw_rad}"], pivot_in_lidar: [0.0, 0.0, -0.40]}
  - name: sphere_off
    label: Sphere, excitation off
    overrides: {sim: {platform: sphere}, controller: {excitation: "off"}}
  - name: peral_fixed
    label: PERAL fixed
    overrides: {sim: {platform: sphere}, controller: {excitation: fixed}}
  - name: peral_adaptive
    label: PERAL adaptive
    overrides: {sim: {platform: sphere}, controller: {excitation: adaptive}}
trajectories:
  - {name: figure8, label: Figure-8, overrides: {planner: {shape: figure8, laps: 12}}}
  - {name: circle, label: Circle, overrides: {planner: {shape: circle, laps: 12}}}
  - {name: oval, label: Oval, overrides: {planner: {shape: oval, laps: 12}}}
