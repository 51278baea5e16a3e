#!/usr/bin/env bash
# env steps per second of each MuJoCo locomotion task: the bare loop (a fixed action) and the
# rollout of a linear policy (bench_locomotion), measured in the same run, as a Markdown table with
# the ratio rollout / bare. Medians of REPS repetitions (default 5). Both count every reset they
# need, so tasks whose episodes end early (Hopper, Walker2d, Ant, Humanoid fall) pay their resets.
# usage: experiments/benchmarks/locomotion_speed.sh [BUILD_DIR] [REPS]
set -euo pipefail
build=${1:-build/release} reps=${2:-5}
bin=$build/bench/bench_locomotion
[ -x "$bin" ] || { echo "locomotion_speed: $bin is missing (spsarl built without MuJoCo?)" >&2; exit 2; }
"$bin" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true --benchmark_min_time=0.5 \
  --benchmark_format=json 2>/dev/null | /usr/bin/python3 -c '
import json, sys
rows = {}
for b in json.load(sys.stdin)["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    kind, task = b["run_name"].split("/", 1)
    rows.setdefault(task, {})[kind] = b["items_per_second"]
print("| task | bare loop (steps/s) | linear-policy rollout (steps/s) | rollout / bare |")
print("|---|---:|---:|---:|")
for task, r in rows.items():
    bare, roll = r["BM_BareLoop"], r["BM_LinearRollout"]
    print(f"| {task} | {bare:,.0f} | {roll:,.0f} | {roll / bare:.2f} |")
'
