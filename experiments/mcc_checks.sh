#!/usr/bin/env bash
# The MountainCarContinuous figures of docs/results.md, "Beyond the paper", recomputed:
#  1. configs/parallel/mountaincar_continuous_n16.toml (output_spsa, N = 16, M = 4) on the reported
#     seeds 0-9, the seeds its settings were chosen on (100-111) and fresh seeds (200-211);
#  2. the median sigma of the Gaussian policy along re-simulated episodes of the seeds 0-9 final
#     policies, and the best fixed velocity-aware controller a = A sign(v)
#     (experiments/analysis/mcc_claims.py).
# Writes OUT/mcc_seeds.md and OUT/mcc_claims.txt (default experiments/results/beyond/).
# usage: experiments/mcc_checks.sh [--ranks N] [--runs DIR] [--out DIR] [--build DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
ranks=2 runs=runs/mcc_checks out=experiments/results/beyond build=build/release
source experiments/lib/script.sh
parse_options mcc_checks ranks runs out build -- "$@"
positive --ranks "$ranks"
bin=$build/spsarl
need_binary "$bin"
allow_mpi_as_root
py=/usr/bin/python3 cfg=experiments/configs/parallel/mountaincar_continuous_n16.toml
mkdir -p "$out"
start=$(date +%s)
for seeds in 0-9 100-111 200-211; do
  nice -n 10 mpirun --oversubscribe -np "$ranks" "$bin" sweep --resume --quiet --seeds "$seeds" \
    --config "$cfg" --out-dir "$runs/seeds$seeds"
done
{
  echo "# MountainCarContinuous, output_spsa with 16 directions x 4 episodes, 200 iterations, by seed set"
  echo
  echo "Made by \`experiments/mcc_checks.sh\`. Score: mean evaluation return of the last 100 iterations,"
  echo "mean ± sd over the seeds (the readout column is the norm of W_a)."
  echo
  $py experiments/analysis/baseline_table.py --group "reported seeds 0-9=$runs/seeds0-9" \
    --group "tuning seeds 100-111=$runs/seeds100-111" --group "fresh seeds 200-211=$runs/seeds200-211"
} >"$out/mcc_seeds.md"
$py experiments/analysis/mcc_claims.py "$runs/seeds0-9" --episodes 100 >"$out/mcc_claims.txt"
cat "$out/mcc_seeds.md" "$out/mcc_claims.txt"
echo "mcc_checks: done in $(( $(date +%s) - start )) s"
