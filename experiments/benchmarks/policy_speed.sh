#!/usr/bin/env bash
# ns per policy step of every type at hidden sizes 32, 128 and 512, beside Eigen's float products
# of the same shapes measured in the same run (bench_policy_types), as a Markdown table with the
# ratio step / products. Medians of REPS repetitions (default 5).
# usage: experiments/benchmarks/policy_speed.sh [BUILD_DIR] [REPS]
set -euo pipefail
build=${1:-build/release} reps=${2:-5}
"$build/bench/bench_policy_types" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
  --benchmark_min_time=0.2 --benchmark_format=json 2>/dev/null | /usr/bin/python3 -c '
import json, sys
rows = {}
for b in json.load(sys.stdin)["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    kind, rest = b["run_name"].split("/", 1)
    policy, hidden = rest.split("/")
    rows.setdefault((policy, int(hidden)), {})[kind] = b["real_time"]
print("| policy | hidden | step (ns) | Eigen products of the same shapes (ns) | step / products |")
print("|---|---:|---:|---:|---:|")
for (policy, hidden), r in sorted(rows.items(), key=lambda kv: (["esn", "gru", "lstm", "mlp"].index(kv[0][0]), kv[0][1])):
    s, p = r["BM_CoreStep"], r["BM_EigenProducts"]
    print(f"| {policy} | {hidden} | {s:.0f} | {p:.0f} | {s / p:.2f} |")
'
