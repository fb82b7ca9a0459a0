# The whole stack on the simulator, in one lockstep process: the lab world, PERAL excitation,
# figure-8. Also on DDS (domain 7, config/station.yaml's), so a station can watch it at real time:
#   peral run config/sim_lab.yaml --set host.pace=1    and    peral station --domain 7
#   peral run config/sim_lab.yaml --for 60             (as fast as the CPU allows)
host:
  name: sim_lab
  domain_id: 7
  clock: sim
  pace: 0          # 1 = real time (for watching from a station)
components:
  - name: sim
    type: sim
    params: {world: lab, platform: sphere}
  - name: ingest
    type: lidar_ingest
  - name: odometry
    type: odometry
    params:
      initial_pose: [-2.5, -1.6, 0.172, 0, 0, 0]   # the lab's start pose; the sphere's LiDAR 0.172 m above the floor (components/sim/PLATFORMS.md)
      pivot_in_lidar: [0.0, 0.0, -0.047]   # shell centre in the LiDAR frame
  - name: mapping
    type: mapping
  - name: planner
    type: planner
    params: {mode: trajectory, shape: figure8, speed: 0.5, laps: 3, origin_from_odom: true}
  - name: controller
    type: controller
    params: {mode: trajectory, excitation: fixed, watch_components: [odometry, ingest]}
  - name: preview          # cloud/preview for a station: <= 100 kB at <= 2 Hz (not the 10 Hz clouds)
    type: cloud_preview
