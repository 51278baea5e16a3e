#!/usr/bin/python3
"""The policy-type table of experiments/policies.sh, and one learning-curve figure per task.

Reads every run log LOGS/<task>-<policy>/<task>-<policy>-<variant>-seed<s>.h5 and its
`spsarl evaluate --json` output EVALS/<same name>.json, and writes policies_table.{md,csv,json} and
curves_<task>.png (the IQM over seeds of eval_return per iteration, one line per policy and
variant) to --out. Per (task, policy, variant): mean ± sd over seeds of each seed's mean evaluation
return (every seed counted), the IQM of those seed means, θ's parameter count, env steps per seed
(every training step), and the training wall time (median over seeds, and the sum).

    /usr/bin/python3 experiments/analysis/policies_table.py --logs DIR --evals DIR --out DIR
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
import figure_output  # noqa: E402
import spsarl_logs  # noqa: E402
import spsarl_stats  # noqa: E402

TASKS = {"cartpole_novel": "CartPoleNoVel-v1", "mountaincar_continuous_novel": "MountainCarContinuousNoVel-v0",
         "point_mass": "PointMassNoVel-v0", "pendulum_novel": "PendulumNoVel-v1"}
POLICIES = ("esn", "deep_esn", "gru", "lstm", "mlp", "linear")
VARIANTS = ("all", "alternating", "output")
NAME = re.compile(r"^(?P<task>[a-z_]+?)-(?P<policy>[a-z_]+)-(?P<variant>all|alternating|output)-seed(?P<seed>\d+)\.h5$")
COLUMNS = ("task", "policy", "variant", "mean", "sd", "iqm", "seeds", "eval_episodes", "parameters",
           "env_steps_per_seed", "wall_s_median", "wall_s_total")


def cells(logs: str, evals: str) -> dict:
    out = {}
    for path in sorted(glob.glob(os.path.join(logs, "*", "*.h5"))):
        m = NAME.match(os.path.basename(path))
        if not m or m["task"] not in TASKS or m["policy"] not in POLICIES:
            continue
        ev_path = os.path.join(evals, os.path.basename(path)[:-3] + ".json")
        if not os.path.exists(ev_path):  # a part still training (policies.sh evaluates after each sweep)
            print(f"policies_table: {path} has no evaluation yet ({ev_path}): left out", file=sys.stderr)
            continue
        with open(ev_path, encoding="utf-8") as f:
            ev = json.load(f)
        run = spsarl_logs.load_run(path)
        it = run.iterations
        out.setdefault((m["task"], m["policy"], m["variant"]), []).append({
            "seed": int(m["seed"]), "mean": float(ev["mean"]), "episodes": int(ev["episodes"]),
            "parameters": int(len(run.theta_final)), "steps": int(np.sum(it["episode_steps"])),
            "wall": float(it["wall_time"][-1]) if len(it["wall_time"]) else 0.0,
            "curve": np.asarray(it["eval_return"], dtype=float)})
    return out


def summarise(key, rows) -> dict:
    means = np.array([r["mean"] for r in rows])
    return {"task": key[0], "policy": key[1], "variant": key[2], "mean": float(means.mean()),
            "sd": spsarl_stats.std(means) if len(means) > 1 else 0.0, "iqm": spsarl_stats.iqm(means),
            "seeds": sorted(r["seed"] for r in rows), "eval_episodes": rows[0]["episodes"],
            "parameters": rows[0]["parameters"], "env_steps_per_seed": float(np.mean([r["steps"] for r in rows])),
            "wall_s_median": float(np.median([r["wall"] for r in rows])),
            "wall_s_total": float(np.sum([r["wall"] for r in rows]))}


def steps_text(n: float) -> str:
    return f"{n / 1e6:.1f}M" if n >= 1e6 else f"{n / 1e3:.0f}k"


def order(key):
    return (list(TASKS).index(key[0]), POLICIES.index(key[1]), VARIANTS.index(key[2]))


def markdown(rows: list) -> str:
    lines = ["| task | policy | variant | mean ± sd over seeds | IQM | seeds × episodes | parameters "
             "| env steps per seed | wall time per seed (all seeds) |",
             "|---|---|---|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {TASKS[r['task']]} | {r['policy']} | {r['variant']} | {r['mean']:.1f} ± {r['sd']:.1f} "
                     f"| {r['iqm']:.1f} | {len(r['seeds'])} × {r['eval_episodes']} | {r['parameters']} "
                     f"| {steps_text(r['env_steps_per_seed'])} | {r['wall_s_median']:.3g} s ({r['wall_s_total']:.3g} s) |")
    lines.append("")
    lines.append("Each seed's final θ scored by `spsarl evaluate --mode mean` on fresh episodes; mean ± sd and IQM "
                 "over the seeds' means, every seed counted. Env steps: every training step. Wall time: training "
                 "only, on a shared 2-core machine.")
    return "\n".join(lines) + "\n"


def curves(data: dict, task: str, out: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for key in sorted((k for k in data if k[0] == task), key=order):
        runs = data[key]
        n = min(len(r["curve"]) for r in runs)
        m = np.vstack([r["curve"][:n] for r in runs])
        ax.plot(np.arange(n), [spsarl_stats.iqm(m[:, i]) for i in range(n)], label=f"{key[1]} ({key[2]})", lw=1)
    ax.set_xlabel("iteration")
    ax.set_ylabel("evaluation return (IQM over seeds)")
    ax.set_title(f"{TASKS[task]}: policy types under SPSA")
    ax.legend(fontsize=7, ncol=2)
    figure_output.save(fig, os.path.join(out, f"curves_{task}.png"), "png", 110)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--logs", required=True)
    ap.add_argument("--evals", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    data = cells(a.logs, a.evals)
    if not data:
        sys.exit(f"policies_table: no run logs under {a.logs}")
    rows = [summarise(k, data[k]) for k in sorted(data, key=order)]
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "policies_table.md"), "w", encoding="utf-8") as f:
        f.write(markdown(rows))
    with open(os.path.join(a.out, "policies_table.csv"), "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: (len(r[k]) if k == "seeds" else r[k]) for k in COLUMNS})
    with open(os.path.join(a.out, "policies_table.json"), "w", encoding="utf-8") as f:
        json.dump(rows, f, indent=1)
    for task in sorted({k[0] for k in data}, key=list(TASKS).index):
        curves(data, task, a.out)


if __name__ == "__main__":
    main()
