# Host config template for experiment runs: the whole simulated stack in one lockstep process.
# `peral experiment` fills the ${...} placeholders per run (world_file, world, platform,
# trajectory, seed, run_dir, reference, resolution, duration_s, start_x, start_y,
# start_yaw_deg, start_yaw_rad), then applies the experiment's overrides (world, platform,
# trajectory, in that order), forces clock: sim / dds: false / the run's seed, and appends a
# `metrics` component that writes the run's results into run_dir.
host:
  name: experiment
  clock: sim
  on_failure: continue
components:
  - name: sim
    type: sim
    params:
      world: "${world_file}"
      platform: sphere
      start: ["${start_x}", "${start_y}", "${start_yaw_deg}"]
  - name: ingest
    type: lidar_ingest
  - name: odometry
    type: odometry
    params:
      # LiDAR pose at start: pivot 0.125 m above the floor + LiDAR 0.175 m above the pivot.
      initial_pose: ["${start_x}", "${start_y}", 0.3, 0.0, 0.0, "${start_yaw_rad}"]
  - name: mapping
    type: mapping
    params:
      resolution: 0.05
      reference: "${reference}"
      eval_resolution: "${resolution}"
      output: "${run_dir}/map"
      completeness_csv: "${run_dir}/mapping_completeness.csv"
  - name: planner
    type: planner
    params:
      mode: trajectory
      shape: figure8
      speed: 0.5
      laps: 2
      origin_x: "${start_x}"
      origin_y: "${start_y}"
      heading: "${start_yaw_rad}"
      start_delay: 1.0
      shutdown_when_done: false
  - name: controller
    type: controller
    params:
      mode: trajectory
      excitation: "off"
