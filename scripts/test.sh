#!/usr/bin/env bash
# Sets up, builds and runs every test: host (optimised), host under ASan+UBSan, and the aarch64
# cross build under qemu, then (with the host preset) the capture test in a qemu-system VM
# (scripts/vm-capture-test.sh) and a short libFuzzer run of every fuzz target (scripts/fuzz.sh).
# Exits non-zero on any failure; ends with a summary and the seconds each stage took.
# Usage: scripts/test.sh [host|host-debug|aarch64 ...]   (default: all three)
#   MOCCD_FUZZ_SECONDS   seconds per fuzz target (default 60, as issue 11 asks), two at a time
#
# On two cores the single-threaded stages share the machine so that no core idles: the VM test
# (one qemu process) runs beside the next compile (host-debug's, or the fuzz build's), never
# beside a test run, whose timings it could disturb; the fuzz targets run two at a time, each
# still on a core of its own for its full time.
set -euo pipefail
cd "$(dirname "$0")/.."

started=$(date +%s)
stage_started=$started
stages=()
# stage_done NAME: the wall-clock seconds since the previous stage ended.
stage_done() {
  local now
  now=$(date +%s)
  stages+=("$1 $((now - stage_started))")
  stage_started=$now
}

scripts/setup.sh
stage_done setup
presets=("$@")
[ ${#presets[@]} -gt 0 ] || presets=(host host-debug aarch64)
jobs=$(nproc)
with_host=0
if printf '%s\n' "${presets[@]}" | grep -qx host; then with_host=1; fi

status=0
summary=()

# The capture backends against the kernel's own virtual drivers, in a VM (needs the host build).
# It runs in the background from the end of the host tests; wait_vm collects it.
vm_pid=""
vm_log=""
vm_started=0
start_vm() {
  echo "=== vm: capture backends on vivid under qemu (in the background, log: $vm_log)"
  vm_started=$(date +%s)
  # A process group of its own, so that an early exit ends qemu too (the EXIT trap).
  setsid scripts/vm-capture-test.sh > "$vm_log" 2>&1 &
  vm_pid=$!
}
wait_vm() {
  [ -n "$vm_pid" ] || return 0
  local result="passed"
  wait "$vm_pid" || { result="FAILED"; status=1; }
  vm_pid=""
  echo "=== vm: capture backends on vivid under qemu: ${result}"
  cat "$vm_log"
  summary+=("vm-capture: ${result}: $(grep -E '^vm-capture-test: (prepare|SKIPPED)' "$vm_log" | tail -n 1)")
  # Its own duration: until its last line, not until it was collected.
  stages+=("vm(background) $(($(stat -c %Y "$vm_log") - vm_started))")
}
trap '[ -z "$vm_pid" ] || kill -- "-$vm_pid" 2> /dev/null || true; [ -z "$vm_log" ] || rm -f "$vm_log"' EXIT

# configure PRESET: cmake --preset, then a check that the cache holds every variable the preset
# sets. When a tree's compiler changes (host-debug was built with GCC before it moved to clang),
# CMake wipes its cache and configures again without the preset's variables: such a host-debug
# tree came out without sanitizers, silently. A second configure applies them; a tree that still
# disagrees stops the run.
configure() {
  local preset=$1 attempt output wrong
  for attempt in 1 2; do
    output=$(cmake --preset "$preset" 2>&1) || { printf '%s\n' "$output" >&2; return 1; }
    wrong=$(printf '%s\n' "$output" | preset_variables_not_in "build/$preset/CMakeCache.txt")
    [ -n "$wrong" ] || return 0
  done
  echo "test.sh: build/$preset does not take the preset's settings ($wrong); delete it" >&2
  return 1
}
# preset_variables_not_in CACHE < cmake output: the names of the "Preset CMake variables" whose
# value the cache does not hold (a compiler given by name matches its full path).
preset_variables_not_in() {
  awk -v cache="$1" '
    BEGIN { while ((getline line < cache) > 0) { i = index(line, "="); if (i == 0) continue
              name = substr(line, 1, i - 1); sub(/:.*/, "", name); value[name] = substr(line, i + 1) } }
    /^Preset CMake variables:/ { inside = 1; next }
    inside && /^$/ { if (seen) exit; next }
    inside && match($0, /^  [A-Za-z_0-9]+(:[A-Z]+)?="/) {
      seen = 1; name = substr($0, 3); sub(/[:=].*/, "", name)
      want = $0; sub(/^[^"]*"/, "", want); sub(/"$/, "", want)
      have = value[name]; tail = "/" want
      if (have != want && !(substr(have, length(have) - length(tail) + 1) == tail)) printf "%s ", name
    }'
}

for preset in "${presets[@]}"; do
  echo "=== ${preset}: configure and build"
  configure "$preset" || { status=1; summary+=("${preset}: FAILED: not configured"); stage_done "${preset}-build"; continue; }
  cmake --build --preset "$preset" -j "$jobs"
  stage_done "${preset}-build"
  wait_vm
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
  stage_done "${preset}-test"
  if [ "$preset" = host ]; then
    vm_log=$(mktemp)
    start_vm
  fi
done

# A short libFuzzer run of every fuzz target (preset fuzz, clang), with the default presets.
if [ $with_host -eq 1 ]; then
  fuzz_seconds=${MOCCD_FUZZ_SECONDS:-60}
  log=$(mktemp)
  if scripts/fuzz.sh --build-only 2>&1 | tee "$log"; then
    stage_done fuzz-build
    wait_vm
    echo "=== fuzz: every target for ${fuzz_seconds} s, two at a time (scripts/fuzz.sh)"
    if FUZZ_JOBS=2 scripts/fuzz.sh --no-build "$fuzz_seconds" 2>&1 | tee "$log"; then result="passed"; else result="FAILED"; status=1; fi
  else
    result="FAILED"
    status=1
  fi
  summary+=("fuzz: ${result}: $(grep -cE '^fuzz_[a-z_]+ +[0-9]+ runs .* ok$' "$log" || true) targets ran clean")
  rm -f "$log"
  stage_done fuzz-run
fi
wait_vm

echo
echo "=== summary"
printf '%s\n' "${summary[@]}"
echo "stages (s): ${stages[*]/ /=}; total $(($(date +%s) - started))"
exit $status
