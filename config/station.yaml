# Ground station: follows the robot over DDS (same domain), serves the browser view on
# http://127.0.0.1:8080/, logs map completeness, confirmed ground targets and component failures,
# and keeps the latest map in station_map.bt. Same as `peral station --domain 7`.
# Run on the station machine: peral run config/station.yaml   (and peral topics / peral echo)
host:
  name: station
  domain_id: 7             # config/sim_lab.yaml's domain
  clock: system
  # dds: defaults discover the robot by multicast on the LAN, like ROS 2; without multicast
  # add `dds: {peers: [ROBOT_ADDRESS]}`.
components:
  - name: station
    type: station
    params: {map_out: station_map.bt, stats_every: 5, http_port: 8080}
