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
