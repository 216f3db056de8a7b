#!/usr/bin/env bash
# Sets up, builds and runs every test: host (optimised), host under ASan+UBSan, and the aarch64
# cross build under qemu. Exits non-zero on any failure; ends with CTest's summary.
# Usage: scripts/test.sh [host|host-debug|aarch64 ...]   (default: all three)
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
presets=("$@")
[ ${#presets[@]} -gt 0 ] || presets=(host host-debug aarch64)
jobs=$(nproc)

status=0
summary=()
for preset in "${presets[@]}"; do
  echo "=== ${preset}: configure and build"
  cmake --preset "$preset" > /dev/null
  cmake --build --preset "$preset" -j "$jobs"
  echo "=== ${preset}: test"
  log=$(mktemp)
  if ctest --preset "$preset" -j "$jobs" 2>&1 | tee "$log"; then
    result="passed"
  else
    result="FAILED"
    status=1
  fi
  summary+=("${preset}: ${result}: $(grep -E 'tests passed|tests failed' "$log" | tail -n 1)")
  rm -f "$log"
done

echo
echo "=== summary"
printf '%s\n' "${summary[@]}"
exit $status
