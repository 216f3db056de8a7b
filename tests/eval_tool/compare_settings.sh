#!/usr/bin/env bash
# Test of scripts/compare-settings.sh (CTest): on a suite of two copies of the tiny sequence, a
# candidate equal to the defaults compares as no difference, a second candidate reuses the
# defaults' run and its own report holds its options, a stale baseline or one of another binary
# is run again, and bad usage or a failing run ends with the status and a message that say so.
set -uo pipefail
export MOCCD_EVAL="$1"
here="$(cd "$(dirname "$0")" && pwd)"
script="$here/../../scripts/compare-settings.sh"
. "$here/tiny_sequence_setup.sh" compare-settings-test
mkdir -p "$work/suite"
cp -r "$work/seq" "$work/suite/a"
cp -r "$work/seq" "$work/suite/b"
sed -i 's/^name: .*/name: tiny_lateral_again/' "$work/suite/b/sequence.yaml"  # compare-runs pairs by name
cmp="$work/cmp"

# 1. The defaults against themselves: zero difference, every file written.
"$script" --suite "$work/suite/" --out "$cmp" --name null -- --threads 1 > "$work/null.txt" 2>&1 ||
  { fail "null candidate"; cat "$work/null.txt"; }
for f in defaults-suite.json defaults-suite.csv defaults-suite.txt null-suite.json null-suite.csv null-suite.txt \
         null-suite.compare.txt; do
  [ -s "$cmp/$f" ] || fail "$f not written"
done
grep -q "recognition 0.0 points \[0.0, 0.0\] (no difference shown)" "$work/null.txt" ||
  fail "the defaults against themselves: no difference"
grep -q "badvalid frames: .*, +0 \[+0, +0\]" "$work/null.txt" || fail "the traces compared too"

# 2. Another candidate: the baseline reused, the candidate's options in its report, its rate printed.
"$script" --suite "$work/suite" --out "$cmp" --name cv -- --filters cv --threads 1 > "$work/cv.txt" 2>&1 ||
  { fail "cv candidate"; cat "$work/cv.txt"; }
grep -q "defaults-suite: reused" "$work/cv.txt" || fail "the defaults' run not reused"
python3 - "$cmp/cv-suite.json" "$cmp/defaults-suite.json" "$work/cv.txt" <<'PY' || fail "the cv report"
import json, sys
cv, base, text = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), open(sys.argv[3]).read()
assert cv["filters"] == ["cv"], cv["filters"]
assert base["filters"] == ["ca", "cv", "cp"], base["filters"]
assert "recognition %.1f %% [" % (100 * cv["recognition_rate"]) in text, "the candidate's rate printed"
PY

# 3. A baseline older than the binary is run again.
touch -d "2000-01-01" "$cmp/defaults-suite.json"
"$script" --suite "$work/suite" --out "$cmp" --name cv -- --filters cv --threads 1 > "$work/stale.txt" 2>&1 ||
  fail "stale baseline"
! grep -q "reused" "$work/stale.txt" || fail "a stale baseline reused"
[ "$cmp/defaults-suite.json" -nt "$MOCCD_EVAL" ] || fail "the baseline not written again"

# 4. A baseline made by another binary is run again, even when it is newer than this one.
cp -p "$MOCCD_EVAL" "$work/other-eval"  # -p: the copy keeps the original's age
MOCCD_EVAL="$work/other-eval" "$script" --suite "$work/suite" --out "$cmp" --name cv -- --filters cv --threads 1 \
  > "$work/other.txt" 2>&1 || fail "another binary"
! grep -q "reused" "$work/other.txt" || fail "a baseline of another binary reused"
grep -qx "$work/other-eval" "$cmp/defaults-suite.eval" || fail "the baseline's binary not recorded"

# 5. Bad usage: status 2; a failing run: status 1 with moccd-eval's reason.
expect() {  # expect STATUS TEXT args...
  local status="$1" text="$2"
  shift 2
  "$script" "$@" > "$work/e.out" 2>&1
  local code=$?
  [ "$code" -eq "$status" ] || fail "'$*' exited with $code, not $status"
  grep -qF -- "$text" "$work/e.out" || { fail "'$*': output lacks '$text'"; cat "$work/e.out"; }
}
mkdir -p "$work/empty"
expect 2 "$work/empty: no sequence folders" --suite "$work/empty" --out "$cmp"
mkdir -p "$work/other/suite"
cp -r "$work/seq" "$work/other/suite/a"
expect 2 "two suites named suite" --suite "$work/suite" --suite "$work/other/suite"
expect 2 "unknown option --filters (moccd-eval's options go after --)" --suite "$work/suite" --filters cv
expect 2 "--name needs letters" --suite "$work/suite" --name "a/b"
expect 2 "--name defaults is the baseline's name" --suite "$work/suite" --name defaults
expect 1 "moccd-eval failed on $work/suite" --suite "$work/suite" --out "$cmp" --name bad -- --filters xx
grep -q "filters" "$work/e.out" || fail "moccd-eval's own message about --filters not shown"
"$script" --help > "$work/help.txt" && grep -q "Ranking changes" "$work/help.txt" || fail "--help"

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "compare-settings: ok"
