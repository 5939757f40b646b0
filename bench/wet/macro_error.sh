#!/usr/bin/env bash
# Speed against error at the macroscale (issue: wet DEM, item 7): how the scene table's accuracy,
# the loading rate (inertial number) and the time-step fraction change the peak deviator stress
# and the degree of saturation of a constant-suction triaxial, and what each costs in wall time.
#
# Each knob is varied alone around the defaults (table 1e-4, I = 1e-3, dt = 0.5 of critical); the
# reference of each block is its most accurate setting. One sample (same seed) throughout, so the
# differences are the knob's effect plus the run-to-run divergence of a chaotic granular system,
# which the finest pair of each block bounds.
#
# The sample is compacted wet (--wetting during_compaction: the protocol docs/wet.md's table was
# measured with; -w before_loading for the default protocol).
#
# Usage: bench/wet/macro_error.sh [-b BUILD_DIR] [-n PARTICLES] [-e MAX_STRAIN] [-j JOBS] [-w WETTING]
# Needs a Release build (./deploy/build.sh). Prints one table row per run and a JSON line each.
set -euo pipefail
build=build; n=2000; strain=0.05; jobs=1; wetting=during_compaction
while getopts "b:n:e:j:w:" o; do
  case $o in b) build=$OPTARG ;; n) n=$OPTARG ;; e) strain=$OPTARG ;; j) jobs=$OPTARG ;; w) wetting=$OPTARG ;;
    *) echo "usage: $0 [-b BUILD_DIR] [-n PARTICLES] [-e MAX_STRAIN] [-j JOBS] [-w WETTING]" >&2; exit 2 ;; esac
done
run=$build/bin/pendular-run
[[ -x $run ]] || { echo "macro_error: $run not found: build first (./deploy/build.sh)" >&2; exit 2; }
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
base=(triaxial --particles "$n" --confining 20kPa --max-strain "$strain" --seed 1 --compaction-friction 0
      --suction 20kPa --theta 20 --menisci contacts_then_stretched --wetting "$wetting")
# name | flags
cases=(
  "table 1e-2|--table-accuracy 1e-2" "table 1e-3|--table-accuracy 1e-3" "table 1e-4 (default)|--table-accuracy 1e-4"
  "table 1e-5 (ref)|--table-accuracy 1e-5"
  "I 1e-2|--inertial-number 1e-2" "I 3e-3|--inertial-number 3e-3" "I 3e-4 (ref)|--inertial-number 3e-4"
  "dt 0.8|--timestep-safety 0.8" "dt 0.25 (ref)|--timestep-safety 0.25"
)
echo "macro_error: $n particles, theta 20 deg, u_c 20 kPa, sigma3 20 kPa, to ${strain} axial strain, seed 1" >&2
i=0
for c in "${cases[@]}"; do
  i=$((i + 1)); flags=${c#*|}
  # shellcheck disable=SC2086
  ( "$run" "${base[@]}" $flags > "$out/$i.json" 2> "$out/$i.err" || echo "FAILED" > "$out/$i.json" ) &
  while (( $(jobs -rp | wc -l) >= jobs )); do wait -n; done
done
wait
field() { sed -n "s/.*\"$2\": \([-0-9.e+]*\).*/\1/p" "$1"; }
printf '%-22s %12s %11s %10s %9s %9s\n' "run" "peak_q[kPa]" "strain_pk" "Sr0[%]" "steps" "wall[s]"
i=0
for c in "${cases[@]}"; do
  i=$((i + 1)); name=${c%%|*}; f=$out/$i.json
  if grep -q FAILED "$f"; then echo "$name: FAILED: $(tail -1 "$out/$i.err")"; continue; fi
  q=$(field "$f" peak_q_pa); e=$(field "$f" strain_at_peak); sr=$(field "$f" saturation)
  st=$(field "$f" steps); w=$(field "$f" wall_s)
  awk -v n="$name" -v q="$q" -v e="$e" -v sr="$sr" -v st="$st" -v w="$w" \
    'BEGIN { printf "%-22s %12.3f %11.4f %10.4f %9d %9.1f\n", n, q / 1000, e, sr * 100, st, w }'
  echo "{\"run\":\"$name\",\"peak_q_pa\":$q,\"strain_at_peak\":$e,\"saturation\":$sr,\"steps\":$st,\"wall_s\":$w}"
done
