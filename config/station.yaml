# Ground station: follows the robot over DDS (same domain), logs map completeness, confirmed
# ground targets and component failures, and keeps the latest map in station_map.bt.
# Run on the station machine: peral run config/station.yaml   (and peral topics / peral echo)
host:
  name: station
  domain_id: 0
  clock: system
  dds:
    peers: [127.0.0.1]     # the robot's address when it is another machine
components:
  - name: station
    type: station
    params: {map_out: station_map.bt, stats_every: 5}
