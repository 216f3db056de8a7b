# Sourced by the end-to-end tests of the evaluation tools, after `here` is set to their folder:
# a work folder removed on exit, a failure counter with fail(), and the tiny sequence of
# make_tiny_sequence.py in "$work/seq".
# Usage: . "$here/tiny_sequence_setup.sh" NAME   (the work folder is /tmp/NAME.XXXXXX)
work="$(mktemp -d "/tmp/$1.XXXXXX")"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

python3 "$here/make_tiny_sequence.py" "$work/seq" || { echo "FAIL: cannot write the sequence"; exit 1; }
