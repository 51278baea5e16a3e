#!/usr/bin/env bash
# Reproduces the paper's four experiments end to end (Ramamurthy et al. 2018; experiments/METHOD.md):
#   the three SPSA variants on each task, ESN Q-learning and SARSA on the two deterministic tasks,
#   actor-critic on the two stochastic tasks; S seeds each, in two `mpirun ... spsarl sweep` calls
#   (logs in DIR/logs/spsa and DIR/logs/baselines: one sweep, one manifest per directory);
#   then Fig. 2 (DIR/fig2_<task>.png), Fig. 3a (DIR/fig3a.md, DIR/fig3a.csv) and Fig. 3b (DIR/fig3b.png).
# Acrobot stochastic starts from W_a ~ U[-0.5, 0.5] as the authors' code did (Table 1's 1e-5 is
# configs/acrobot_stochastic_table1.toml) and SPSA has the plateau escape on (METHOD.md#output-scaling,
# #plateau-escape); experiments/paper_cells.sh compares both with the earlier settings.
# --baseline-bias off trains the baselines without their readout bias (baseline.readout_bias =
# false), as the Fig. 3a table of docs/results.md and experiments/results/paper/ were made; the
# default, on, is the config default (the bias-on cells: docs/results.md, "The baselines with the
# readout bias"). A directory holds one plan:
# switching the option over an existing --out is refused (give another --out).
# Re-running it skips the runs that are already completed and resumes checkpointed ones.
# usage: experiments/reproduce_paper.sh [--ranks N] [--seeds S] [--baseline-bias on|off] [--out DIR] [--build DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
ranks=$(nproc)
seeds=10
out=runs/paper
build=build/release
baseline_bias=on
source experiments/lib/script.sh
parse_options reproduce_paper ranks seeds baseline_bias out build -- "$@"
positive --seeds "$seeds"
positive --ranks "$ranks"
case $baseline_bias in
  on) bias_set=() ;;
  off) bias_set=(--set baseline.readout_bias=false) ;;
  *) die_usage "--baseline-bias must be on or off, got '$baseline_bias'" ;;
esac
bin=$build/spsarl
need_binary "$bin"
allow_mpi_as_root
C=experiments/configs
mkdir -p "$out/logs/spsa" "$out/logs/baselines"
# Before each sweep had its own directory (and its manifest), both wrote to DIR/logs: move those
# logs to where their sweep now looks, which then renames them to their run names and resumes them.
for f in "$out"/logs/*.h5 "$out"/logs/*.h5.ckpt "$out"/logs/*.h5.ckpt.prev; do
  [ -e "$f" ] || continue
  case $(basename "$f") in
    *-all-seed*|*-alternating-seed*|*-output-seed*) mv -n "$f" "$out/logs/spsa/" ;;
    *) mv -n "$f" "$out/logs/baselines/" ;;
  esac
  echo "reproduce_paper: moved $f to the directory of its sweep"
done
start=$(date +%s%N)

echo "== SPSA: 4 tasks x 3 variants x $seeds seeds on $ranks ranks"
mpirun --oversubscribe -np "$ranks" "$bin" sweep --resume --quiet \
  --config $C/acrobot_deterministic.toml --config $C/mountaincar_deterministic.toml \
  --config $C/acrobot_stochastic.toml --config $C/mountaincar_continuous.toml \
  --variants all,alternating,output --seeds "0-$((seeds - 1))" --out-dir "$out/logs/spsa"

echo "== baselines: Q and SARSA (deterministic tasks), actor-critic (stochastic tasks), readout bias $baseline_bias"
# Exit 3: a baseline diverged (its readout passed baseline.max_readout_norm, METHOD.md#readout-divergence).
# That is a result to report (the run is logged as diverged and scored on its completed iterations).
rc=0
mpirun --oversubscribe -np "$ranks" "$bin" sweep --resume --quiet \
  --config $C/acrobot_deterministic_q.toml --config $C/acrobot_deterministic_sarsa.toml \
  --config $C/mountaincar_deterministic_q.toml --config $C/mountaincar_deterministic_sarsa.toml \
  --config $C/acrobot_stochastic_ac.toml --config $C/mountaincar_continuous_ac.toml \
  --seeds "0-$((seeds - 1))" --out-dir "$out/logs/baselines" ${bias_set[@]+"${bias_set[@]}"} || rc=$?
[ "$rc" = 0 ] || [ "$rc" = 3 ] || exit "$rc"
if [ "$rc" = 3 ]; then
  # The sweep's code is its runs' largest, so 3 could hide a run that failed (1): every baseline
  # log must say completed or diverged.
  /usr/bin/python3 - "$out/logs/baselines" <<'PY' || exit 1
import glob, sys
import h5py
bad = []
for p in sorted(glob.glob(sys.argv[1] + "/*.h5")):
    with h5py.File(p, "r") as f:
        for name, run in f["runs"].items():
            status = run.attrs["status"]
            status = status.decode() if isinstance(status, bytes) else str(status)
            if status not in ("completed", "diverged"):
                bad.append(f"{p} ({name}): {status}")
if bad:
    sys.exit("reproduce_paper: baseline runs neither completed nor diverged:\n  " + "\n  ".join(bad))
PY
  echo "reproduce_paper: some baseline runs diverged (see their logs' status_message)"
fi

echo "== analysis (the scripts search DIR/logs recursively)"
py=/usr/bin/python3
$py experiments/analysis/learning_curves.py "$out/logs" --out "$out" --strict
$py experiments/analysis/summary_table.py "$out/logs" --out "$out" --strict
$py experiments/analysis/gaussian_policy.py "$out/logs" --out "$out" --strict

wall=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }')
echo "$wall" > "$out/wall_time.txt"
echo "reproduce_paper: done in ${wall} s on $ranks ranks; figures and tables in $out/"
