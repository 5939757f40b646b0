#!/usr/bin/env bash
# The paper's Table 2: the degree of saturation at the start of the triaxial loading (sigma3 =
# 20 kPa, menisci at contacts only) for theta = 0, 20, 40, 60 deg at 20 kPa and 300 kPa suction,
# ours beside the paper's. Each case runs `pendular-run triaxial` to the smallest axial strain
# (0.1 %): preparation (isotropic compaction at 20 kPa, the sample preset -p, default paper, or a
# compaction friction -f; docs/calibration.md; menisci formed
# before loading, or during the compaction with -w during_compaction) and the first records,
# whose JSON "saturation" is S_r at the start of loading. With wetting before_loading the eight
# share one dry prepared sample: the first case prepares it into a --sample-cache, the other seven
# start from it (bit-identical to preparing anew: docs/reproduction.md, "Prepared samples").
#
# Usage: bench/wet/table2.sh [-b BUILD_DIR] [-n PARTICLES] [-p paper|dense|loose | -f COMPACTION_FRICTION_DEG]
#                            [-s SEED] [-j JOBS] [-w before_loading|during_compaction]
set -euo pipefail
build=build; n=2000; prep=(--preparation paper); what="preparation paper"; seed=1; jobs=1; wetting=before_loading
while getopts "b:n:p:f:s:j:w:" o; do
  case $o in b) build=$OPTARG ;; n) n=$OPTARG ;; s) seed=$OPTARG ;; j) jobs=$OPTARG ;;
    p) prep=(--preparation "$OPTARG"); what="preparation $OPTARG" ;;
    f) prep=(--compaction-friction "$OPTARG"); what="compaction friction $OPTARG deg" ;;
    w) wetting=$OPTARG ;;
    *) echo "usage: $0 [-b BUILD_DIR] [-n PARTICLES] [-p PRESET | -f COMPACTION_FRICTION_DEG] [-s SEED] [-j JOBS] [-w WETTING]" >&2
       exit 2 ;; esac
done
run=$build/bin/pendular-run
[[ -x $run ]] || { echo "table2: $run not found: build first (./deploy/build.sh)" >&2; exit 2; }
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
# theta suction paper_Sr_percent (Duriez & Wan, Table 2)
cases=("0 20kPa 3.76" "20 20kPa 3.03" "40 20kPa 1.59" "60 20kPa 0.44"
       "0 300kPa 0.046" "20 300kPa 0.040" "40 300kPa 0.025" "60 300kPa 0.009")
echo "table2: $n particles, seed $seed, $what, sigma3 20 kPa, menisci contacts_only, wetting $wetting" >&2
cache=()
[[ $wetting == before_loading ]] && cache=(--sample-cache "$out/samples")
SECONDS=0
i=0
for c in "${cases[@]}"; do
  read -r th su _ <<< "$c"; i=$((i + 1))
  ( "$run" triaxial --particles "$n" --seed "$seed" --confining 20kPa --max-strain 0.001 "${prep[@]}" \
      --suction "$su" --theta "$th" --menisci contacts_only --wetting "$wetting" "${cache[@]}" > "$out/$i.json" \
      2> "$out/$i.err" || echo FAILED > "$out/$i.json" ) &
  # The first case alone: it prepares the sample the others start from.
  if (( i == 1 )) && (( ${#cache[@]} )); then wait; fi
  while (( $(jobs -rp | wc -l) >= jobs )); do wait -n; done
done
wait
within=0
printf '%9s %9s %12s %12s %8s %9s %9s\n' "theta[deg]" "u_c" "Sr ours[%]" "Sr paper[%]" "ratio" "Z" "porosity"
i=0
for c in "${cases[@]}"; do
  read -r th su paper <<< "$c"; i=$((i + 1)); f=$out/$i.json
  if grep -q FAILED "$f"; then echo "$th $su: FAILED: $(tail -1 "$out/$i.err")"; continue; fi
  read -r sr m por < <(/usr/bin/python3 -c 'import json, sys
s = json.load(open(sys.argv[1]))["summary"]
print(s["saturation"], s["coordination"], s["porosity_initial"])' "$f")
  awk -v th="$th" -v su="$su" -v sr="$sr" -v p="$paper" -v m="$m" -v por="$por" \
    'BEGIN { printf "%9s %9s %12.4f %12.4f %8.3f %9.3f %9.4f\n", th, su, sr * 100, p, sr * 100 / p, m, por }'
  within=$((within + $(awk -v sr="$sr" -v p="$paper" 'BEGIN { r = sr * 100 / p; print (r >= 0.85 && r <= 1.15) ? 1 : 0 }')))
done
echo "cells within +-15 % of the paper: $within of ${#cases[@]}; wall time $SECONDS s"
