#!/usr/bin/env bash
# bench/wet/table2.sh as a user runs it, on a small sample: eight rows, each with a positive S_r and
# ratio (it once printed zeros when pendular-run's JSON changed shape), and the tally line.
# Usage: table2_script.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
out=$("$1/bench/wet/table2.sh" -b "$2" -n 100 -j 2 2>&1)
echo "$out"
rows=$(echo "$out" | awk '$2 ~ /kPa$/ && $3 > 0 && $5 > 0 { n++ } END { print n + 0 }')
[[ $rows == 8 ]] || { echo "FAIL: $rows of 8 rows with a positive S_r and ratio" >&2; exit 1; }
echo "$out" | grep -q '^cells within +-15 % of the paper: [0-8] of 8; wall time' ||
  { echo "FAIL: no tally line" >&2; exit 1; }
echo "ok: 8 rows"
