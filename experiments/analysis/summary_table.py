#!/usr/bin/python3
"""Summary table like Fig. 3a of Ramamurthy et al. (2018): fig3a.md and fig3a.csv.

Per task and method, three scores, each labelled in the output:

(a) all seeds. Per seed: the mean of the raw evaluation returns of the last 100 iterations
    (all iterations if the run has fewer). Over seeds: mean, sample standard deviation (ddof=1),
    IQM (interquartile mean: drop floor(n/4) seeds at each end, scipy trim_mean(0.25)), and a
    percentile-bootstrap 95% CI of the mean (10000 resamples, numpy default_rng(0)).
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

    /usr/bin/python3 experiments/analysis/summary_table.py LOGS... --out DIR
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


def stats(values) -> dict:
    v = np.asarray(values, dtype=np.float64)
    lo, hi = S.bootstrap_ci(v)
    return dict(n=int(v.size), mean=float(np.mean(v)) if v.size else math.nan, std=S.std(v),
                iqm=S.iqm(v), ci_lo=lo, ci_hi=hi)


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
               n_incomplete=sum(r.status != "completed" for r in runs),
               n_short=sum(r.n_iterations < LAST for r in runs),
               seeds=" ".join(str(r.seed) for r in runs))
    row.update({f"all_{k}": v for k, v in a.items() if k != "n"})
    row.update(filter_rule=rule_text(task), n_kept=len(kept), n_failed=len(runs) - len(kept),
               failed_seeds=" ".join(str(r.seed) for r, f in zip(runs, fails) if f))
    row.update({f"filtered_{k}": v for k, v in b.items() if k != "n"})
    row.update(paper_style_filtered=pooled(kept), paper_style_all=pooled(runs))
    return row


CSV_COLUMNS = ["task", "method", "paper", "n_seeds", "n_incomplete", "n_short",
               "all_mean", "all_std", "all_iqm", "all_ci_lo", "all_ci_hi",
               "filter_rule", "n_kept", "n_failed", "failed_seeds",
               "filtered_mean", "filtered_std", "filtered_iqm", "filtered_ci_lo", "filtered_ci_hi",
               "paper_style_filtered", "paper_style_all", "seeds"]


def build_rows(runs: list) -> list:
    groups = L.group_runs(runs)
    tasks = L.ordered(set(groups) | set(L.TASKS) if runs else groups, L.TASKS)
    rows = []
    for task in tasks:
        by_method = groups.get(task, {})
        if not by_method:
            continue
        methods = set(by_method) | {m for m, v in PAPER_FIG3A.items() if task in v}
        for method in L.ordered(methods, L.METHODS):
            if method in by_method:
                rows.append(summarise(task, method, by_method[method]))
            else:
                row = {c: "" for c in CSV_COLUMNS}
                row.update(task=task, method=method, paper=PAPER_FIG3A[method][task], n_seeds=0,
                           filter_rule=rule_text(task))
                rows.append(row)
    return rows


def fmt(v, digits: int = 2) -> str:
    if v == "" or v is None:
        return ""
    if isinstance(v, float):
        return "" if math.isnan(v) else f"{v:.{digits}f}"
    return str(v)


def write_csv(rows: list, path: str) -> None:
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({c: (fmt(r.get(c, ""), 6) if isinstance(r.get(c), float) else r.get(c, ""))
                        for c in CSV_COLUMNS})


def _pm(mean, sd) -> str:
    m, s = fmt(mean), fmt(sd)
    if not m:
        return "—"
    return f"{m} ± {s}" if s else m


def _ci(lo, hi) -> str:
    return f"[{fmt(lo)}, {fmt(hi)}]" if fmt(lo) else "—"


def write_markdown(rows: list, path: str) -> None:
    out = ["# Fig. 3a: mean evaluation return over the last 100 iterations", "",
           "Generated by `experiments/analysis/summary_table.py` from spsarl run logs. Columns:", "",
           "- **paper**: Fig. 3a of Ramamurthy et al. (2018), 10 seeds, as listed in `experiments/analysis/paper_results.py` "
           "(the authors clipped, smoothed and filtered failed runs; compare with (c)).",
           "- **(a) all seeds**: per seed, the mean raw evaluation return of the last 100 iterations; "
           "then over seeds: mean ± sample sd, IQM (interquartile mean), percentile-bootstrap 95% CI "
           "of the mean (10000 resamples, seed 0).",
           "- **(b) failed runs removed**: the same per-seed scores over the seeds that pass the "
           "authors' filter (rule given per task).",
           "- **(c) paper-style**: clipped + smoothed curves, last 100 values pooled over the seeds "
           "that pass the filter (the authors' computation); in brackets the same over all seeds.",
           "- n: seeds counted; kept/n: seeds that pass the filter (failed seeds listed).", ""]
    by_task = {}
    for r in rows:
        by_task.setdefault(r["task"], []).append(r)
    for task, trs in by_task.items():
        out += [f"## {L.TASK_TITLES.get(task, task)} (`{task}`)", "",
                f"Filter: {rule_text(task)}.", "",
                "| method | paper | n | (a) mean ± sd | (a) IQM | (a) 95% CI | kept/n | (b) mean ± sd "
                "| (b) IQM | (b) 95% CI | (c) paper-style: filtered (all seeds) |",
                "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for r in trs:
            paper = fmt(r["paper"]) or "—"
            if not r["n_seeds"]:
                out.append(f"| {r['method']} | {paper} | 0 | no runs | | | | | | | |")
                continue
            kept = f"{r['n_kept']}/{r['n_seeds']}"
            if r["failed_seeds"]:
                kept += f" (failed: {r['failed_seeds']})"
            c = fmt(r["paper_style_filtered"]) or "—"
            c += f" ({fmt(r['paper_style_all'])})"
            notes = []
            if r["n_incomplete"]:
                notes.append(f"{r['n_incomplete']} not completed")
            if r["n_short"]:
                notes.append(f"{r['n_short']} with < {LAST} iterations")
            method = r["method"] + (f" ({'; '.join(notes)})" if notes else "")
            out.append(f"| {method} | {paper} | {r['n_seeds']} | {_pm(r['all_mean'], r['all_std'])} "
                       f"| {fmt(r['all_iqm'])} | {_ci(r['all_ci_lo'], r['all_ci_hi'])} | {kept} "
                       f"| {_pm(r['filtered_mean'], r['filtered_std'])} | {fmt(r['filtered_iqm']) or '—'} "
                       f"| {_ci(r['filtered_ci_lo'], r['filtered_ci_hi'])} | {c} |")
        out.append("")
    with open(path, "w") as f:
        f.write("\n".join(out))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    L.add_log_arguments(ap)
    args = ap.parse_args(argv)
    runs = L.load_from_args(args)
    if not runs:
        raise SystemExit("error: no readable run logs")
    os.makedirs(args.out, exist_ok=True)
    rows = build_rows(runs)
    md, cs = os.path.join(args.out, "fig3a.md"), os.path.join(args.out, "fig3a.csv")
    write_markdown(rows, md)
    write_csv(rows, cs)
    print(md)
    print(cs)
    return 0


if __name__ == "__main__":
    sys.exit(main())
