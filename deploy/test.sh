#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite.
#   deploy/test.sh              the README's test command (CI runs exactly this)
#   deploy/test.sh --sanitize   instead: core/ and its unit tests built with AddressSanitizer and
#                               UndefinedBehaviorSanitizer (build-asan/, ~10 min of build on 2 cores,
#                               too long for CI's budget on top of the suite) and run; any finding fails
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [[ "${1:-}" == "--sanitize" ]]; then
  build="${PENDULAR_ASAN_BUILD_DIR:-$root/build-asan}"
  "$root/deploy/install-deps.sh"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DPENDULAR_BUILD_SERVICE=OFF -DPENDULAR_BUILD_BENCH=OFF \
    -DCMAKE_CXX_FLAGS="-O1 -g1 -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer" >/dev/null
  cmake --build "$build" -j"$(nproc)"
  cd "$build"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --output-on-failure -j"$(nproc)" --timeout 1800
  exit 0
fi
[[ $# -eq 0 ]] || { echo "usage: deploy/test.sh [--sanitize]" >&2; exit 2; }
build="${PENDULAR_BUILD_DIR:-$root/build}"
# The Slurm executor's tests need a real Slurm: its packages too (deploy/slurm-local.sh starts it,
# as a ctest fixture, and stops it when the tests are done).
"$root/deploy/install-deps.sh" --slurm
"$root/deploy/build.sh"
# The ctest fixture stops the local cluster; this covers a run cut short.
trap '"$root/deploy/slurm-local.sh" stop >/dev/null 2>&1 || true' EXIT
cd "$build"
ctest --output-on-failure -j"$(nproc)" --timeout 900
