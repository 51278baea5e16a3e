#!/usr/bin/env bash
# The paper's open question: does SPSA train other recurrent policies (GRU, LSTM, a deep ESN) as
# well as the ESN, and what do memoryless ones (MLP, linear) reach on the same partially observed
# tasks? Every policy type gets each task's config from experiments/configs/memory/ (and the
# point-mass task of experiments/custom_env) with only its [policy] replaced
# (experiments/configs/policies/), so all share the head and the env-step budget (iterations,
# directions, episodes); experiments/configs/policies/<task>/<policy>.toml holds the SPSA gains
# tuned for a type on seeds 100 and up, where the task's own (the ESN's) did not suit it.
#  1. trains seeds 0..N-1 of every (task, policy, variant) with `spsarl sweep --resume`, one
#     sweep per cell in OUT/logs/<task>-<policy>-<variant>/;
#  2. scores every final θ on K fresh episodes with `spsarl evaluate --mode mean` (OUT/evals/) and
#     keeps a small record of the run (OUT/runs/: parameters, env steps, wall time, curve);
#  3. writes OUT/policies_table.{md,csv,json} and OUT/curves_<task>.png from evals/ and runs/
#     (and, for the committed study's OUT, the table in docs/results.md).
# A second call resumes: finished runs are kept; parts can run in separate sittings (--tasks,
# --policies, --variants), on other machines too: OUT/logs is not committed, and the table is
# made from the committed evals/ and runs/. OUT/configs holds the configs that ran.
# usage: experiments/policies.sh [--tasks a,b] [--policies p,q] [--variants v,w] [--seeds N]
#                                [--episodes K] [--ranks R] [--out DIR] [--build DIR]
#                                [--point-mass BIN] [--quick]
#   tasks: cartpole_novel, mountaincar_continuous_novel, point_mass, pendulum_novel
#   policies: esn, deep_esn, gru, lstm, mlp, linear; variants: all, alternating, output
#   (linear has one block, so it runs `all` only)
#   --quick: 3 iterations, 2 seeds, 5 episodes, into runs/policies_quick.
set -euo pipefail
cd "$(dirname "$0")/.."
tasks=cartpole_novel,mountaincar_continuous_novel,point_mass,pendulum_novel
policies=esn,deep_esn,gru,lstm,mlp,linear variants=all,alternating,output
seeds="" episodes="" ranks=$(nproc) out="" build=build/release point_mass=build/custom_env/point_mass quick=0
source experiments/lib/script.sh
parse_options policies tasks policies variants seeds episodes ranks out build point_mass quick! -- "$@"
sets=()
if [ "$quick" -eq 1 ]; then
  : "${seeds:=2}" "${episodes:=5}" "${out:=runs/policies_quick}"
  sets=(--set run.iterations=3)
else
  : "${seeds:=10}" "${episodes:=100}" "${out:=experiments/results/policies}"
fi
positive --seeds "$seeds"; positive --episodes "$episodes"; positive --ranks "$ranks"
need_binary "$build/spsarl"
IFS=, read -r -a task_list <<< "$tasks"
IFS=, read -r -a policy_list <<< "$policies"
IFS=, read -r -a variant_list <<< "$variants"
task_config() {
  case $1 in
    point_mass) echo experiments/custom_env/point_mass.toml ;;
    *) echo "experiments/configs/memory/$1.toml" ;;
  esac
}
for t in "${task_list[@]}"; do
  [ -f "$(task_config "$t")" ] || { echo "policies: unknown task '$t'" >&2; exit 2; }
  if [ "$t" = point_mass ] && [ ! -x "$point_mass" ]; then
    echo "policies: the point_mass task needs $point_mass (experiments/custom_env/README.md builds it)" >&2; exit 2
  fi
done
for p in "${policy_list[@]}"; do
  [ -f "experiments/configs/policies/$p.toml" ] || { echo "policies: unknown policy '$p'" >&2; exit 2; }
done
for v in "${variant_list[@]}"; do
  case $v in all | alternating | output) ;; *) echo "policies: unknown variant '$v'" >&2; exit 2 ;; esac
done
allow_mpi_as_root
launch=()
[ "$ranks" -gt 1 ] && launch=(mpirun --oversubscribe -np "$ranks")
eval_seed=20260  # keys the evaluation episodes, apart from every training seed
py=/usr/bin/python3
mkdir -p "$out/logs" "$out/evals" "$out/runs" "$out/configs"
start=$(date +%s)
for t in "${task_list[@]}"; do
  bin=$build/spsarl
  [ "$t" = point_mass ] && bin=$point_mass
  for p in "${policy_list[@]}"; do
    cell=$t-$p
    cfg=$out/configs/$cell.toml
    tuned=experiments/configs/policies/$t/$p.toml
    [ -f "$tuned" ] || tuned=
    "$py" experiments/analysis/compose_policy_config.py "$(task_config "$t")" "experiments/configs/policies/$p.toml" \
      "$cell" "$cfg" $tuned
    t0=$(date +%s)
    for v in "${variant_list[@]}"; do
      [ "$p" = linear ] && [ "$v" != all ] && continue  # one block: every variant is `all`
      "${launch[@]}" "$bin" sweep --resume --quiet --seeds "0-$((seeds - 1))" --variants "$v" \
        --out-dir "$out/logs/$cell-$v" --config "$cfg" "${sets[@]}"
      for log in "$out/logs/$cell-$v"/*.h5; do
        run=$(basename "$log" .h5)
        j=$out/evals/$run.json
        "$bin" evaluate --log "$log" --theta final --mode mean --episodes "$episodes" --seed "$eval_seed" --json \
          > "$j.tmp"
        mv "$j.tmp" "$j"
        "$py" experiments/analysis/policy_run_record.py "$log" "$out/runs/$run.json"
      done
    done
    echo "policies: $cell done in $(( $(date +%s) - t0 )) s"
  done
done
docs=()
[ "$out" = experiments/results/policies ] && docs=(--docs docs/results.md)  # the committed study only
"$py" experiments/analysis/policies_table.py --runs "$out/runs" --evals "$out/evals" --out "$out" "${docs[@]}"
echo "policies: done in $(( $(date +%s) - start )) s; table in $out/policies_table.md"
