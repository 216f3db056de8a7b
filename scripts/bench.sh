#!/usr/bin/env bash
# The benchmark suite of issue 10: builds what it needs (host preset, and the aarch64 cross build
# of the frame loop when its files are there), renders one benchmark sequence with its fixed seed,
# runs every benchmark, counts instructions (callgrind on the host, a qemu plugin for aarch64) and
# writes docs/performance.md. Every figure in that file comes from here.
#
# Usage: scripts/bench.sh [--sequence NAME] [--repetitions N] [--long-frames N] [--no-aarch64]
#                         [--suite DIR]
#   --sequence NAME   sequence of the short suite to benchmark on (default s13_pointing_pointing)
#   --repetitions N   repetitions of every Google Benchmark (default 5)
#   --long-frames N   frames of the long run, the replay looped (default 900)
#   --no-aarch64      skip the cross build and its instruction counts under qemu
#   --suite DIR       rendered standard suite (scripts/make-benchmark.sh) on which the float build's
#                     accuracy is compared with the double build's and the accuracy/speed curve is
#                     run (default out/benchmark; skipped when it holds no complete sequence)
# Run it on a machine as quiet as you can get: the report records the load average at start and
# end. Timed runs are not niced.
set -euo pipefail
cd "$(dirname "$0")/.."

sequence=s13_pointing_pointing
repetitions=5
long_frames=900
aarch64=1
suite=out/benchmark
while [ $# -gt 0 ]; do
  case "$1" in
    --sequence) sequence=$2; shift 2 ;;
    --repetitions) repetitions=$2; shift 2 ;;
    --long-frames) long_frames=$2; shift 2 ;;
    --no-aarch64) aarch64=0; shift ;;
    --suite) suite=$2; shift 2 ;;
    *) echo "usage: scripts/bench.sh [--sequence NAME] [--repetitions N] [--long-frames N] [--no-aarch64] [--suite DIR]" >&2
       exit 2 ;;
  esac
done

for tool in cmake python3 valgrind callgrind_annotate lscpu; do
  command -v "$tool" > /dev/null || { echo "bench: $tool is missing (scripts/setup.sh, apt: valgrind)" >&2; exit 1; }
done

out=build/bench
mkdir -p "$out"
meta=$out/meta.txt
{
  echo "started=$(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "load_start=$(cut -d' ' -f1-3 /proc/loadavg)"
  echo "commit=$(git rev-parse --short HEAD 2> /dev/null || echo unknown)$(git diff --quiet HEAD 2> /dev/null || echo ' (with local changes)')"
  echo "sequence=$sequence"
  echo "repetitions=$repetitions"
  echo "long_frames=$long_frames"
} > "$meta"

jobs=$(( $(nproc) < 2 ? $(nproc) : 2 ))
echo "bench: building the host preset's benchmark tools and no-heap tests"
cmake --preset host > "$out/configure-host.log"
cmake --build --preset host -j "$jobs" --target moccd-bench moccd-bench-frames moccd-render moccd-eval \
  moccd_test_tracker moccd_test_moccd moccd_test_file_hal > "$out/build-host.log"
bin=build/host/src/tools

frames=$out/$sequence
if [ ! -f "$frames/COMPLETE" ]; then
  echo "bench: rendering $sequence of the short suite into $frames (fixed seed)"
  rm -rf "$frames"
  "$bin/moccd-render/moccd-render" --out "$frames" --suite short --sequence "$sequence" \
    --no-contact-sheet > "$out/render.log" 2>&1
fi

# The no-heap tests the report cites, run at this commit.
heap_tests=(
  "moccd_test_tracker TrackerLoop ZeroHeapOverManyFrames"
  "moccd_test_moccd MoccdFit ZeroHeapPerFit"
  "moccd_test_file_hal FileCapture NoHeapAfterStartOverAWholeReplayWithErrorsAndFaults"
)
: > "$out/heap_tests.txt"
for entry in "${heap_tests[@]}"; do
  read -r binary group name <<< "$entry"
  exe=$(find build/host/tests -name "$binary" -type f -perm -u+x | head -n 1)
  if [ -n "$exe" ] && "$exe" -sg "$group" -sn "$name" > "$out/heap_test.log" 2>&1 &&
     grep -q "OK (" "$out/heap_test.log"; then
    echo "$group.$name passed" >> "$out/heap_tests.txt"
  else
    echo "$group.$name FAILED" >> "$out/heap_tests.txt"
  fi
done

echo "bench: Google Benchmark suite, $repetitions repetitions (a few minutes)"
"$bin/moccd-bench/moccd-bench" --sequence="$frames" --benchmark_repetitions="$repetitions" \
  --benchmark_min_time=0.5 --benchmark_out="$out/bench.json" --benchmark_out_format=json \
  > "$out/bench.txt" 2> "$out/bench.err"

echo "bench: long run, $long_frames frames"
"$bin/moccd-bench-frames/moccd-bench-frames" --sequence "$frames" --frames "$long_frames" --filters 3 \
  --csv "$out/long_run.csv" > "$out/long_run.txt"

echo "bench: instruction counts per frame (callgrind)"
# The whole sequence once from the coarse initial pose, as in one pass of BM_TrackerFrame.
callgrind_frames=$(find "$frames/cam0" -name '*.pgm' | wc -l)
for filters in 1 2 3; do
  valgrind --tool=callgrind --toggle-collect='moccd::Tracker::step*' \
    --callgrind-out-file="$out/callgrind.$filters.out" \
    "$bin/moccd-bench-frames/moccd-bench-frames" --sequence "$frames" --frames "$callgrind_frames" \
    --filters "$filters" > "$out/callgrind.$filters.txt" 2> "$out/callgrind.$filters.log"
done
callgrind_annotate --inclusive=no "$out/callgrind.3.out" > "$out/callgrind.3.annotate.txt" 2> /dev/null
echo "callgrind_frames=$callgrind_frames" >> "$meta"

# Float against double (issue 10): the same tools built with MOCCD_PIXEL_FLOAT (the MOCCD's
# per-pixel arithmetic in float) next to the host build's double. Speed: the frame loop of both,
# alternated, CPU time and callgrind instructions; accuracy: the reported phi frame by frame on the
# benchmark sequence and the evaluation of the standard suite by both builds.
echo "bench: float against double (a second build with MOCCD_PIXEL_FLOAT)"
float_build=build/bench-float
precision=$out/precision
rm -rf "$precision"
mkdir -p "$precision"
cmake -S . -B "$float_build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DMOCCD_WERROR=ON \
  -DMOCCD_BUILD_TESTS=OFF -DMOCCD_PIXEL_FLOAT=ON > "$out/configure-float.log"
cmake --build "$float_build" -j "$jobs" --target moccd-bench-frames moccd-eval > "$out/build-float.log"
declare -A precision_dir=([double]=build/host [float]=$float_build)
for round in 1 2 3; do
  for kind in double float; do
    "${precision_dir[$kind]}/src/tools/moccd-bench-frames/moccd-bench-frames" --sequence "$frames" \
      --frames 300 --filters 3 --csv "$precision/$kind.$round.csv" > "$precision/$kind.$round.txt"
  done
done
valgrind --tool=callgrind --toggle-collect='moccd::Tracker::step*' \
  --callgrind-out-file="$precision/callgrind.float.3.out" \
  "$float_build/src/tools/moccd-bench-frames/moccd-bench-frames" --sequence "$frames" \
  --frames "$callgrind_frames" --filters 3 > "$precision/callgrind.float.3.txt" 2> "$precision/callgrind.float.3.log"
suite_dirs=()
for dir in "$suite"/*/; do
  [ -f "$dir/COMPLETE" ] && suite_dirs+=("${dir%/}")
done
echo "suite=$suite" > "$precision/suite.txt"
echo "suite_sequences=${#suite_dirs[@]}" >> "$precision/suite.txt"
if [ "${#suite_dirs[@]}" -gt 0 ]; then
  echo "bench: evaluating ${#suite_dirs[@]} sequences of $suite with both builds"
  for kind in double float; do
    "${precision_dir[$kind]}/src/tools/moccd-eval/moccd-eval" --threads "$jobs" \
      --json "$precision/eval.$kind.json" "${suite_dirs[@]}" > "$precision/eval.$kind.txt" 2>&1
  done
fi

# Accuracy against speed (issue 10): the standard suite at a few settings of K, the window and the
# iterations around the defaults, one sequence at a time for the per-frame times.
echo "bench: accuracy against speed on $suite (scripts/bench-curve.sh, about ten suite runs)"
scripts/bench-curve.sh --suite "$suite" --threads 1 --out "$out/curve" > "$out/curve.log" 2>&1

# The board's build: the same frame loop, cross-compiled, run under qemu-aarch64 with a small
# instruction-counting plugin (scripts/qemu-insn-count.c; qemu has no callgrind). The count is of
# the whole process, so each run is repeated with --no-track and the difference is the tracker's.
# qemu says nothing about the board's speed; the counts and the pose checksum are what it gives.
aarch64_status="skipped (--no-aarch64)"
if [ "$aarch64" = 1 ]; then
  if [ -d build/deps/aarch64 ] && command -v aarch64-linux-gnu-g++ > /dev/null &&
     command -v qemu-aarch64 > /dev/null && command -v cc > /dev/null; then
    echo "bench: aarch64 cross build of the frame loop, instruction counts under qemu"
    plugin=$out/qemu-insn-count.so
    a64=build/aarch64/src/tools/moccd-bench-frames/moccd-bench-frames
    run_a64() {
      qemu-aarch64 -L /usr/aarch64-linux-gnu -plugin "$plugin" "$a64" --sequence "$frames" \
        --frames "$callgrind_frames" "$@"
    }
    if cc -std=c11 -O2 -shared -fPIC -o "$plugin" scripts/qemu-insn-count.c > "$out/plugin-aarch64.log" 2>&1 &&
       cmake --preset aarch64 > "$out/configure-aarch64.log" 2>&1 &&
       cmake --build --preset aarch64 -j "$jobs" --target moccd-bench-frames > "$out/build-aarch64.log" 2>&1; then
      aarch64_status="ran"
      for filters in 1 2 3; do
        if ! run_a64 --filters "$filters" > "$out/aarch64.$filters.txt" 2>&1 ||
           ! run_a64 --filters "$filters" --no-track > "$out/aarch64.$filters.baseline.txt" 2>&1 ||
           ! grep -q guest_instructions "$out/aarch64.$filters.txt"; then
          aarch64_status="failed under qemu (see $out/aarch64.$filters*.txt)"
        fi
      done
      echo "aarch64_compiler=$(aarch64-linux-gnu-g++ --version | head -n 1)" >> "$meta"
    else
      aarch64_status="failed to build (see $out/*aarch64.log)"
    fi
  else
    aarch64_status="skipped (no build/deps/aarch64, aarch64-linux-gnu-g++, cc or qemu-aarch64: run scripts/setup.sh)"
  fi
fi

# The headline benchmark once more, last: on a shared VM the host's speed can move between runs
# and within one while the load average stays low (a run here measured 5.6 ms a frame, and 3.9 ms
# ten minutes later with the same instruction counts). The two samples, at the start and the
# end of the run, show whether it moved during this one.
echo "bench: the frame benchmark again, at the end of the run"
"$bin/moccd-bench/moccd-bench" --sequence="$frames" --benchmark_repetitions="$repetitions" \
  --benchmark_min_time=0.5 --benchmark_filter='^BM_TrackerFrame/3$' \
  --benchmark_out="$out/bench-end.json" --benchmark_out_format=json > "$out/bench-end.txt" 2>> "$out/bench.err"

{
  echo "aarch64_status=$aarch64_status"
  echo "cpu_model=$(lscpu | sed -n 's/^Model name: *//p' | head -n 1)"
  echo "cpus=$(nproc)"
  echo "threads_per_core=$(lscpu | sed -n 's/^Thread(s) per core: *//p' | head -n 1)"
  echo "compiler=$(c++ --version | head -n 1)"
  echo "benchmark_library=$(dpkg-query -W -f '${Version}' libbenchmark-dev 2> /dev/null || echo unknown)"
  echo "finished=$(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "load_end=$(cut -d' ' -f1-3 /proc/loadavg)"
} >> "$meta"

python3 scripts/bench-report.py --dir "$out" --compile-commands build/host/compile_commands.json \
  --out docs/performance.md
echo "bench: wrote docs/performance.md (raw results in $out)"
