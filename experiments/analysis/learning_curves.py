#!/usr/bin/python3
"""Learning curves like Fig. 2 of Ramamurthy et al. (2018): one PNG per task (fig2_<task>.png).

For every method: the evaluation return per iteration (the return of the evaluation episode of
the updated theta), averaged over seeds, with a 95% band over seeds. The band is a Student-t
interval, mean +- t_{0.975, n-1} * sd / sqrt(n), computed per iteration over the seeds' (smoothed)
curves; with one seed no band is drawn. Seeds with fewer iterations simply stop contributing
(the band uses the seeds present at each iteration).

Smoothing: each seed's curve is first smoothed by a trailing rolling mean of --smooth N
iterations (default 10: light, so the curve stays close to the raw data; --smooth 1 plots the
raw per-iteration mean). --paper-smoothing uses the authors' windows instead (200 for Acrobot,
50 for MountainCarContinuous, none for MountainCar) and clips Acrobot returns at -500 as they
did. The faint thin line under each mean is the unsmoothed mean over seeds.

    /usr/bin/python3 experiments/analysis/learning_curves.py LOGS... --out DIR [--smooth N]
"""
from __future__ import annotations

import argparse
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_results as P  # noqa: E402
import spsarl_logs as L  # noqa: E402
import spsarl_stats as S  # noqa: E402

# The authors' scoring rules (paper_results.py, experiments/METHOD.md#scoring): clip level and
# rolling window per task.
PAPER_CLIP = {t: r["clip"] for t, r in P.SCORING_RULES.items() if r["clip"] is not None}
PAPER_WINDOW = {t: r["window"] for t, r in P.SCORING_RULES.items() if r["window"] > 1}

COLORS = {"all_spsa": "tab:blue", "alternating_spsa": "tab:orange", "output_spsa": "tab:green",
          "output_q": "tab:red", "output_sarsa": "tab:purple", "actor_critic": "tab:brown"}


def stack(curves) -> np.ndarray:
    """seeds x max_len matrix, NaN-padded."""
    n = max((c.size for c in curves), default=0)
    m = np.full((len(curves), n), np.nan)
    for i, c in enumerate(curves):
        m[i, :c.size] = c
    return m


def plot_task(task: str, by_method: dict, out_dir: str, smooth: int, paper: bool) -> str:
    fig, ax = plt.subplots(figsize=(7, 4.5))
    seed_counts = []
    for method in L.ordered(by_method, L.METHODS):
        runs = by_method[method]
        raw = []
        for r in runs:
            y = r.eval_return.copy()
            if paper and task in PAPER_CLIP:
                y = np.maximum(y, PAPER_CLIP[task])
            raw.append(y)
        window = PAPER_WINDOW.get(task, 1) if paper else smooth
        sm = [S.rolling_mean(y, window) for y in raw]
        raw_m, sm_m = stack(raw), stack(sm)
        if raw_m.shape[1] == 0:
            continue
        x = np.arange(sm_m.shape[1])
        mean, lo, hi = S.t_ci(sm_m)
        color = COLORS.get(method)
        n = len(runs)
        seed_counts.append(n)
        line, = ax.plot(x, mean, lw=1.6, color=color, label=f"{method} (n={n})")
        if window > 1:
            ax.plot(x, np.nanmean(raw_m, axis=0), lw=0.5, alpha=0.25, color=line.get_color())
        if n >= 2:
            ax.fill_between(x, lo, hi, color=line.get_color(), alpha=0.2, lw=0)
    ax.set_xlabel("iteration")
    ylabel = "evaluation episode return"
    if paper:
        w = PAPER_WINDOW.get(task, 1)
        extra = []
        if task in PAPER_CLIP:
            extra.append(f"clipped at {PAPER_CLIP[task]:g}")
        if w > 1:
            extra.append(f"rolling mean {w}")
        ylabel += f" ({', '.join(extra)})" if extra else ""
    elif smooth > 1:
        ylabel += f" (rolling mean {smooth})"
    ax.set_ylabel(ylabel)
    if seed_counts and min(seed_counts) == max(seed_counts):
        seeds = f"{seed_counts[0]} seeds"
    else:
        seeds = f"{min(seed_counts, default=0)}-{max(seed_counts, default=0)} seeds"
    ax.set_title(f"{L.TASK_TITLES.get(task, task)}\n{seeds} per method; band: 95% t-interval over seeds",
                 fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    path = os.path.join(out_dir, f"fig2_{task}.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    L.add_log_arguments(ap)
    ap.add_argument("--smooth", type=int, default=10,
                    help="trailing rolling-mean window per seed before averaging (1 = raw; default 10)")
    ap.add_argument("--paper-smoothing", action="store_true",
                    help="use the authors' clip (-500, Acrobot) and windows (200 Acrobot, 50 MCC)")
    args = ap.parse_args(argv)
    if args.smooth < 1:
        ap.error("--smooth must be >= 1")
    runs = L.load_from_args(args)
    if not runs:
        raise SystemExit("error: no readable run logs")
    os.makedirs(args.out, exist_ok=True)
    groups = L.group_runs(runs)
    for task in L.ordered(groups, L.TASKS):
        print(plot_task(task, groups[task], args.out, args.smooth, args.paper_smoothing))
    return 0


if __name__ == "__main__":
    sys.exit(main())
