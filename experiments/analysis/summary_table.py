#!/usr/bin/python3
"""Summary table: Fig. 3a of Ramamurthy et al. (2018) for the paper's four tasks (fig3a.md and
fig3a.csv), and a neutral table for any other task (summary.md and summary.csv: score (a) alone,
no paper column, no authors' filter).

One row per task, method and grid point: the runs of a `spsarl sweep --grid` are grouped by their
grid point (the sweep's manifest.json, the grid tag in the run name, or the config values in
which the runs differ: grid_points.py); the row is labelled `all_spsa l=1e-3 c=0.05` and the CSV's
`grid` column holds the point in full (`spsa.l=1e-3 spsa.c=0.05`; fig3a.csv has the column only
when a grid is present, so the paper's table keeps its columns).

Per row, three scores, each labelled in the output:

(a) all seeds. Per seed: the mean of the raw evaluation returns of the last 100 iterations
    (all iterations if the run has fewer). Over seeds: mean, sample standard deviation (ddof=1),
    a percentile-bootstrap 95% CI of the mean, the IQM (interquartile mean: drop floor(n/4)
    seeds at each end, scipy trim_mean(0.25)) and the IQM's 95% stratified bootstrap CI
    (rliable's method: seeds resampled with replacement within the task, IQM recomputed,
    percentile interval). Both bootstraps: --bootstrap-resamples (10000) draws from numpy
    default_rng(--bootstrap-seed, 0), so the table is reproducible.
(b) the authors' failed-run filter (experiments/METHOD.md#failed-run-filter): the same
    per-seed scores and statistics over the seeds that survive the filter. A seed fails if the
    last value of its smoothed curve is a failure: Acrobot returns clipped at -500 and smoothed
    by a trailing rolling mean of 200, failure <= -500; MountainCarContinuous smoothed by a
    rolling mean of 50, failure <= 0. No filter is known for the deterministic MountainCar task:
    all its seeds are counted.
(c) paper-style score: the clipped and smoothed curves (as in (b); MountainCar unsmoothed, no
    window is known), their last 100 values pooled over the seeds that pass the filter and
    averaged: how the authors computed Fig. 3a. Also given over all seeds.

The paper's values (Fig. 3a) and the scoring rules are read from paper_results.py, beside this
script; experiments/METHOD.md#scoring explains them.

A run is incomplete when its status is not `completed` or it has fewer iterations than its
config's run.iterations; the table says "k of n runs incomplete" beside the method.

    /usr/bin/python3 experiments/analysis/summary_table.py LOGS... --out DIR
        [--bootstrap-resamples 10000] [--bootstrap-seed 0]
"""
from __future__ import annotations

import argparse
import csv
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_results as P  # noqa: E402
import spsarl_logs as L  # noqa: E402
import spsarl_stats as S  # noqa: E402
import wording as W  # noqa: E402

LAST = P.LAST_ITERATIONS

# Fig. 3a of the paper and the authors' scoring rules per task (clip level, rolling window,
# failure threshold): paper_results.py, explained in experiments/METHOD.md#scoring.
PAPER_FIG3A = P.PAPER_FIG3A
FILTER_RULES = P.SCORING_RULES
NO_RULE = P.NO_RULE


def rule_text(task: str) -> str:
    r = FILTER_RULES.get(task)
    if r is None:
        return "no rule known for this task: all seeds counted"
    if r["fail_at_or_below"] is None:
        return "no filter is known for this task: all seeds counted"
    parts = []
    if r["clip"] is not None:
        parts.append(f"clip at {r['clip']:g}")
    parts.append(f"rolling mean {r['window']}")
    parts.append(f"fail if final smoothed value <= {r['fail_at_or_below']:g}")
    return ", ".join(parts)


def paper_curve(task: str, y: np.ndarray) -> np.ndarray:
    r = FILTER_RULES.get(task, NO_RULE)
    if r["clip"] is not None:
        y = np.maximum(y, r["clip"])
    return S.rolling_mean(y, r["window"])


def failed(task: str, y: np.ndarray) -> bool:
    r = FILTER_RULES.get(task, NO_RULE)
    if r["fail_at_or_below"] is None or y.size == 0:
        return False
    return bool(paper_curve(task, y)[-1] <= r["fail_at_or_below"])


# Bootstrap settings of both CIs (main() sets them from the command line).
BOOTSTRAP = dict(resamples=10000, seed=0)


def stats(values) -> dict:
    v = np.asarray(values, dtype=np.float64)
    lo, hi = S.bootstrap_ci(v, **BOOTSTRAP)
    iqm_lo, iqm_hi = S.stratified_iqm_ci([v], **BOOTSTRAP)  # one task: the stratum
    return dict(n=int(v.size), mean=float(np.mean(v)) if v.size else math.nan, std=S.std(v),
                mean_ci_lo=lo, mean_ci_hi=hi, iqm=S.iqm(v), iqm_ci_lo=iqm_lo, iqm_ci_hi=iqm_hi)


def finite_returns(run) -> np.ndarray:
    """The evaluation returns without the NaN of a diverged run's last row (LOG_SCHEMA.md): a
    diverged run is scored on the iterations it completed."""
    y = np.asarray(run.eval_return, dtype=np.float64)
    return y[np.isfinite(y)]


def summarise(task: str, method: str, runs: list) -> dict:
    runs = [r for r in runs if finite_returns(r).size > 0]
    per_seed = np.array([float(np.mean(finite_returns(r)[-LAST:])) for r in runs])
    fails = [failed(task, finite_returns(r)) for r in runs]
    kept = [r for r, f in zip(runs, fails) if not f]
    kept_scores = np.array([s for s, f in zip(per_seed, fails) if not f])

    def pooled(rs):
        vals = [paper_curve(task, finite_returns(r))[-LAST:] for r in rs]
        return float(np.mean(np.concatenate(vals))) if vals else math.nan

    a, b = stats(per_seed), stats(kept_scores)
    row = dict(task=task, method=method,
               paper=PAPER_FIG3A.get(method, {}).get(task, math.nan),
               n_seeds=len(runs),
               n_incomplete=sum(r.incomplete for r in runs),
               n_short=sum(r.n_iterations < LAST for r in runs),
               seeds=" ".join(str(r.seed) for r in runs))
    row.update({f"all_{k}": v for k, v in a.items() if k != "n"})
    row.update(filter_rule=rule_text(task), n_kept=len(kept), n_failed=len(runs) - len(kept),
               failed_seeds=" ".join(str(r.seed) for r, f in zip(runs, fails) if f))
    row.update({f"filtered_{k}": v for k, v in b.items() if k != "n"})
    row.update(paper_style_filtered=pooled(kept), paper_style_all=pooled(runs))
    return row


STAT_COLUMNS = ["mean", "std", "mean_ci_lo", "mean_ci_hi", "iqm", "iqm_ci_lo", "iqm_ci_hi"]
CSV_COLUMNS = ["task", "method", "paper", "n_seeds", "n_incomplete", "n_short",
               *(f"all_{c}" for c in STAT_COLUMNS),
               "filter_rule", "n_kept", "n_failed", "failed_seeds",
               *(f"filtered_{c}" for c in STAT_COLUMNS),
               "paper_style_filtered", "paper_style_all", "seeds"]


def build_rows(runs: list) -> list:
    """One row per task, method and grid point (L.Series); for the paper's tasks also an empty
    row for each method the paper reports but the logs lack."""
    groups = L.group_series(runs)
    rows = []
    for task in L.ordered(groups, L.TASKS):
        series = groups[task]
        present = {s.method for s in series}
        missing = [m for m, v in PAPER_FIG3A.items() if task in v and m not in present]
        for method in L.ordered(present | set(missing), L.METHODS):
            for s in (x for x in series if x.method == method):
                row = summarise(task, method, s.runs)
                row.update(label=s.label, grid=" ".join(f"{k}={v}" for k, v in s.grid.items()))
                if s.grid:  # the paper's value is of its own setting, not of a grid point
                    row["paper"] = math.nan
                rows.append(row)
            if method in missing:
                row = {c: "" for c in CSV_COLUMNS}
                row.update(task=task, method=method, label=method, grid="", paper=PAPER_FIG3A[method][task],
                           n_seeds=0, filter_rule=rule_text(task))
                rows.append(row)
    return rows


def fmt(v, digits: int = 2) -> str:
    if v == "" or v is None:
        return ""
    if isinstance(v, float):
        return "" if math.isnan(v) else f"{v:.{digits}f}"
    return str(v)


# summary.csv (tasks that are not the paper's): the grid point, score (a) and the counts.
OTHER_CSV_COLUMNS = ["task", "method", "grid", "n_seeds", "n_incomplete", "n_short",
                     *(f"all_{c}" for c in STAT_COLUMNS), "seeds"]


def csv_columns(rows: list, paper: bool) -> list:
    if not paper:
        return OTHER_CSV_COLUMNS
    if any(r.get("grid") for r in rows):
        return CSV_COLUMNS[:2] + ["grid"] + CSV_COLUMNS[2:]
    return CSV_COLUMNS


def write_csv(rows: list, path: str, columns: list = CSV_COLUMNS) -> None:
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        for r in rows:
            w.writerow({c: (fmt(r.get(c, ""), 6) if isinstance(r.get(c), float) else r.get(c, ""))
                        for c in columns})


def _pm(mean, sd) -> str:
    m, s = fmt(mean), fmt(sd)
    if not m:
        return "—"
    return f"{m} ± {s}" if s else m


def _ci(lo, hi) -> str:
    return f"[{fmt(lo)}, {fmt(hi)}]" if fmt(lo) else "—"


def _iqm_ci(iqm, lo, hi) -> str:
    return f"{fmt(iqm)} {_ci(lo, hi)}" if fmt(iqm) else "—"


def method_notes(r: dict) -> str:
    """"all_spsa (1 of 10 runs incomplete; 2 runs with < 100 iterations)"."""
    notes = []
    if r["n_incomplete"]:
        notes.append(W.incomplete_note(r["n_incomplete"], r["n_seeds"]))
    if r["n_short"]:
        notes.append(f"{W.plural(r['n_short'], 'run')} with < {LAST} iterations")
    return r.get("label", r["method"]) + (f" ({'; '.join(notes)})" if notes else "")


def table_row(r: dict) -> str:
    paper = fmt(r["paper"]) or "—"
    if not r["n_seeds"]:
        return f"| {r['method']} | {paper} | 0 | no runs | | | | | | | |"
    kept = f"{r['n_kept']}/{r['n_seeds']}"
    if r["failed_seeds"]:
        kept += f" (failed: {r['failed_seeds']})"
    c = (fmt(r["paper_style_filtered"]) or "—") + f" ({fmt(r['paper_style_all'])})"
    cells = [method_notes(r), paper, str(r["n_seeds"])]
    for part in ("all", "filtered"):
        cells += [_pm(r[f"{part}_mean"], r[f"{part}_std"]),
                  _ci(r[f"{part}_mean_ci_lo"], r[f"{part}_mean_ci_hi"]),
                  _iqm_ci(r[f"{part}_iqm"], r[f"{part}_iqm_ci_lo"], r[f"{part}_iqm_ci_hi"])]
        if part == "all":
            cells.append(kept)
    return "| " + " | ".join(cells + [c]) + " |"


def header(resamples: int, seed: int) -> list:
    return ["# Fig. 3a: mean evaluation return over the last 100 iterations", "",
            "Generated by `experiments/analysis/summary_table.py` from spsarl run logs. Columns:", "",
            "- **paper**: Fig. 3a of Ramamurthy et al. (2018), 10 seeds, as listed in `experiments/analysis/paper_results.py` "
            "(the authors clipped, smoothed and filtered failed runs; compare with (c)).",
            "- **(a) all seeds**: per seed, the mean raw evaluation return of the last 100 iterations; "
            "then over seeds: mean ± sample sd; the mean's percentile-bootstrap 95% CI; the IQM "
            "(interquartile mean) with, in brackets, the IQM's 95% stratified bootstrap CI (rliable's "
            "method: seeds resampled within the task, IQM recomputed, percentile interval). "
            f"Both bootstraps: {resamples} resamples, seed {seed}.",
            "- **(b) failed runs removed**: the same per-seed scores over the seeds that pass the "
            "authors' filter (rule given per task).",
            "- **(c) paper-style**: clipped + smoothed curves, last 100 values pooled over the seeds "
            "that pass the filter (the authors' computation); in brackets the same over all seeds.",
            "- n: seeds counted; kept/n: seeds that pass the filter (failed seeds listed). A run is "
            "incomplete if its status is not `completed` or it has fewer iterations than planned.", ""]


def other_header(resamples: int, seed: int) -> list:
    return ["# Summary: mean evaluation return over the last 100 iterations", "",
            "Generated by `experiments/analysis/summary_table.py` from spsarl run logs. One row per "
            "method and grid point. Columns:", "",
            "- per seed, the mean raw evaluation return of the last 100 iterations (all of them if "
            "fewer); over seeds: mean ± sample sd; the mean's percentile-bootstrap 95% CI; the IQM "
            "(interquartile mean) with, in brackets, the IQM's 95% stratified bootstrap CI. "
            f"Both bootstraps: {resamples} resamples, seed {seed}.",
            "- n: seeds counted. A run is incomplete if its status is not `completed` or it has "
            "fewer iterations than planned.", ""]


def other_row(r: dict) -> str:
    cells = [method_notes(r), str(r["n_seeds"]), _pm(r["all_mean"], r["all_std"]),
             _ci(r["all_mean_ci_lo"], r["all_mean_ci_hi"]),
             _iqm_ci(r["all_iqm"], r["all_iqm_ci_lo"], r["all_iqm_ci_hi"])]
    return "| " + " | ".join(cells) + " |"


def write_other_markdown(rows: list, path: str) -> None:
    """summary.md: the tasks that are not the paper's, without its column or its filter."""
    out = other_header(BOOTSTRAP["resamples"], BOOTSTRAP["seed"])
    by_task = {}
    for r in rows:
        by_task.setdefault(r["task"], []).append(r)
    for task, trs in by_task.items():
        out += [f"## `{task}`", "",
                "| method | n | mean ± sd | mean, 95% bootstrap CI | IQM [IQM, 95% stratified bootstrap CI] |",
                "|---|---:|---:|---:|---:|"]
        out += [other_row(r) for r in trs]
        out.append("")
    with open(path, "w") as f:
        f.write("\n".join(out))


def write_markdown(rows: list, path: str) -> None:
    out = header(BOOTSTRAP["resamples"], BOOTSTRAP["seed"])
    by_task = {}
    for r in rows:
        by_task.setdefault(r["task"], []).append(r)
    for task, trs in by_task.items():
        out += [f"## {L.TASK_TITLES.get(task, task)} (`{task}`)", "",
                f"Filter: {rule_text(task)}.", "",
                "| method | paper | n | (a) mean ± sd | (a) mean, 95% bootstrap CI "
                "| (a) IQM [IQM, 95% stratified bootstrap CI] | kept/n | (b) mean ± sd "
                "| (b) mean, 95% bootstrap CI | (b) IQM [IQM, 95% stratified bootstrap CI] "
                "| (c) paper-style: filtered (all seeds) |",
                "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
        out += [table_row(r) for r in trs]
        out.append("")
    with open(path, "w") as f:
        f.write("\n".join(out))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    L.add_log_arguments(ap)
    ap.add_argument("--bootstrap-resamples", type=int, default=10000,
                    help="resamples of both bootstrap CIs (default 10000)")
    ap.add_argument("--bootstrap-seed", type=int, default=0,
                    help="seed of the bootstraps' numpy generator (default 0)")
    args = ap.parse_args(argv)
    if args.bootstrap_resamples < 1:
        ap.error("--bootstrap-resamples must be >= 1")
    BOOTSTRAP.update(resamples=args.bootstrap_resamples, seed=args.bootstrap_seed)
    runs = L.load_from_args(args)
    if not runs:
        raise SystemExit("error: no readable run logs")
    os.makedirs(args.out, exist_ok=True)
    rows = build_rows(runs)
    paper = [r for r in rows if r["task"] in L.TASKS]
    other = [r for r in rows if r["task"] not in L.TASKS]
    for part, stem, write in ((paper, "fig3a", write_markdown), (other, "summary", write_other_markdown)):
        if not part:
            continue
        md, cs = os.path.join(args.out, stem + ".md"), os.path.join(args.out, stem + ".csv")
        write(part, md)
        write_csv(part, cs, csv_columns(part, part is paper))
        print(md)
        print(cs)
    return 0


if __name__ == "__main__":
    sys.exit(main())
