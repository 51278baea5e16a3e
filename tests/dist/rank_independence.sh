#!/usr/bin/env bash
# The final θ and every logged value are bit-identical for the serial evaluator and for
# P = 1, 2, 3, 4 MPI ranks (N = 8 directions, M = 2 episodes).
# usage: rank_independence.sh SPSARL MPIEXEC WORKDIR CONFIG...
set -euo pipefail
spsarl=$1 mpiexec=$2 work=$3
shift 3
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work"
for cfg in "$@"; do
  name=$(basename "$cfg" .toml)
  "$spsarl" train --config "$cfg" --out "$work/$name-serial.h5" --quiet
  for p in 1 2 3 4; do
    "$mpiexec" --oversubscribe -np "$p" "$spsarl" train --config "$cfg" --out "$work/$name-np$p.h5" --quiet
    /usr/bin/python3 "$here/compare_logs.py" "$work/$name-serial.h5" "$work/$name-np$p.h5"
  done
done
