#!/usr/bin/env bash
# End to end on this machine, over 127.0.0.1 only: moccd-trackd replays a sequence with the file
# HAL and moccd-recv verifies the stream; then forged and corrupted datagrams are sent to the
# receiver; then the daemon runs endlessly and is stopped with SIGTERM; then a camera dies; then a
# camera comes and goes.
# Usage: host_end_to_end.sh MOCCD_TRACKD MOCCD_RECV
set -euo pipefail
trackd="$1"
recv="$2"
source "$(dirname "$0")/common.sh"
begin_test

frames=72
make_key "$work/key"
make_sequence "$work/seq" "$frames"

start_receiver() {  # start_receiver NAME [options]: sets recv_pid and port
  local name="$1"
  shift
  rm -f "$work/$name.port"
  "$recv" --key "$work/key" --port 0 --port-file "$work/$name.port" --idle-ms $((replay_timeout * 1000)) "$@" \
    > "$work/$name.out" 2> "$work/$name.log" &
  recv_pid=$!
  pids+=("$recv_pid")
  wait_for_file "$work/$name.port" 10 || fail "$name: the receiver did not start"
  port=$(cat "$work/$name.port")
}

start_trackd() {  # start_trackd CONFIG LOG: a replay of the sequence to the receiver's port; sets trackd_pid
  "$trackd" --replay "$work/seq" --config "$1" --key "$work/key" --destination "127.0.0.1:$port" 2> "$2" &
  trackd_pid=$!
  pids+=("$trackd_pid")
}

echo "--- 1. replay: every frame arrives, sequence numbers gap-free"
start_receiver replay --until-shutdown --quiet --csv "$work/replay.csv" --raw "$work/replay.raw"
"$trackd" --replay "$work/seq" --key "$work/key" --destination "127.0.0.1:$port" 2> "$work/trackd.log" &
trackd_pid=$!
pids+=("$trackd_pid")
wait_pid "$trackd_pid" "$replay_timeout" || { cat "$work/trackd.log" >&2; fail "moccd-trackd --replay exited non-zero"; }
wait_pid "$recv_pid" 10 || fail "moccd-recv exited non-zero"
cat "$work/trackd.log"
cat "$work/replay.log"
grep -q "summary:" "$work/trackd.log" || fail "no summary line from the daemon"
accepted=$(summary_field "$work/replay.log" accepted)
[ "$(summary_field "$work/replay.log" rejected)" = 0 ] || fail "the receiver rejected genuine datagrams"
[ "$(summary_field "$work/replay.log" gaps)" = 0 ] || fail "sequence numbers have gaps"
# One datagram per frame, alerts if any, and the shutdown datagram last.
rows=$(($(wc -l < "$work/replay.csv") - 1))
[ "$rows" = "$accepted" ] || fail "csv rows $rows != accepted $accepted"
awk -F, -v frames="$frames" '
  NR == 1 { next }
  { if ($2 != NR - 1) { print "sequence " $2 " at row " NR - 1; bad = 1 } }
  $8 == "none" { seen[$3]++ ; poses++ }
  END {
    for (f = 0; f < frames; f++) if (seen[f] != 1) { print "frame " f " seen " seen[f] + 0 " times"; bad = 1 }
    if (poses != frames) { print "poses " poses " != frames " frames; bad = 1 }
    if ($8 != "shutdown") { print "last datagram is not the shutdown one"; bad = 1 }
    exit bad
  }' "$work/replay.csv" || fail "the replay's stream is not one pose per frame in order"
grep -q "latency_ms p50=" "$work/trackd.log" || fail "no latency figures"
[ "$(stat -c %s "$work/replay.raw")" = $((accepted * 484)) ] || fail "raw record size"

echo "--- 2. forged, corrupted and replayed datagrams are rejected"
start_receiver forged
first="$work/first.bin"
dd if="$work/replay.raw" of="$first" bs=484 count=1 status=none
dd if="$work/replay.raw" of="$work/seventy.bin" bs=484 skip=69 count=1 status=none
printf 'not a pose datagram' > "$work/garbage.bin"
send_bytes "$port" "$work/garbage.bin"                      # bad magic
send_bytes "$port" "$first" 0 100                           # truncated
cat "$first" "$first" > "$work/double.bin"
send_bytes "$port" "$work/double.bin"                       # oversized
cp "$first" "$work/flip.bin"
printf '\x7f' | dd of="$work/flip.bin" bs=1 seek=70 conv=notrunc status=none
send_bytes "$port" "$work/flip.bin"                         # bad checksum
cp "$first" "$work/mac.bin"
printf '\x00\x01\x02\x03' | dd of="$work/mac.bin" bs=1 seek=470 conv=notrunc status=none
send_bytes "$port" "$work/mac.bin"                          # bad MAC
make_key "$work/other.key"
send_bytes "$port" "$work/seventy.bin"                      # genuine: accepted
send_bytes "$port" "$work/seventy.bin"                      # replayed
send_bytes "$port" "$first"                                 # 69 behind: too old
sleep 0.5
kill -TERM "$recv_pid"
wait_pid "$recv_pid" 5
cat "$work/forged.log"
for expect in accepted=1 bad_magic=1 truncated=1 oversized=1 bad_checksum=1 bad_mac=1 replayed=1 too_old=1 rejected=7; do
  grep -q " $expect" "$work/forged.log" || fail "receiver summary lacks $expect"
done

echo "--- 3. a wrong key: nothing is accepted"
"$recv" --key "$work/other.key" --port 0 --port-file "$work/wrong.port" --idle-ms 2000 > /dev/null 2> "$work/wrong.log" &
recv_pid=$!
pids+=("$recv_pid")
wait_for_file "$work/wrong.port" 10 || fail "receiver did not start"
send_bytes "$(cat "$work/wrong.port")" "$first"
wait_pid "$recv_pid" 10
grep -q " accepted=0 " "$work/wrong.log" && grep -q " bad_mac=1" "$work/wrong.log" || fail "a foreign key was accepted"

echo "--- 4. a world-readable key is refused by both ends"
cp "$work/key" "$work/open.key"
chmod 0644 "$work/open.key"
if "$trackd" --replay "$work/seq" --key "$work/open.key" 2> "$work/open.log"; then fail "daemon took an open key"; fi
grep -q "0644" "$work/open.log" || fail "no reason given for the open key"
if "$recv" --key "$work/open.key" --idle-ms 100 2> /dev/null; then fail "receiver took an open key"; fi

echo "--- 5. SIGTERM stops an endless run cleanly, with a shutdown datagram"
cat > "$work/loop.yaml" <<YAML
version: 1
file:
  playback: recorded_rate
  loop: true
health:
  status_interval_ms: 200
YAML
start_receiver term --until-shutdown --quiet --csv "$work/term.csv"
start_trackd "$work/loop.yaml" "$work/term_trackd.log"
# Timed from readiness, and stopped only once frames flow, so that a slow build's long init and
# first frames count for nothing.
wait_for_line "$work/term_trackd.log" "moccd-trackd: running:" "$replay_timeout" || fail "the looping daemon did not start"
sleep 1.5
wait_for_line "$work/term_trackd.log" "moccd-trackd: frames=.* tracked=[1-9]" "$replay_timeout" \
  || fail "the looping daemon tracked no frame"
kill -0 "$trackd_pid" || fail "the looping daemon ended by itself"
status_lines=$(grep -c 'moccd-trackd: frames=' "$work/term_trackd.log")
kill -TERM "$trackd_pid"
# It finishes the frame in hand first: that may take a second in a sanitizer build.
wait_pid "$trackd_pid" 60 || fail "the daemon did not exit with 0 after SIGTERM"
wait_pid "$recv_pid" 10
grep -q "Terminated: stopping" "$work/term_trackd.log" || fail "no stop message"
[ "$status_lines" -ge 3 ] || fail "$status_lines status lines in the 1.5 s after readiness at 200 ms, not 3 or more"
tail -n 1 "$work/term.csv" | grep -q ",lost,0,shutdown," || fail "last datagram is not shutdown/lost"
[ "$(summary_field "$work/term.log" gaps)" = 0 ] || fail "gaps after SIGTERM"

echo "--- 6. a camera dies: a lost datagram goes out at once"
cat > "$work/dies.yaml" <<YAML
version: 1
file:
  playback: lockstep
  faults:
    - {kind: missing, camera: 1, first_frame: 30}
YAML
start_receiver dies --until-shutdown --quiet --csv "$work/dies.csv"
start_trackd "$work/dies.yaml" "$work/dies_trackd.log"
wait_pid "$trackd_pid" "$replay_timeout" || fail "daemon failed with a dead camera"
wait_pid "$recv_pid" 5
# The alert follows the last frame with camera 1 within one datagram or two.
alert_row=$(awk -F, '$8 == "camera_lost" { print NR - 1; exit }' "$work/dies.csv")
[ -n "$alert_row" ] || fail "no camera_lost datagram"
awk -F, -v row="$alert_row" 'NR - 1 == row && ($6 != "lost" || $7 != 0) { exit 1 }' "$work/dies.csv" \
  || fail "the camera_lost datagram does not say lost"
frame_before=$(awk -F, -v row="$alert_row" 'NR - 1 == row { print $3 }' "$work/dies.csv")
[ "$frame_before" -ge 29 ] && [ "$frame_before" -le 30 ] || fail "alert came after frame $frame_before, not after 29 or 30"
awk -F, 'NR > 1 && $3 >= 30 && $8 == "none" && int($39) % 4 >= 2 { exit 1 }' "$work/dies.csv" \
  || fail "camera 1 reported present after it died"

echo "--- 7. a camera that comes and goes: one alert per loss, not one per missing frame"
# Camera 1 misses half its frames in 20..39 (a loose contact), is steady in 40..59, and misses
# 60 and 61 (a new loss: it was back for 20 sets, more than camera_back_sets).
cat > "$work/flaps.yaml" <<YAML
version: 1
file:
  playback: lockstep
  faults:
    - {kind: missing, camera: 1, first_frame: 20, last_frame: 39, probability: 0.5}
    - {kind: missing, camera: 1, first_frame: 60, last_frame: 61}
health:
  camera_back_sets: 10
YAML
start_receiver flaps --until-shutdown --quiet --csv "$work/flaps.csv"
start_trackd "$work/flaps.yaml" "$work/flaps_trackd.log"
wait_pid "$trackd_pid" "$replay_timeout" || fail "daemon failed with a flapping camera"
wait_pid "$recv_pid" 5
# From the poses: the frames camera 1 missed, and the first of them in each loss.
read -r missed first_miss < <(awk -F, 'NR > 1 && $8 == "none" && int($39) % 4 < 2 && $3 < 40 {
    if (!n++) first = $3 } END { print n + 0, first + 0 }' "$work/flaps.csv")
[ "$missed" -ge 5 ] || fail "camera 1 missed only $missed frames in 20..39: the fault plan did not flap"
alerts=$(awk -F, '$8 == "camera_lost" { printf "%s ", $3 }' "$work/flaps.csv")
# An alert carries the frame before it: the last one tracked when the loss was seen.
[ "$(wc -w <<< "$alerts")" = 2 ] || fail "camera_lost alerts after frames: $alerts; $missed missed frames, 2 losses"
read -r first_alert second_alert <<< "$alerts"
[ "$first_alert" -ge $((first_miss - 1)) ] && [ "$first_alert" -le "$first_miss" ] ||
  fail "the first alert came after frame $first_alert, the first missed frame was $first_miss"
[ "$second_alert" -ge 59 ] && [ "$second_alert" -le 60 ] || fail "the second alert came after frame $second_alert, not 59 or 60"

echo "PASS: daemon end to end"
