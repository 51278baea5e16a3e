#!/usr/bin/env bash
# The figures of docs/results.md, "Your own environment: PointMassNoVel", recomputed: installs the release build into a
# prefix under RUNS, builds experiments/custom_env against it, trains PointMassNoVel-v0 with
# experiments/custom_env/point_mass.toml on seeds 0-9 (`point_mass sweep`, MPI) and scores each
# final θ with `point_mass evaluate` on 100 fresh episodes (seed 0). Writes OUT/seeds.md
# (default experiments/results/custom_env/). About 90 s with 2 ranks on 2 cores.
# usage: experiments/custom_env_seeds.sh [--ranks N] [--runs DIR] [--out DIR] [--build DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
ranks=2 runs=runs/custom_env out=experiments/results/custom_env build=build/release
source experiments/lib/script.sh
parse_options custom_env_seeds ranks runs out build -- "$@"
positive --ranks "$ranks"
need_binary "$build/spsarl"
allow_mpi_as_root
mkdir -p "$runs" "$out"
prefix=$(realpath "$runs")/install example=$runs/build
cmake --install "$build" --prefix "$prefix" >/dev/null
cmake -S experiments/custom_env -B "$example" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$example" >/dev/null
pm=$example/point_mass cfg=experiments/custom_env/point_mass.toml
done_before=$(compgen -G "$runs/seeds0-9/*.h5" | wc -l || true)
start=$(date +%s)
mpirun --oversubscribe -np "$ranks" "$pm" sweep --config "$cfg" --seeds 0-9 --out-dir "$runs/seeds0-9" --resume --quiet
seconds=$(( $(date +%s) - start ))
"$pm" evaluate --log "$runs/seeds0-9" --episodes 100 --seed 0 --json >"$runs/evaluate.json"
timing="$seconds s"
[ "$done_before" -eq 0 ] || timing="$seconds s; $done_before runs were already in $runs and only resumed or skipped"
/usr/bin/python3 - "$runs/evaluate.json" "$timing" "$ranks" >"$out/seeds.md" <<'PY'
import json, sys
import numpy as np
runs = json.load(open(sys.argv[1]))["runs"]
means = np.array([r["mean"] for r in runs])
print("# PointMassNoVel-v0 (experiments/custom_env), seeds 0-9")
print()
print("Made by `experiments/custom_env_seeds.sh`: `point_mass sweep` of `point_mass.toml` on seeds 0-9")
print(f"under `mpirun -np {sys.argv[3]}` ({sys.argv[2]}), each final θ scored by `point_mass evaluate")
print("--episodes 100 --seed 0`. For scale: doing nothing -279, the best position-only rules -72 to")
print("-76, a braking rule that sees the velocity -5 (point_mass.hpp).")
print()
print("| run | mean | sd | IQM |")
print("|---|---:|---:|---:|")
for r in runs:
    print(f"| {r['run']} | {r['mean']:.1f} | {r['std']:.1f} | {r['iqm']:.1f} |")
print()
print(f"Over the 10 seeds (each a 100-episode mean): **{means.mean():.1f} ± {means.std(ddof=1):.1f}**, "
      f"from {means.min():.1f} to {means.max():.1f}.")
PY
cat "$out/seeds.md"
