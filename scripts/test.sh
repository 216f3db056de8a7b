#!/usr/bin/env bash
# Sets up, builds and runs every test: host (optimised), host under ASan+UBSan, and the aarch64
# cross build under qemu, then (with the host preset) the capture test in a qemu-system VM
# (scripts/vm-capture-test.sh). Exits non-zero on any failure; ends with a summary.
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

# The capture backends against the kernel's own virtual drivers, in a VM (needs the host build).
if printf '%s\n' "${presets[@]}" | grep -qx host; then
  echo "=== vm: capture backends on vivid under qemu"
  log=$(mktemp)
  if scripts/vm-capture-test.sh 2>&1 | tee "$log"; then result="passed"; else result="FAILED"; status=1; fi
  summary+=("vm-capture: ${result}: $(grep -E '^vm-capture-test: (prepare|SKIPPED)' "$log" | tail -n 1)")
  rm -f "$log"
fi

# A short libFuzzer run of every fuzz target (preset fuzz, clang), with the default presets.
if printf '%s\n' "${presets[@]}" | grep -qx host; then
  echo "=== fuzz: every target for ${MOCCD_FUZZ_SECONDS:-20} s (scripts/fuzz.sh)"
  log=$(mktemp)
  if scripts/fuzz.sh "${MOCCD_FUZZ_SECONDS:-20}" 2>&1 | tee "$log"; then result="passed"; else result="FAILED"; status=1; fi
  summary+=("fuzz: ${result}: $(grep -cE '^fuzz_[a-z_]+ +[0-9]+ runs .* ok$' "$log" || true) targets ran clean")
  rm -f "$log"
fi

echo
echo "=== summary"
printf '%s\n' "${summary[@]}"
exit $status
