# The robot: one composed process on the sphere's computer. MID360 over UDP, motor board over
# serial, the full PERAL stack in between; every topic is also on DDS for the ground station.
host:
  name: robot
  domain_id: 0
  clock: system
  on_failure: continue
  dds:
    peers: [127.0.0.1]     # add the ground station's address for a remote station
    interfaces: []         # all interfaces
    shared_memory: false   # containers often lack a shared /dev/shm
components:
  - name: mid360
    type: mid360
    params: {bind_ip: 0.0.0.0}
  - name: ingest
    type: lidar_ingest
  - name: odometry
    type: odometry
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
