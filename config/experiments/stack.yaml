# Host config template for experiment runs: the whole simulated stack in one lockstep process.
# `peral experiment` fills the ${...} placeholders per run (world_file, world, platform,
# trajectory, seed, run_dir, reference, reference_bt, resolution, duration_s, start_x, start_y,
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
      # LiDAR pose at start = the platform's LiDAR optical centre at rest (components/sim/PLATFORMS.md,
      # `peral world info WORLD --platform all`): sphere 0.172 m (0.047 m above the shell centre);
      # wheeled / static_tilt 0.207 m (pivot_in_lidar z -0.082); rotating 0.70 m (z -0.40). The values
      # here are the sphere's; other platforms need theirs (runner placeholder, see BOARD 11:27).
      initial_pose: ["${start_x}", "${start_y}", 0.172, 0.0, 0.0, "${start_yaw_rad}"]
      pivot_in_lidar: [0.0, 0.0, -0.047]
  - name: mapping
    type: mapping
    params:
      resolution: 0.05
      # The survey's octree (.bt beside the PCD, the PCD when there is none): the same voxels,
      # read without parsing the PCD (which dominated a run's start-up).
      reference: "${reference_bt}"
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
