# What `./dev demo` runs: a short lab comparison of a wheeled robot with a fixed horizontal
# LiDAR against PERAL (the sphere with adaptive excitation). Two runs, in parallel on two
# cores; finishes in well under 2 minutes and prints its summary table.
#   peral experiment config/experiments/demo.yaml --out out/demo
experiment:
  name: demo
  description: Lab, figure-8 at 0.5 m/s — fixed horizontal LiDAR vs PERAL.
  stack: stack.yaml
  duration_s: 30
  seeds: [1]
  reference: {resolution: 0.1}
worlds:
  - {name: lab, label: Lab, file: ../worlds/lab.yaml}
platforms:
  - name: fixed_horizontal
    label: Wheeled + fixed horizontal LiDAR
    overrides:
      sim: {platform: wheeled}
      controller: {excitation: "off"}
      # odometry starts at the wheeled base's LiDAR height (stack.yaml has the sphere's)
      odometry: {initial_pose: ["${start_x}", "${start_y}", 0.207, 0.0, 0.0, "${start_yaw_rad}"], pivot_in_lidar: [0.0, 0.0, -0.082]}
  - name: peral
    label: PERAL (adaptive)
    overrides: {sim: {platform: sphere}, controller: {excitation: adaptive}}
trajectories:
  - figure8
