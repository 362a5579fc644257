#!/usr/bin/env bash
# Installs the Debian packages crater builds and runs with (DESIGN §1).
# A no-op when every package is already present; otherwise needs root.
#   install-deps.sh             what the build and `make test` need
#   install-deps.sh container   also what the container test needs (podman,
#                               buildah, debootstrap; tests/integration/test_deploy.py)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libhdf5-dev libeigen3-dev libspdlog-dev libgtest-dev libcli11-dev libsqlite3-dev
  python3-grpcio python3-protobuf python3-h5py python3-numpy python3-matplotlib python3-pytest python3-pandas
  clang libfuzzer-14-dev libomp-dev
  slurm-wlm munge
  paraview python3-paraview xvfb xauth
)
if [ "${1:-}" = "container" ]; then
  packages+=(podman buildah debootstrap)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
