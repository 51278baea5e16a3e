#!/usr/bin/env bash
# The three Fig. 3a cells that plain SPSA missed (issue 13), before and after the two changes:
#   Acrobot stochastic all_spsa and alternating_spsa: Table 1's output scaling 1e-5
#     (configs/acrobot_stochastic_table1.toml) against the authors' W_a ~ U[-0.5, 0.5], the default
#     (configs/acrobot_stochastic.toml, METHOD.md#output-scaling), first with plain SPSA, then with
#     the plateau escape as well (it acts on runs that sit at -2000 for 50 iterations);
#   MountainCar alternating_spsa (and all_spsa, which the rule also touches): the paper's plain SPSA
#     (spsa.plateau_patience = 0) against the default plateau escape (METHOD.md#plateau-escape).
# Seeds 0..S-1, all counted. Logs in DIR/logs/<set>/ (one sweep each), the table in DIR/cells.md
# (committed as experiments/results/paper/cells.md). Re-running skips completed runs.
# usage: experiments/paper_cells.sh [--ranks N] [--seeds S] [--out DIR] [--build DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
ranks=$(nproc)
seeds=10
out=runs/paper_cells
build=build/release
source experiments/lib/script.sh
parse_options paper_cells ranks seeds out build -- "$@"
positive --seeds "$seeds"
positive --ranks "$ranks"
bin=$build/spsarl
need_binary "$bin"
allow_mpi_as_root
C=experiments/configs
L=$out/logs
# sweep SET CONFIG ARGS...: one sweep per set of logs (one manifest per directory).
sweep() {
  local set=$1 cfg=$2
  shift 2
  mkdir -p "$L/$set"
  echo "== $set: $(basename "$cfg") $*, seeds 0-$((seeds - 1)), $ranks ranks"
  mpirun --oversubscribe -np "$ranks" "$bin" sweep --resume --quiet --config "$cfg" "$@" \
    --seeds "0-$((seeds - 1))" --out-dir "$L/$set"
}
sweep acrobot_table1 $C/acrobot_stochastic_table1.toml --variants all,alternating
sweep acrobot_code_plain $C/acrobot_stochastic.toml --variants all,alternating --set spsa.plateau_patience=0
sweep acrobot_default $C/acrobot_stochastic.toml --variants all,alternating
sweep mountaincar_plain $C/mountaincar_deterministic.toml --variants all,alternating --set spsa.plateau_patience=0
sweep mountaincar_default $C/mountaincar_deterministic.toml --variants all,alternating

table1="Table 1 scaling 1e-5 (acrobot_stochastic_table1.toml)"
code="W_a ~ U[-0.5, 0.5] as the authors' code, plain SPSA (acrobot_stochastic.toml, spsa.plateau_patience = 0)"
both="W_a ~ U[-0.5, 0.5] and the plateau escape: the defaults (acrobot_stochastic.toml)"
plain="plain SPSA (spsa.plateau_patience = 0)"
escape="plateau escape, the default"
/usr/bin/python3 experiments/analysis/cells_table.py --overwrite --out "$out/cells.md" \
  --title "The paper cells SPSA missed, before and after (seeds 0-$((seeds - 1)), all counted)" \
  --cell acrobot_stochastic all_spsa "$table1" "$L/acrobot_table1" "$code" "$L/acrobot_code_plain" \
  --cell acrobot_stochastic alternating_spsa "$table1" "$L/acrobot_table1" "$code" "$L/acrobot_code_plain" \
  --cell acrobot_stochastic all_spsa "$code" "$L/acrobot_code_plain" "$both" "$L/acrobot_default" \
  --cell acrobot_stochastic alternating_spsa "$code" "$L/acrobot_code_plain" "$both" "$L/acrobot_default" \
  --cell mountaincar_deterministic alternating_spsa "$plain" "$L/mountaincar_plain" "$escape" "$L/mountaincar_default" \
  --cell mountaincar_deterministic all_spsa "$plain" "$L/mountaincar_plain" "$escape" "$L/mountaincar_default"
echo "paper_cells: table in $out/cells.md"
