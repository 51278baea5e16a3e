#!/usr/bin/env bash
# Runs every paper and memory config (experiments/configs/*.toml, memory/*.toml) with two spsarl
# binaries, for every SPSA variant and the baselines each config names, and compares the two logs
# with tests/dist/compare_logs.py --full. Use it before and after a change that must not move a bit:
#   experiments/log_identity.sh OLD_SPSARL NEW_SPSARL [ITERATIONS] [OUTDIR] [CONFIG...]
# CONFIG...: other configs instead, such as the policy study's (experiments/results/policies/configs).
# Exit 0 when every pair is identical (apart from the build's own identity: its git commit).
set -euo pipefail
old=${1:?old spsarl binary}; new=${2:?new spsarl binary}; iters=${3:-40}
out=${4:-$(mktemp -d)}
shift $(( $# < 4 ? $# : 4 ))
[[ -e $out && -n $(ls -A "$out" 2>/dev/null) ]] && { echo "$out is not empty: give a new directory" >&2; exit 2; }
here=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
fail=0; n=0
configs=("$@")
[[ ${#configs[@]} -eq 0 ]] && configs=("$here"/experiments/configs/*.toml "$here"/experiments/configs/memory/*.toml)
for cfg in "${configs[@]}"; do
  name=$(basename "$cfg" .toml); dir=$(basename "$(dirname "$cfg")")
  variants=(default)
  grep -q '^method *= *"\(q\|sarsa\|actor_critic\)"' "$cfg" || variants=(output all alternating)
  for v in "${variants[@]}"; do
    set_args=(--set run.iterations="$iters" --quiet)
    [[ $v != default ]] && set_args+=(--variant "$v")
    for which in old new; do
      bin=$old; [[ $which == new ]] && bin=$new
      "$bin" train --config "$cfg" "${set_args[@]}" --out "$out/$dir-$name-$v-$which.h5" >/dev/null
    done
    n=$((n + 1))
    if ! /usr/bin/python3 "$here/tests/dist/compare_logs.py" --full --ignore @spsarl_git_commit \
        --ignore @spsarl_git_describe --ignore sessions/spsarl_git_commit --ignore sessions/spsarl_git_describe "$out/$dir-$name-$v-old.h5" "$out/$dir-$name-$v-new.h5"; then
      echo "DIFFERS: $dir/$name $v"; fail=$((fail + 1))
    fi
  done
done
echo "$n log pairs compared, $fail differ ($out)"
exit $((fail > 0))
