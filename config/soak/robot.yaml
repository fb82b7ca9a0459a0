# The composed robot process as on the sphere (config/robot.yaml's components, system clock,
# real time), with stand-ins for the hardware: the simulator drives a livox_replay that sends
# protocol-correct Mid-360 packets over UDP to the real mid360 driver, and serial_drive talks
# to a drive board emulated on a pty by config/soak/bench.yaml. The simulator also consumes
# drive/wheels, so the robot moves. Run by `./dev soak [MINUTES]` (tests/soak/run_soak.sh),
# which rewrites the domain, the map folder and the pty path below for each run.
host:
  name: robot
  domain_id: 42
  clock: system
  on_failure: continue
  dds: {localhost_only: true}   # the soak never leaves this machine
components:
  - name: sim
    type: sim
    params: {world: lab, platform: sphere}
    remaps: {lidar/raw: sensor/lidar_raw, imu: sensor/imu}
  - name: replay
    type: livox_replay
    params: {dest_ip: 127.0.0.1}
  - name: mid360
    type: mid360
    params: {bind_ip: 127.0.0.1, check_crc: true, time_source: sensor}
  - name: ingest
    type: lidar_ingest
  - name: odometry
    type: odometry
    params:
      initial_pose: [-2.5, -1.6, 0.172, 0, 0, 0]   # the sphere's LiDAR height (components/sim/PLATFORMS.md)
      pivot_in_lidar: [0.0, 0.0, -0.047]   # shell centre in the LiDAR frame
  - name: mapping
    type: mapping
    params: {output: /tmp/peral_soak/map}
  - name: planner
    type: planner
    params: {mode: trajectory, shape: figure8, speed: 0.5, laps: 100, origin_from_odom: true}
  - name: controller
    type: controller
    params: {mode: trajectory, excitation: adaptive, watch_components: [odometry, ingest]}
  - name: drive
    type: serial_drive
    params: {device: /tmp/peral_soak/ttyDRIVE, wait_for_device: true}
