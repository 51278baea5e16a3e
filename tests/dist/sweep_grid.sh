#!/usr/bin/env bash
# --grid under mpirun -np 2: the Cartesian product (x variants x seeds), one log per run whose
# file stem is its run name (with the grid values encoded), the values applied in each log's
# resolved config, a manifest listing every run as completed, and one grid run reproduced
# bit-identically by `spsarl train --tag`.
# usage: sweep_grid.sh SPSARL MPIEXEC WORKDIR CONFIG
set -uo pipefail
spsarl=$1 mpiexec=$2 work=$3 cfg=$4
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
"$mpiexec" --oversubscribe -np 2 "$spsarl" sweep --config "$cfg" --set run.iterations=4 \
  --grid spsa.l=1e-3,1e-2 --grid spsa.c=0.05,0.1 --variants all,output --seeds 0-1 --out-dir "$work/g" \
  >"$work/out.txt" 2>&1 || { cat "$work/out.txt"; fail "grid sweep"; }
cat "$work/out.txt"
/usr/bin/python3 - "$work/g" <<'PY' || exit 1
import glob, itertools, json, os, sys
import h5py
d = sys.argv[1]
enc = {"1e-3": "1e_m3", "1e-2": "1e_m2", "0.05": "0.05", "0.1": "0.1"}
want = {}
for v, l, c, s in itertools.product(["all", "output"], ["1e-3", "1e-2"], ["0.05", "0.1"], [0, 1]):
    want[f"rank_test_cartpole-{v}-spsa.l_e{enc[l]}-spsa.c_e{enc[c]}-seed{s}"] = (v, l, c, s)
logs = {os.path.basename(p)[:-3]: p for p in glob.glob(d + "/*.h5")}
if set(logs) != set(want):
    sys.exit(f"FAIL: logs {sorted(logs)} != planned {sorted(want)}")
hashes = {}
for stem, p in logs.items():
    v, l, c, s = want[stem]
    with h5py.File(p, "r") as f:
        (name,) = list(f["runs"])
        r = f["runs"][name]
        if name != stem:
            sys.exit(f"FAIL: {p} holds run {name}, not {stem}")
        cfg = {k: (x.decode() if isinstance(x, bytes) else str(x)) for k, x in r["config"].attrs.items()}
        if float(cfg["spsa.l"]) != float(l) or float(cfg["spsa.c"]) != float(c) or cfg["spsa.variant"] != v:
            sys.exit(f"FAIL: {p}: config has l={cfg['spsa.l']} c={cfg['spsa.c']} variant={cfg['spsa.variant']}")
        if int(r.attrs["seed"]) != s or r.attrs["status"] != "completed":
            sys.exit(f"FAIL: {p}: seed {r.attrs['seed']} status {r.attrs['status']}")
        hashes[stem] = r.attrs["config_hash"]
        hashes[stem] = hashes[stem].decode() if isinstance(hashes[stem], bytes) else hashes[stem]
m = json.load(open(d + "/manifest.json"))
assert m["format"] == "spsarl-sweep-manifest" and m["run_count"] == 16 and m["ranks"] == 2, m
runs = m["runs"]
if [r["index"] for r in runs] != list(range(16)):
    sys.exit("FAIL: manifest indices")
for r in runs:
    stem = r["name"]
    v, l, c, s = want[stem]
    ok = (r["log"] == stem + ".h5" and r["status"] == "completed" and r["exit_code"] == 0 and r["seed"] == s
          and r["variant"] == v and r["grid"] == {"spsa.l": l, "spsa.c": c} and r["config_hash"] == hashes[stem])
    if not ok:
        sys.exit(f"FAIL: manifest entry {r}")
print("ok: 16 grid runs named, applied and listed in the manifest")
PY
# One grid run alone: the same run name and bit-identical rows.
stem=rank_test_cartpole-output-spsa.l_e1e_m2-spsa.c_e0.05-seed1
"$spsarl" train --config "$cfg" --set run.iterations=4 --set spsa.l=1e-2 --set spsa.c=0.05 --variant output --seed 1 \
  --tag spsa.l_e1e_m2-spsa.c_e0.05 --out "$work/alone.h5" --quiet || fail "train alone"
/usr/bin/python3 "$here/compare_logs.py" "$work/alone.h5" "$work/g/$stem.h5" || fail "grid run differs from train alone"
/usr/bin/python3 -c 'import h5py,sys; n=list(h5py.File(sys.argv[1],"r")["runs"]); sys.exit(0 if n==[sys.argv[2]] else f"name {n}")' \
  "$work/alone.h5" "$stem" || fail "train --tag gives another run name"
# The same sweep again: every run is skipped, the manifest keeps its plan.
"$spsarl" sweep --config "$cfg" --set run.iterations=4 --grid spsa.l=1e-3,1e-2 --grid spsa.c=0.05,0.1 \
  --variants all,output --seeds 0-1 --out-dir "$work/g" >"$work/again.txt" 2>&1 || { cat "$work/again.txt"; fail "rerun"; }
[ "$(grep -c "already completed" "$work/again.txt")" = 16 ] || { cat "$work/again.txt"; fail "not all 16 skipped"; }
echo "ok: grid sweep"
