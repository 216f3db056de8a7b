#!/usr/bin/env bash
# End-to-end test of moccd-converge (CTest): on the tiny sequence of make_tiny_sequence.py, the
# table has one row per offset with every fit counted, --set reaches the fit, and a bad command
# line fails with status 2.
set -uo pipefail
converge_exe="$1"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/tiny_sequence_setup.sh" moccd-converge-test
"$converge_exe" --offsets-cm 0,2 --trials 3 --every 2 "$work/seq" > "$work/out.txt" 2> "$work/err.txt"
rc=$?
[ "$rc" -eq 0 ] || { fail "run exited with $rc"; cat "$work/out.txt" "$work/err.txt"; }
# Frames 0, 2 and 4 have ground truth (frame 3 has none): 3 fits at offset 0, 9 at 2 cm.
grep -Eq '^ 0\.0/0\.0 +3 ' "$work/out.txt" || { fail "offset 0 row with 3 fits"; cat "$work/out.txt"; }
grep -Eq '^ 2\.0/4\.0 +9 ' "$work/out.txt" || { fail "offset 2 row with 9 fits"; cat "$work/out.txt"; }
# One Gauss-Newton step instead of up to 20 leaves the 2 cm starts elsewhere: another table.
"$converge_exe" --offsets-cm 0,2 --trials 3 --every 2 --set tracker.moccd.max_iterations=1 \
  --set tracker.moccd.min_iterations=1 "$work/seq" > "$work/one.txt" 2> /dev/null || fail "--set run"
grep -Eq '^ 2\.0/4\.0 +9 ' "$work/one.txt" || { fail "--set run: offset 2 row with 9 fits"; cat "$work/one.txt"; }
cmp -s "$work/out.txt" "$work/one.txt" && fail "--set tracker.moccd.max_iterations=1 must change the fits"
"$converge_exe" --set tracker.moccd.bogus=1 "$work/seq" > /dev/null 2> "$work/err3.txt"
[ $? -eq 2 ] && grep -q "tracker.moccd.bogus: unknown key" "$work/err3.txt" || fail "a bad --set must fail naming the key"
"$converge_exe" --trials 0 "$work/seq" > /dev/null 2>&1
[ $? -eq 2 ] || fail "--trials 0 must fail with status 2"
"$converge_exe" "$work/nothing" > /dev/null 2> "$work/err2.txt"
[ $? -eq 1 ] && grep -q "nothing" "$work/err2.txt" || fail "a missing sequence must fail naming it"
[ "$failures" -eq 0 ] && echo "moccd-converge end to end: passed"
exit $((failures > 0))
