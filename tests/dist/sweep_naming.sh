#!/usr/bin/env bash
# The naming rule: a sweep's log file stem is the run name inside it, for SPSA and baseline
# configs whose file name differs from run.name. Logs named by the old rule
# (`<config stem>[-<variant>]-seed<k>.h5`), a completed one and an interrupted one with its
# checkpoint, are renamed by `sweep --resume`, which then skips and resumes them to logs
# bit-identical to a fresh sweep's.
# usage: sweep_naming.sh SPSARL WORKDIR SPSA_CONFIG BASELINE_CONFIG
set -uo pipefail
spsarl=$1 work=$2 spsa_cfg=$3 q_cfg=$4
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work/cfg"
fail() { echo "FAIL: $*"; exit 1; }
cp "$spsa_cfg" "$work/cfg/mytask.toml"
cp "$q_cfg" "$work/cfg/mybaseline.toml"
set_=(--set run.iterations=60 --set run.checkpoint_every=2)
"$spsarl" sweep --config "$work/cfg/mytask.toml" --config "$work/cfg/mybaseline.toml" "${set_[@]}" --seeds 0-1 \
  --out-dir "$work/ref" --quiet || fail "reference sweep"
/usr/bin/python3 - "$work/ref" <<'PY' || exit 1
import glob, os, sys
import h5py
stems = sorted(os.path.basename(p)[:-3] for p in glob.glob(sys.argv[1] + "/*.h5"))
want = sorted(f"{n}-seed{s}" for n in ("rank_test_cartpole-all", "rank_test_cartpole_q-q") for s in (0, 1))
if stems != want:
    sys.exit(f"FAIL: log names {stems}, expected {want}")
for s in stems:
    names = list(h5py.File(f"{sys.argv[1]}/{s}.h5", "r")["runs"])
    if names != [s]:
        sys.exit(f"FAIL: {s}.h5 holds {names}")
print("ok: file stem = run name")
PY

# The old rule's names: config stem + seed (no --variants given).
mkdir -p "$work/old"
train() { "$spsarl" train --config "$work/cfg/mytask.toml" "${set_[@]}" --quiet "$@"; }
train --seed 0 --out "$work/old/mytask-seed0.h5" || fail "legacy run 0"
# spsarl itself in the background (not a function's subshell), so the signal reaches it.
"$spsarl" train --config "$work/cfg/mytask.toml" "${set_[@]}" --quiet --seed 1 --out "$work/old/mytask-seed1.h5" &
pid=$!
for _ in $(seq 1 1500); do [ -e "$work/old/mytask-seed1.h5.ckpt" ] && break; sleep 0.01; done
kill -TERM $pid
wait $pid
rc=$?
[ "$rc" -eq 130 ] || fail "legacy run 1 was not interrupted (exit $rc)"
"$spsarl" sweep --config "$work/cfg/mytask.toml" "${set_[@]}" --seeds 0-1 --out-dir "$work/old" --resume \
  >"$work/resume.txt" 2>&1 || { cat "$work/resume.txt"; fail "resume of old-rule logs"; }
cat "$work/resume.txt"
for s in 0 1; do
  grep -q "renamed mytask-seed$s.h5 -> rank_test_cartpole-all-seed$s.h5" "$work/resume.txt" || fail "no rename of seed $s"
  /usr/bin/python3 "$here/compare_logs.py" "$work/ref/rank_test_cartpole-all-seed$s.h5" \
    "$work/old/rank_test_cartpole-all-seed$s.h5" || fail "seed $s differs from the fresh sweep"
done
grep -q "already completed" "$work/resume.txt" || fail "the completed old-rule log was not skipped"
! compgen -G "$work/old/mytask-*" >/dev/null || fail "old-rule files left: $(ls "$work/old")"
echo "ok: naming rule and old-rule logs"
