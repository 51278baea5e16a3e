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
while [ $# -gt 0 ]; do
  case $1 in
    --ranks) ranks=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    -h|--help) sed -n '2,7p' "$0"; exit 0 ;;
    *) echo "plateau_tuning: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
bin=$build/spsarl
[ -x "$bin" ] || { echo "plateau_tuning: $bin not found; build first" >&2; exit 1; }
[ "$ranks" -ge 1 ] 2>/dev/null || { echo "plateau_tuning: --ranks must be a positive integer" >&2; exit 2; }
if [ "$(id -u)" -eq 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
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
