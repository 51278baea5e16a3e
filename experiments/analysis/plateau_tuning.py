#!/usr/bin/python3
"""Summary of the plateau-escape tuning sweeps (experiments/plateau_tuning.sh): plateau_tuning.md.

Groups the runs under LOGS by (variant, spsa.plateau_patience, spsa.plateau_max_scale) as their
logs' config records them and, per group, gives the mean ± sd over seeds of the per-seed score
(mean raw evaluation return of the last 100 iterations), the number of seeds and the worst seed,
and the score of each --watch seed. Seeds must be the same in every group (checked).

    /usr/bin/python3 experiments/analysis/plateau_tuning.py LOGS... --out FILE.md [--watch 158]
"""
from __future__ import annotations

import argparse
import collections
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import spsarl_logs as L  # noqa: E402
import summary_table as T  # noqa: E402


def groups(runs: list) -> dict:
    out = collections.defaultdict(dict)
    for r in runs:
        key = (r.method, int(r.config["spsa.plateau_patience"]), float(r.config["spsa.plateau_max_scale"]))
        out[key][r.seed] = float(np.mean(T.finite_returns(r)[-T.LAST:]))
    return out


def markdown(g: dict, watch: list) -> str:
    seed_sets = {tuple(sorted(v)) for v in g.values()}
    if len(seed_sets) != 1:
        raise SystemExit(f"plateau_tuning: the groups have different seeds: {sorted(map(len, seed_sets))} seeds")
    seeds = next(iter(seed_sets))
    lines = ["# Plateau escape: tuning sweeps", "",
             f"MountainCar (deterministic), seeds {seeds[0]}-{seeds[-1]} ({len(seeds)} seeds), growth "
             "per the logs' spsa.plateau_growth. Score per seed: mean raw evaluation return of the last "
             "100 iterations. P = 0 is plain SPSA. Written by experiments/analysis/plateau_tuning.py.", "",
             "| method | P | s_max | mean ± sd | worst seed | " + " | ".join(f"seed {w}" for w in watch) + " |",
             "|---|---:|---:|---:|---:|" + "---:|" * len(watch)]
    for (method, p, s_max), by_seed in sorted(g.items()):
        v = np.array([by_seed[s] for s in seeds])
        worst = seeds[int(np.argmin(v))]
        cells = " | ".join(f"{by_seed[w]:.1f}" if w in by_seed else "" for w in watch)
        s_text = "" if p == 0 else f"{s_max:g}"
        lines.append(f"| {method} | {p} | {s_text} | {v.mean():.2f} ± {np.std(v, ddof=1):.2f} | "
                     f"{v.min():.1f} (seed {worst}) | {cells} |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("logs", nargs="+")
    p.add_argument("--out", required=True)
    p.add_argument("--watch", type=int, action="append", default=[])
    args = p.parse_args(argv)
    runs = L.load_runs(args.logs, strict=True, dedupe=False)  # one seed in many groups
    # Plain runs share (P = 0) whatever their s_max: one group.
    for r in runs:
        if int(r.config["spsa.plateau_patience"]) == 0:
            r.config["spsa.plateau_max_scale"] = "0"
    text = markdown(groups(runs), args.watch)
    with open(args.out, "w", encoding="utf-8") as f:
        f.write(text)
    print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
