#!/usr/bin/env bash
# The plateau-escape tuning (experiments/METHOD.md#plateau-escape): MountainCar (deterministic), both
# variants, tuning seeds 130-179 only (never the reported seeds 0-9), plain SPSA against a grid of
# patience P (spsa.plateau_patience) and largest enlargement s_max (spsa.plateau_max_scale), growth 2.
# The three grids are the ones that were run, in order. Logs in DIR/<sweep>/, the table in
# DIR/plateau_tuning.md (committed as experiments/results/paper/plateau_tuning.md). About 1100 runs.
# usage: experiments/plateau_tuning.sh [--ranks N] [--out DIR] [--build DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
ranks=$(nproc) out=runs/plateau_tuning build=build/release
source experiments/lib/script.sh
parse_options plateau_tuning ranks out build -- "$@"
positive --ranks "$ranks"
bin=$build/spsarl
need_binary "$bin"
allow_mpi_as_root
cfg=experiments/configs/mountaincar_deterministic.toml
# sweep DIR VARIANTS ARGS...: one sweep per directory, one rank per run (runs are short).
sweep() {
  local dir=$1 variants=$2
  shift 2
  mkdir -p "$out/$dir"
  mpirun --oversubscribe -np "$ranks" "$bin" sweep --resume --quiet --group-size 1 --config $cfg \
    --variants "$variants" --seeds 130-179 "$@" --out-dir "$out/$dir"
}
sweep plain all,alternating --set spsa.plateau_patience=0
sweep grid1 all,alternating --grid spsa.plateau_patience=10,30,100 --grid spsa.plateau_max_scale=8,64
sweep grid2 alternating --grid spsa.plateau_patience=50,100 --grid spsa.plateau_max_scale=4,16
sweep grid3 all,alternating --set spsa.plateau_patience=50 --grid spsa.plateau_max_scale=4,8
/usr/bin/python3 experiments/analysis/plateau_tuning.py "$out"/plain "$out"/grid1 "$out"/grid2 "$out"/grid3 \
  --watch 158 --out "$out/plateau_tuning.md"
