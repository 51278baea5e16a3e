#!/usr/bin/env bash
# The README's main job: a short two-process MPI training run of experiments/configs/quickstart.toml
# (MountainCar, velocity hidden, 4 SPSA directions per iteration), then its learning curve.
# Every invocation writes a new directory, so nothing from an earlier run is overwritten.
# usage: experiments/quickstart.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/release/spsarl
[ -x "$bin" ] || { echo "quickstart: $bin not found; build first: cmake --preset release && cmake --build --preset release" >&2; exit 1; }
out=${1:-runs/quickstart-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out"

# OpenMPI refuses to run as root without these; set them only when we are root.
if [ "$(id -u)" -eq 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi

mpirun --oversubscribe -np 2 "$bin" train --config experiments/configs/quickstart.toml --out "$out/quickstart.h5"
/usr/bin/python3 experiments/analysis/learning_curves.py "$out/quickstart.h5" --out "$out"
echo "quickstart: log $out/quickstart.h5, plot $(ls "$out"/learning_curves_*.png)"
