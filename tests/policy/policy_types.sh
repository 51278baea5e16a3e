#!/usr/bin/env bash
# Every policy type under the trainer: the log's theta_layout names the type's blocks; θ and every
# logged value are bit-identical serial and under 1, 2 and 3 MPI ranks; a run killed with -9 and
# resumed from its checkpoint ends bit-identical to an uninterrupted one.
# usage: policy_types.sh SPSARL MPIEXEC WORKDIR CONFIG...
set -euo pipefail
spsarl=$1 mpiexec=$2 work=$3
shift 3
here=$(cd "$(dirname "$0")" && pwd)
compare() { /usr/bin/python3 "$here/../dist/compare_logs.py" "$@"; }
rm -rf "$work" && mkdir -p "$work"
export OMPI_MCA_btl_vader_backing_directory=$work
for cfg in "$@"; do
  name=$(basename "$cfg" .toml)
  "$spsarl" train --config "$cfg" --out "$work/$name-serial.h5" --quiet
  /usr/bin/python3 - "$work/$name-serial.h5" "$name" <<'PY'
import sys, h5py
want = {"gru": ["W_x", "W_h", "W_x_1", "W_h_1", "W_a"], "lstm": ["W_x", "W_h", "W_x_1", "W_h_1", "W_a"],
        "mlp": ["W_x", "W_x_1", "W_a"], "linear": ["W_a"], "deep_esn": ["W_s", "W_h", "W_s_1", "W_h_1", "W_a"]}
f = h5py.File(sys.argv[1], "r")
run = f["runs"][list(f["runs"])[0]]
names = [n.decode() for n in run["theta_layout/names"][()]]
assert names == want[sys.argv[2]], (sys.argv[2], names)
print(sys.argv[2], "blocks:", names)
PY
  for p in 1 2 3; do
    "$mpiexec" --oversubscribe -np "$p" "$spsarl" train --config "$cfg" --out "$work/$name-np$p.h5" --quiet
    compare "$work/$name-serial.h5" "$work/$name-np$p.h5"
  done
  # Resume: long enough to be killed part-way (checkpoints every 7 iterations).
  long=(--set run.iterations=3000)
  "$spsarl" train --config "$cfg" "${long[@]}" --out "$work/$name-ref.h5" --quiet
  "$spsarl" train --config "$cfg" "${long[@]}" --out "$work/$name-killed.h5" --quiet &
  pid=$!
  /usr/bin/python3 "$here/../app/kill_at.py" "$work/$name-killed.h5" "$pid" 100 KILL
  rc=0; wait "$pid" 2>/dev/null || rc=$?
  [ "$rc" = 137 ] || { echo "FAIL: $name: the run ended with $rc before it could be killed"; exit 1; }
  "$spsarl" train --config "$cfg" "${long[@]}" --out "$work/$name-killed.h5" --resume --quiet
  compare "$work/$name-ref.h5" "$work/$name-killed.h5"
done
echo "ok: every policy type is rank-count independent and resumes bit-identically"
