#!/usr/bin/python3
"""Two MountainCarContinuous figures of docs/results.md ("Beyond the paper"), recomputed:

  * sd: the Gaussian policy's standard deviation along re-simulated episodes of each run's final
    policy (numpy ESN and Gymnasium's dynamics from gaussian_policy.py, sampled actions): the
    median over visited steps, per run;
  * controller: the best fixed velocity-aware controller a = A * sign(v) (it sees the velocity,
    which the ESN policies do not), over a grid of A, by its mean return over episodes from
    Gymnasium's start distribution (x ~ U[-0.6, -0.4], v = 0, 999-step limit).

    /usr/bin/python3 experiments/analysis/mcc_claims.py [LOG or DIR ...] [--episodes 100] [--seed 0]
"""
from __future__ import annotations

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gaussian_policy as G  # noqa: E402
import spsarl_logs as L  # noqa: E402

AMPLITUDES = tuple(round(0.05 * i, 2) for i in range(1, 21))  # 0.05 .. 1.0


def sign_controller_return(amplitude: float, episodes: int, seed: int) -> float:
    """Mean return of a = amplitude * sign(v) over `episodes` Gymnasium starts."""
    rng = np.random.default_rng(seed)
    total = 0.0
    for _ in range(episodes):
        x, v = float(rng.uniform(-0.6, -0.4)), 0.0
        for _ in range(G.MAX_STEPS):
            x, v, r, done = G.mcc_step(x, v, amplitude * float(np.sign(v)))
            total += r
            if done:
                break
    return total / episodes


def best_controller(episodes: int, seed: int):
    scores = {a: sign_controller_return(a, episodes, seed) for a in AMPLITUDES}
    best = max(scores, key=scores.get)
    return best, scores[best], scores


def median_sd(run: "L.Run", episodes: int, seed: int) -> float:
    visited, _ = G.simulate(G.NumpyEsn.from_run(run), episodes, "sample", seed)
    return float(np.median(visited["sd"]))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("logs", nargs="*", help="Gaussian-head SPSA logs (files or directories) for the sd figure")
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    a, score, scores = best_controller(args.episodes, args.seed)
    print(f"a = A sign(v), {args.episodes} episodes (seed {args.seed}): best A = {a:g}, mean return {score:.2f}")
    print("  " + ", ".join(f"A={k:g}: {v:.1f}" for k, v in scores.items()))
    if args.logs:
        runs = sorted(L.load_runs(args.logs, strict=True), key=lambda r: r.seed)
        sds = []
        for r in runs:
            sd = median_sd(r, min(args.episodes, 5), args.seed)
            sds.append(sd)
            print(f"{r.name}: median sd along 5 sampled episodes = {sd:.4f}")
        print(f"median over {len(sds)} runs: {np.median(sds):.4f} (range {min(sds):.4f} .. {max(sds):.4f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
