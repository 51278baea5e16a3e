#!/usr/bin/python3
"""The memory-task table: spsarl's final policies against RecurrentPPO (rl-baselines3-zoo).

Reads, for every task, the sweep's run logs LOGS/<task>/<run name>.h5 (run names end in -seed<s>) and the matching
`spsarl evaluate --json` outputs EVAL/<task>-seed<s>.json (written by experiments/memory_tasks.sh),
and writes memory_table.md, memory_table.csv and memory_table.json to --out.

Columns, per task:
- RecurrentPPO's score (mean ± sd over evaluation episodes) and training budget, as published in
  rl-baselines3-zoo's benchmark.md (RPPO below);
- spsarl: mean ± sd over seeds of each seed's mean evaluation return (every seed counted, no
  filter), and the IQM of those seed means;
- env steps: the mean over seeds of the sum of the log's episode_steps (every step of training,
  the perturbed episodes and the per-iteration evaluation);
- wall time: the median over seeds of the training wall time (the log's last wall_time, which
  also survives a resume) and its sum over seeds (the cost of training them one after another).

    /usr/bin/python3 experiments/analysis/memory_table.py --logs DIR --evals DIR --out DIR
        [--tasks t1,t2,...]
"""
from __future__ import annotations

import argparse
import csv
import glob
import json
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import spsarl_logs  # noqa: E402
import spsarl_stats  # noqa: E402

# rl-baselines3-zoo, benchmark.md (RecurrentPPO = ppo_lstm rows): the score of the final agent
# with the deterministic action, and its training budget in env steps. None: not in the benchmark.
RPPO = {
    "cartpole_novel": ("CartPoleNoVel-v1", 500.0, 0.0, 100_000),
    "pendulum_novel": ("PendulumNoVel-v1", -217.9, 140.1, 100_000),
    "mountaincar_continuous_novel": ("MountainCarContinuousNoVel-v0", 91.5, 1.8, 300_000),
    "acrobot_positions": ("Acrobot-v1, positions (not in the zoo's memory set)", None, None, None),
}
TASK_ORDER = tuple(RPPO)
COLUMNS = ("task", "env", "rppo_score", "rppo_sd", "rppo_budget_steps", "spsarl_mean", "spsarl_sd",
           "spsarl_iqm", "seeds", "eval_episodes", "spsarl_env_steps_per_seed",
           "spsarl_train_wall_s_median", "spsarl_train_wall_s_total")
SEED_FILE = re.compile(r"^(?P<task>.+)-seed(?P<seed>\d+)\.(h5|json)$")


class TableError(Exception):
    pass


def load_eval(path: str) -> dict:
    with open(path, encoding="utf-8") as f:
        d = json.load(f)
    for k in ("mean", "episodes", "returns"):
        if k not in d:
            raise TableError(f"{path}: evaluate output has no '{k}'")
    if len(d["returns"]) != d["episodes"]:
        raise TableError(f"{path}: {len(d['returns'])} returns for {d['episodes']} episodes")
    return d


def task_rows(logs: str, evals: str, task: str) -> list:
    """(seed, eval mean, episodes, env steps, train wall) for every log of the task."""
    rows = []
    for p in sorted(glob.glob(os.path.join(logs, task, "*-seed*.h5"))):
        m = SEED_FILE.match(os.path.basename(p))
        if not m:  # the directory is the task's: every <run name>-seed<s>.h5 in it is one of its seeds
            continue
        run = spsarl_logs.load_run(p)
        ev_path = os.path.join(evals, f"{task}-seed{m['seed']}.json")
        if not os.path.exists(ev_path):
            raise TableError(f"{p}: no evaluation {ev_path}")
        ev = load_eval(ev_path)
        it = run.iterations
        rows.append((int(m["seed"]), float(ev["mean"]), int(ev["episodes"]),
                     int(np.sum(it["episode_steps"])), float(it["wall_time"][-1]) if len(it["wall_time"]) else 0.0))
    return rows


def summarise(task: str, rows: list) -> dict:
    env, score, sd, budget = RPPO.get(task, (task, None, None, None))
    means = np.array([r[1] for r in rows])
    episodes = sorted({r[2] for r in rows})
    return {
        "task": task, "env": env, "rppo_score": score, "rppo_sd": sd, "rppo_budget_steps": budget,
        "spsarl_mean": float(means.mean()), "spsarl_sd": spsarl_stats.std(means) if len(means) > 1 else 0.0,
        "spsarl_iqm": spsarl_stats.iqm(means), "seeds": [r[0] for r in rows],
        "seed_means": [float(x) for x in means],
        "eval_episodes": episodes[0] if len(episodes) == 1 else episodes,
        "spsarl_env_steps_per_seed": float(np.mean([r[3] for r in rows])),
        "spsarl_train_wall_s_median": float(np.median([r[4] for r in rows])),
        "spsarl_train_wall_s_total": float(np.sum([r[4] for r in rows])),
    }


def steps_text(n) -> str:
    if n is None:
        return "—"
    if n >= 1e6:
        return f"{n / 1e6:.1f}M"
    return f"{n / 1e3:.0f}k" if n >= 1e4 else f"{n:.0f}"


def markdown(rows: list) -> str:
    lines = ["| task | RecurrentPPO score | RecurrentPPO budget | spsarl mean ± sd over seeds | spsarl IQM "
             "| seeds × eval episodes | spsarl env steps per seed | spsarl wall time |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        ppo = "—" if r["rppo_score"] is None else f"{r['rppo_score']:.1f} ± {r['rppo_sd']:.1f}"
        wall = (f"{r['spsarl_train_wall_s_median']:.3g} s per seed "
                f"({r['spsarl_train_wall_s_total']:.3g} s all seeds)")
        lines.append(f"| {r['env']} | {ppo} | {steps_text(r['rppo_budget_steps'])} "
                     f"| {r['spsarl_mean']:.1f} ± {r['spsarl_sd']:.1f} | {r['spsarl_iqm']:.1f} "
                     f"| {len(r['seeds'])} × {r['eval_episodes']} | {steps_text(r['spsarl_env_steps_per_seed'])} "
                     f"| {wall} |")
    lines.append("")
    lines.append("RecurrentPPO: rl-baselines3-zoo, benchmark.md (ppo_lstm), final agent, deterministic action. "
                 "spsarl: each seed's final θ evaluated by `spsarl evaluate` on fresh episodes with the "
                 "deterministic action; mean ± sd and IQM over the seeds' means, every seed counted. "
                 "Env steps: every training step (perturbed and per-iteration evaluation episodes). "
                 "Wall time: training only, median over seeds (sum over seeds), on a shared 2-core machine.")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--logs", required=True)
    p.add_argument("--evals", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--tasks", default=",".join(TASK_ORDER))
    a = p.parse_args(argv)
    rows = []
    try:
        for task in a.tasks.split(","):
            tr = task_rows(a.logs, a.evals, task)
            if tr:
                rows.append(summarise(task, tr))
        if not rows:
            raise TableError(f"no run logs of the tasks {a.tasks} in {a.logs}")
    except (TableError, spsarl_logs.LogError, OSError, ValueError) as e:
        print(f"memory_table: {e}", file=sys.stderr)
        return 1
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "memory_table.md"), "w", encoding="utf-8") as f:
        f.write(markdown(rows))
    with open(os.path.join(a.out, "memory_table.json"), "w", encoding="utf-8") as f:
        json.dump(rows, f, indent=1)
    with open(os.path.join(a.out, "memory_table.csv"), "w", encoding="utf-8", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r[k] is None else (len(r[k]) if k == "seeds" else r[k])) for k in COLUMNS})
    print(markdown(rows), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
