#!/usr/bin/env bash
# Rewrites tests/reliability/golden_replay.txt, the committed output of the tracker on the short
# replay that Determinism.GoldenReplay compares, after a deliberate numeric change of the tracker.
# Builds the host preset's reliability tests, runs the golden test with MOCCD_REGENERATE_GOLDEN=1,
# then checks the new file against a second run and shows the diff for review.
# Usage: scripts/regenerate-golden.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset host > /dev/null
cmake --build --preset host -j 2 --target moccd_test_reliability
MOCCD_REGENERATE_GOLDEN=1 build/host/tests/moccd_test_reliability -sg Determinism -sn GoldenReplay
build/host/tests/moccd_test_reliability -sg Determinism
git --no-pager diff --stat -- tests/reliability/golden_replay.txt
