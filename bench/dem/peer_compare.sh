#!/usr/bin/env bash
# Runs LAMMPS, LIGGGHTS and Pendular on the same peer-bench packings, same steps, in one run, and
# prints a Markdown table of particle-steps per second (best and median of REPEATS, interleaved)
# with ratios.
#
#   bench/dem/peer_compare.sh [-n "1000 5000 20000"] [-s STEPS] [-r REPEATS] [-b BUILD_DIR] [-p PEER_DIR]
#                             [-a OTHER_PENDULAR_RUN] [-l]
#
# -a: a second pendular-run binary (e.g. a build of an earlier revision), run with the decks' law
# in the same rounds and reported as "pendular (-a)": a before/after comparison in one run.
# -l: also the other contact laws in the same rounds (Hertz-Mindlin, and rolling resistance
# mu_r = 0.1 on the paper's law and on Hertz-Mindlin), and a second table of their step cost
# relative to the paper's linear law and to the same law without rolling.
#
# Needs: lmp and liggghts (Debian packages lammps, liggghts), mpirun for the 2-process peer runs,
# and a build of pendular-run (default: <repo>/build-dem/bin/pendular-run).
# Particle-steps/s = N * steps / (second "Loop time" of the deck; the first run of 200 is warm-up);
# ours: pendular-run bench, also after 200 warm-up steps.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
sizes="1000 5000 20000"
steps=2000
repeats=3
build="$repo/build-dem"
peer="$repo/../shared/peer-bench"
alt=""
laws=0
while getopts "n:s:r:b:p:a:lh" opt; do
  case $opt in
    n) sizes="$OPTARG" ;;
    s) steps="$OPTARG" ;;
    r) repeats="$OPTARG" ;;
    b) build="$OPTARG" ;;
    p) peer="$OPTARG" ;;
    a) alt="$OPTARG" ;;
    l) laws=1 ;;
    *) sed -n '2,19p' "$0"; exit 2 ;;
  esac
done
run="$build/bin/pendular-run"
[[ -x "$run" ]] || { echo "error: $run not built" >&2; exit 2; }
[[ -z "$alt" || -x "$alt" ]] || { echo "error: $alt is not an executable" >&2; exit 2; }
[[ -d "$peer/packings" ]] || { echo "error: no peer-bench packings under $peer" >&2; exit 2; }
have_lmp=$(command -v lmp >/dev/null && echo 1 || echo 0)
have_lig=$(command -v liggghts >/dev/null && echo 1 || echo 0)
have_mpi=$(command -v mpirun >/dev/null && echo 1 || echo 0)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/lammps" "$work/liggghts"
ln -s "$(cd "$peer/packings" && pwd)" "$work/packings"
cp "$peer/lammps/bench_gran_hooke_history.lmp" "$work/lammps/"
cp "$peer/liggghts/bench_hooke_stiffness.lig" "$work/liggghts/"

# best and median of a list of numbers (one per line)
stats() { sort -g | awk '{a[NR]=$1} END {printf "%.2f %.2f", a[NR], a[int((NR+1)/2)]}'; }

# peer_rate CODE N PROCS -> M particle-steps/s of one run
peer_rate() {
  local code=$1 n=$2 np=$3 exe deck dir
  if [[ $code == lammps ]]; then exe=lmp; deck=bench_gran_hooke_history.lmp; dir="$work/lammps"
  else exe=liggghts; deck=bench_hooke_stiffness.lig; dir="$work/liggghts"; fi
  local launch=("$exe")
  [[ $np -gt 1 ]] && launch=(mpirun -np "$np" "$exe")
  (cd "$dir" && "${launch[@]}" -in "$deck" -var N "$n" -var nsteps "$steps" -log none -screen out.txt >/dev/null 2>&1)
  awk -v n="$n" '/^Loop time of/ {c++; if (c == 2) printf "%.4f\n", n * $9 / $4 / 1e6}' "$dir/out.txt"
}

ours_json() {  # N THREADS LAW [BINARY [MORE BENCH FLAGS...]] -> JSON line
  local n=$1 t=$2 law=$3 bin="${4:-$run}"
  shift 4 2>/dev/null || shift $#
  "$bin" bench --packing "$peer/packings/dense_$n.xyzr" --steps "$steps" --threads "$t" --law "$law" "$@" 2>/dev/null
}
# -l variants: name -> law and flags
declare -A variant_law=([hertz]=hertz [paper_rolling]=paper [hertz_rolling]=hertz)
declare -A variant_flags=([hertz]="" [paper_rolling]="--rolling-friction 0.1" [hertz_rolling]="--rolling-friction 0.1")
declare -A variant_name=([hertz]="hertz (Hertz-Mindlin, E=50 MPa, nu=0.25, local damping, dt=3e-8)"
                         [paper_rolling]="paper + rolling (mu_r=0.1)"
                         [hertz_rolling]="hertz + rolling (mu_r=0.1)")
law_rows=""
field() { sed -E "s/.*\"$1\": ([0-9.e+-]+).*/\1/"; }

echo "Steps per run: $steps (+200 warm-up), repeats: $repeats, host: $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ), load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
[[ -n "$alt" ]] && echo "pendular (-a): $alt"
echo
echo "| N | code | law | procs/threads | best M p-steps/s | median | contacts/particle | ours(peer law)/this, best |"
echo "|---:|---|---|---:|---:|---:|---:|---:|"
for n in $sizes; do
  for np in 1 2; do
    declare -A vals=() best=()
    cpp_peer=""; cpp_paper=""; cpp_alt=""
    # Repeats interleaved (one run of every code per round), so that a change in machine load hits
    # all codes alike instead of one block.
    for r in $(seq "$repeats"); do
      for code in lammps liggghts; do
        [[ $code == lammps && $have_lmp == 0 ]] && continue
        [[ $code == liggghts && $have_lig == 0 ]] && continue
        [[ $np -gt 1 && $have_mpi == 0 ]] && continue
        vals[$code]+="$(peer_rate $code "$n" "$np")"$'\n'
      done
      for law in peer paper; do
        j="$(ours_json "$n" "$np" "$law")"
        vals[pendular-$law]+="$(echo "$j" | field particle_steps_per_s | awk '{printf "%.4f", $1 / 1e6}')"$'\n'
        eval "cpp_$law=\$(echo \"\$j\" | field contacts_per_particle)"
      done
      if [[ $laws == 1 ]]; then
        for v in hertz paper_rolling hertz_rolling; do
          # shellcheck disable=SC2086
          j="$(ours_json "$n" "$np" "${variant_law[$v]}" "$run" ${variant_flags[$v]})"
          vals[pendular-$v]+="$(echo "$j" | field particle_steps_per_s | awk '{printf "%.4f", $1 / 1e6}')"$'\n'
        done
      fi
      if [[ -n "$alt" ]]; then
        j="$(ours_json "$n" "$np" peer "$alt")"
        vals[pendular-alt]+="$(echo "$j" | field particle_steps_per_s | awk '{printf "%.4f", $1 / 1e6}')"$'\n'
        cpp_alt="$(echo "$j" | field contacts_per_particle)"
      fi
    done
    for code in "${!vals[@]}"; do
      best[$code]="$(printf '%s' "${vals[$code]}" | grep -v '^$' | stats)"
    done
    ours_best="$(echo "${best[pendular-peer]}" | cut -d' ' -f1)"
    if [[ $laws == 1 ]]; then
      rate() { echo "${best[pendular-$1]}" | cut -d' ' -f1; }
      for v in hertz paper_rolling hertz_rolling; do
        base=paper; [[ $v == hertz_rolling ]] && base=hertz
        law_rows+="| $n | $np | ${variant_name[$v]} | $(rate "$v") | $(awk -v p="$(rate paper)" -v x="$(rate "$v")" 'BEGIN {printf "%.3f", p / x}') | $base | $(awk -v p="$(rate "$base")" -v x="$(rate "$v")" 'BEGIN {printf "%.3f", p / x}') |"$'\n'
      done
    fi
    for code in lammps liggghts pendular-alt pendular-peer pendular-paper; do
      [[ -z "${best[$code]:-}" ]] && continue
      read -r b m <<<"${best[$code]}"
      ratio="$(awk -v o="$ours_best" -v b="$b" 'BEGIN {printf "%.2f", o / b}')"
      case $code in
        pendular-peer) name=pendular; law="peer (kn=1450, viscous, dt=3e-8)"; c="$cpp_peer" ;;
        pendular-paper) name=pendular; law="paper (kn=2YR1R2/(R1+R2), local damping, dt=3e-8)"; c="$cpp_paper" ;;
        pendular-alt) name="pendular (-a)"; law="peer (kn=1450, viscous, dt=3e-8)"; c="$cpp_alt" ;;
        *) name=$code; law="deck (hooke, history)"; c="-" ;;
      esac
      echo "| $n | $name | $law | $np | $b | $m | $c | $ratio |"
    done
    unset best vals
  done
done
if [[ $laws == 1 ]]; then
  echo
  echo "Step cost of the other laws (best particle-steps/s of the same rounds; cost = rate of the base / rate of the law):"
  echo
  echo "| N | threads | law | best M p-steps/s | cost vs paper (linear) | base | cost vs base |"
  echo "|---:|---:|---|---:|---:|---|---:|"
  printf '%s' "$law_rows"
fi
echo
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
