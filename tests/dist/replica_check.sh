#!/usr/bin/env bash
# The replica check: when one rank's θ drifts (simulated by the test-only
# SPSARL_TEST_DIVERGE_* switch), the run stops with an error naming the rank and the iteration.
# usage: replica_check.sh SPSARL MPIEXEC WORKDIR CONFIG
set -uo pipefail
spsarl=$1 mpiexec=$2 work=$3 cfg=$4
rm -rf "$work" && mkdir -p "$work"
SPSARL_TEST_DIVERGE_RANK=2 SPSARL_TEST_DIVERGE_AT=4 timeout 20 "$mpiexec" --oversubscribe -np 3 \
  -x SPSARL_TEST_DIVERGE_RANK -x SPSARL_TEST_DIVERGE_AT "$spsarl" train --config "$cfg" \
  --set run.hash_check_every=1 --out "$work/run.h5" --quiet >"$work/out.txt" 2>&1
rc=$?
cat "$work/out.txt"
[ "$rc" -ne 0 ] && [ "$rc" -ne 124 ] || { echo "FAIL: exit code $rc"; exit 1; }
grep -q "replica check failed at iteration 4: θ on rank(s) 2 differs from rank 0" "$work/out.txt" \
  || { echo "FAIL: no message naming rank 2 and iteration 4"; exit 1; }
echo "ok: replica mismatch detected (exit $rc)"
