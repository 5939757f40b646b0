#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${PENDULAR_BUILD_DIR:-$root/build}"
"$root/deploy/build.sh"
cd "$build"
ctest --output-on-failure -j"$(nproc)" --timeout 900
