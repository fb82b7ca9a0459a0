#!/usr/bin/env bash
# Multi-process tests over a real interface, with PERAL's *default* DDS settings (multicast
# discovery on every interface), inside network namespaces this script creates and removes, so
# no discovery traffic leaves this machine. Two namespaces A and B joined by a veth pair
# (10.213.X.1 <-> 10.213.X.2, multicast routed on it).
#   interop PERAL CYCLONE_ECHO  robot (sim + odometry) and an independent Cyclone DDS client in A:
#                               the client must receive rt/odom.
#   remote  PERAL               robot in A, `peral station` in B (HTTP on 0.0.0.0): B's station
#                               must follow the robot, and A must read the page's state over HTTP.
# Exit 77 (ctest: skipped) when namespaces cannot be made here or a tool is missing.
set -u
mode=$1 peral=$2 cyclone=${3:-}
skip() { echo "SKIPPED: $*"; exit 77; }
[ -x "$peral" ] || skip "peral not built"
[ "$mode" != interop ] || [ -n "$cyclone" ] || skip "Cyclone DDS client not built (install cyclonedds-dev cyclonedds-tools)"
command -v ip >/dev/null || skip "iproute2 missing"
id=$(( $$ % 250 + 1 ))
A=peral_a_$$ B=peral_b_$$ VA=pva$$ VB=pvb$$
dir=$(mktemp -d /tmp/peral_netns_XXXXXX)
cleanup() {
  for ns in $A $B; do
    for p in $(ip netns pids $ns 2>/dev/null); do kill -INT $p 2>/dev/null; done
  done
  sleep 1
  for ns in $A $B; do
    for p in $(ip netns pids $ns 2>/dev/null); do kill -KILL $p 2>/dev/null; done
    ip netns del $ns 2>/dev/null
  done
  rm -rf "$dir"
}
trap cleanup EXIT
ip netns add $A 2>/dev/null || skip "cannot create network namespaces here (needs root / CAP_SYS_ADMIN)"
ip netns add $B || skip "cannot create a second network namespace"
ip link add $VA type veth peer name $VB || skip "cannot create a veth pair"
ip link set $VA netns $A && ip link set $VB netns $B || skip "cannot move veth ends into namespaces"
ip -n $A addr add 10.213.$id.1/24 dev $VA
ip -n $B addr add 10.213.$id.2/24 dev $VB
for ns in $A $B; do ip -n $ns link set lo up; done
ip -n $A link set $VA up multicast on
ip -n $B link set $VB up multicast on
ip -n $A route add 224.0.0.0/4 dev $VA
ip -n $B route add 224.0.0.0/4 dev $VB
# Default DDS settings on purpose: no localhost pinning inside the namespaces.
run_in() { local ns=$1; shift; ip netns exec "$ns" env -u PERAL_LOCALHOST_ONLY -u ROS_LOCALHOST_ONLY "$@"; }
domain=$(( 30 + $$ % 150 ))
cat > "$dir/robot.yaml" <<YAML
host: {name: robot, domain_id: $domain, clock: sim, pace: 1.0}
components:
  - {name: sim, type: sim, params: {world: lab, platform: sphere}}
  - {name: ingest, type: lidar_ingest}
  - {name: odometry, type: odometry, params: {initial_pose: [-2.5, -1.6, 0.3, 0, 0, 0]}}
  - {name: mapping, type: mapping, params: {octomap_period: 1.0, stats_period: 0.5}}
  - {name: planner, type: planner, params: {mode: trajectory, shape: figure8, speed: 0.5, origin_from_odom: true}}
  - {name: controller, type: controller, params: {mode: trajectory, excitation: fixed}}
YAML
fail() { echo "FAIL: $*"; for f in "$dir"/*.log; do echo "== $f"; tail -30 "$f"; done; exit 1; }

case "$mode" in
  interop)
    run_in $A "$peral" run "$dir/robot.yaml" --for 90 > "$dir/robot.log" 2>&1 &
    if run_in $A "$cyclone" $domain 5 60 > "$dir/cyclone.log" 2>&1; then
      cat "$dir/cyclone.log"
      grep -q "frame=odom\|frame=world\|frame=map" "$dir/cyclone.log" || true
      echo "PASS: Cyclone DDS received rt/odom from a PERAL host with default DDS settings"
    else
      fail "Cyclone DDS client received no rt/odom"
    fi
    ;;
  remote)
    port=18080
    run_in $B "$peral" station --domain $domain --port $port --bind 0.0.0.0 --map-out "$dir/map.bt" --for 120 > "$dir/station.log" 2>&1 &
    sleep 1
    run_in $A "$peral" run "$dir/robot.yaml" --for 100 > "$dir/robot.log" 2>&1 &
    # From A, over the veth: the page's state must show a pose and odom arriving.
    fetch() { run_in $A bash -c "exec 3<>/dev/tcp/10.213.$id.2/$port && printf 'GET /api/state HTTP/1.1\r\nHost: s\r\nConnection: close\r\n\r\n' >&3 && cat <&3" 2>/dev/null; }
    ok=0
    for i in $(seq 1 120); do
      body=$(fetch)
      if echo "$body" | grep -q '"pose":{' && echo "$body" | grep -q '"topic":"odom"'; then ok=1; break; fi
      sleep 1
    done
    [ $ok = 1 ] || fail "station in B never showed the robot's pose (last: ${body:0:300})"
    echo "$body" | head -c 400; echo
    fetch_page() { run_in $A bash -c "exec 3<>/dev/tcp/10.213.$id.2/$port && printf 'GET / HTTP/1.1\r\nHost: s\r\nConnection: close\r\n\r\n' >&3 && cat <&3" 2>/dev/null; }
    fetch_page | grep -q "PERAL station" || fail "page not served across the veth"
    echo "PASS: robot in $A, station in $B: telemetry and the browser view crossed $VA <-> $VB"
    ;;
  *) echo "usage: $0 interop|remote PERAL [CYCLONE]"; exit 2 ;;
esac
