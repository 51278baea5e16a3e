#!/usr/bin/env bash
# A rank that errors or dies must not hang the job: it exits non-zero within 10 s and says
# which rank failed. The failure is injected with the test-only SPSARL_TEST_FAIL_* switch.
# usage: no_hang.sh SPSARL MPIEXEC WORKDIR CONFIG MODE(throw|kill) [RANK [TRAIN_ARG...]]
#   RANK: the failing rank of 3 (default 1); TRAIN_ARGs are added to `spsarl train` (e.g.
#   --set run.mpi_schedule=dynamic, where rank 0 also holds the shared episode counter)
set -uo pipefail
spsarl=$1 mpiexec=$2 work=$3 cfg=$4 mode=$5 rank=${6:-1}
shift $(($# < 6 ? $# : 6))
rm -rf "$work" && mkdir -p "$work"
# A rank killed by SIGKILL cannot unlink its shared-memory segment: keep OpenMPI's segments in
# $work (removed with it) instead of leaving them in /dev/shm.
export OMPI_MCA_btl_vader_backing_directory=$work
start=$(date +%s%N)
SPSARL_TEST_FAIL_RANK=$rank SPSARL_TEST_FAIL_AT=3 SPSARL_TEST_FAIL_MODE=$mode \
  timeout 10 "$mpiexec" --oversubscribe -np 3 -x SPSARL_TEST_FAIL_RANK -x SPSARL_TEST_FAIL_AT \
  -x SPSARL_TEST_FAIL_MODE "$spsarl" train --config "$cfg" --set run.iterations=1000 "$@" \
  --out "$work/run.h5" --quiet >"$work/out.txt" 2>&1
rc=$?
elapsed=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN { printf "%.2f", (b - a) / 1e9 }')
cat "$work/out.txt"
echo "exit code $rc after ${elapsed}s"
[ "$rc" -ne 0 ] || { echo "FAIL: the job exited 0"; exit 1; }
[ "$rc" -ne 124 ] || { echo "FAIL: the job hung (killed by timeout after 10 s)"; exit 1; }
if [ "$mode" = throw ]; then
  grep -q "rank $rank failed: injected test failure at iteration 3" "$work/out.txt" || { echo "FAIL: no message naming rank $rank"; exit 1; }
else
  grep -Eq "rank $rank .*(exited on signal 9|Killed)" "$work/out.txt" || { echo "FAIL: no message naming rank $rank"; exit 1; }
fi
echo "ok: failure of rank $rank ($mode) ended the job in ${elapsed}s"
