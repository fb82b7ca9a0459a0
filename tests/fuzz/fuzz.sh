#!/usr/bin/env bash
# Build and run PERAL's libFuzzer targets (clang, ASan + UBSan) in their own build dir.
#   fuzz.sh build DIR                    configure + build every target into DIR
#   fuzz.sh run DIR TARGET SECONDS       fuzz one target, seeds from tests/fuzz/corpus/TARGET; new
#                                        inputs go to DIR/corpus/TARGET, crashes to DIR/artifacts/
#   fuzz.sh list                         the targets
# Exit code: 0 no finding, 1 a finding (crash input and stack printed), 2 usage / build error,
# 3 interrupted by a signal (no finding).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
targets=$(sed -n 's/^set(PERAL_FUZZ_TARGETS \(.*\))$/\1/p' "$here/CMakeLists.txt")
case "${1:-}" in
  list) echo "$targets" ;;
  build)
    [ -n "${2:-}" ] || { echo "usage: fuzz.sh build DIR" >&2; exit 2; }
    export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$(cd "$here/../.." && pwd)}
    mkdir -p "$2"
    cmake -S "$here" -B "$2" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ >"$2/configure.log" 2>&1 ||
      { cat "$2/configure.log"; exit 2; }
    cmake --build "$2" --target fuzzers -j "${PERAL_JOBS:-2}" || exit 2
    ;;
  run)
    [ $# -ge 4 ] || { echo "usage: fuzz.sh run DIR TARGET SECONDS" >&2; exit 2; }
    dir=$2 t=$3 secs=$4
    [ -x "$dir/fuzz_$t" ] || { echo "fuzz: $dir/fuzz_$t not built (fuzz.sh build $dir)" >&2; exit 2; }
    mkdir -p "$dir/corpus/$t" "$dir/artifacts"
    seeds="$here/corpus/$t"
    [ -d "$seeds" ] || seeds=""
    # rss_limit: a decoder that allocates what a header claims fails here, not on the robot.
    # close_fd_mask=1: the decoders' chatter on stdout (OctoMap prints per read) slows runs.
    export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}
    export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
    "$dir/fuzz_$t" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -close_fd_mask=1 \
      -print_final_stats=1 -artifact_prefix="$dir/artifacts/$t-" "$dir/corpus/$t" $seeds \
      >"$dir/$t.log" 2>&1 && rc=0 || rc=$?
    grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|INFO: Loaded|#[0-9]+ +DONE)" "$dir/$t.log" || true
    if [ $rc -eq 72 ]; then  # libFuzzer's exit code for SIGINT/SIGTERM from outside: no finding
      echo "fuzz: $t interrupted by a signal before ${secs}s (no finding); log $dir/$t.log"
      exit 3
    fi
    if [ $rc -ne 0 ]; then
      echo "fuzz: $t FOUND A PROBLEM (exit $rc); log $dir/$t.log:"
      grep -E -A40 "ERROR: (AddressSanitizer|libFuzzer|UndefinedBehaviorSanitizer)|runtime error|deadly signal" "$dir/$t.log" | head -80
      ls "$dir/artifacts/$t-"* 2>/dev/null || true
      exit 1
    fi
    echo "fuzz: $t ok for ${secs}s"
    ;;
  *) sed -n '2,8p' "$0"; exit 2 ;;
esac
