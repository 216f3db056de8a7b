#!/usr/bin/env bash
# The main job, for a new user on a fresh Debian 12 machine: set up, build, render the short
# benchmark suite (once), and track it with the paper's best variant, the three-filter MOCCD,
# scored against the ground truth. Prints the table and says where the images and reports are.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset host > /dev/null
cmake --build --preset host -j "$(nproc)"

suite=out/benchmark-short
out=out/demo
if ! find "$suite" -mindepth 2 -maxdepth 2 -name sequence.yaml 2> /dev/null | grep -q .; then
  echo "demo: rendering the short benchmark suite into $suite"
  scripts/make-benchmark.sh --short "$suite"
fi
mapfile -t sequences < <(find "$suite" -mindepth 2 -maxdepth 2 -name sequence.yaml -printf '%h\n' | sort)

rm -rf "$out"
mkdir -p "$out"
echo "demo: tracking ${#sequences[@]} sequences of $suite with the three-filter MOCCD (ca,cv,cp)"
status=0
build/host/src/tools/moccd-eval/moccd-eval --method moccd --filters ca,cv,cp \
  --overlay "$out/overlays" --overlay-every 10 --json "$out/report.json" --plot "$out/histogram.svg" \
  "${sequences[@]}" || status=$?
echo
echo "demo: overlays (contour of the estimate, ground truth p1 p2 p3): $out/overlays/<sequence>/cam<c>_<frame>.png"
echo "demo: report $out/report.json, histogram $out/histogram.svg"
echo "demo: the full experiment of the paper: scripts/reproduce-paper.sh (see docs/results.md)"
exit "$status"
