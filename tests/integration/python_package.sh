#!/usr/bin/env bash
# The pendular Python package as a user installs it: a venv over Debian's python3 that sees
# python3-grpcio and python3-protobuf, pip install of client/python with no network (its gRPC
# modules generated from proto/ at build time), then its pytest suite against a real pendulard.
#   python_package.sh SOURCE_DIR PENDULARD PENDULAR
set -euo pipefail
src="$1" pendulard="$2" pendular="$3"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp -r "$src/client/python" "$work/src"
rm -rf "$work/src/build" "$work/src/"*.egg-info
/usr/bin/python3 -m venv --system-site-packages "$work/venv"
PENDULAR_PROTO_DIR="$src/proto" "$work/venv/bin/pip" install -q --no-build-isolation --no-index "$work/src"
cd "$work"
PYTHONDONTWRITEBYTECODE=1 PENDULARD="$pendulard" PENDULAR="$pendular" \
  "$work/venv/bin/python" -m pytest -q -p no:cacheprovider "$src/client/python/tests"
