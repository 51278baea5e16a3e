#!/usr/bin/env bash
# Installs every Debian 12 package that spsarl's build, tests, benchmarks and analysis scripts
# need. Idempotent: when everything is present it installs nothing and touches no network.
set -euo pipefail

packages=(
  build-essential cmake git
  libeigen3-dev libopenmpi-dev openmpi-bin libboost-serialization-dev libhdf5-dev hdf5-tools
  libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev librandom123-dev libspectra-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-14 libfuzzer-14-dev libclang-rt-14-dev
  python3-h5py python3-numpy python3-matplotlib python3-pandas
  python3-dev pybind11-dev python3-pybind11
  iproute2
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: run as root or install sudo" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
echo "install-deps: installing ${missing[*]}"
"${sudo_cmd[@]}" apt-get update
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
