#!/usr/bin/env bash
# Soak of the tracking daemon (issue 11): many frames through moccd-trackd with the file HAL, one
# sequence looped (--loop N), the stream received and verified by moccd-recv as the controller would.
# Records and checks:
#   - heap allocations after init: the soak build moccd-trackd-soak counts every allocation of the
#     process (tests/support/heap_counter.cpp) from the return of Pipeline::start() (just before
#     READY=1) to the end of the run; any one fails;
#   - resident memory: VmRSS of /proc/PID/status sampled every 0.5 s (first, after warm-up, last,
#     max); growth after warm-up beyond 1 MiB fails;
#   - the covariance trace of the published poses (the sum of the three point covariances'
#     diagonals, m^2) over the run and in its first and last tenth: non-finite or non-positive fails;
#   - counters: frames captured = passes x sequence frames = tracked + sets dropped, published =
#     tracked - results dropped, frozen 0; the stream's sequence numbers consecutive from 1 (no gap,
#     nothing rejected), its results in frame order with exactly the dropped frames missing, the
#     shutdown datagram last.
# Then writes the figures between the soak markers of docs/reliability.md (unless --no-doc).
#
# Usage: scripts/soak.sh [--frames N] [--sequence DIR] [--trackd BIN --recv BIN] [--no-doc]
#   --frames N      at least N frames (default 100000), rounded up to whole passes of the sequence
#   --sequence DIR  the sequence to loop (default out/benchmark-short/s01_screw_fist)
#   --trackd, --recv  use these binaries (moccd-trackd-soak, moccd-recv) instead of building the
#                   host preset's
#   --no-doc        check only, leave docs/reliability.md alone
# Run it under `nice -n 10` on a shared machine.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
frames=100000
sequence="$root/out/benchmark-short/s01_screw_fist"
trackd=""
recv=""
write_doc=1
command_line="scripts/soak.sh $*"
while [ $# -gt 0 ]; do
  case "$1" in
    --frames) frames="$2"; shift 2 ;;
    --sequence) sequence="$2"; shift 2 ;;
    --trackd) trackd="$2"; shift 2 ;;
    --recv) recv="$2"; shift 2 ;;
    --no-doc) write_doc=0; shift ;;
    --help) sed -n '2,/^set -euo/p' "$0" | sed '$d'; exit 0 ;;
    *) echo "soak: unknown option $1" >&2; exit 2 ;;
  esac
done

if [ -z "$trackd" ] || [ -z "$recv" ]; then
  cmake --preset host > /dev/null
  cmake --build --preset host -j2 --target moccd-trackd-soak moccd-recv
  trackd="$root/build/host/src/tools/moccd-trackd/moccd-trackd-soak"
  recv="$root/build/host/src/tools/moccd-recv/moccd-recv"
fi
[ -f "$sequence/sequence.yaml" ] || { echo "soak: no sequence at $sequence (scripts/make-benchmark.sh --short makes it)" >&2; exit 2; }
# The commit the run measures, taken now: the tree may move on while a long soak runs.
revision=$(git -C "$root" rev-parse --short HEAD)
git -C "$root" diff --quiet HEAD -- src hal include 2> /dev/null || revision="$revision with local changes"
seq_frames=$(awk '/^frames:/ { print $2 }' "$sequence/sequence.yaml")
passes=$(((frames + seq_frames - 1) / seq_frames))
total=$((passes * seq_frames))

work=$(mktemp -d)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2> /dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2> /dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
(umask 077 && od -An -tx1 -N32 /dev/urandom | tr -d ' \n' > "$work/key")

"$recv" --key "$work/key" --port 0 --port-file "$work/port" --until-shutdown --quiet \
  --csv "$work/stream.csv" --idle-ms 600000 2> "$work/recv.log" &
recv_pid=$!
pids+=("$recv_pid")
for _ in $(seq 200); do [ -s "$work/port" ] && break; sleep 0.05; done
[ -s "$work/port" ] || { cat "$work/recv.log" >&2; echo "soak: the receiver did not start" >&2; exit 1; }

echo "soak: $total frames ($passes passes of $(basename "$sequence"), $seq_frames frames) ..."
begin=$(date +%s.%N)
"$trackd" --replay "$sequence" --loop "$passes" --key "$work/key" \
  --destination "127.0.0.1:$(cat "$work/port")" 2> "$work/trackd.log" &
trackd_pid=$!
pids+=("$trackd_pid")
# Resident memory every half second while the daemon runs (seconds since start, kB), from the
# moment it says it runs (init done: rig read, pool and tracker allocated, threads started).
until grep -q "moccd-trackd: running:" "$work/trackd.log" 2> /dev/null || ! kill -0 "$trackd_pid" 2> /dev/null; do
  sleep 0.05
done
while kill -0 "$trackd_pid" 2> /dev/null; do
  rss=$(awk '/^VmRSS:/ { print $2 }' "/proc/$trackd_pid/status" 2> /dev/null || true)
  [ -n "$rss" ] && echo "$(awk -v b="$begin" -v n="$(date +%s.%N)" 'BEGIN { printf "%.1f", n - b }') $rss" >> "$work/rss.txt"
  sleep 0.5
done
touch "$work/rss.txt"
trackd_rc=0
wait "$trackd_pid" || trackd_rc=$?
elapsed=$(awk -v b="$begin" -v n="$(date +%s.%N)" 'BEGIN { printf "%.1f", n - b }')
recv_rc=0
wait "$recv_pid" || recv_rc=$?
pids=()

failures=()
check() {  # check CONDITION_TEXT EXPRESSION: records a failure when the arithmetic expression is 0
  if ! (($2)); then failures+=("$1"); fi
}
field() { grep -o " $2=[0-9.]*" "$1" | tail -n 1 | cut -d= -f2; }

summary="$work/summary.txt"
grep "moccd-trackd: summary:" "$work/trackd.log" > "$summary" || { tail -n 20 "$work/trackd.log" >&2; echo "soak: no summary from the daemon (exit $trackd_rc)" >&2; exit 1; }
heap=$(sed -n 's/.*heap allocations after init: \([0-9]*\).*/\1/p' "$work/trackd.log" | tail -n 1)
captured=$(field "$summary" frames)
tracked=$(field "$summary" tracked)
drops=$(field "$summary" drops)
set_drops=$(field "$summary" set_drops)
result_drops=$(field "$summary" result_drops)
published=$(field "$summary" published)
alerts=$(field "$summary" alerts)
frozen=$(field "$summary" frozen)
send_failures=$(field "$summary" send_failures)
last_sequence=$(field "$summary" last_sequence)
p50=$(grep -o "p50=[0-9.]*" "$summary" | cut -d= -f2)
p99=$(grep -o "p99=[0-9.]*" "$summary" | cut -d= -f2)
lmax=$(grep -o "max=[0-9.]*" "$summary" | cut -d= -f2)
accepted=$(field "$work/recv.log" accepted)
gaps=$(field "$work/recv.log" gaps)
rejected=$(field "$work/recv.log" rejected)

check "the daemon exited with $trackd_rc" "trackd_rc == 0"
check "the receiver exited with $recv_rc" "recv_rc == 0"
check "heap allocations after init: ${heap:-none reported}" "${heap:-1} == 0"
check "frames captured $captured != $total" "captured == total"
check "drops $drops != sets $set_drops + results $result_drops" "drops == set_drops + result_drops"
check "captured $captured != tracked $tracked + dropped sets $set_drops" "captured == tracked + set_drops"
check "published $published != tracked $tracked - dropped results $result_drops" \
  "published == tracked - result_drops"
check "frozen images $frozen" "frozen == 0"
check "send failures $send_failures" "send_failures == 0"
check "last sequence $last_sequence != published $published + alerts $alerts + shutdown 1" \
  "last_sequence == published + alerts + 1"
check "receiver accepted $accepted != last sequence $last_sequence" "accepted == last_sequence"
check "sequence gaps $gaps" "gaps == 0"
check "rejected datagrams $rejected" "rejected == 0"

# The stream: sequence numbers, frame order, states, covariance trace (valid poses).
read -r rows seq_ok results skipped last_shutdown tracking degraded lost valid bad_cov \
  tr_min tr_max first_range last_range stalled_alerts camera_alerts < <(awk -F, -v seqf="$seq_frames" -v total="$total" -v tenth=$((published / 10)) -v results_all="$published" '
  NR == 1 { next }
  {
    ++rows
    if ($2 != rows) seq_bad = 1
    last_alert = $8
    if ($8 == "stalled") ++stalled
    if ($8 == "camera_lost") ++camera_lost
    if ($8 != "none") next
    ++results
    # Running frame number: a frame not above the previous one starts the next pass. The frames
    # the stream skips must be exactly the dropped ones; a repeated or reordered frame would make
    # the count jump by a pass.
    if (results > 1 && $3 <= frame) ++pass
    running = pass * seqf + $3
    skipped += running - (results == 1 ? 0 : last_running + 1)
    last_running = running
    frame = $3
    state[$6]++
    if ($7 != 1) next
    ++valid
    # xx, yy, zz of p1, p2, p3: columns 27..35 (moccd-recv --csv); inf and nan come as text.
    t = 0
    text = 0
    for (i = 27; i <= 35; ++i) { t += $i; if ($i ~ /[a-zA-Z]/ && $i !~ /^[-+0-9.]+[eE][-+]?[0-9]+$/) text = 1 }
    if (text || !(t > 0) || t > 1e30) { ++bad; next }
    if (n == 0 || t < mn) mn = t
    if (n == 0 || t > mx) mx = t
    ++n
    if (results <= tenth) { if (fn == 0 || t < fmn) fmn = t; if (fn == 0 || t > fmx) fmx = t; ++fn }
    if (results > results_all - tenth) { if (ln == 0 || t < lmn) lmn = t; if (ln == 0 || t > lmx) lmx = t; ++ln }
  }
  function range(count, low, high) { return count == 0 ? "none" : sprintf("%.4g..%.4g", low, high) }
  END {
    skipped += total - 1 - last_running
    printf "%d %d %d %d %d %d %d %d %d %d %.4g %.4g %s %s %d %d\n", rows, !seq_bad, results, skipped,
      last_alert == "shutdown", state["tracking"], state["degraded"], state["lost"], valid, bad,
      mn, mx, range(fn, fmn, fmx), range(ln, lmn, lmx), stalled, camera_lost
  }' "$work/stream.csv")
check "stream rows $rows != accepted $accepted" "rows == accepted"
check "alerts in the stream $stalled_alerts + $camera_alerts != alerts sent $alerts" \
  "stalled_alerts + camera_alerts == alerts"
check "stream sequence numbers not 1, 2, 3 ..." "seq_ok == 1"
check "results in the stream $results != published $published" "results == published"
check "frames missing from the stream $skipped != dropped sets $set_drops + results $result_drops" \
  "skipped == set_drops + result_drops"
check "the last datagram is not the shutdown one" "last_shutdown == 1"
check "covariance traces not finite and positive: $bad_cov" "bad_cov == 0"
check "no valid pose in the whole run" "valid > 0"

# Resident memory: first sample, after warm-up (the first tenth of the samples), last, max after
# warm-up.
read -r samples rss_first rss_warm rss_last rss_max < <(awk '
  { r[NR] = $2 }
  END {
    w = int(NR / 10) + 1; m = 0
    for (i = w; i <= NR; ++i) if (r[i] > m) m = r[i]
    print NR + 0, r[1] + 0, r[w] + 0, r[NR] + 0, m
  }' "$work/rss.txt")
check "no resident memory sample" "samples > 0"
check "resident memory grew by $((rss_max - rss_warm)) kB after warm-up" "rss_max - rss_warm <= 1024"

ms_frame=$(awk -v e="$elapsed" -v n="$captured" 'BEGIN { printf "%.2f", 1000 * e / n }')
report() {
  echo "Command: \`nice -n 10 $command_line\` on $(basename "$sequence") ($seq_frames frames at"
  echo "$(awk '/^fps:/ { print $2 }' "$sequence/sequence.yaml") fps, $(awk '/resolution:/ { print $2 $3; exit }' "$sequence/rig.yaml" | tr -d '[]' | tr ',' 'x') x 3 cameras), $passes passes, lockstep, the"
  echo "three-filter tracker (ca, cv, cp) with default settings; $(date -u +%Y-%m-%d), host preset, $revision."
  echo
  echo "| figure | measured |"
  echo "|---|---|"
  echo "| frames captured / tracked / sets dropped (tracker busy) | $captured / $tracked / $set_drops |"
  echo "| results published / dropped (output thread busy, pose ring full) | $published / $result_drops |"
  echo "| wall time | $elapsed s ($ms_frame ms per frame; latency p50 $p50 ms, p99 $p99 ms, max $lmax ms) |"
  echo "| heap allocations after init (Pipeline::start() returned to the end) | $heap |"
  echo "| resident memory, kB: first / after warm-up / last / max after warm-up ($samples samples, 0.5 s apart) | $rss_first / $rss_warm / $rss_last / $rss_max |"
  echo "| states of the $results results: tracking / degraded / lost | $tracking / $degraded / $lost |"
  echo "| covariance trace of the $valid valid poses, m^2: min / max | $tr_min / $tr_max |"
  echo "| ... in the first tenth of the results / in the last tenth | $first_range / $last_range |"
  echo "| datagrams sent = results + alerts + shutdown | $last_sequence = $published + $alerts + 1 |"
  echo "| alerts in the stream: tracking stalled / camera lost | $stalled_alerts / $camera_alerts |"
  echo "| receiver: accepted / sequence gaps / rejected | $accepted / $gaps / $rejected |"
  echo "| frames the stream skips (in frame order, none repeated) = dropped sets + results | $skipped = $set_drops + $result_drops |"
  echo "| frozen images, send failures | $frozen, $send_failures |"
  echo
  if [ ${#failures[@]} -eq 0 ]; then
    echo "Every check passed."
  else
    echo "Failed checks: $(IFS=';'; echo "${failures[*]}")."
  fi
}
report | tee "$work/report.md"

if [ "$write_doc" = 1 ]; then
  doc="$root/docs/reliability.md"
  grep -q '<!-- soak:begin -->' "$doc" || { echo "soak: $doc has no soak markers" >&2; exit 1; }
  awk -v report="$work/report.md" '
    /<!-- soak:begin -->/ { print; while ((getline line < report) > 0) print line; skip = 1; next }
    /<!-- soak:end -->/ { skip = 0 }
    !skip { print }' "$doc" > "$work/doc.md"
  cp "$work/doc.md" "$doc"
  echo "soak: figures written to docs/reliability.md"
fi
if [ ${#failures[@]} -gt 0 ]; then
  printf 'FAIL: %s\n' "${failures[@]}" >&2
  exit 1
fi
echo "PASS: soak"
