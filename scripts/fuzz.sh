#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (preset fuzz: clang, ASan+UBSan) and runs each for
# SECONDS_PER_TARGET seconds (default 60), starting from the committed seed corpus fuzz/corpus/<t>.
# New inputs go into build/fuzz/corpus/<t> (kept between runs, never committed), crashes into
# build/fuzz/artifacts/<t>/. Prints one line per target with its executions; exits non-zero if any
# target found a crash, a leak, a timeout or broke one of its invariants.
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET]      FUZZ_TARGETS="fuzz_a fuzz_b" to run only some.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
targets=(${FUZZ_TARGETS:-fuzz_pgm_reader fuzz_rig_yaml fuzz_opencv_calibration fuzz_kalibr_camchain
                          fuzz_sequence_yaml fuzz_groundtruth_csv fuzz_daemon_config fuzz_pose_stream
                          fuzz_tracker_step})
jobs=${FUZZ_BUILD_JOBS:-2}

if ! command -v clang++ > /dev/null; then
  echo "fuzz: clang++ is not installed (Debian: clang, libclang-rt-dev)"; exit 1
fi
echo "=== fuzz: configure and build (preset fuzz)"
cmake --preset fuzz > /dev/null
cmake --build --preset fuzz -j "$jobs" --target "${targets[@]}"

# Inputs larger than these are not what the targets read: a few KB of text, one datagram series,
# three 160x120 images of 16-bit samples.
max_len_of() {
  case "$1" in
    fuzz_tracker_step) echo 115207 ;;
    fuzz_pgm_reader) echo 8192 ;;
    *) echo 16384 ;;
  esac
}

status=0
results=()
for t in "${targets[@]}"; do
  corpus=build/fuzz/corpus/$t
  artifacts=build/fuzz/artifacts/$t
  mkdir -p "$corpus" "$artifacts"
  log=build/fuzz/$t.log
  echo "=== fuzz: $t for ${seconds} s"
  rc=0
  build/fuzz/fuzz/"$t" "$corpus" fuzz/corpus/"$t" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len="$(max_len_of "$t")" -print_final_stats=1 \
    -artifact_prefix="$artifacts/" > "$log" 2>&1 || rc=$?
  runs=$(grep -oE '^Done [0-9]+ runs in [0-9]+ second' "$log" | tail -n 1 | awk '{print $2" runs in "$5" s"}' || true)
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -n 1 || true)
  if [ "$rc" -eq 0 ]; then
    result="ok"
  else
    result="FAILED (exit $rc; see $log and $artifacts/)"
    status=1
    grep -E '^==[0-9]+==ERROR|runtime error|fuzz invariant broken|SUMMARY' "$log" | head -n 5 || true
  fi
  results+=("$(printf '%-26s %-26s %-10s %s' "$t" "${runs:-no runs}" "${cov:-}" "$result")")
done

echo
echo "=== fuzz summary (${seconds} s per target)"
printf '%s\n' "${results[@]}"
exit $status
