#!/usr/bin/env bash
# A sweep (2 configs × 2 variants × 2 seeds over rank groups) gives the same runs as running
# each run alone with `spsarl train`.
# usage: sweep_equivalence.sh SPSARL MPIEXEC WORKDIR CONFIG_A CONFIG_B
set -euo pipefail
spsarl=$1 mpiexec=$2 work=$3 a=$4 b=$5
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work/alone"
"$mpiexec" --oversubscribe -np 4 "$spsarl" sweep --config "$a" --config "$b" --variants all,output \
  --seeds 0-1 --group-size 2 --out-dir "$work/sweep"
n=0
for cfg in "$a" "$b"; do
  task=$(sed -n 's/^name = "\(.*\)"$/\1/p' "$cfg")  # run.name: the sweep's log is named after the run
  for v in all output; do
    for s in 0 1; do
      out="$work/alone/$task-$v-seed$s.h5"
      "$spsarl" train --config "$cfg" --variant "$v" --seed "$s" --out "$out" --quiet
      /usr/bin/python3 "$here/compare_logs.py" "$out" "$work/sweep/$(basename "$out")"
      n=$((n + 1))
    done
  done
done
logs=$(ls "$work/sweep"/*.h5 | wc -l)
[ "$logs" -eq "$n" ] || { echo "sweep wrote $logs logs, expected $n"; exit 1; }
echo "sweep equivalence: $n runs identical"
