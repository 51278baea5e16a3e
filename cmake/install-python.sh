#!/usr/bin/env bash
# Builds the Python package spsarl and installs it for Debian's /usr/bin/python3, offline (the
# Debian packages of cmake/install-deps.sh are all it needs; nothing is downloaded):
#
#   sudo bash cmake/install-python.sh            # into /usr/local: /usr/local/lib/python3.X/dist-packages
#   bash cmake/install-python.sh PREFIX          # elsewhere: then PYTHONPATH=PREFIX/lib/python3.X/dist-packages
#
# It configures its own build tree (build/python-install, or $SPSARL_PYTHON_BUILD_DIR) without
# the tests and benchmarks, builds the one extension module, and runs
# `cmake --install BUILD --component python --prefix PREFIX`.
set -euo pipefail
source_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
prefix=${1:-/usr/local}
build=${SPSARL_PYTHON_BUILD_DIR:-$source_dir/build/python-install}

mkdir -p "$build"
cmake -S "$source_dir" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSPSARL_BUILD_TESTS=OFF \
      -DSPSARL_BUILD_BENCHMARKS=OFF -DSPSARL_PYTHON=ON >"$build/configure.log" 2>&1 \
  || { cat "$build/configure.log" >&2; echo "install-python: configuring failed (missing packages? run: sudo bash cmake/install-deps.sh)" >&2; exit 1; }
if ! grep -q "building the Python package" "$build/configure.log"; then
  grep "Python package" "$build/configure.log" >&2 || true
  echo "install-python: pybind11 or the Python headers are missing; run: sudo bash cmake/install-deps.sh" >&2
  exit 1
fi
cmake --build "$build" --target spsarl_python -j "$(nproc)"
cmake --install "$build" --component python --prefix "$prefix"
site=$(/usr/bin/python3 -c 'import sys; print(f"lib/python{sys.version_info[0]}.{sys.version_info[1]}/dist-packages")')
if [ "$prefix" = /usr/local ]; then
  /usr/bin/python3 -c 'import spsarl; print("install-python: /usr/bin/python3 imports spsarl", spsarl.__version__, "from", spsarl.__file__)'
else
  echo "install-python: installed into $prefix/$site; use it with PYTHONPATH=$prefix/$site"
fi
