#!/usr/bin/env bash
# What DDS Security costs per message (a measurement, not a test): a talker with identity `robot`
# sends COUNT samples of SIZE bytes at RATE Hz to a listener with identity `station` in another
# process, on loopback, once open and once secured (AES-GCM payloads, GMAC-signed submessages).
# Prints the CPU seconds (user+sys) of each process and the samples delivered; the difference in
# CPU per sample is the cost of the encryption.
#   bench_secure.sh PERAL [SIZE RATE COUNT]     e.g. 409600 10 200 (a cloud), 700 100 2000 (odom)
set -euo pipefail
peral=$1 size=${2:-409600} rate=${3:-10} count=${4:-200}
export PERAL_LOCALHOST_ONLY=1
dir=$(mktemp -d /tmp/peral_bench_secure.XXXXXX)
trap 'rm -rf "$dir"' EXIT
"$peral" security init "$dir/ks" >/dev/null
domain=$((150 + $$ % 80))
secs=$(awk -v c="$count" -v r="$rate" 'BEGIN { printf "%.1f", c / r + 4 }')
cat >"$dir/talker.yaml" <<YAML
host: {name: robot, domain_id: $domain, clock: system}
components:
  - {name: tx, type: talker, params: {rate: $rate, count: $count, size: $size}}
YAML
cat >"$dir/listener.yaml" <<YAML
host: {name: station, domain_id: $domain, clock: system}
components:
  - {name: rx, type: listener, params: {out: $dir/got.txt}}
YAML
TIMEFORMAT="%U %S"
printf "%-7s %9s %7s %6s %12s %12s %10s %16s\n" mode size rate sent delivered "talker cpu" "rx cpu" "cpu/sample [us]"
for mode in open secure; do
  sec=(); lsec=()
  if [ "$mode" = secure ]; then sec=(--secure "$dir/ks"); lsec=(--secure "$dir/ks" --identity station); fi
  rm -f "$dir/got.txt"
  { time "$peral" run "$dir/listener.yaml" "${lsec[@]}" --for "$(awk -v s="$secs" 'BEGIN{print s + 3}')" >"$dir/rx.log" 2>&1; } 2>"$dir/rx.time" &
  rx=$!
  # the listener discovers first (its own start-up is not what is measured)
  for _ in $(seq 1 50); do grep -q "started\|running" "$dir/rx.log" 2>/dev/null && break; sleep 0.1; done
  sleep 1
  { time "$peral" run "$dir/talker.yaml" "${sec[@]}" --for "$secs" >"$dir/tx.log" 2>&1; } 2>"$dir/tx.time"
  wait $rx || true
  got=$(wc -l <"$dir/got.txt" 2>/dev/null || echo 0)
  read -r tu ts <"$dir/tx.time"; read -r ru rs <"$dir/rx.time"
  awk -v m="$mode" -v s="$size" -v r="$rate" -v c="$count" -v g="$got" -v tu="$tu" -v ts="$ts" -v ru="$ru" -v rs="$rs" \
    'BEGIN { t = tu + ts; x = ru + rs; printf "%-7s %9d %7d %6d %12d %12.2f %12.2f %10.0f\n", m, s, r, c, g, t, x, (g > 0 ? (t + x) / g * 1e6 : -1) }'
done
