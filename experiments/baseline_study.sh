#!/usr/bin/env bash
# The baselines, made as strong as honest work allows (issue 13; experiments/METHOD.md#readout-bias):
#  1. every baseline config of the paper with and without the readout bias, on the reported seeds
#     0-9 (actor-critic on Acrobot stochastic and MountainCarContinuous, Q and SARSA on the two
#     deterministic tasks), plus MountainCarContinuous actor-critic without the entropy bonus, on
#     seeds 0-9 and on the held-out seeds 100-109 (the held-out figure of docs/results.md);
#  2. a small study for MountainCar Q-learning and SARSA on the tuning seeds 100-102 (never the
#     reported ones): the readout bias, gamma = 0.99, a normalised step lr / (1 + |x|^2), optimistic
#     (zero) initial values, two epsilon schedules and combinations, 1000 episodes each as in the
#     paper;
#  3. the best setting of step 2 per method, picked by its mean score on the tuning seeds, on seeds 0-9.
# Writes the tables to OUT (default experiments/results/baselines/) and the logs under RUNS.
# Re-running skips the runs already done. Scores: mean evaluation return of the last 100 iterations,
# every seed counted (experiments/analysis/baseline_table.py).
# usage: experiments/baseline_study.sh [--ranks N] [--runs DIR] [--out DIR] [--build DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
ranks=2 runs=runs/baselines out=experiments/results/baselines build=build/release
source experiments/lib/script.sh
parse_options baseline_study ranks runs out build -- "$@"
positive --ranks "$ranks"
bin=$build/spsarl
need_binary "$bin"
allow_mpi_as_root
C=experiments/configs py=/usr/bin/python3 table=experiments/analysis/baseline_table.py
mkdir -p "$out" "$runs"
start=$(date +%s)

# sweep DIR SEEDS CONFIG [--set ...]: a diverged run (exit 3) is a result here, not an error.
sweep() {
  local dir=$1 seeds=$2 config=$3 rc=0
  shift 3
  nice -n 10 mpirun --oversubscribe -np "$ranks" "$bin" sweep --resume --quiet --seeds "$seeds" \
    --out-dir "$runs/$dir" --config "$config" "$@" || rc=$?
  [ "$rc" = 0 ] || [ "$rc" = 3 ] || { echo "baseline_study: sweep $dir failed (exit $rc)" >&2; exit "$rc"; }
}

echo "== 1. readout bias on / off, seeds 0-9"
for cfg in acrobot_deterministic_q acrobot_deterministic_sarsa mountaincar_deterministic_q \
           mountaincar_deterministic_sarsa acrobot_stochastic_ac mountaincar_continuous_ac; do
  sweep "bias/$cfg/on" 0-9 "$C/$cfg.toml"
  sweep "bias/$cfg/off" 0-9 "$C/$cfg.toml" --set baseline.readout_bias=false
done
for b in on off; do
  sweep "bias/mountaincar_continuous_ac_beta0/$b" 0-9 "$C/mountaincar_continuous_ac.toml" \
    --set baseline.entropy_bonus=0.0 --set baseline.readout_bias=$([ $b = on ] && echo true || echo false)
done
sweep "bias/mountaincar_continuous_ac_beta0_heldout/off" 100-109 "$C/mountaincar_continuous_ac.toml" \
  --set baseline.entropy_bonus=0.0 --set baseline.readout_bias=false
# MountainCar Q/SARSA as spsarl ran them before the norm limit: no bias, no limit (METHOD.md#readout-divergence).
for m in q sarsa; do
  sweep "no_limit/mountaincar_deterministic_$m" 0-9 "$C/mountaincar_deterministic_$m.toml" \
    --set baseline.readout_bias=false --set baseline.max_readout_norm=1e300
done
{
  echo "# Readout bias on and off: every baseline config, seeds 0-9"
  echo
  echo "Made by \`experiments/baseline_study.sh\` (step 1). Score: mean evaluation return of the last 100"
  echo "iterations, mean ± sd over the seeds, every seed counted; \"on\" is the default."
  paper_of() { case $1 in acrobot_deterministic_q) echo -123.7 ;; acrobot_deterministic_sarsa) echo -132.3 ;;
    mountaincar_deterministic_q) echo -150.7 ;; mountaincar_deterministic_sarsa) echo -163.9 ;;
    acrobot_stochastic_ac) echo -193.9 ;; *) echo 72.6 ;; esac; }
  for cfg in acrobot_deterministic_q acrobot_deterministic_sarsa mountaincar_deterministic_q \
             mountaincar_deterministic_sarsa acrobot_stochastic_ac mountaincar_continuous_ac \
             mountaincar_continuous_ac_beta0; do
    echo
    echo "## $cfg"
    echo
    $py $table --paper "$(paper_of $cfg)" --group "bias on=$runs/bias/$cfg/on" --group "bias off=$runs/bias/$cfg/off"
  done
  echo
  echo "## mountaincar_continuous_ac_beta0, held-out seeds 100-109, bias off (the held-out figure of docs/results.md)"
  echo
  $py $table --paper 72.6 --group "bias off=$runs/bias/mountaincar_continuous_ac_beta0_heldout/off"
  echo
  echo "## MountainCar Q and SARSA without the bias and without the norm limit (max_readout_norm = 1e300)"
  echo
  $py $table --group "q=$runs/no_limit/mountaincar_deterministic_q" \
    --group "sarsa=$runs/no_limit/mountaincar_deterministic_sarsa"
} >"$out/readout_bias.md"
# The baseline rows of docs/results.md, scored as Fig. 3a (with the authors' scoring too),
# and MountainCarContinuous actor-critic without the entropy bonus (seeds 0-9 and 100-109).
for b in on off; do
  mkdir -p "$out/fig3a_bias_$b" "$out/fig3a_mcc_ac_beta0_bias_$b"
  $py experiments/analysis/summary_table.py $(for cfg in acrobot_deterministic_q acrobot_deterministic_sarsa \
      mountaincar_deterministic_q mountaincar_deterministic_sarsa acrobot_stochastic_ac mountaincar_continuous_ac; do
      echo "$runs/bias/$cfg/$b"; done) --out "$out/fig3a_bias_$b" >/dev/null
  $py experiments/analysis/summary_table.py "$runs/bias/mountaincar_continuous_ac_beta0/$b" \
    --out "$out/fig3a_mcc_ac_beta0_bias_$b" >/dev/null
done
mkdir -p "$out/fig3a_mcc_ac_beta0_heldout_bias_off"
$py experiments/analysis/summary_table.py "$runs/bias/mountaincar_continuous_ac_beta0_heldout/off" \
  --out "$out/fig3a_mcc_ac_beta0_heldout_bias_off" >/dev/null

echo "== 2. MountainCar Q/SARSA study, tuning seeds 100-102"
# name|overrides (space-separated --set values)
settings=(
  "table1_no_bias|baseline.readout_bias=false"
  "bias|"
  "bias_g0.99|baseline.discount=0.99"
  "bias_nlms|baseline.normalized_step=true"
  "bias_g0.99_nlms|baseline.discount=0.99 baseline.normalized_step=true"
  "bias_zero_init|baseline.q_init=zero"
  "bias_g0.99_zero_init|baseline.discount=0.99 baseline.q_init=zero"
  "bias_eps_fast|baseline.epsilon_decay_iterations=100"
  "bias_eps_slow|baseline.epsilon_decay_iterations=1000 baseline.epsilon_end=0.01"
  "bias_g0.99_nlms_zero_init|baseline.discount=0.99 baseline.normalized_step=true baseline.q_init=zero"
  "bias_g0.99_nlms_zero_init_eps_fast|baseline.discount=0.99 baseline.normalized_step=true baseline.q_init=zero baseline.epsilon_decay_iterations=100"
  "bias_g0.99_nlms_lr0.1|baseline.discount=0.99 baseline.normalized_step=true baseline.learning_rate=0.1"
)
sets_of() {  # the --set arguments of setting $1
  local s
  for s in "${settings[@]}"; do
    if [ "${s%%|*}" = "$1" ]; then
      local o
      for o in ${s#*|}; do printf -- '--set\n%s\n' "$o"; done
      return 0
    fi
  done
  echo "baseline_study: unknown setting $1" >&2; exit 1
}
for m in q sarsa; do
  groups=()
  for s in "${settings[@]}"; do
    name=${s%%|*}
    mapfile -t extra < <(sets_of "$name")
    sweep "study/$m/$name" 100-102 "$C/mountaincar_deterministic_$m.toml" "${extra[@]}"
    groups+=(--group "$name=$runs/study/$m/$name")
  done
  paper=$([ $m = q ] && echo -150.7 || echo -163.9)
  $py $table --paper "$paper" "${groups[@]}" --pick >"$runs/study_$m.txt"
done
{
  echo "# MountainCar Q-learning and SARSA: the study on tuning seeds 100-102"
  echo
  echo "Made by \`experiments/baseline_study.sh\` (step 2): MountainCar-v0, positions only, Table 1's"
  echo "reservoir, 1000 training episodes; each row one setting (\`--set\` overrides of"
  echo "\`configs/mountaincar_deterministic_{q,sarsa}.toml\`, listed in the script). Score: mean evaluation"
  echo "return of the last 100 iterations, mean ± sd over the 3 seeds. A run whose readout norm passed"
  echo "\`baseline.max_readout_norm\` (1e4) is \`diverged\` and scored on its rows before that."
  for m in q sarsa; do
    echo
    echo "## $m"
    echo
    sed '$d' "$runs/study_$m.txt"
    echo
    echo "Best on the tuning seeds: \`$(tail -n 1 "$runs/study_$m.txt")\`."
  done
} >"$out/mountaincar_td_study.md"

echo "== 3. the best study setting per method, seeds 0-9"
{
  echo "# MountainCar Q-learning and SARSA: the best tuning-seed setting on seeds 0-9"
  echo
  echo "Made by \`experiments/baseline_study.sh\` (step 3), against Table 1's settings with the bias"
  echo "(the default) and without it (spsarl before the bias), on the same seeds."
  for m in q sarsa; do
    best=$(tail -n 1 "$runs/study_$m.txt")
    mapfile -t extra < <(sets_of "$best")
    sweep "best/$m/$best" 0-9 "$C/mountaincar_deterministic_$m.toml" "${extra[@]}"
    paper=$([ $m = q ] && echo -150.7 || echo -163.9)
    echo
    echo "## $m (best: \`$best\`: \`${extra[*]:-defaults}\`)"
    echo
    $py $table --paper "$paper" --group "$best=$runs/best/$m/$best" \
      --group "bias (default)=$runs/bias/mountaincar_deterministic_$m/on" \
      --group "no bias=$runs/bias/mountaincar_deterministic_$m/off"
  done
} >"$out/mountaincar_td_best.md"
echo "baseline_study: done in $(( $(date +%s) - start )) s; tables in $out/"
