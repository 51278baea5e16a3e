#!/usr/bin/python3
"""Before/after table of chosen Fig. 3a cells: cells.md (experiments/paper_cells.sh).

Each --cell names a task and method (as in fig3a.md) and two sets of logs, "before" and "after"
a change, each with a label saying what it is. Per set the score is that of summary_table.py:
(a) all seeds counted (per seed the mean raw evaluation return of the last 100 iterations; mean
± sample sd over seeds, and the IQM), and (c) the paper-style score in brackets
(experiments/METHOD.md#scoring). A second table lists the per-seed scores, so a stuck seed is
visible. Runs that are incomplete are counted and named, never dropped silently.

    /usr/bin/python3 experiments/analysis/cells_table.py --out FILE.md [--title TEXT]
        --cell TASK METHOD BEFORE_LABEL BEFORE_LOGS AFTER_LABEL AFTER_LOGS  [--cell ...]
"""
from __future__ import annotations

import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import spsarl_logs as L  # noqa: E402
import summary_table as T  # noqa: E402


def score_set(task: str, method: str, logs: str) -> dict:
    """summary_table's row for (task, method) over the logs under `logs`, and per-seed scores."""
    runs = [r for r in L.load_runs([logs], strict=True) if r.task == task and r.method == method]
    if not runs:
        raise SystemExit(f"cells_table: no {method} runs of task {task} under {logs}")
    runs.sort(key=lambda r: r.seed)
    row = T.summarise(task, method, runs)
    row["per_seed"] = [(r.seed, float(T.finite_returns(r)[-T.LAST:].mean())) for r in runs]
    row["incomplete_seeds"] = [r.seed for r in runs if r.incomplete]
    return row


def _pm(r: dict) -> str:
    text = f"{r['all_mean']:.1f} ± {r['all_std']:.1f} [{r['paper_style_filtered']:.1f}]"
    if r["incomplete_seeds"]:
        text += f" ({len(r['incomplete_seeds'])} incomplete: seeds {' '.join(map(str, r['incomplete_seeds']))})"
    return text


def markdown(cells: list, title: str) -> str:
    lines = [f"# {title}", "",
             "Mean evaluation return of the last 100 iterations, all seeds counted (mean ± sd over "
             "seeds, ddof 1); IQM beside it; [paper-style score] as in fig3a.md "
             "(experiments/METHOD.md#scoring). Written by experiments/analysis/cells_table.py.", "",
             "| task | method | paper | before | IQM | after | IQM | before is | after is |",
             "|---|---|---:|---:|---:|---:|---:|---|---|"]
    for c in cells:
        b, a = c["before"], c["after"]
        paper = b["paper"]
        paper_text = "" if isinstance(paper, str) or math.isnan(paper) else f"{paper:.1f}"
        lines.append(f"| {c['task']} | {c['method']} | {paper_text} | {_pm(b)} | {b['all_iqm']:.1f} | "
                     f"{_pm(a)} | {a['all_iqm']:.1f} | {c['before_label']} | {c['after_label']} |")
    lines += ["", "Per-seed scores (mean raw evaluation return of the last 100 iterations):", ""]
    for c in cells:
        for which in ("before", "after"):
            seeds = " ".join(f"{s}: {v:.1f}" for s, v in c[which]["per_seed"])
            lines.append(f"- {c['task']} {c['method']}, {which} ({c[which + '_label']}): {seeds}")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True, help="markdown file to write (refused if it exists, unless --overwrite)")
    p.add_argument("--overwrite", action="store_true")
    p.add_argument("--title", default="Fig. 3a cells before and after")
    p.add_argument("--cell", nargs=6, action="append", required=True,
                   metavar=("TASK", "METHOD", "BEFORE_LABEL", "BEFORE_LOGS", "AFTER_LABEL", "AFTER_LOGS"))
    args = p.parse_args(argv)
    if os.path.exists(args.out) and not args.overwrite:
        p.error(f"{args.out} exists (pass --overwrite to replace it)")
    for task, method, _, before, _, after in args.cell:
        for d in (before, after):
            if not os.path.exists(d):
                p.error(f"--cell {task} {method}: {d} does not exist")
    cells = []
    for task, method, before_label, before, after_label, after in args.cell:
        cells.append(dict(task=task, method=method, before_label=before_label, after_label=after_label,
                          before=score_set(task, method, before), after=score_set(task, method, after)))
    text = markdown(cells, args.title)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w", encoding="utf-8") as f:
        f.write(text)
    print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
