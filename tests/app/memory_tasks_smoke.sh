#!/usr/bin/env bash
# Smoke test of experiments/memory_tasks.sh: a --quick run (3 iterations, 2 seeds, 5 evaluation
# episodes) of two tasks must write the table with the documented columns, one row per task and
# both seeds counted; bad options are refused before anything is written.
# usage: memory_tasks_smoke.sh SPSARL_BINARY WORK_DIR
set -euo pipefail
bin=$1 work=$2
repo=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work" && mkdir -p "$work"
script=$repo/experiments/memory_tasks.sh
fail() { echo "FAIL: $*" >&2; exit 1; }

# Refusals: exit 2, nothing created.
for bad in "--seeds 0" "--episodes x" "--tasks cartpole_novel,nosuch" "--frobnicate"; do
  # shellcheck disable=SC2086
  if "$script" --quick $bad --out "$work/bad" --build "$(dirname "$bin")" 2> "$work/err"; then fail "accepted $bad"; fi
  [ -e "$work/bad" ] && fail "$bad created $work/bad"
  [ -s "$work/err" ] || fail "$bad: no message"
done

"$script" --quick --ranks 1 --tasks cartpole_novel,mountaincar_continuous_novel --out "$work/out" \
  --build "$(dirname "$bin")" > "$work/log" 2>&1 || { cat "$work/log"; fail "the quick run failed"; }
out=$work/out
for f in memory_table.md memory_table.csv memory_table.json curves_cartpole_novel.png \
         curves_mountaincar_continuous_novel.png; do
  [ -s "$out/$f" ] || fail "missing $f"
done
/usr/bin/python3 - "$out" <<'PY'
import csv, json, sys
out = sys.argv[1]
cols = ["task", "env", "rppo_score", "rppo_sd", "rppo_budget_steps", "spsarl_mean", "spsarl_sd", "spsarl_iqm",
        "seeds", "eval_episodes", "spsarl_env_steps_per_seed", "spsarl_train_wall_s_median",
        "spsarl_train_wall_s_total"]
with open(f"{out}/memory_table.csv") as f:
    r = csv.DictReader(f)
    assert r.fieldnames == cols, r.fieldnames
    rows = list(r)
assert [x["task"] for x in rows] == ["cartpole_novel", "mountaincar_continuous_novel"], rows
for x in rows:
    assert x["seeds"] == "2" and x["eval_episodes"] == "5", x
    assert float(x["spsarl_env_steps_per_seed"]) > 0, x
assert rows[0]["rppo_score"] == "500.0" and rows[1]["rppo_budget_steps"] == "300000", rows
rows_json = json.load(open(f"{out}/memory_table.json"))
for x in rows_json:
    assert len(x["seed_means"]) == 2 and x["seeds"] == [0, 1], x
md = open(f"{out}/memory_table.md").read()
for h in ("RecurrentPPO score", "RecurrentPPO budget", "spsarl mean ± sd over seeds", "spsarl IQM",
          "spsarl env steps per seed", "spsarl wall time", "CartPoleNoVel-v1", "MountainCarContinuousNoVel-v0"):
    assert h in md, h
PY
echo "memory_tasks smoke: ok"
