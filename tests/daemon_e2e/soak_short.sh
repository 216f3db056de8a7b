#!/usr/bin/env bash
# A short soak (scripts/soak.sh, checks only): 2,000 frames of the end-to-end test's band sequence
# looped through the soak build of the daemon, against the receiver. Host preset only.
# Usage: soak_short.sh MOCCD_TRACKD_SOAK MOCCD_RECV
set -euo pipefail
trackd="$1"
recv="$2"
source "$(dirname "$0")/common.sh"
begin_test
make_sequence "$work/seq" 40
bash "$(dirname "$0")/../../scripts/soak.sh" --frames 2000 --sequence "$work/seq" \
  --trackd "$trackd" --recv "$recv" --no-doc
