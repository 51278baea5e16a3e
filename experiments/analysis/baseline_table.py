#!/usr/bin/python3
"""One row per group of baseline (or SPSA) runs: scores, divergences and readout norms.

Used by experiments/baseline_study.sh. A group is LABEL=DIR (every *.h5 under DIR, recursively).

    /usr/bin/python3 experiments/analysis/baseline_table.py --group "bias=runs/b/on" \\
        --group "no bias=runs/b/off" [--paper -150.7] [--pick] [--out table.md]

Per run:
  - score: the mean evaluation return of its last 100 iterations with a finite return (a diverged
    run's last row has none: LOG_SCHEMA.md), as in docs/results.md's "all seeds counted";
  - goal episodes: training episodes (f_plus) whose return beats the task's time-out return
    (MountainCar-v0: > -200, i.e. the goal was reached); blank for other tasks;
  - readout norm: the Frobenius norm of theta_final's learnt blocks (every block after W_s, W_h).
Per group: mean ± sd over seeds of the scores, the IQM, the runs by status, goal episodes summed,
and the largest readout norm. With --pick the label of the group with the best mean score is
printed last on stdout, on a line of its own (ties: the first listed).
"""
from __future__ import annotations

import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import spsarl_logs as L  # noqa: E402
import spsarl_stats as S  # noqa: E402

LAST = 100
# Return of an episode that hit the time limit without reaching the goal, per env id.
TIMEOUT_RETURN = {"MountainCar-v0": -200.0}


def run_score(run: "L.Run") -> float:
    y = np.asarray(run.eval_return, dtype=np.float64)
    y = y[np.isfinite(y)]
    return float(np.mean(y[-LAST:])) if y.size else math.nan


def goal_episodes(run: "L.Run"):
    timeout = TIMEOUT_RETURN.get(run.config.get("env.id", ""))
    if timeout is None:
        return None
    f = np.asarray(run.iterations["f_plus"], dtype=np.float64)
    return int(np.sum(f > timeout))


def readout_norm(run: "L.Run") -> float:
    if run.theta_final is None:
        return math.nan
    parts = [b.extract(run.theta_final).ravel() for b in run.layout if b.name not in ("W_s", "W_h")]
    return float(np.linalg.norm(np.concatenate(parts))) if parts else math.nan


def summarise(label: str, runs: list) -> dict:
    scores = np.array([run_score(r) for r in runs])
    goals = [goal_episodes(r) for r in runs]
    statuses = {}
    for r in runs:
        statuses[r.status] = statuses.get(r.status, 0) + 1
    norms = [readout_norm(r) for r in runs]
    return dict(label=label, n=len(runs), seeds=" ".join(str(r.seed) for r in sorted(runs, key=lambda r: r.seed)),
                mean=float(np.mean(scores)) if scores.size else math.nan, sd=S.std(scores), iqm=S.iqm(scores),
                statuses=statuses,
                goals=None if any(g is None for g in goals) else (sum(goals), sum(r.n_iterations for r in runs)),
                max_norm=max(norms) if norms else math.nan)


def row_text(s: dict, paper) -> str:
    status = ", ".join(f"{v} {k}" for k, v in sorted(s["statuses"].items()))
    goals = "" if s["goals"] is None else f"{s['goals'][0]} / {s['goals'][1]}"
    cells = [s["label"], s["seeds"], f"{s['mean']:.1f} ± {s['sd']:.1f}", f"{s['iqm']:.1f}", status, goals,
             f"{s['max_norm']:.3g}"]
    if paper is not None:
        cells.insert(2, f"{paper:g}")
    return "| " + " | ".join(cells) + " |"


def table(summaries: list, paper=None) -> str:
    head = ["setting", "seeds", "mean ± sd (all seeds)", "IQM", "runs", "training episodes reaching the goal",
            "largest final readout norm"]
    if paper is not None:
        head.insert(2, "paper")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    return "\n".join(lines + [row_text(s, paper) for s in summaries]) + "\n"


def pick(summaries: list) -> str:
    best = None
    for s in summaries:
        if math.isfinite(s["mean"]) and (best is None or s["mean"] > best["mean"]):
            best = s
    if best is None:
        raise SystemExit("baseline_table: no group has a finite score")
    return best["label"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--group", action="append", required=True, metavar="LABEL=DIR")
    ap.add_argument("--paper", type=float, default=None, help="the paper's value, shown in its own column")
    ap.add_argument("--pick", action="store_true", help="print the best group's label last")
    ap.add_argument("--out", default=None, help="also write the table to this file")
    args = ap.parse_args(argv)
    summaries = []
    for g in args.group:
        label, sep, path = g.partition("=")
        if not sep or not label or not path:
            ap.error(f"--group wants LABEL=DIR, got {g!r}")
        runs = L.load_runs([path], strict=True)
        if not runs:
            raise SystemExit(f"baseline_table: no run logs under {path}")
        summaries.append(summarise(label, runs))
    text = table(summaries, args.paper)
    sys.stdout.write(text)
    if args.out:
        with open(args.out, "w", encoding="utf-8") as f:
            f.write(text)
    if args.pick:
        print(pick(summaries))
    return 0


if __name__ == "__main__":
    sys.exit(main())
