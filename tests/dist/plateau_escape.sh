#!/usr/bin/env bash
# Plateau escape under MPI: the run's c_k is enlarged (the rule triggered) and the log is
# bit-identical for the serial evaluator and P = 1..4 ranks (rank_independence.sh).
# usage: plateau_escape.sh SPSARL MPIEXEC WORKDIR CONFIG
set -euo pipefail
spsarl=$1 mpiexec=$2 work=$3 cfg=$4
here=$(cd "$(dirname "$0")" && pwd)
"$here/rank_independence.sh" "$spsarl" "$mpiexec" "$work" "$cfg"
/usr/bin/python3 - "$work/$(basename "$cfg" .toml)-serial.h5" <<'PY'
import sys
import h5py
import numpy as np
f = h5py.File(sys.argv[1], "r")
run = f["runs"][list(f["runs"])[0]]
cfg = run["config"].attrs
c, gamma = float(cfg["spsa.c"]), float(cfg["spsa.gamma"])
k = run["iterations/iteration"][:]
ratio = run["iterations/c_k"][:] / (c / (k + 1.0) ** gamma)
if not np.any(ratio > 1.5):
    sys.exit(f"FAIL: the plateau rule never enlarged c_k (c_k / schedule: {ratio})")
print(f"plateau escape triggered: c_k / schedule reached {ratio.max():g}")
PY
