#!/usr/bin/python3
"""Learning curves, one figure per task: Fig. 2 of Ramamurthy et al. (2018) for the paper's
four tasks (fig2_<task>.<format>), the same plot with a neutral title for any other task
(learning_curves_<task>.<format>); --format png|pdf|svg, --dpi.

One curve per method and grid point: the runs of a `spsarl sweep --grid` are grouped by their
grid point (the sweep's manifest.json, the grid tag in the run name, or the config values in
which the runs differ: grid_points.py), and the legend names it, e.g. `all_spsa l=1e-3 c=0.05`.
For every curve: the evaluation return (the return of the evaluation episode of the updated
theta) over --x iterations (default), cumulative environment steps or wall-clock time, with a
95% band over seeds:
- --stat mean (default): mean over seeds, band mean +- t_{0.975, n-1} * sd / sqrt(n);
- --stat iqm: IQM over seeds, band the IQM's 95% stratified bootstrap CI (rliable's method;
  --bootstrap-resamples, --bootstrap-seed).
With one seed no band is drawn. Seeds with fewer iterations stop contributing (the band uses
the seeds present at each x); there the line is dashed and the band hatched, and the legend
says "k of n runs incomplete" when runs did not complete (status or fewer iterations than
planned). For steps/time the seeds' x values differ: each seed's curve is interpolated onto a
common grid, as the caption says. Bands are clipped to the task's achievable return range
(return_range.py: built-in envs, or the range a custom env declares in its EnvSpec, recorded
in the log; --return-range LO HI for an env without one, --no-band-clip).

Smoothing: each seed's curve is first smoothed by a trailing rolling mean of --smooth N
iterations (default 10: light, so the curve stays close to the raw data; --smooth 1 plots the
raw per-iteration mean). --paper-smoothing uses the authors' windows instead (200 for Acrobot,
50 for MountainCarContinuous, none for MountainCar) and clips Acrobot returns at -500 as they
did. The faint thin line under each curve is the unsmoothed statistic over seeds.

    /usr/bin/python3 experiments/analysis/learning_curves.py LOGS... --out DIR [--smooth N]
        [--x iterations|steps|time] [--stat mean|iqm] [--format png|pdf|svg] [--dpi D]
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
import curve_plot as CP  # noqa: E402
import curves as C  # noqa: E402
import figure_output as FO  # noqa: E402
import paper_results as P  # noqa: E402
import spsarl_logs as L  # noqa: E402
import wording as W  # noqa: E402

# The authors' scoring rules (paper_results.py, experiments/METHOD.md#scoring): clip level and
# rolling window per task.
PAPER_CLIP = {t: r["clip"] for t, r in P.SCORING_RULES.items() if r["clip"] is not None}
PAPER_WINDOW = {t: r["window"] for t, r in P.SCORING_RULES.items() if r["window"] > 1}

COLORS = {"all_spsa": "tab:blue", "alternating_spsa": "tab:orange", "output_spsa": "tab:green",
          "output_q": "tab:red", "output_sarsa": "tab:purple", "actor_critic": "tab:brown"}


def figure_name(task: str, fmt: str) -> str:
    """fig2_<task> for the paper's tasks, learning_curves_<task> for any other."""
    stem = f"fig2_{task}" if task in L.TASKS else f"learning_curves_{task}"
    return f"{stem.replace(os.sep, '_')}.{fmt}"


def _colors(series: list) -> list:
    """The paper's colour per method when each method has one curve; with grid points, one
    colour per curve (tab10, tab20, then evenly spaced viridis)."""
    if len({s.method for s in series}) == len(series):
        return [COLORS.get(s.method) for s in series]
    n = len(series)
    cmap = plt.get_cmap("tab10" if n <= 10 else "tab20" if n <= 20 else "viridis")
    return [cmap(i if n <= 20 else i / (n - 1)) for i in range(n)]


def plot_task(task: str, series: list, out_dir: str, args) -> str:
    """One figure for `task`: a curve per L.Series (method and grid point). Returns the file written."""
    paper = args.paper_smoothing
    fig, ax = plt.subplots(figsize=(7, 4.5))
    seed_counts, drawn = [], []
    for s, color in zip(series, _colors(series)):
        clip = PAPER_CLIP.get(task) if paper else None
        window = PAPER_WINDOW.get(task, 1) if paper else args.smooth
        curve = C.build(s.runs, window, args.x_mode, args.stat, transform=_clipper(clip),
                        resamples=args.bootstrap_resamples, seed=args.bootstrap_seed,
                        value_range=CP.value_range(args), floor=clip)
        if curve is None:
            continue
        seed_counts.append(curve.n_runs)
        drawn.append(curve)
        CP.draw(ax, curve, CP.legend_label(s.label, curve), color=color, faint_raw=window > 1)
    ax.set_xlabel(C.X_LABELS[args.x_mode])
    ax.set_ylabel(_ylabel(task, args))
    per = "curve" if any(s.grid for s in series) else "method"
    head = f"{L.TASK_TITLES.get(task, task)}\n{W.count_range(seed_counts, 'seed')} per {per}"
    band, *extra = CP.notes(drawn, args.stat, args.bootstrap_resamples)
    ax.set_title(f"{head}; {band}", fontsize=10)
    if extra:
        fig.text(0.01, 0.005, "; ".join(extra), fontsize=7, ha="left", va="bottom", wrap=True)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8 if len(series) <= 8 else 6, loc="lower right", ncol=1 if len(series) <= 8 else 2)
    fig.tight_layout(rect=(0, 0.03 if extra else 0, 1, 1))
    return FO.save(fig, os.path.join(out_dir, figure_name(task, args.format)), args.format, args.dpi)


def _clipper(clip):
    """The authors' clip of raw returns (identity without one)."""
    if clip is None:
        return lambda y: y
    return lambda y: np.maximum(y, clip)


def _ylabel(task: str, args) -> str:
    ylabel = "evaluation episode return"
    if args.stat == "iqm":
        ylabel = "IQM of " + ylabel
    if args.paper_smoothing:
        w = PAPER_WINDOW.get(task, 1)
        extra = []
        if task in PAPER_CLIP:
            extra.append(f"clipped at {PAPER_CLIP[task]:g}")
        if w > 1:
            extra.append(f"rolling mean {w}")
        ylabel += f" ({', '.join(extra)})" if extra else ""
    elif args.smooth > 1:
        ylabel += f" (rolling mean {args.smooth})"
    return ylabel


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    L.add_log_arguments(ap)
    ap.add_argument("--smooth", type=int, default=10,
                    help="trailing rolling-mean window per seed before averaging (1 = raw; default 10)")
    ap.add_argument("--paper-smoothing", action="store_true",
                    help="use the authors' clip (-500, Acrobot) and windows (200 Acrobot, 50 MCC)")
    CP.add_curve_arguments(ap)
    FO.add_figure_arguments(ap)
    args = ap.parse_args(argv)
    if args.smooth < 1:
        ap.error("--smooth must be >= 1")
    CP.check_curve_arguments(ap, args)
    FO.check_figure_arguments(ap, args)
    args.format = args.format or "png"
    runs = L.load_from_args(args)
    if not runs:
        raise SystemExit("error: no readable run logs")
    os.makedirs(args.out, exist_ok=True)
    groups = L.group_series(runs)
    for task in L.ordered(groups, L.TASKS):
        print(plot_task(task, groups[task], args.out, args))
    return 0


if __name__ == "__main__":
    sys.exit(main())
