# The test bench around a soaked robot process (config/soak/robot.yaml): the drive board on a
# pty, and a monitor that measures the robot from outside (/proc for CPU and memory, DDS for
# odom latency, control-loop period and diagnostics). tests/soak/run_soak.sh sets the domain,
# the pty path, the robot's pid and the report path.
host:
  name: bench
  domain_id: 42
  clock: system
  dds: {localhost_only: true}   # the soak never leaves this machine
components:
  - name: board
    type: drive_board_emulator
    params: {link: /tmp/peral_soak/ttyDRIVE}
  - name: monitor
    type: soak_monitor
    params: {out: /tmp/peral_soak/report.md, warmup: 60}
