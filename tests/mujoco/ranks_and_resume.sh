#!/usr/bin/env bash
# A locomotion task under the trainer: θ and every logged value bit-identical serial and under 1,
# 2 and 3 MPI ranks, and a run killed with -9 and resumed from its checkpoint bit-identical to an
# uninterrupted one.
# usage: ranks_and_resume.sh SPSARL MPIEXEC WORKDIR CONFIG [--set KEY=VALUE ...] (for every run)
set -euo pipefail
spsarl=$1 mpiexec=$2 work=$3 cfg=$4
shift 4
sets=("$@")
here=$(cd "$(dirname "$0")" && pwd)
compare() { /usr/bin/python3 "$here/../dist/compare_logs.py" "$@"; }
rm -rf "$work" && mkdir -p "$work"
export OMPI_MCA_btl_vader_backing_directory=$work
"$spsarl" train --config "$cfg" ${sets[@]+"${sets[@]}"} --out "$work/serial.h5" --quiet
for p in 1 2 3; do
  "$mpiexec" --oversubscribe -np "$p" "$spsarl" train --config "$cfg" ${sets[@]+"${sets[@]}"} \
    --out "$work/np$p.h5" --quiet
  compare "$work/serial.h5" "$work/np$p.h5"
done
long=(${sets[@]+"${sets[@]}"} --set run.iterations=100)  # long enough to be killed part-way (checkpoints every 3)
"$spsarl" train --config "$cfg" "${long[@]}" --out "$work/ref.h5" --quiet
"$spsarl" train --config "$cfg" "${long[@]}" --out "$work/killed.h5" --quiet &
pid=$!
/usr/bin/python3 "$here/../app/kill_at.py" "$work/killed.h5" "$pid" 20 KILL
rc=0; wait "$pid" 2>/dev/null || rc=$?
[ "$rc" = 137 ] || { echo "FAIL: the run ended with $rc before it could be killed"; exit 1; }
"$spsarl" train --config "$cfg" "${long[@]}" --out "$work/killed.h5" --resume --quiet
compare "$work/ref.h5" "$work/killed.h5"
# A linear policy (ARS's tools) exported from the log replays to the log's returns, bit for bit,
# in the run's env settings (the file's env_settings: no --set needed).
if grep -q '^type = "linear"' "$cfg"; then
  rm -f "$work/policy.h5"
  "$spsarl" export-policy --log "$work/ref.h5" --out "$work/policy.h5"
  "$spsarl" evaluate --log "$work/ref.h5" --mode mean --episodes 3 --seed 11 --json >"$work/a.json"
  "$spsarl" evaluate --linear-policy "$work/policy.h5" --mode mean --episodes 3 --seed 11 --json >"$work/b.json"
  /usr/bin/python3 -c 'import json, sys; a, b = (json.load(open(p))["returns"] for p in sys.argv[1:]); assert a == b, (a, b)' \
    "$work/a.json" "$work/b.json" || { echo "FAIL: the exported policy does not replay to the log's returns"; exit 1; }
  echo "replayed: $work/policy.h5 gives the log's returns"
fi
