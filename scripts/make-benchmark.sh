#!/usr/bin/env bash
# Renders the benchmark suite with moccd-render: one folder per sequence in the shared format
# (docs: dataset-format.md), each with a contact sheet (contact_sheet.png).
#
# Usage: scripts/make-benchmark.sh [--short|--validation|--occlusion|--ranking] [--labels]
#                                  [--fps F] [--speed S] [OUT_DIR]
#   (default)  the standard suite: 14 sequences x 120 image triples, into out/benchmark
#   --short    the CI suite: 3 sequences x 30 triples, into out/benchmark-short
#   --validation  held-out suite: the standard entries with other seeds, 14 x 80, into
#              out/benchmark-validation (check a change on scenes it was not chosen on)
#   --occlusion  the safety-figure suite: 4 x 120 triples, a pole crossing in front of the limb
#              (o01, o02) or the person leaving the view and coming back (o03, o04), into
#              out/benchmark-occlusion
#   --ranking  the ranking suite: every configuration x motion x person, 80 x 60 triples (other
#              seeds), into out/benchmark-ranking (scripts/compare-runs.py ranks changes on it)
#   --labels   also write label masks (labels/camN/NNNNNN.pgm)
#   --fps F    the same motions at F frames per second instead of the suites' 15 (F / 15 times
#              the frames over the same duration), into the default folder with -Ffps appended
#   --speed S  the motions S times as fast (0 < S <= 8), the same frames at the same rate: a
#              person's quick reach, which the written motions are not; -Sx appended to the folder
#   OUT_DIR    where to write instead of the default
# A sequence already complete in OUT_DIR (its completion marker and its last frame of every
# camera exist) is kept; anything else there (a half-written sequence) is rendered again.
# MOCCD_RENDER may name the moccd-render binary; otherwise the host build's is used (built here
# when missing). Rendering uses up to 2 threads.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() { sed -n '2,25p' "$0" | sed 's/^# \{0,1\}//'; }

suite=standard
out=""
fps=15  # every suite's rate (render/benchmark_suite.cpp)
speed=1
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --short) suite=short ;;
    --validation) suite=validation ;;
    --occlusion) suite=occlusion ;;
    --ranking) suite=ranking ;;
    --labels) extra+=(--labels) ;;
    --fps)
      [ $# -ge 2 ] && [[ "$2" =~ ^[1-9][0-9]*$ ]] && [ "$2" -le 240 ] ||
        { echo "make-benchmark: --fps needs a whole number of frames per second, 1 to 240" >&2; exit 2; }
      fps=$2; shift ;;
    --speed)
      [ $# -ge 2 ] && [[ "$2" =~ ^[0-9]+(\.[0-9]+)?$ ]] && awk -v s="$2" 'BEGIN { exit !(s > 0 && s <= 8) }' ||
        { echo "make-benchmark: --speed needs a number above 0 and at most 8" >&2; exit 2; }
      speed=$(awk -v s="$2" 'BEGIN { printf "%g", s }'); shift ;;  # 2.0 and 2 name one folder
    -h|--help) usage; exit 0 ;;
    -*) echo "make-benchmark: unknown option $1" >&2; usage >&2; exit 2 ;;
    *) out="$1" ;;
  esac
  shift
done
if [ -z "$out" ]; then
  out=out/benchmark
  [ "$suite" = short ] && out=out/benchmark-short
  [ "$suite" = validation ] && out=out/benchmark-validation
  [ "$suite" = occlusion ] && out=out/benchmark-occlusion
  [ "$suite" = ranking ] && out=out/benchmark-ranking
  [ "$fps" = 15 ] || out="$out-${fps}fps"
  [ "$speed" = 1 ] || out="$out-${speed}x"
fi

renderer=${MOCCD_RENDER:-build/host/src/tools/moccd-render/moccd-render}
if [ ! -x "$renderer" ]; then
  echo "make-benchmark: building moccd-render"
  cmake --preset host > /dev/null
  cmake --build --preset host --target moccd-render -j 2
fi

complete() {  # complete DIR FRAMES
  local dir=$1 frames=$2 last cam
  [ -f "$dir/COMPLETE" ] && [ -f "$dir/contact_sheet.png" ] || return 1
  last=$(printf '%06d.pgm' $((frames - 1)))
  for cam in "$dir"/cam*/; do
    [ -f "$cam$last" ] || return 1
  done
  [ -d "$dir/cam0" ]
}

mkdir -p "$out"
start=$(date +%s)
rendered=0
kept=0
while read -r name frames; do
  dir="$out/$name"
  frames=$(((frames * fps + 7) / 15))  # the same duration at the rate asked for
  if complete "$dir" "$frames"; then
    echo "$name: complete, kept"
    kept=$((kept + 1))
    continue
  fi
  rm -rf "$dir"
  "$renderer" --suite "$suite" --sequence "$name" --out "$dir" --fps "$fps" --frames "$frames" \
    --speed "$speed" ${extra[@]+"${extra[@]}"}
  rendered=$((rendered + 1))
done < <("$renderer" --list --suite "$suite")
echo "make-benchmark: suite '$suite' in $out: $rendered rendered, $kept kept, $(($(date +%s) - start)) s"
