#!/usr/bin/env bash
# Beyond the paper, after experiments/reproduce_paper.sh:
#  1. the same iteration budget with parallelism: 16 directions per iteration spread over MPI
#     (experiments/configs/parallel/), against the paper's single-direction runs;
#  2. the alternating variant with a random block schedule (spsa.schedule = "random") against the
#     paper's cyclic one, on all four tasks.
# Writes DIR/parallel_<task>.png, DIR/schedule_<task>.png, DIR/random_schedule/fig3a.md and
# DIR/parallel/summary.md (the _n16 tasks are not the paper's: a neutral table, no paper column).
# usage: experiments/beyond_paper.sh [--ranks N] [--seeds S] [--paper DIR] [--out DIR] [--build DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
ranks=$(nproc) seeds=10 paper=runs/paper out=runs/beyond build=build/release
source experiments/lib/script.sh
parse_options beyond_paper ranks seeds paper out build -- "$@"
positive --seeds "$seeds"
positive --ranks "$ranks"
bin=$build/spsarl
need_binary "$bin"
[ -d "$paper/logs/spsa" ] || { echo "beyond_paper: $paper/logs/spsa not found; run experiments/reproduce_paper.sh first" >&2; exit 1; }
allow_mpi_as_root
C=experiments/configs py=/usr/bin/python3 s="0-$((seeds - 1))"
start=$(date +%s)

mpirun --oversubscribe -np "$ranks" "$bin" sweep --resume --quiet --seeds "$s" --out-dir "$out/parallel" \
  --config $C/parallel/acrobot_deterministic_n16.toml --config $C/parallel/mountaincar_deterministic_n16.toml \
  --config $C/parallel/mountaincar_continuous_n16.toml
mpirun --oversubscribe -np "$ranks" "$bin" sweep --resume --quiet --seeds "$s" --out-dir "$out/random_schedule" \
  --variants alternating --set 'spsa.schedule="random"' \
  --config $C/acrobot_deterministic.toml --config $C/mountaincar_deterministic.toml \
  --config $C/acrobot_stochastic.toml --config $C/mountaincar_continuous.toml

L=$paper/logs/spsa  # reproduce_paper.sh: one directory per sweep
$py experiments/analysis/compare_curves.py --title "Acrobot (deterministic): 1 vs 16 directions, 1000 iterations" \
  --group "all_spsa, N=1 (paper setting)" $L/acrobot_deterministic-all-seed*.h5 \
  --group "all_spsa, N=16, l=1.28e-4" $out/parallel/acrobot_deterministic_n16-all-seed*.h5 --out "$out/parallel_acrobot_deterministic.png"
$py experiments/analysis/compare_curves.py --title "MountainCar (deterministic): 1 vs 16 directions, 1000 iterations" \
  --group "all_spsa, N=1 (paper setting)" $L/mountaincar_deterministic-all-seed*.h5 \
  --group "all_spsa, N=16, l=1.6e-2" $out/parallel/mountaincar_deterministic_n16-all-seed*.h5 --out "$out/parallel_mountaincar_deterministic.png"
$py experiments/analysis/compare_curves.py --title "MountainCarContinuous: 1 vs 16x4 episodes, 200 iterations" \
  --group "output_spsa, N=1 (paper setting)" $L/mountaincar_continuous-output-seed*.h5 \
  --group "output_spsa, N=16, M=4, l=4e-2, c=0.1, β=0.1, ρ=1.2" $out/parallel/mountaincar_continuous_n16-output-seed*.h5 --out "$out/parallel_mountaincar_continuous.png"
for task in acrobot_deterministic mountaincar_deterministic acrobot_stochastic mountaincar_continuous; do
  $py experiments/analysis/compare_curves.py --title "$task: alternating_spsa block schedules" \
    --group "cyclic W_s, W_h, W_a (paper)" $L/$task-alternating-seed*.h5 \
    --group "random block per iteration" $out/random_schedule/$task-alternating-seed*.h5 --out "$out/schedule_$task.png"
done
$py experiments/analysis/summary_table.py "$out/random_schedule" --out "$out/random_schedule" --strict
$py experiments/analysis/summary_table.py "$out/parallel" --out "$out/parallel" --strict
echo "beyond_paper: done in $(( $(date +%s) - start )) s; figures in $out/"
