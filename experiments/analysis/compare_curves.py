#!/usr/bin/python3
"""Overlay learning curves of labelled groups of runs (for example the paper's single-direction
runs against 16-direction runs of the same task, or two block schedules).

usage: compare_curves.py --group LABEL PATH [PATH...] --group LABEL PATH... --title T --out FILE
         [--smooth N] [--x iterations|steps|time] [--stat mean|iqm] [--format png|pdf|svg] [--dpi D]

Each group is any mix of logs and directories. The curve is, over the group's runs, the mean
of the evaluation return (rolling mean of N, default 10) with a 95% t-interval band, or with
--stat iqm the IQM with its 95% stratified bootstrap CI, drawn as learning_curves.py draws them
(curves.py: x axis, interpolation onto a common grid for steps/time, band clipped to the
achievable return range, dashed/hatched where not every run has data, "k of n runs
incomplete"). The legend gives each group's last-100-iteration mean over runs. The format
comes from --format or the extension of --out (FILE.png, FILE.pdf, FILE.svg)."""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import curve_plot as CP  # noqa: E402
import curves as C  # noqa: E402
import figure_output as FO  # noqa: E402
import spsarl_logs  # noqa: E402


def parse(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--group", nargs="+", action="append", metavar=("LABEL", "PATH"), required=True)
    p.add_argument("--title", default="")
    p.add_argument("--out", required=True)
    p.add_argument("--smooth", type=int, default=10)
    CP.add_curve_arguments(p)
    FO.add_figure_arguments(p, default_dpi=110)
    a = p.parse_args(argv)
    if a.smooth < 1:
        p.error("--smooth must be >= 1")
    for group in a.group:
        if len(group) < 2:
            p.error("--group needs a label and at least one path")
    CP.check_curve_arguments(p, a)
    FO.check_figure_arguments(p, a)
    a.out, a.format = FO.output_file(p, a.out, a.format)
    return p, a


def main(argv=None) -> int:
    p, a = parse(argv)
    groups = []
    for label, *paths in a.group:  # every group is read before anything is drawn or written
        runs = spsarl_logs.load_runs(paths, strict=True, dedupe=False)
        runs = [r for r in runs if r.n_iterations > 0]
        if not runs:
            p.error(f"group {label}: no runs in {paths}")
        groups.append((label, runs))
    fig, ax = plt.subplots(figsize=(8, 4.5))
    drawn = []
    for label, runs in groups:
        curve = C.build(runs, a.smooth, a.x_mode, a.stat, resamples=a.bootstrap_resamples,
                        seed=a.bootstrap_seed, value_range=CP.value_range(a))
        last = np.mean([r.eval_return[-100:].mean() for r in runs])
        CP.draw(ax, curve, CP.legend_label(label, curve, f"last-100 mean {last:.1f}"))
        drawn.append(curve)
    ax.set_xlabel(C.X_LABELS[a.x_mode])
    ax.set_ylabel(("IQM of " if a.stat == "iqm" else "") + f"evaluation return (rolling mean {a.smooth})")
    ax.set_title(a.title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.text(0.01, 0.005, "; ".join(CP.notes(drawn, a.stat, a.bootstrap_resamples)), fontsize=7,
             ha="left", va="bottom", wrap=True)
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    print(FO.save(fig, a.out, a.format, a.dpi))
    return 0


if __name__ == "__main__":
    sys.exit(main())
