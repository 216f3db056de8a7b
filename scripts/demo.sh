#!/usr/bin/env bash
# The main job, for a new user on a fresh Debian 12 machine: set up, build, and run what the
# tracker chain has so far. Today that is the firmware contract itself: the no-heap test.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset host > /dev/null
cmake --build --preset host -j "$(nproc)"
build/host/tests/moccd_test_foundation -v
