#!/usr/bin/env bash
# Installs the Debian 12 packages Pendular builds and runs with. Idempotent:
# when everything is present it only checks, and it never runs apt-get.
#   deploy/install-deps.sh           build, run and test
#   deploy/install-deps.sh --peers   also LAMMPS and LIGGGHTS, for bench/dem peer comparison
#   deploy/install-deps.sh --slurm   also Slurm and munge, for the Slurm executor's tests (deploy/slurm-local.sh)
set -euo pipefail

packages=(
  build-essential cmake g++ git pkg-config
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libeigen3-dev libspdlog-dev libcli11-dev libboost-dev libsqlite3-dev
  libgtest-dev nlohmann-json3-dev openssl
  gnuplot-nox
  python3 python3-grpcio python3-protobuf
  python3-vtk9 python3-venv python3-setuptools python3-pytest python3-pandas
)
for arg in "$@"; do
  case "$arg" in
    --peers) packages+=(lammps liggghts openmpi-bin) ;;
    --slurm) packages+=(slurm-wlm slurmctld slurmd slurm-client munge) ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "deploy: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "deploy: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
echo "deploy: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
