#!/usr/bin/env bash
# The accuracy/speed curve of issue 10: the standard suite evaluated by moccd-eval with the
# three-filter tracker at settings around the defaults, one parameter at a time (K =
# samples_per_camera, the window max_half_window, max_iterations; the others at their defaults),
# and the section of docs/performance.md written from those runs by scripts/bench-curve.py.
# scripts/bench.sh calls it; run alone, it prints the section (moccd-eval must be built).
#
# Usage: scripts/bench-curve.sh [--suite DIR] [--threads N] [--out DIR] [--eval EXE]
#   --suite DIR   rendered standard suite (default out/benchmark; every sequence with COMPLETE)
#   --threads N   moccd-eval --threads: the per-frame times come from runs on N threads (default
#                 1: a sequence at a time, so that the sequences do not share the cores)
#   --out DIR     raw results (default build/bench/curve); DIR/section.md is the section
#   --eval EXE    the moccd-eval to run (default build/host/src/tools/moccd-eval/moccd-eval)
set -euo pipefail
cd "$(dirname "$0")/.."

suite=out/benchmark
threads=1
out=build/bench/curve
eval_exe=build/host/src/tools/moccd-eval/moccd-eval
while [ $# -gt 0 ]; do
  case "$1" in
    --suite) suite=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --eval) eval_exe=$2; shift 2 ;;
    *) echo "usage: scripts/bench-curve.sh [--suite DIR] [--threads N] [--out DIR] [--eval EXE]" >&2
       exit 2 ;;
  esac
done
[ -x "$eval_exe" ] || { echo "bench-curve: $eval_exe is not built" >&2; exit 1; }

# The values tried, a few on either side of each default that fit the capacities
# (capacity.hpp: kMaxSamplePoints 96, kMaxPixelsPerNormal 81, so a half window of at most 40).
# The default row runs with no --set; a value equal to the default is left out.
sweep=(
  "samples_per_camera 24 36 64"
  "max_half_window 20 30"
  "max_iterations 5 10 15"
)

rm -rf "$out"
mkdir -p "$out"
suite_dirs=()
for dir in "$suite"/*/; do
  [ -f "$dir/COMPLETE" ] && suite_dirs+=("${dir%/}")
done
{
  echo "suite=$suite"
  echo "suite_sequences=${#suite_dirs[@]}"
  echo "threads=$threads"
  echo "load_start=$(cut -d' ' -f1-3 /proc/loadavg)"
} > "$out/meta.txt"
if [ "${#suite_dirs[@]}" -eq 0 ]; then
  echo "bench-curve: no complete sequence in $suite (scripts/make-benchmark.sh, or --suite DIR)" >&2
  python3 scripts/bench-curve.py --dir "$out" --out "$out/section.md"
  exit 0
fi

run_row() {  # name [--set KEY=VALUE]
  local name=$1; shift
  local load
  load=$(cut -d' ' -f1 /proc/loadavg)
  echo "bench-curve: $name (${#suite_dirs[@]} sequences, $threads thread(s))" >&2
  "$eval_exe" --threads "$threads" --filters ca,cv,cp "$@" --json "$out/$name.json" \
    --trace "$out/$name.csv" "${suite_dirs[@]}" > "$out/$name.txt" 2>&1 ||
    { echo "bench-curve: moccd-eval failed, see $out/$name.txt" >&2; exit 1; }
  echo "$name $load" >> "$out/rows.txt"
}
run_row default
for entry in "${sweep[@]}"; do
  read -r key values <<< "$entry"
  default=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['tracker_config']['tracker.moccd.' + sys.argv[2]])" \
            "$out/default.json" "$key")
  for value in $values; do
    [ "$value" = "$default" ] && continue
    run_row "$key=$value" --set "tracker.moccd.$key=$value"
  done
done
echo "load_end=$(cut -d' ' -f1-3 /proc/loadavg)" >> "$out/meta.txt"
python3 scripts/bench-curve.py --dir "$out" --out "$out/section.md"
cat "$out/section.md"
