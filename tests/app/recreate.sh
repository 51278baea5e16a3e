#!/usr/bin/env bash
# A run re-created from its log alone (`spsarl train --config RUN.h5`) is the same run: every
# dataset and attribute of the two logs is bit-identical except wall_time and the session's
# provenance (command line, host, start time), compared with tests/dist/compare_logs.py --full.
# usage: recreate.sh SPSARL MPIEXEC WORKDIR MODE
#   serial  the quickstart with --set/--seed/--variant overrides, re-created from its log, from
#           a renamed copy (the signature, not the extension), with --run, from an old log
#           without config_resolved_toml, and with an override on top (which must differ)
#   mpi     that serial run re-created under mpiexec -np 2 (equal except the MPI extras)
#   sweep   a log written by `spsarl sweep`, re-created by `spsarl train`
set -euo pipefail
spsarl=$1 mpiexec=$2 work=$3 mode=$4
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
compare="/usr/bin/python3 $here/../dist/compare_logs.py"
rm -rf "$work" && mkdir -p "$work" && cd "$work"
quick=$root/experiments/configs/quickstart.toml
overrides=(--seed 7 --variant output --set run.iterations=15 --set spsa.directions=3
           --set policy.reservoir_size=20 --set env.max_episode_steps=120 --set spsa.c=0.123456789012345678)
fail() { echo "FAIL [$mode]: $*"; exit 1; }

case "$mode" in
  serial)
    "$spsarl" train --config "$quick" "${overrides[@]}" --out orig.h5 --quiet
    "$spsarl" train --config orig.h5 --out again.h5 --quiet
    $compare --full orig.h5 again.h5
    # The log is recognised by its signature, whatever its name.
    cp orig.h5 orig.log
    "$spsarl" train --config orig.log --run quickstart-output-seed7 --out renamed.h5 --quiet
    $compare --full orig.h5 renamed.h5
    # A log written before config_resolved_toml existed: its config/ group is used instead.
    cp orig.h5 old.h5
    /usr/bin/python3 -c 'import h5py, sys; del h5py.File(sys.argv[1], "r+")["runs/quickstart-output-seed7"].attrs["config_resolved_toml"]' old.h5
    "$spsarl" train --config old.h5 --out from_old.h5 --quiet
    $compare --full orig.h5 from_old.h5
    # Overrides apply on top of the logged config, and then the runs must differ.
    "$spsarl" train --config orig.h5 --set spsa.c=0.2 --out changed.h5 --quiet
    if $compare orig.h5 changed.h5 >compare.txt; then fail "an override on top changed nothing"; fi
    grep -q "iterations/c_k" compare.txt || fail "c_k should differ: $(cat compare.txt)"
    # The comparison itself catches a changed attribute and a changed dtype.
    cp again.h5 tampered.h5
    /usr/bin/python3 -c 'import h5py, numpy as np, sys; h5py.File(sys.argv[1], "r+")["runs/quickstart-output-seed7"].attrs["status_iteration"] = np.int32(15)' tampered.h5
    if $compare --full orig.h5 tampered.h5 >compare.txt; then fail "compare_logs.py --full missed a dtype change"; fi
    grep -q "status_iteration: type" compare.txt || fail "$(cat compare.txt)" ;;
  mpi)
    "$spsarl" train --config "$quick" "${overrides[@]}" --out orig.h5 --quiet
    "$mpiexec" --oversubscribe -np 2 "$spsarl" train --config orig.h5 --out mpi.h5 --quiet
    # The serial log has no MPI extras; the session ran on 2 ranks.
    $compare --full --ignore @ranks --ignore sessions/ranks --ignore @mpi_ranks --ignore @wire_iterations \
      --ignore @wire_root_bytes_per_iteration --ignore @load_imbalance_static \
      --ignore @load_imbalance_dynamic_estimate --ignore @load_makespan_static_steps \
      --ignore @load_makespan_ideal_steps --ignore @load_makespan_dynamic_estimate_steps \
      --ignore wire_bytes_sent_per_rank --ignore wire_bytes_received_per_rank orig.h5 mpi.h5
    /usr/bin/python3 "$here/../train/check_log_schema.py" mpi.h5 15 2 ;;
  sweep)
    "$spsarl" sweep --config "$quick" --seeds 3 --variants alternating --set run.iterations=12 \
      --set spsa.directions=2 --out-dir sw --quiet
    log=sw/quickstart-alternating-seed3.h5
    [ -f "$log" ] || fail "the sweep wrote no $log: $(ls sw)"
    "$spsarl" train --config "$log" --out again.h5 --quiet
    $compare --full "$log" again.h5 ;;
  *)
    echo "unknown mode '$mode'"
    exit 2 ;;
esac
echo "ok [$mode]"
