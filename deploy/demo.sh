#!/usr/bin/env bash
# The first command a new user runs: installs what is missing, builds, starts
# pendulard on loopback (unless one already answers there) with its store in
# the default data directory, and runs the demo against it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${PENDULAR_BUILD_DIR:-$root/build}"
server="${PENDULAR_SERVER:-127.0.0.1:50051}"
data_dir="${PENDULAR_DATA_DIR:-${XDG_DATA_HOME:-$HOME/.local/share}/pendular}"
"$root/deploy/build.sh"
bin="$build/bin"
export PENDULAR_SERVER="$server"

if "$bin/pendular" --timeout 3 health >/dev/null 2>&1; then
  echo "demo: pendulard already serving on $server"
else
  mkdir -p "$data_dir"
  echo "demo: starting pendulard on $server (data in $data_dir, log in $data_dir/pendulard.log)"
  nohup "$bin/pendulard" --listen "$server" --data-dir "$data_dir" >"$data_dir/pendulard.out" 2>&1 &
  for _ in $(seq 1 100); do
    grep -q "^listening on" "$data_dir/pendulard.out" 2>/dev/null && break
    kill -0 $! 2>/dev/null || { echo "demo: pendulard failed to start:" >&2; cat "$data_dir/pendulard.out" >&2; exit 1; }
    sleep 0.1
  done
  echo "demo: stop it with: kill $!"
fi

run() { echo; echo "\$ pendular $*"; "$bin/pendular" "$@"; }
run info
run health
run -o json info

# Laplace–Young bridges (paper Section 2): r = 2, θ = 20°, u* = 100.
run bridge solve --r 2 --theta 20 --ustar 100 --delta1 10
run bridge rupture --r 2 --theta 20 --ustar 100
run -o json bridge at --r1 0.0145mm --r2 0.029mm --suction 20kPa --theta 20 --distance 1um
run bridge compare --r 1 --theta 10 --volume 1e-3 --distance 0.01

# A scene bridge table (paper Section 3.1: θ = 20°, D50 = 0.058 mm, Dmax/Dmin = 3, u_c = 20 kPa),
# built once and cached, then a query answered from it.
run table build --theta 20 --rmin 0.0145mm --rmax 0.0435mm --suction 20kPa
table_id=$("$bin/pendular" -o json table build --theta 20 --rmin 0.0145mm --rmax 0.0435mm --suction 20kPa |
           sed -n 's/.*"id":"\([0-9a-f]*\)".*/\1/p')
run table query "$table_id" --r 2 --ustar 11.9 --distance 0.01

# A small wet campaign (paper Section 4, Fig. 10): θ = 0, 30, 60° at u_c = 20 kPa, with its dry
# reference (suction 0), at σ3 = 10 and 20 kPa, two samples (seeds): 4 dry + 3 × 4 wet triaxial
# compressions of 300 particles to 5 %. Wet jobs run with the paper's menisci
# (contacts_then_stretched, the default when a suction is given), each wetted at σ3 from the dry
# sample of its seed. The summary shows c falling with θ: `cohesion_at_dry_phi_pa` is the
# paper's reading (φ that of the dry samples, c what the liquid adds), with its standard error.
args="--theta 0,30,60 --suction 0,20kPa --confining 10kPa,20kPa --seeds 1,2 --particles 300 --max-strain 0.05"
# shellcheck disable=SC2086
campaign=$("$bin/pendular" -o json submit campaign $args)
campaign_id=$(echo "$campaign" | sed -n 's/.*"campaign_id":"\([^"]*\)".*/\1/p')
echo; echo "\$ pendular submit campaign $args   # -> $campaign_id"
for job in $(echo "$campaign" | grep -o 'j-[0-9a-f]*'); do "$bin/pendular" watch "$job" >/dev/null; done
run jobs --campaign "$campaign_id"
run summary "$campaign_id"
run plot "$campaign_id" --out "$data_dir/campaign.png"
first_job=$(echo "$campaign" | grep -o 'j-[0-9a-f]*' | head -1)
run plot "$first_job" --out "$data_dir/triaxial.png"
