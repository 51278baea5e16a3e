#!/usr/bin/env bash
# The scaling benchmark: for n = 40, 200, 1000, 2000, 5000 units, a dense reservoir
# (connectivity 0.7, all entries perturbed) and a sparse one (10 non-zeros per row,
# spsa.keep_sparsity = true so the sparse kernel stays valid), it measures in one process
# (bench/scale_probe) init time, ESN step time, the per-iteration split (rollouts, δ generation
# and θ± forming, update, logging, θ hash), peak RSS against the up-front estimate and the
# checkpoint's size and time; and from a 2-rank `spsarl train` the bytes on the wire per
# iteration, which must be the same at every n. Writes scale.jsonl and scale.md (the table with
# the fitted growth exponents) to OUT_DIR.
# usage: experiments/benchmarks/scale.sh [--build DIR] [--out OUT_DIR] [--sizes "40 200 ..."]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=build/release
out=experiments/results/scale
sizes="40 200 1000 2000 5000"
source experiments/lib/script.sh
parse_options scale build out sizes -- "$@"
need_binary "$build/bench/scale_probe"
allow_mpi_as_root
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cfg=experiments/benchmarks/scale.toml
jsonl="$out/scale.jsonl"
: > "$jsonl"
t_start=$(date +%s)
for n in $sizes; do
  for kind in dense sparse; do
    if [ $kind = dense ]; then
      sets=(--set policy.reservoir_size=$n --set policy.reservoir_connectivity=0.7 --set spsa.keep_sparsity=false)
    else
      rho=$(/usr/bin/python3 -c "print(min(1.0, 10 / $n))")
      sets=(--set policy.reservoir_size=$n --set policy.reservoir_connectivity=$rho --set spsa.keep_sparsity=true)
    fi
    iters=3
    probe=$(nice -n 5 "$build/bench/scale_probe" $cfg $iters "$work/probe" "${sets[@]}")
    # Wire bytes from a real 2-rank run (2 iterations): the root's attribute in the log.
    log="$work/wire-$n-$kind.h5"
    t0=$(date +%s%N)
    nice -n 5 mpirun --oversubscribe -np 2 "$build/spsarl" train --config $cfg "${sets[@]}" \
      --set run.iterations=2 --out "$log" --quiet
    mpi_s=$(( ($(date +%s%N) - t0) / 1000000 ))
    wire=$(/usr/bin/python3 - "$log" <<'PY'
import sys, h5py
f = h5py.File(sys.argv[1], "r")
run = f["runs"][list(f["runs"])[0]]
print(float(run.attrs["wire_root_bytes_per_iteration"]))
PY
)
    echo "${probe%\}}, \"kind\": \"$kind\", \"wire_root_bytes_per_iteration\": $wire, \"mpi_run_2it_ms\": $mpi_s}" | tee -a "$jsonl"
  done
done
/usr/bin/python3 experiments/benchmarks/scale_table.py "$jsonl" > "$out/scale.md"
cat "$out/scale.md"
echo "scale.sh: $(( $(date +%s) - t_start )) s"
