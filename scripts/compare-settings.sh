#!/usr/bin/env bash
# Measures a candidate setting against the defaults as docs/moccd.md ("Ranking changes") does:
# moccd-eval with the defaults and with the candidate's options on each suite, every report and
# trace kept, and scripts/compare-runs.py's paired comparison of the two printed for each suite.
#
# Usage: scripts/compare-settings.sh [--suite DIR]... [--out DIR] [--name NAME] [-- OPTIONS...]
#   --suite DIR  a folder of rendered sequences, repeatable. Default: the ranking suite and the
#                ranking suite at twice its speed (out/benchmark-ranking, out/benchmark-ranking-2x:
#                scripts/make-benchmark.sh --ranking [--speed 2]), those of them rendered
#   --out DIR    where the reports go (default out/compare)
#   --name NAME  the candidate's name in the file names (default candidate)
#   OPTIONS      moccd-eval's options for the candidate, e.g. --set tracker.prior_fps=0 or
#                --filters cv; none compares the defaults with themselves (a determinism check)
# Writes OUT/defaults-SUITE.{json,csv,txt} and OUT/NAME-SUITE.{json,csv,txt} (SUITE: the suite
# folder's name) and OUT/NAME-SUITE.compare.txt. The defaults' report of a suite is reused while it
# is newer than the suite folder and the moccd-eval binary and was made by that same binary
# (OUT/defaults-SUITE.eval names it); delete it to run it again.
# Default folders are the repository's. MOCCD_EVAL may name the moccd-eval binary; otherwise the
# host build's is used (built here when missing). Exit status 2 on bad usage, 1 when a run fails
# (its message shown).
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"  # paths given stay relative to where it is called from

usage() { sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; }
die() { echo "compare-settings: $*" >&2; exit 2; }

suites=()
out=$repo/out/compare
name=candidate
while [ $# -gt 0 ]; do
  case "$1" in
    --suite) [ $# -ge 2 ] || die "--suite needs a folder"; suites+=("${2%/}"); shift ;;
    --out) [ $# -ge 2 ] || die "--out needs a folder"; out=$2; shift ;;
    --name)
      [ $# -ge 2 ] && [[ "$2" =~ ^[A-Za-z0-9._-]+$ ]] || die "--name needs letters, digits, '.', '_' or '-'"
      name=$2; shift ;;
    --) shift; break ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown option $1 (moccd-eval's options go after --)" ;;
  esac
  shift
done
[ "$name" != defaults ] || die "--name defaults is the baseline's name"
if [ ${#suites[@]} -eq 0 ]; then
  for dir in "$repo/out/benchmark-ranking" "$repo/out/benchmark-ranking-2x"; do
    [ -d "$dir" ] && suites+=("$dir")
  done
  [ ${#suites[@]} -gt 0 ] ||
    die "no suite given and none rendered (scripts/make-benchmark.sh --ranking, and --ranking --speed 2)"
fi
declare -A seen=()
for dir in "${suites[@]}"; do
  compgen -G "$dir/*/sequence.yaml" > /dev/null || die "$dir: no sequence folders (*/sequence.yaml) in it"
  suite=$(basename "$dir")
  [ -z "${seen[$suite]:-}" ] || die "two suites named $suite: their reports would share file names"
  seen[$suite]=1
done

evaluate=${MOCCD_EVAL:-$repo/build/host/src/tools/moccd-eval/moccd-eval}
if [ ! -x "$evaluate" ]; then
  echo "compare-settings: building moccd-eval"
  (cd "$repo" && cmake --preset host > /dev/null && cmake --build --preset host --target moccd-eval -j 2)
fi
evaluate_path=$(realpath "$evaluate")
mkdir -p "$out"

run() {  # run PREFIX SUITE_DIR [options...]: one moccd-eval run into PREFIX.{json,csv,txt}
  local prefix=$1 dir=$2
  shift 2
  echo "compare-settings: $(basename "$prefix") (${*:-the defaults})"
  if ! "$evaluate" "$@" --json "$prefix.json" --trace "$prefix.csv" "$dir"/*/ > "$prefix.txt"; then
    echo "compare-settings: moccd-eval failed on $dir (output in $prefix.txt):" >&2
    tail -n 5 "$prefix.txt" >&2
    exit 1
  fi
}

for dir in "${suites[@]}"; do
  suite=$(basename "$dir")
  base="$out/defaults-$suite"
  if [ -f "$base.json" ] && [ -f "$base.csv" ] && [ "$base.json" -nt "$evaluate" ] && [ "$base.json" -nt "$dir" ] &&
     [ "$(cat "$base.eval" 2> /dev/null)" = "$evaluate_path" ]; then
    echo "compare-settings: defaults-$suite: reused (made by this moccd-eval, newer than it and the suite)"
  else
    run "$base" "$dir"
    echo "$evaluate_path" > "$base.eval"
  fi
  run "$out/$name-$suite" "$dir" "$@"
  python3 "$repo/scripts/compare-runs.py" "$base.json" "$out/$name-$suite.json" > "$out/$name-$suite.compare.txt"
  echo "== $suite"
  grep -Ev '^    [^ ]+: p[123] ' "$out/$name-$suite.compare.txt" || true  # all but the pairs that changed
done
