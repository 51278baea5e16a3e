#!/usr/bin/python3
"""Overlay learning curves of labelled groups of runs (for example the paper's single-direction
runs against 16-direction runs of the same task, or two block schedules).

usage: compare_curves.py --group LABEL PATH [PATH...] --group LABEL PATH... --title T --out FILE.png
         [--smooth N]

Each group is any mix of logs and directories. The curve is the mean over the group's runs of
the evaluation return (rolling mean of N, default 10) with a 95% t-interval band over runs, as
learning_curves.py draws them. The legend gives each group's last-100-iteration mean."""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import spsarl_logs  # noqa: E402
import spsarl_stats  # noqa: E402


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--group", nargs="+", action="append", metavar=("LABEL", "PATH"), required=True)
    p.add_argument("--title", default="")
    p.add_argument("--out", required=True)
    p.add_argument("--smooth", type=int, default=10)
    a = p.parse_args(argv)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for group in a.group:
        if len(group) < 2:
            p.error("--group needs a label and at least one path")
        label, paths = group[0], group[1:]
        runs = spsarl_logs.load_runs(paths, strict=True, dedupe=False)
        if not runs:
            p.error(f"group {label}: no runs in {paths}")
        n = min(len(r.iterations["eval_return"]) for r in runs)
        curves = np.stack([spsarl_stats.rolling_mean(r.iterations["eval_return"][:n], a.smooth) for r in runs])
        raw_last = np.array([r.iterations["eval_return"][:n][-100:].mean() for r in runs])
        mean = curves.mean(axis=0)
        x = np.arange(n)
        line, = ax.plot(x, mean, label=f"{label} (n={len(runs)}, last-100 mean {raw_last.mean():.1f})")
        if len(runs) > 1:
            half = spsarl_stats.t975(len(runs) - 1) * curves.std(axis=0, ddof=1) / np.sqrt(len(runs))
            ax.fill_between(x, mean - half, mean + half, color=line.get_color(), alpha=0.2)
    ax.set_xlabel("iteration")
    ax.set_ylabel(f"evaluation return (rolling mean {a.smooth})")
    ax.set_title(a.title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    fig.savefig(a.out, dpi=110)
    print(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
