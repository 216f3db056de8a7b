#!/usr/bin/env bash
# The paper's experiment (section 5.2, figures 7 to 12) on the standard suite: six runs of
# moccd-eval, a JSON report and a histogram for each in docs/results/, and docs/results.md with the
# measured figures side by side with the paper's. Every number in docs/results.md comes from these
# runs; the script never edits one by hand.
#
#   scripts/reproduce-paper.sh [SUITE_DIR]          standard suite (default out/benchmark), into docs/
#   scripts/reproduce-paper.sh --short [SUITE_DIR]  short CI suite (default out/benchmark-short), into
#                                                    out/results-short/ (a quick check, docs untouched)
#
# The suite is rendered with scripts/make-benchmark.sh when absent (it reuses what is there).
# Environment: THREADS (moccd-eval --threads; default all cores).
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"

short=0
if [ "${1:-}" = "--short" ]; then
  short=1
  shift
fi
if [ "${1:-}" = "--help" ] || [ "$#" -gt 1 ]; then
  sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
if [ "$short" -eq 1 ]; then
  suite="${1:-out/benchmark-short}"
  results_dir="out/results-short"
  report="out/results-short.md"
else
  suite="${1:-out/benchmark}"
  results_dir="docs/results"
  report="docs/results.md"
fi
suite="${suite%/}"
# The ms per frame are wall times on cores other processes may share: the report gives the load
# average at the start and at the end, as scripts/bench.sh does.
load_start="$(cut -d' ' -f1-3 /proc/loadavg)"

command -v python3 > /dev/null || { echo "reproduce-paper: python3 is needed (scripts/setup.sh installs it)" >&2; exit 1; }

echo "reproduce-paper: building the host tools"
cmake --preset host > /dev/null
cmake --build --preset host -j "$(nproc)" --target moccd-eval
eval_exe="build/host/src/tools/moccd-eval/moccd-eval"

if [ -x scripts/make-benchmark.sh ]; then
  if [ "$short" -eq 1 ]; then
    scripts/make-benchmark.sh --short "$suite"
  else
    scripts/make-benchmark.sh "$suite"
  fi
elif [ -d "$suite" ]; then
  echo "reproduce-paper: scripts/make-benchmark.sh is not in this tree; using the sequences in $suite as they are"
else
  echo "reproduce-paper: no $suite and no scripts/make-benchmark.sh to render it" >&2
  exit 1
fi
mapfile -t sequences < <(find "$suite" -mindepth 2 -maxdepth 2 -name sequence.yaml -printf '%h\n' | sort)
if [ "${#sequences[@]}" -eq 0 ]; then
  echo "reproduce-paper: no sequence (no */sequence.yaml) in $suite" >&2
  exit 1
fi
echo "reproduce-paper: ${#sequences[@]} sequences in $suite"

mkdir -p "$results_dir"
threads=()
[ -n "${THREADS:-}" ] && threads=(--threads "$THREADS")

# name | moccd-eval options (the paper's figure for each is in scripts/results-report.py)
variants=(
  "moccd-cv|--method moccd --filters cv"
  "moccd-ca-cv|--method moccd --filters ca,cv"
  "moccd-ca-cv-cp|--method moccd --filters ca,cv,cp"
  "moccd-ca-cv-cp-cams01|--method moccd --filters ca,cv,cp --cameras 0,1"
  "pf|--method pf"
  "ac|--method ac"
)
commands_file="$results_dir/commands.txt"
: > "$commands_file"
failed=0
for v in "${variants[@]}"; do
  name="${v%%|*}"
  read -r -a opts <<< "${v#*|}"
  rm -f "$results_dir/$name.json" "$results_dir/$name.svg" "$results_dir/$name.log"
  cmd=("$eval_exe" "${opts[@]}" "${threads[@]}" --json "$results_dir/$name.json"
       --plot "$results_dir/$name.svg" "${sequences[@]}")
  printf '%s\n' "${cmd[*]}" >> "$commands_file"
  echo "reproduce-paper: $name"
  set +e
  "${cmd[@]}" | tee "$results_dir/$name.txt"
  rc=${PIPESTATUS[0]}
  set -e
  if [ "$rc" -ne 0 ]; then
    echo "reproduce-paper: $name exited with status $rc" >&2
    echo "$rc" > "$results_dir/$name.failed"
    failed=$((failed + 1))
  else
    rm -f "$results_dir/$name.failed"
  fi
done

load_end="$(cut -d' ' -f1-3 /proc/loadavg)"

python3 scripts/results-report.py --results "$results_dir" --suite "$suite" \
  --sequences "${#sequences[@]}" --commit "$(git rev-parse --short HEAD 2>/dev/null || echo unknown)" \
  --short "$short" --load-start "$load_start" --load-end "$load_end" --out "$report"
echo "reproduce-paper: wrote $report"
if [ "$failed" -ne 0 ]; then
  echo "reproduce-paper: $failed run(s) failed; $report says which" >&2
  exit 1
fi
