#!/usr/bin/env bash
# An interrupted sweep, launched again with --resume, skips its completed runs, resumes the
# interrupted ones from their checkpoints, and ends with logs bit-identical to an uninterrupted
# sweep (what experiments/reproduce_paper.sh relies on).
# usage: sweep_resume.sh SPSARL MPIEXEC WORKDIR CONFIG
set -uo pipefail
spsarl=$1 mpiexec=$2 work=$3 cfg=$4
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work"
sweep() { "$mpiexec" --oversubscribe -np 2 "$spsarl" sweep --config "$cfg" --seeds 0-3 \
  --out-dir "$@"; }
sweep "$work/reference" --quiet || { echo "FAIL: reference sweep"; exit 1; }

# mpirun itself in the background (not a subshell), so the signal reaches it.
"$mpiexec" --oversubscribe -np 2 "$spsarl" sweep --config "$cfg" --seeds 0-3 \
  --out-dir "$work/resumed" --resume --quiet &
pid=$!
# Signal as soon as the first checkpoint exists: runs are then certainly in progress.
for _ in $(seq 1 1500); do
  compgen -G "$work/resumed/*.ckpt" >/dev/null && break
  sleep 0.02
done
kill -TERM $pid  # a batch scheduler's stop; SIGINT is ignored by background jobs of scripts
wait $pid
rc=$?
echo "interrupted sweep exited $rc"
[ "$rc" -ne 0 ] || { echo "FAIL: the sweep finished before the interrupt; nothing was tested"; exit 1; }
/usr/bin/python3 - "$work/resumed" <<'PY' || exit 1
import glob, sys
import h5py
status = {}
for p in sorted(glob.glob(sys.argv[1] + "/*.h5")):
    with h5py.File(p, "r") as f:
        status[p] = f["runs"][list(f["runs"])[0]].attrs["status"]
print(status)
if all(s == "completed" for s in status.values()) and len(status) == 4:
    sys.exit("FAIL: every run completed before the interrupt")
PY
sweep "$work/resumed" --resume || { echo "FAIL: resumed sweep"; exit 1; }
for ref in "$work"/reference/*.h5; do
  /usr/bin/python3 "$here/compare_logs.py" "$ref" "$work/resumed/$(basename "$ref")" || exit 1
done
echo "ok: interrupted sweep resumed to identical logs"
