# Slope: the tactical centre's 14 deg ramp (0.6 m rise), straight up, per platform.
# reached_height_m (runs.csv) shows who got up: 0.6 m = on the platform.
#   peral experiment config/experiments/slope.yaml --out out/slope
experiment:
  name: slope
  description: Straight run up the 14 deg ramp at 0.4 m/s.
  stack: stack.yaml
  energy_baseline: sphere_off
  duration_s: 25
  seeds: [1, 2]
  reference: false
  plots: [trajectory, tracking_error, pitch]
worlds:
  - name: tactical
    label: Tactical centre (ramp)
    file: ../worlds/tactical.yaml
    start: [-4.0, -3.5, 0]
platforms:
  - name: wheeled_fixed
    label: Wheeled + fixed LiDAR
    overrides: {sim: {platform: wheeled}, controller: {excitation: "off"}}
  - name: sphere_off
    label: Sphere, excitation off
    overrides: {sim: {platform: sphere}, controller: {excitation: "off"}}
  - name: peral_adaptive
    label: PERAL adaptive
    overrides: {sim: {platform: sphere}, controller: {excitation: adaptive}}
trajectories:
  - {name: ramp, label: Up the ramp, overrides: {planner: {shape: file, file: "${experiment_dir}/slope_path.csv", speed: 0.4}}}
