# The robot: one composed process on the sphere's computer. MID360 over UDP, motor board over
# serial, the full PERAL stack in between; every topic is also on DDS for the ground station.
host:
  name: robot
  domain_id: 0
  clock: system
  on_failure: continue
  dds:
    peers: [127.0.0.1]     # multicast discovery finds a station on the LAN; add its address where multicast does not pass
    interfaces: []         # all interfaces
    shared_memory: false   # containers often lack a shared /dev/shm
components:
  - name: mid360
    type: mid360
    params: {bind_ip: 0.0.0.0}   # sensor_ip: the Mid-360's address, to hear no one else
  - name: ingest
    type: lidar_ingest
  - name: odometry
    type: odometry
    params:
      # MID360 built-in IMU: at (11.0, 23.29, -44.12) mm in the point-cloud frame, axes aligned
      # (Livox Mid-360 User Manual v1.0, 2023.01, "Coordinates", p. 12) -> LiDAR origin in the
      # IMU frame is the negation. Time offset 0: both are stamped by the same sensor clock.
      lidar_in_imu: [-0.011, -0.02329, 0.04412]
      lidar_rpy_in_imu: [0, 0, 0]
      imu_time_offset: 0.0
  - name: mapping
    type: mapping
    params: {output: /var/lib/peral/map}
  - name: planner
    type: planner
    params: {mode: goal}
  - name: controller
    type: controller
    params: {mode: goal, excitation: adaptive}
  - name: drive
    type: serial_drive
    params: {device: /dev/ttyUSB0}
  - name: preview          # cloud/preview for the ground station: <= 100 kB at <= 2 Hz over the radio
    type: cloud_preview
