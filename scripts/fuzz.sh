#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (preset fuzz: clang, ASan+UBSan) and runs each for
# SECONDS_PER_TARGET seconds (default 60), starting from the committed seed corpus fuzz/corpus/<t>.
# New inputs go into build/fuzz/corpus/<t> (kept between runs, never committed), crashes into
# build/fuzz/artifacts/<t>/. Prints one line per target with its executions; exits non-zero if any
# target found a crash, a leak, a timeout or broke one of its invariants.
# Usage: scripts/fuzz.sh [--build-only | --no-build] [SECONDS_PER_TARGET]
#   FUZZ_TARGETS="fuzz_a fuzz_b" to run only some; FUZZ_JOBS=N runs N targets at a time (default 1;
#   each target is one process on one core, so more than the machine's cores shortens their runs).
set -euo pipefail
cd "$(dirname "$0")/.."

build=1
run=1
case "${1:-}" in
  --build-only) run=0; shift ;;
  --no-build) build=0; shift ;;
esac
seconds=${1:-60}
targets=(${FUZZ_TARGETS:-fuzz_pgm_reader fuzz_rig_yaml fuzz_opencv_calibration fuzz_kalibr_camchain
                          fuzz_sequence_yaml fuzz_groundtruth_csv fuzz_daemon_config fuzz_pose_stream
                          fuzz_tracker_step})
jobs=${FUZZ_BUILD_JOBS:-2}
parallel=${FUZZ_JOBS:-1}

if ! command -v clang++ > /dev/null; then
  echo "fuzz: clang++ is not installed (Debian: clang, libclang-rt-dev)"; exit 1
fi
if [ $build -eq 1 ]; then
  echo "=== fuzz: configure and build (preset fuzz)"
  cmake --preset fuzz > /dev/null
  cmake --build --preset fuzz -j "$jobs" --target "${targets[@]}"
fi
[ $run -eq 1 ] || exit 0

# Inputs larger than these are not what the targets read: a few KB of text, one datagram series,
# three 160x120 images of 16-bit samples.
max_len_of() {
  case "$1" in
    fuzz_tracker_step) echo 115207 ;;
    fuzz_pgm_reader) echo 8192 ;;
    *) echo 16384 ;;
  esac
}

# One target: its exit code goes to build/fuzz/<t>.rc, its output to build/fuzz/<t>.log.
run_target() {
  local t="$1" corpus=build/fuzz/corpus/$1 artifacts=build/fuzz/artifacts/$1 rc=0
  mkdir -p "$corpus" "$artifacts"
  build/fuzz/fuzz/"$t" "$corpus" fuzz/corpus/"$t" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len="$(max_len_of "$t")" -print_final_stats=1 \
    -artifact_prefix="$artifacts/" > "build/fuzz/$t.log" 2>&1 || rc=$?
  echo "$rc" > "build/fuzz/$t.rc"
}

running=0
for t in "${targets[@]}"; do
  if [ "$running" -ge "$parallel" ]; then
    wait -n || true
    running=$((running - 1))
  fi
  rm -f "build/fuzz/$t.rc"
  echo "=== fuzz: $t for ${seconds} s"
  run_target "$t" &
  running=$((running + 1))
done
wait

status=0
results=()
for t in "${targets[@]}"; do
  log=build/fuzz/$t.log
  artifacts=build/fuzz/artifacts/$t
  rc=$(cat "build/fuzz/$t.rc" 2> /dev/null || echo "no exit code")
  runs=$(grep -oE '^Done [0-9]+ runs in [0-9]+ second' "$log" | tail -n 1 | awk '{print $2" runs in "$5" s"}' || true)
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -n 1 || true)
  if [ "$rc" = 0 ]; then
    result="ok"
  else
    result="FAILED (exit $rc; see $log and $artifacts/)"
    status=1
    grep -E '^==[0-9]+==ERROR|runtime error|fuzz invariant broken|SUMMARY' "$log" | head -n 5 || true
  fi
  results+=("$(printf '%-26s %-26s %-10s %s' "$t" "${runs:-no runs}" "${cov:-}" "$result")")
done

echo
echo "=== fuzz summary (${seconds} s per target, ${parallel} at a time)"
printf '%s\n' "${results[@]}"
exit $status
