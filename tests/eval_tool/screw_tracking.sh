#!/usr/bin/env bash
# The whole loop on a rendered benchmark sequence (issue 6): the screw-tightening motion, tracked
# through its reversals by the three-filter bank with the default settings. Renders the standard
# suite's s03_screw_outstretched (bare forearm, clutter behind; all 120 frames, because the
# renderer draws motion and scene for the sequence's length, so a shorter one would be another
# sequence), tracks it with moccd-eval, and checks the trace against the ground truth.
#
# Limits, with what the suite's run measured on it (moccd-eval --trace; the means are those of
# docs/results.md): no frame lost (0 of 120); the wrist within 8 cm in every frame (at most
# 3.8 cm); the mean error good, under 6 cm, for elbow and wrist (3.7 and 2.7 cm). The fingertip
# is printed, not checked: its error is the hand's tilt in depth, which the images barely fix
# (5.7 cm here; 8.7 cm with the wider prior of before ec4b4ee); on another scene of the same
# motion (the one a clang-built renderer drew before its random draws were ordered,
# docs/reliability.md, "Determinism"; measured with that wider prior) elbow and wrist were 4.3 and
# 2.8 cm off, no frame lost, the wrist at most 4.2 cm, the fingertip 15.5 cm. s01_screw_fist, the striped
# sleeve, is not tracked by the MOCCD's side model at all (docs/results-why.md, issue 7).
# With SPEED (moccd-render --speed) the same sequence plays that many times as fast, twice the
# reversals or more, under the same limits: at 2 a person's quick strokes, what the filters and the
# prior are sized for (docs/moccd.md, "Faster motions"); measured at 2: no frame lost, the wrist at
# most 4.8 cm, elbow and wrist 3.9 and 2.7 cm, the fingertip 5.6 cm (at 3: 5.2, 4.0, 2.8, 7.2 cm).
# Usage: screw_tracking.sh MOCCD_RENDER MOCCD_EVAL [SPEED]
set -uo pipefail
render_exe="$1"
eval_exe="$2"
speed="${3:-1}"
frames=120
work="$(mktemp -d /tmp/moccd-screw-tracking.XXXXXX)"
trap 'rm -rf "$work"' EXIT

"$render_exe" --out "$work/s03" --suite standard --sequence s03_screw_outstretched \
  --frames "$frames" --speed "$speed" --no-contact-sheet > "$work/render.txt" 2>&1 ||
  { echo "FAIL: rendering"; cat "$work/render.txt"; exit 1; }
"$eval_exe" --threads 1 --json "$work/r.json" --trace "$work/t.csv" "$work/s03" > "$work/eval.txt" 2>&1 ||
  { echo "FAIL: moccd-eval"; cat "$work/eval.txt"; exit 1; }
cat "$work/eval.txt"

python3 - "$work/s03" "$work/t.csv" "$work/r.json" "$frames" "$speed" <<'PY'
import csv, json, math, re, sys
truth = list(csv.DictReader(open(sys.argv[1] + "/groundtruth.csv")))
fps = float(re.search(r"^fps: *([0-9.]+)", open(sys.argv[1] + "/sequence.yaml").read(), re.M).group(1))
trace = list(csv.DictReader(open(sys.argv[2])))
report = json.load(open(sys.argv[3]))
frames = int(sys.argv[4])
speed = float(sys.argv[5])
failures = []
def need(cond, what):
    if not cond:
        failures.append(what)

need(len(trace) == frames and len(truth) == frames, "one trace row and one truth row a frame")
filters = report["filters"]
need(sorted(filters) == ["ca", "cp", "cv"], "the default bank of three filters, not %s" % filters)

# The motion reverses: the screw strokes swing the forearm's azimuth one way, pause, and swing it
# back. Count the sign changes of its rate over the strokes (rates above 0.1 rad/s; a stroke peaks
# at about 0.5).
def azimuth(row):
    return math.atan2(float(row["p2_y"]) - float(row["p1_y"]), float(row["p2_x"]) - float(row["p1_x"]))
reversals = 0
last_sign = 0
for a, b in zip(truth, truth[1:]):
    rate = (azimuth(b) - azimuth(a)) * fps
    if abs(rate) < 0.1:
        continue
    sign = 1 if rate > 0 else -1
    if last_sign and sign != last_sign:
        reversals += 1
    last_sign = sign
need(reversals >= 6 * speed, "the rendered motion reverses at least %d times (it did %d times)" % (6 * speed, reversals))

lost = [int(r["frame"]) for r in trace if r["state"] == "lost"]
need(not lost, "no frame lost (lost: %s)" % lost)
need(all(r["pose_valid"] == "1" for r in trace), "every pose valid")
worst_wrist = max(float(r["error_p2_m"]) for r in trace)
need(worst_wrist < 0.08, "the wrist within 8 cm in every frame (worst %.3f m)" % worst_wrist)
mean = report["sequences"][0]["mean_error_m"]
need(mean["p1"] < 0.06, "elbow good: mean %.3f m" % mean["p1"])
need(mean["p2"] < 0.06, "wrist good: mean %.3f m" % mean["p2"])

print("reversals %d, lost %d of %d, worst wrist %.3f m, mean p1 %.3f p2 %.3f p3 %.3f m" %
      (reversals, len(lost), len(trace), worst_wrist, mean["p1"], mean["p2"], mean["p3"]))
for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
PY
status=$?
[ "$status" -eq 0 ] && echo "screw tracking: ok"
exit "$status"
