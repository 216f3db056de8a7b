#!/usr/bin/env bash
# End-to-end test of moccd-eval (CTest): a tiny sequence written here, one run with every output,
# the JSON report checked for its keys and their meaning, and the error cases (bad options, a
# missing or unreadable sequence) checked for their exit status and a message naming the path.
set -uo pipefail
eval_exe="$1"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/tiny_sequence_setup.sh" moccd-eval-test

# 1. A full run; a trailing '/' on the path is allowed.
"$eval_exe" "$work/seq/" --filters cv,ca --threads 1 --json "$work/r.json" --plot "$work/r.svg" \
  --overlay "$work/ov" --overlay-every 2 --trace "$work/t.csv" --bank-trace "$work/b.csv" \
  > "$work/out.txt" 2> "$work/err.txt"
rc=$?
[ "$rc" -eq 0 ] || { fail "run exited with $rc"; cat "$work/out.txt" "$work/err.txt"; }
grep -q "recognition rate" "$work/out.txt" || fail "no recognition rate in the table"
grep -q "tiny_lateral" "$work/out.txt" || fail "no sequence row in the table"
python3 - "$work/r.json" <<'PY' || fail "JSON report"
import json, sys
r = json.load(open(sys.argv[1]))
def need(cond, what):
    if not cond:
        print("JSON:", what); sys.exit(1)
for k in ("recognition_rate", "buckets", "sequences", "ms_per_frame", "method", "filters",
          "cameras", "threads"):
    need(k in r, "missing key " + k)
need(0.0 <= r["recognition_rate"] <= 1.0, "recognition_rate outside 0..1")
need(r["method"] == "moccd", "method")
need(r["filters"] == ["cv", "ca"], "filters in the order given")
need(r["cameras"] == [0, 1, 2], "cameras default to all")
need(r["threads"] == 1, "threads")
need(r["ms_per_frame"] > 0, "ms_per_frame")
for p in ("p1", "p2", "p3"):
    need(len(r["buckets"][p]) == 5 and sum(r["buckets"][p]) == 1, "buckets of " + p)
s = r["sequences"]
need(len(s) == 1, "one sequence")
s = s[0]
need(s["name"] == "tiny_lateral" and s["frames"] == 6, "name, frames")
need(s["scored_frames"] == 5, "frame 3 has no ground truth: 5 scored frames")
need(isinstance(s["lost_frames"], int) and 0 <= s["lost_frames"] <= 6, "lost_frames")
need(all(s["mean_error_m"][p] >= 0 for p in ("p1", "p2", "p3")), "mean_error_m")
insufficient = sum(r["buckets"][p][4] for p in ("p1", "p2", "p3"))
need(abs(r["recognition_rate"] - (3 - insufficient) / 3.0) < 1e-9, "rate matches the buckets")
need(s["screened_out"] == {"skewed": 0, "frozen": 0, "unstructured": 0}, "the camera screen keeps every image")
PY
python3 - "$work/t.csv" <<'PY' || fail "trace CSV"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 6, "one trace row per frame"
assert [int(r["frame"]) for r in rows] == list(range(6)), "frames in order"
assert rows[3]["error_p1_m"] == "", "frame 3 has no ground truth: no error"
assert all(float(r["error_p2_m"]) >= 0 for r in rows if r["error_p2_m"]), "errors"
assert all(r["state"] in ("tracking", "degraded", "lost") for r in rows), "states"
assert all((r["state"] == "lost") == (r["pose_valid"] == "0") for r in rows), "lost means no pose"
import math
for r in rows:  # the estimate: the forearm between p1 and p2 has the sequence's length
    p1 = [float(r[k]) for k in ("p1_x", "p1_y", "p1_z")]
    p2 = [float(r[k]) for k in ("p2_x", "p2_y", "p2_z")]
    assert abs(math.dist(p1, p2) - 0.27) < 1e-3, "forearm length of the estimate"
    assert 0 < float(r["r1"]) < 0.2 and 0 < float(r["r4"]) < 0.2, "radii of the estimate"
    for k in ("sigma_p1_m", "sigma_p2_m", "sigma_p3_m"):  # the published covariance's spread
        assert 0 < float(r[k]) < 1, k
PY
python3 - "$work/t.csv" "$work/b.csv" <<'PY' || fail "bank trace CSV"
import csv, sys
frames = list(csv.DictReader(open(sys.argv[1])))
bank = list(csv.DictReader(open(sys.argv[2])))
assert len(bank) == 2 * len(frames), "one bank row per frame and filter"
assert [r["model"] for r in bank[:2]] == ["cv", "ca"], "the bank in the order given"
for f in frames:
    rows = [b for b in bank if b["frame"] == f["frame"]]
    won = [b for b in rows if b["won"] == "1"]
    assert len(won) == (1 if f["winner_model"] else 0), "the trace's winner is the one that won"
    for b in won:
        assert b["model"] == f["winner_model"], "the winner's model"
        assert abs(float(b["confirmation"]) - float(f["confirmation"])) < 1e-3, "its confirmation"
        if f["error_p1_m"]:  # the reported estimate is the winner's fit, valid or not
            for p in ("p1", "p2", "p3"):
                assert abs(float(b["fit_error_%s_m" % p]) - float(f["error_%s_m" % p])) < 2e-4, "fit error"
    if f["frame"] == "0":  # the first frame starts every instance at the coarse pose
        assert len({b["start_error_p1_m"] for b in rows}) == 1, "one start at frame 0"
    if not f["error_p1_m"]:
        assert all(b["start_error_p1_m"] == "" for b in rows), "no truth: no error"
PY
grep -q "<svg" "$work/r.svg" || fail "no SVG histogram"
[ -f "$work/ov/tiny_lateral/cam0_000000.png" ] || fail "no overlay of frame 0"
[ -f "$work/ov/tiny_lateral/cam2_000004.png" ] || fail "no overlay of frame 4 camera 2"
[ ! -e "$work/ov/tiny_lateral/cam0_000001.png" ] || fail "overlay of frame 1 with --overlay-every 2"

# 2. Two cameras and a PNG plot.
"$eval_exe" "$work/seq" --cameras 0,1 --threads 1 --json "$work/c.json" --plot "$work/c.png" \
  > /dev/null 2>&1 || fail "two-camera run"
python3 -c "import json,sys; r=json.load(open(sys.argv[1])); sys.exit(r['cameras'] != [0, 1])" \
  "$work/c.json" || fail "cameras 0,1 in the JSON"
head -c 8 "$work/c.png" | od -An -c | grep -q "P   N   G" || fail "--plot .png is not a PNG"

# 3. The daemon's camera screen: camera 1 stamped 30 ms late in frames 2 and 4 (beyond 20 ms, half
# the 25 fps interval) is left out there; 15 ms late in frame 1 is within and kept.
cp -r "$work/seq" "$work/skewed"
python3 - "$work/skewed/timestamps.csv" <<'PY'
import sys
late = {(1, 1): 15000000, (2, 1): 30000000, (4, 1): 30000000}
with open(sys.argv[1], "w") as f:
    f.write("frame,camera,t_ns\n")
    for frame in range(6):
        for camera in range(3):
            f.write("%d,%d,%d\n" % (frame, camera, frame * 40000000 + late.get((frame, camera), 0)))
PY
"$eval_exe" "$work/skewed" --threads 1 --json "$work/s.json" > "$work/s.txt" 2>&1 || fail "skewed run"
python3 -c "import json,sys; r=json.load(open(sys.argv[1])); sys.exit(r['sequences'][0]['screened_out'] != {'skewed': 2, 'frozen': 0, 'unstructured': 0})" \
  "$work/s.json" || fail "the screen leaves out camera 1 of frames 2 and 4"
grep -q "camera screen left out 2 images: 2 stamped apart" "$work/s.txt" || fail "no screen line in the table"

# 4. Tracker settings: --set reaches the tracker (the trace's iterations column, which the run of
# part 1 shows above the limit set here), --config reads the daemon's own file, --filters and
# --cameras win over its tracker.filters and tracker.camera_mask, and the JSON records the values.
python3 -c "import csv,sys; sys.exit(max(int(r['iterations']) for r in csv.DictReader(open(sys.argv[1]))) <= 2)" \
  "$work/t.csv" || fail "the default run must take more than 2 iterations somewhere (else part 4 proves nothing)"
"$eval_exe" "$work/seq" --filters cv,ca --threads 1 --set tracker.moccd.max_iterations=2 \
  --set tracker.moccd.min_iterations=1 --json "$work/k.json" --trace "$work/k.csv" > "$work/k.txt" 2>&1 ||
  { fail "--set run"; cat "$work/k.txt"; }
python3 - "$work/k.json" "$work/k.csv" <<'PY' || fail "--set max_iterations=2 in the trace and the JSON"
import csv, json, sys
r = json.load(open(sys.argv[1]))
iterations = [int(row["iterations"]) for row in csv.DictReader(open(sys.argv[2]))]
assert len(iterations) == 6 and max(iterations) == 2, iterations
assert r["tracker_settings"] == {"tracker.filters": "[cv, ca]", "tracker.moccd.min_iterations": 1,
                                 "tracker.moccd.max_iterations": 2}, r["tracker_settings"]
assert r["filters"] == ["cv", "ca"] and r["method"] == "moccd", "existing keys kept"
c = r["tracker_config"]  # every setting the tracker ran with
assert c["tracker.moccd.max_iterations"] == 2 and c["tracker.moccd.samples_per_camera"] >= 4, c
assert len(c) == 48 and all(k in c for k in r["tracker_settings"]), sorted(c)
assert c["tracker.moccd.hand_outline"] == "paper", c
PY
grep -q "^tracker settings: tracker.filters=\[cv, ca\] tracker.moccd.min_iterations=1 tracker.moccd.max_iterations=2" \
  "$work/k.txt" || fail "the table's first line names the settings"
example="$here/../../config/moccd-trackd.example.yaml"
"$eval_exe" "$work/seq" --threads 1 --config "$example" --set tracker.moccd.samples_per_camera=24 \
  --json "$work/x.json" > /dev/null 2>&1 || fail "--config with the daemon's example file"
python3 - "$work/x.json" <<'PY' || fail "--config example: the JSON"
import json, sys
r = json.load(open(sys.argv[1]))
s = r["tracker_settings"]
assert s["tracker.moccd.samples_per_camera"] == 24 and s["tracker.moccd.max_iterations"] == 20, s
assert s["tracker.camera_mask"] == 7 and s["tracker.filters"] == "[ca, cv, cp]", s
assert r["filters"] == ["ca", "cv", "cp"] and r["cameras"] == [0, 1, 2], (r["filters"], r["cameras"])
PY
printf 'tracker:\n  filters: [cv]\n  camera_mask: 3\n' > "$work/mask.yaml"
"$eval_exe" "$work/seq" --threads 1 --config "$work/mask.yaml" --json "$work/m.json" > /dev/null 2>&1 ||
  fail "--config camera_mask 3"
python3 -c "import json,sys; r=json.load(open(sys.argv[1])); sys.exit((r['cameras'], r['filters']) != ([0, 1], ['cv']))" \
  "$work/m.json" || fail "tracker.camera_mask 3 and tracker.filters [cv] of the file are used"
"$eval_exe" "$work/seq" --threads 1 --config "$work/mask.yaml" --cameras 0,2 --filters ca \
  --json "$work/w.json" > /dev/null 2>&1 || fail "--config with --cameras and --filters"
python3 -c "import json,sys; r=json.load(open(sys.argv[1])); s=r['tracker_settings']; sys.exit((r['cameras'], r['filters'], s['tracker.camera_mask'], s['tracker.filters']) != ([0, 2], ['ca'], 5, '[ca]'))" \
  "$work/w.json" || fail "--cameras and --filters win over the file"

# 5. Errors: non-zero exit, and the reason names what is wrong.
expect_error() {  # expected-text args...
  local expected="$1"; shift
  "$eval_exe" "$@" > "$work/e.out" 2> "$work/e.err"
  local code=$?
  [ "$code" -ne 0 ] || fail "'$*' exited with 0"
  grep -qF -- "$expected" "$work/e.err" || { fail "'$*': message lacks '$expected'"; cat "$work/e.err"; }
}
expect_error "$work/nowhere" "$work/nowhere"
expect_error "$work/nowhere" "$work/seq" "$work/nowhere/"
mkdir -p "$work/empty"
expect_error "$work/empty" "$work/empty"
expect_error "--bogus" --bogus "$work/seq"
expect_error "'cx'" --filters cv,cx "$work/seq"
expect_error "--bank-trace needs --method moccd" --method ac --bank-trace "$work/x.csv" "$work/seq"
expect_error "twice" --filters cv,cv "$work/seq"
expect_error "--cameras 0,7" --cameras 0,7 "$work/seq"
expect_error "--threads" --threads 0 "$work/seq"
expect_error "--method" --method kalman "$work/seq"
expect_error "SEQUENCE_DIR" --json "$work/x.json"
expect_error "tracker.moccd.gamma9: unknown key" --set tracker.moccd.gamma9=1 "$work/seq"
expect_error "tracker.moccd.max_iterations: must be in [1, 1000]" --set tracker.moccd.max_iterations=0 "$work/seq"
expect_error "not KEY=VALUE" --set max_iterations "$work/seq"
expect_error "min_iterations: must not exceed max_iterations" --set tracker.moccd.max_iterations=2 "$work/seq"
expect_error "$work/none.yaml" --config "$work/none.yaml" "$work/seq"
printf 'tracker:\n  moccd:\n    max_iteration: 5\n' > "$work/typo.yaml"
expect_error "config $work/typo.yaml: tracker.moccd.max_iteration: unknown key" --config "$work/typo.yaml" "$work/seq"
expect_error "not for --method pf" --method pf --set tracker.coast_frames=1 "$work/seq"
cp -r "$work/seq" "$work/broken" && rm "$work/broken/cam1/000002.pgm"
expect_error "$work/broken/cam1/000002.pgm" --threads 1 "$work/broken"
"$eval_exe" --help | grep -q -- "--filters" || fail "--help"
"$eval_exe" --help | grep -q -- "--set KEY=VALUE" || fail "--help names --set"

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "moccd-eval end to end: ok"
