#!/usr/bin/env bash
# Regenerates the fault-injection table of docs/reliability.md from a run of the fault tests:
# builds the host preset's reliability tests, runs the Faults* groups with
# MOCCD_RELIABILITY_TABLE set (each test records its measured outcome; the binary writes the table
# at exit) and replaces the lines between the table markers of docs/reliability.md.
# Usage: scripts/reliability-table.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset host > /dev/null
cmake --build --preset host -j 2 --target moccd_test_reliability
table=$(mktemp)
trap 'rm -f "$table"' EXIT
MOCCD_RELIABILITY_TABLE="$table" build/host/tests/moccd_test_reliability -g Faults
python3 - "$table" docs/reliability.md <<'PY'
import sys
table = open(sys.argv[1]).read()
doc_path = sys.argv[2]
doc = open(doc_path).read()
begin, end = "<!-- fault-table:begin -->\n", "<!-- fault-table:end -->"
a, b = doc.index(begin) + len(begin), doc.index(end)
open(doc_path, "w").write(doc[:a] + table + doc[b:])
PY
echo "docs/reliability.md: fault table updated"
