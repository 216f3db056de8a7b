#!/usr/bin/env bash
# Test of scripts/compare-runs.py (CTest): on reports written here, whose differences and intervals
# are known, the figures it prints; on two real moccd-eval runs of the tiny sequence, that it
# reads the tool's JSON and trace; and that bad input ends with status 2 and a message naming it.
set -uo pipefail
eval_exe="$1"
here="$(cd "$(dirname "$0")" && pwd)"
compare="$here/../../scripts/compare-runs.py"
. "$here/tiny_sequence_setup.sh" compare-runs-test

# Ten sequences, all pairs sufficient in A. B: the same. C: p3 insufficient everywhere. D: one
# sequence (q07) insufficient on all three points. The traces: 4 scored frames a sequence.
python3 - "$work" <<'PY'
import json, os, sys
work = sys.argv[1]
names = ["q%02d" % i for i in range(1, 11)]

def report(path, buckets, rate=None):
    seqs = [{"name": n, "frames": 4, "scored_frames": 4, "lost_frames": 1, "error": None,
             "mean_error_m": {"p1": 0.05, "p2": 0.05, "p3": 0.05}, "buckets": buckets(n)} for n in names]
    good = sum(b != "insufficient" for s in seqs for b in s["buckets"].values())
    json.dump({"recognition_rate": good / 30.0 if rate is None else rate, "filters": ["ca", "cv", "cp"],
               "cameras": [0, 1, 2], "tracker_settings": {}, "sequences": seqs}, open(path, "w"))

good = lambda n: {"p1": "good", "p2": "very good", "p3": "sufficient"}
report(work + "/a.json", good)
report(work + "/b.json", good)
report(work + "/c.json", lambda n: dict(good(n), p3="insufficient"))
report(work + "/d.json", lambda n: dict.fromkeys(("p1", "p2", "p3"), "insufficient") if n == "q07" else good(n))
report(work + "/badrate.json", good, rate=0.5)
report(work + "/nine.json", good)
r = json.load(open(work + "/nine.json")); r["sequences"].pop(); json.dump(r, open(work + "/nine.json", "w"))

def trace(path, worst_of, valid_of):
    with open(path, "w") as f:
        f.write("sequence,frame,state,pose_valid,error_p1_m,error_p2_m,error_p3_m\n")
        for n in names:
            for frame in range(4):
                w = worst_of(n, frame)
                valid = valid_of(n, frame)
                f.write("%s,%d,%s,%d,0.01,0.02,%.4f\n" % (n, frame, "tracking" if valid else "lost", valid, w))
# A: per sequence worst 0.03, 0.09, 0.15, 0.15 m, valid in frames 0..2: fr6 10, fr12 20,
# badvalid 10 (frame 2), goodvalid 20. C: frame 2 also within 12 cm in q01..q05: badvalid 5.
trace(work + "/a.csv", lambda n, f: (0.03, 0.09, 0.15, 0.15)[f], lambda n, f: f < 3)
trace(work + "/c.csv", lambda n, f: 0.10 if f == 2 and n <= "q05" else (0.03, 0.09, 0.15, 0.15)[f],
      lambda n, f: f < 3)
PY

run() {  # run OUT args...: compare-runs.py, output in $work/OUT
  local out="$1"; shift
  python3 "$compare" "$@" > "$work/$out" 2> "$work/$out.err"
}

# 1. Known figures.
run same.txt --no-trace "$work/a.json" "$work/b.json" || fail "A against an identical B"
grep -q "^10 sequences, 30 pairs" "$work/same.txt" || fail "sequence and pair count"
grep -q "recognition 100.0 % \[100.0, 100.0\] (30 of 30 pairs)" "$work/same.txt" || fail "A's rate"
grep -q "recognition 0.0 points \[0.0, 0.0\] (no difference shown)" "$work/same.txt" || fail "identical runs: zero"
grep -q "sign test p = 1.000" "$work/same.txt" || fail "identical runs: sign test"
run worse.txt "$work/a.json" "$work/c.json" "$work/d.json" || fail "A against C and D"
grep -q "recognition -33.3 points \[-33.3, -33.3\] (worse)" "$work/worse.txt" ||
  fail "p3 lost everywhere: -33.3 points on every resample"
grep -q "p3: 100.0 % -> 0.0 %, -100.0 points" "$work/worse.txt" || fail "C's p3"
grep -q "sequences: 0 gained, 10 lost (sign test p = 0.002)" "$work/worse.txt" || fail "C's sign test (2/1024)"
grep -q "recognition -10.0 points \[-30.0, 0.0\] (no difference shown)" "$work/worse.txt" ||
  fail "one sequence lost: -10 points, an interval reaching 0"
grep -q "q07: p1 good -> insufficient !, p2 very good -> insufficient !, p3 sufficient -> insufficient !" \
  "$work/worse.txt" || fail "D's changed sequence"
grep -q "sequences with a pair across 12 cm (!): 10" "$work/worse.txt" || fail "C changes every sequence"
grep -q "frames within 6 cm: 0.250 -> 0.250, +0.000 \[+0.000, +0.000\]" "$work/worse.txt" || fail "C's trace: fr6"
grep -q "frames within 12 cm: 0.500 -> 0.625, +0.125" "$work/worse.txt" || fail "C's trace: fr12"
grep -q "badvalid frames: 10 -> 5, -5 " "$work/worse.txt" || fail "C's trace: badvalid"
grep -q "goodvalid frames: 20 -> 25, +5 " "$work/worse.txt" || fail "C's trace: goodvalid"
grep -q "| $work/c.json | 66.7 % | -33.3 \[-33.3, -33.3\] | 0 / 10 (0.002) |" "$work/worse.txt" || fail "summary row of C"
! grep -q "badvalid change" "$work/worse.txt" || fail "D has no trace: no trace columns in the summary"
run worse2.txt "$work/a.json" "$work/c.json" "$work/d.json"
cmp -s "$work/worse.txt" "$work/worse2.txt" || fail "two runs print different figures (the seed is fixed)"
run alone.txt "$work/d.json" || fail "one report alone"
grep -q "recognition 90.0 % \[70.0, 100.0\] (27 of 30 pairs)" "$work/alone.txt" || fail "one report: its rate and interval"
! grep -q "^|" "$work/alone.txt" || fail "one report: no comparison table"
run seed.txt --seed 7 --resamples 500 "$work/a.json" "$work/d.json" || fail "--seed --resamples"
grep -q "500 paired bootstrap resamples of the sequences (seed 7)" "$work/seed.txt" || fail "seed and resamples named"

# 2. Real moccd-eval reports: the tool's JSON and trace read, its rate reproduced.
"$eval_exe" "$work/seq" --threads 1 --json "$work/e1.json" --trace "$work/e1.csv" > /dev/null 2>&1 || fail "moccd-eval run 1"
"$eval_exe" "$work/seq" --threads 1 --filters cv --json "$work/e2.json" --trace "$work/e2.csv" > /dev/null 2>&1 ||
  fail "moccd-eval run 2"
run real.txt "$work/e1.json" "$work/e2.json" || { fail "real reports"; cat "$work/real.txt.err"; }
python3 - "$work/e1.json" "$work/e2.json" "$work/real.txt" <<'PY' || fail "real reports: the printed rates"
import json, sys
text = open(sys.argv[3]).read()
for path in sys.argv[1:3]:
    r = json.load(open(path))
    assert "%s: recognition %.1f %% [" % (path, 100 * r["recognition_rate"]) in text, path
assert "trace %s: 5 scored frames" % sys.argv[1].replace(".json", ".csv") in text, "frame 3 has no ground truth"
assert "filters cv;" in text, "B's settings named"
PY

# 3. Bad input.
expect_error() {  # expected-text args...
  local expected="$1"; shift
  python3 "$compare" "$@" > "$work/e.out" 2> "$work/e.err"
  local code=$?
  [ "$code" -eq 2 ] || fail "'$*' exited with $code, not 2"
  grep -qF -- "$expected" "$work/e.err" || { fail "'$*': message lacks '$expected'"; cat "$work/e.err"; }
}
expect_error "need a report"
expect_error "$work/none.json: cannot read" "$work/a.json" "$work/none.json"
echo '{"sequences": [' > "$work/cut.json"
expect_error "$work/cut.json: not JSON" "$work/a.json" "$work/cut.json"
echo '{"rate": 1}' > "$work/other.json"
expect_error "$work/other.json: not a moccd-eval --json report" "$work/a.json" "$work/other.json"
expect_error "not on the same sequences (only in the first: q10" "$work/a.json" "$work/nine.json"
expect_error "$work/badrate.json: recognition_rate 0.5000 does not match" "$work/a.json" "$work/badrate.json"
head -n 20 "$work/a.csv" > "$work/b.csv"
expect_error "$work/b.csv: no rows for q06" "$work/a.json" "$work/b.json"
echo "frame,x" > "$work/b.csv"
expect_error "$work/b.csv: not a moccd-eval --trace file" "$work/a.json" "$work/b.json"
rm "$work/b.csv"
expect_error "unknown option --bogus" --bogus "$work/a.json" "$work/b.json"
expect_error "--resamples: 'many' is not a whole number" --resamples many "$work/a.json" "$work/b.json"
python3 "$compare" --help > "$work/help.txt" && grep -q "paired bootstrap" "$work/help.txt" || fail "--help"

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "compare-runs: ok"
