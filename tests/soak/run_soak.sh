#!/usr/bin/env bash
# Soak the composed robot process: config/soak/robot.yaml (real time, system clock, MID360 packets
# over UDP from livox_replay, drive board on a pty) for SECONDS, measured from outside by
# config/soak/bench.yaml's soak_monitor. Writes OUT/report.md and prints it.
#   run_soak.sh PERAL_BIN SOURCE_DIR SECONDS OUT [WARMUP_S]
set -euo pipefail
peral=$1; src=$2; secs=$3; out=$4; warm=${5:-60}
mkdir -p "$out"
out=$(cd "$out" && pwd)
domain=$((100 + $$ % 100))
# Ports of this run's Mid-360 streams (not the SDK defaults): two soaks on one machine (CI and a
# sanitizer run) must not send into each other's driver.
port=$((20000 + $$ % 2000 * 4))
link="$out/ttyDRIVE"
for f in robot bench; do
  sed -e "s|domain_id: 42|domain_id: $domain|" -e "s|/tmp/peral_soak|$out|g" "$src/config/soak/$f.yaml" >"$out/$f.yaml"
done
sed -i "s|warmup: 60|warmup: $warm|" "$out/bench.yaml"
rm -f "$out/report.md" "$link"
echo "soak: ${secs} s, domain $domain, Mid-360 ports $port/$((port + 1)), output in $out"
"$peral" run "$out/robot.yaml" --for "$secs" \
  --set "replay.point_port=$port" --set "replay.imu_port=$((port + 1))" \
  --set "mid360.point_port=$port" --set "mid360.imu_port=$((port + 1))" >"$out/robot.log" 2>&1 &
robot=$!
"$peral" run "$out/bench.yaml" --set "monitor.pid=$robot" >"$out/bench.log" 2>&1 &
bench=$!
trap 'kill -INT $robot $bench 2>/dev/null || true' INT TERM
rc=0
wait $robot || rc=$?
kill -INT $bench 2>/dev/null || true
wait $bench || true
echo "robot exit code: $rc"
if [ -f "$out/report.md" ]; then cat "$out/report.md"; else echo "no report (see $out/bench.log)"; fi
exit $rc
