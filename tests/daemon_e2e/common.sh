# Shared pieces of the daemon's end-to-end tests (sourced). Only loopback addresses; every process
# started is ended by its pid in the EXIT trap.

fail() { echo "FAIL: $*" >&2; exit 1; }

pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2> /dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2> /dev/null || true; done
  [ -n "${work:-}" ] && rm -rf "$work"
}

# Every test's start: its work folder, removed (and every process in pids ended) at exit.
begin_test() {
  work=$(mktemp -d)
  trap cleanup EXIT
}

# A 32-byte key as 64 hex digits, private to this user.
make_key() {
  (umask 077 && od -An -tx1 -N32 /dev/urandom | tr -d ' \n' > "$1")
}

# make_sequence DIR FRAMES: three 160x120 cameras looking along +z at a bright band, in the
# sequence format of dataset-format.md. Enough for the pipeline to run; not a tracking benchmark.
make_sequence() {
  local dir="$1" frames="$2" w=160 h=120
  mkdir -p "$dir"
  cat > "$dir/rig.yaml" <<YAML
version: 1
cameras:
YAML
  local offsets=(0.2 0.0 -0.2)  # camera c sits at x = -offset
  for c in 0 1 2; do
    local tx=${offsets[$c]}
    cat >> "$dir/rig.yaml" <<YAML
  - name: cam$c
    resolution: [$w, $h]
    intrinsics: [150.0, 150.0, 79.5, 59.5]
    distortion: [0.0, 0.0, 0.0, 0.0, 0.0]
    T_cam_world: [1, 0, 0, $tx,
                  0, 1, 0, 0,
                  0, 0, 1, 0,
                  0, 0, 0, 1]
YAML
  done
  cat > "$dir/sequence.yaml" <<YAML
version: 1
name: e2e_band
frames: $frames
fps: 25
forearm_length: 0.27
hand_length: 0.19
init: [-0.2, 0.0, 1.2, 0.0, 0.0, 0.0, 0.0, 0.045, 0.042]
YAML
  # Grey 60 with a band of 200 across rows 50..69. Row 0 carries read noise of +-2 grey levels
  # (the characters ':' to '>' are 58 to 62), different in every image as a real sensor's: the
  # daemon takes an image that repeats its camera's previous one exactly for a frozen camera.
  local rest="$dir/.rest.pgm" levels=':;<=>' seed=12345 c f x row
  {
    head -c $((49 * w)) /dev/zero | tr '\0' '\074'
    head -c $((20 * w)) /dev/zero | tr '\0' '\310'
    head -c $(((h - 70) * w)) /dev/zero | tr '\0' '\074'
  } > "$rest"
  for c in 0 1 2; do
    mkdir -p "$dir/cam$c"
    for ((f = 0; f < frames; f++)); do
      row=""
      for ((x = 0; x < w; x++)); do
        seed=$(((seed * 1103515245 + 12345) % 2147483648))
        row+=${levels:$(((seed >> 16) % 5)):1}
      done
      { printf 'P5\n%d %d\n255\n%s' "$w" "$h" "$row"; cat "$rest"; } > "$dir/cam$c/$(printf '%06d' "$f").pgm"
    done
  done
  rm -f "$rest"
}

# wait_for_file FILE SECONDS
wait_for_file() {
  local i
  for ((i = 0; i < $2 * 20; i++)); do [ -s "$1" ] && return 0; sleep 0.05; done
  return 1
}

# How long a replay may take before the test gives up: a safety net against a hang, not a speed
# bound. Sanitizer and emulator builds track a frame in up to a second or more, and a replay runs
# to its end however long that takes. CTest's timeout for these scripts is above it.
replay_timeout=${MOCCD_E2E_REPLAY_TIMEOUT:-600}

# wait_for_line FILE PATTERN SECONDS: waits until a line of FILE matches the extended regex PATTERN.
wait_for_line() {
  local i
  for ((i = 0; i < $3 * 20; i++)); do grep -Eq "$2" "$1" 2> /dev/null && return 0; sleep 0.05; done
  return 1
}

# wait_pid PID SECONDS: waits for the process to end, fails the test if it does not in time.
wait_pid() {
  local i
  for ((i = 0; i < $2 * 20; i++)); do
    kill -0 "$1" 2> /dev/null || { wait "$1"; return $?; }
    sleep 0.05
  done
  fail "process $1 still running after $2 s"
}

# summary_field LOG NAME: a number from moccd-recv's summary line.
summary_field() { grep -o " $2=[0-9]*" "$1" | tail -n 1 | cut -d= -f2; }

# send_bytes PORT FILE [SKIP COUNT]: one UDP datagram to 127.0.0.1:PORT.
send_bytes() {
  local port="$1" file="$2" skip="${3:-0}" count="${4:-}"
  if [ -n "$count" ]; then
    dd if="$file" bs=1 skip="$skip" count="$count" status=none > "$work/.dgram"
  else
    cp "$file" "$work/.dgram"
  fi
  # One write: one datagram.
  dd if="$work/.dgram" bs=65536 count=1 status=none > "/dev/udp/127.0.0.1/$port"
}
