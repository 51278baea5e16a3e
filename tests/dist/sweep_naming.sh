#!/usr/bin/env bash
# The naming rule: a sweep's log file stem is the run name inside it, for SPSA and baseline
# configs whose file name differs from run.name.
# usage: sweep_naming.sh SPSARL WORKDIR SPSA_CONFIG BASELINE_CONFIG
set -uo pipefail
spsarl=$1 work=$2 spsa_cfg=$3 q_cfg=$4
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
