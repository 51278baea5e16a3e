#!/usr/bin/env bash
# The performance suite: one Markdown table of medians with their targets.
#   env steps/s (Google Benchmark, concrete type), rollout steps/s (env + filter + ESN + head),
#   bytes on the wire per iteration, the 1 -> 2 rank speed-up of a 16-direction Acrobot run,
#   and the paper reproduction's wall time (with --reproduce, or from REPRO_DIR/wall_time.txt).
# usage: experiments/benchmarks/run_all.sh [--build DIR] [--reproduce]
# Timings on shared machines are noisy: every figure is a median of repetitions in one run.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=build/release
reproduce=0
source experiments/lib/script.sh
parse_options run_all build reproduce! -- "$@"
need_binary "$build/spsarl"
allow_mpi_as_root
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
py=/usr/bin/python3

bench() {  # bench program, filter -> JSON file
  "$build/bench/$1" --benchmark_filter="$2" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
    --benchmark_format=json --benchmark_out="$work/$1.json" --benchmark_out_format=json >/dev/null
}
bench bench_env 'BM_Concrete|BM_Filtered'
bench bench_policy 'Rollout|EsnStep'

# Wire bytes and rank speed-up: Acrobot (deterministic config) with 16 directions, 200 iterations.
cfg=experiments/configs/acrobot_deterministic.toml
sets=(--set spsa.directions=16 --set run.iterations=200)
times1=() times2=()
for rep in 1 2 3; do
  for np in 1 2; do
    rm -f "$work/np$np.h5" "$work/np$np.h5.ckpt" "$work/np$np.h5.ckpt.prev"
    t0=$(date +%s%N)
    mpirun --oversubscribe -np $np "$build/spsarl" train --config $cfg "${sets[@]}" --out "$work/np$np.h5" --quiet
    t=$(( ($(date +%s%N) - t0) / 1000000 ))
    if [ $np = 1 ]; then times1+=("$t"); else times2+=("$t"); fi
  done
done

repro="n/a (run with --reproduce)"
if [ $reproduce = 1 ]; then
  t0=$(date +%s)
  bash experiments/reproduce_paper.sh --build "$build" --out "$work/repro" >/dev/null
  repro="$(( $(date +%s) - t0 )) s"
fi

"$py" - "$work" "${times1[*]}" "${times2[*]}" "$repro" <<'PY'
import json, statistics, sys
import h5py
work, t1, t2, repro = sys.argv[1], sys.argv[2].split(), sys.argv[3].split(), sys.argv[4]

def medians(path):
    out = {}
    for b in json.load(open(path))["benchmarks"]:
        if b.get("aggregate_name") == "median":
            out[b["run_name"]] = b
    return out

env = medians(f"{work}/bench_env.json")
pol = medians(f"{work}/bench_policy.json")
rows = []
targets = {"Acrobot": "≥ 3M", "MountainCar": "≥ 30M"}
for name, b in env.items():
    if name.startswith("BM_Concrete"):
        env_name = name.split("::")[-1].split(">")[0]
        rows.append((f"env step, {env_name}", f"{b['items_per_second']/1e6:.2f}M steps/s", targets.get(env_name, "")))
for name, b in env.items():
    if name.startswith("BM_Filtered"):
        rows.append((f"env step + filter, {name.split('/')[1]}", f"{b['items_per_second']/1e6:.2f}M steps/s", ""))
rtargets = {"Acrobot_greedy": "≥ 2M", "MountainCar_greedy": "≥ 6M"}
for name, b in pol.items():
    if "Rollout" in name:
        key = name.split("/")[1]
        rows.append((f"rollout (env+ESN+head), {key}", f"{b['items_per_second']/1e6:.2f}M steps/s", rtargets.get(key, "")))
    elif "EsnStep" in name:
        rows.append((f"ESN step (40 units), {name.split('/')[1]}", f"{b['real_time']:.0f} ns", ""))

f = h5py.File(f"{work}/np2.h5", "r")
run = f["runs"][list(f["runs"])[0]]
rows.append(("wire bytes per iteration, root of 2 ranks (N=16)", f"{run.attrs['wire_root_bytes_per_iteration']:.0f} B", "seeds + scalars only"))
rows.append(("load imbalance of the static split (env steps)", f"{run.attrs['load_imbalance_static']:.3f}x ideal", ""))
m1, m2 = statistics.median(map(int, t1)), statistics.median(map(int, t2))
rows.append(("1→2 rank speed-up, Acrobot N=16 × 200 it", f"{m1/m2:.2f}x ({m1} ms → {m2} ms)", "→ 2x"))
rows.append(("paper reproduction wall time", repro, "≤ 180 s"))

print("| measure | median | target |")
print("|---|---:|---|")
for r in rows:
    print(f"| {r[0]} | {r[1]} | {r[2]} |")
PY
