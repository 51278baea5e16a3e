#!/usr/bin/env bash
# Installs the Debian 12 packages spsarl needs. Idempotent: when everything is present it installs
# nothing and touches no network.
#   install-deps.sh         everything: the build, the tests, benchmarks, fuzzing (clang), the
#                           Python module and the analysis scripts (the README's test command)
#   install-deps.sh --main  only what the README's main job needs: configuring the release preset,
#                           building `spsarl`, a two-rank run and its plot
set -euo pipefail

# What `cmake --preset release` needs to configure (GoogleTest and Google Benchmark included,
# because the release preset configures the test and benchmark targets, even when only `spsarl`
# is then built), plus mpirun and what the plot script imports.
main_packages=(
  build-essential cmake git
  libeigen3-dev libopenmpi-dev openmpi-bin libboost-serialization-dev libhdf5-dev
  libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev librandom123-dev libspectra-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libmujoco-dev
  python3-h5py python3-numpy python3-matplotlib
  # Not used by spsarl: matplotlib's python3-fonttools depends on "python3-scipy | python3-munkres",
  # and apt takes the first. Present, munkres satisfies it, which keeps out 25 packages (SciPy,
  # Pythran, OpenBLAS, the Python headers): about a quarter of the main command's install.
  python3-munkres
)
# The rest of the test command: clang and libFuzzer (the fuzz stage), the Python module's build,
# pandas (to_pandas and the summary tables), h5dump, and `ip` for the two-host MPI case.
test_packages=(
  hdf5-tools
  clang-14 libfuzzer-14-dev libclang-rt-14-dev
  python3-pandas python3-dev pybind11-dev python3-pybind11
  iproute2
)

case "${1:-}" in
  "") packages=("${main_packages[@]}" "${test_packages[@]}") ;;
  --main) packages=("${main_packages[@]}") ;;
  *) echo "usage: install-deps.sh [--main]" >&2; exit 2 ;;
esac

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
