#!/usr/bin/env bash
# Beyond the paper: the memory tasks of rl-baselines3-zoo's benchmark.md (CartPoleNoVel,
# PendulumNoVel, MountainCarContinuousNoVel; Acrobot on the positions view for completeness),
# spsarl's ESN + SPSA against the zoo's RecurrentPPO.
#  1. trains seeds 0..N-1 of every task with `spsarl sweep` (experiments/configs/memory/, tuned on
#     seeds 100 and up, see each config's comments), over MPI ranks;
#  2. evaluates every final θ with `spsarl evaluate` on fresh episodes with the deterministic
#     action (`--mode mean`);
#  3. writes OUT/memory_table.{md,csv,json} (experiments/analysis/memory_table.py) and one
#     learning-curve figure per task, OUT/curves_<task>.png.
# A second call resumes: completed runs are kept (sweep --resume); the evaluations, cheap and
# derived from the logs, are redone. OUT/logs is not committed (.gitignore): a fresh checkout trains
# anew and reproduces the committed table, curves and OUT/evals/*.json.
# usage: experiments/memory_tasks.sh [--seeds N] [--tasks a,b,...] [--episodes K] [--ranks R]
#                                    [--out DIR] [--build DIR] [--quick]
#   --quick: a smoke run (3 iterations, 2 directions, 1 episode per F(θ±), 2 seeds, 5 evaluation
#            episodes unless given) into runs/memory_quick unless --out is given.
set -euo pipefail
cd "$(dirname "$0")/.."
all_tasks=cartpole_novel,pendulum_novel,mountaincar_continuous_novel,acrobot_positions
seeds="" episodes="" ranks=$(nproc) out="" build=build/release quick=0 tasks=$all_tasks
source experiments/lib/script.sh
parse_options memory_tasks seeds tasks episodes ranks out build quick! -- "$@"
sets=()
if [ "$quick" -eq 1 ]; then
  : "${seeds:=2}" "${episodes:=5}" "${out:=runs/memory_quick}"
  sets=(--set run.iterations=3 --set spsa.directions=2 --set spsa.episodes_per_evaluation=1)
else
  : "${seeds:=10}" "${episodes:=100}" "${out:=experiments/results/memory}"
fi
# Validate everything before the first run starts.
positive --seeds "$seeds"; positive --episodes "$episodes"; positive --ranks "$ranks"
C=experiments/configs/memory
IFS=, read -r -a task_list <<< "$tasks"
for t in "${task_list[@]}"; do
  [ -f "$C/$t.toml" ] || { echo "memory_tasks: unknown task '$t' (no $C/$t.toml; tasks: $all_tasks)" >&2; exit 2; }
done
bin=$build/spsarl py=/usr/bin/python3
need_binary "$bin"
"$bin" evaluate --help > /dev/null 2>&1 || { echo "memory_tasks: $bin has no 'evaluate' command" >&2; exit 1; }
allow_mpi_as_root
launch=()
[ "$ranks" -gt 1 ] && launch=(mpirun --oversubscribe -np "$ranks")
# Evaluation seed: `evaluate` keys its episodes by it, apart from every training seed.
eval_seed=20260
mkdir -p "$out/logs" "$out/evals"
start=$(date +%s)
# One sweep directory per task: a directory holds one sweep plan (its manifest.json), and a log's
# file name is its run name, <run.name>-<variant>-seed<k>.h5 (docs/guide.md, "Log names").
log_of() {  # TASK SEED: the one log of that seed in the task's directory
  local f=("$out/logs/$1"/*-seed"$2".h5)
  [ -f "${f[0]}" ] && [ ${#f[@]} -eq 1 ] || { echo "memory_tasks: no single log of seed $2 in $out/logs/$1" >&2; exit 1; }
  echo "${f[0]}"
}
for t in "${task_list[@]}"; do
  t0=$(date +%s)
  "${launch[@]}" "$bin" sweep --resume --quiet --seeds "0-$((seeds - 1))" --out-dir "$out/logs/$t" \
    --config "$C/$t.toml" "${sets[@]}"
  for ((s = 0; s < seeds; s++)); do
    j=$out/evals/$t-seed$s.json
    "$bin" evaluate --log "$(log_of "$t" "$s")" --theta final --mode mean --episodes "$episodes" \
      --seed "$eval_seed" --json > "$j.tmp"
    mv "$j.tmp" "$j"
  done
  "$py" experiments/analysis/compare_curves.py --title "$t: evaluation return of θ_k, seeds 0-$((seeds - 1))" \
    --group "spsarl ($t.toml)" $(for ((s = 0; s < seeds; s++)); do log_of "$t" "$s"; done) \
    --out "$out/curves_$t.png"
  echo "memory_tasks: $t done in $(( $(date +%s) - t0 )) s"
done
"$py" experiments/analysis/memory_table.py --logs "$out/logs" --evals "$out/evals" --out "$out" --tasks "$tasks"
echo "memory_tasks: done in $(( $(date +%s) - start )) s; table in $out/memory_table.md"
