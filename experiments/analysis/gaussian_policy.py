#!/usr/bin/python3
"""Action densities of a trained Gaussian ESN policy on MountainCarContinuous, like Fig. 3b of
Ramamurthy et al. (2018): fig3b.<format> (--format png|pdf|svg, --dpi; in PDF/SVG the
scatter of visited states is rasterised at --dpi to keep the file small).

The ESN forward pass is re-implemented in numpy from theta_final, theta_layout and the resolved
config of the log (policy.leaking_rate):
    h_t = (1 - beta) h_{t-1} + beta tanh(W_h h_{t-1} + W_s s_t),   h_0 = 0 at episode start,
    y_t = W_a h_t,   mean = y[:n_a],   sd = softplus(y[n_a:]).
The ESN sees only the standardised position, s = (x - m) / sd with m = (lo + hi) / 2 and
sd = (hi - lo) / sqrt(12) over the position bounds [-1.2, 0.6] (velocity removed).

Because the policy sees the position only, its action distribution at a position depends on the
reservoir state, which carries the (hidden) velocity and history. So the script simulates
MountainCarContinuous in numpy (Gymnasium's dynamics), collects the visited (position, reservoir
state) pairs, and for a few positions plots the mixture over the visited states near that
position of N(mean, sd^2) clipped to [-1, 1]: a density on (-1, 1) plus point masses at -1 and
+1 (the probability that the sample is clipped), drawn as markers.

    /usr/bin/python3 experiments/analysis/gaussian_policy.py LOG [LOG...] --out DIR
        [--episodes 5] [--actions sample|mean] [--positions -1.0 -0.5 0.0 0.4] [--seed 0]
        [--format png|pdf|svg] [--dpi 120]

With several logs (or a directory) the run with the best mean evaluation return over its last
100 iterations is used.
"""
from __future__ import annotations

import argparse
import math
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figure_output as FO  # noqa: E402
import spsarl_logs as L  # noqa: E402
import wording as W  # noqa: E402

# MountainCarContinuous-v0 (Gymnasium).
MIN_POS, MAX_POS = -1.2, 0.6
MAX_SPEED = 0.07
GOAL_POS, GOAL_VEL = 0.45, 0.0
POWER = 0.0015
MAX_STEPS = 999
POS_MEAN = (MIN_POS + MAX_POS) / 2
POS_SD = (MAX_POS - MIN_POS) / math.sqrt(12.0)


def softplus(x):
    x = np.asarray(x, dtype=np.float64)
    return np.log1p(np.exp(-np.abs(x))) + np.maximum(x, 0.0)


def standardise_position(x):
    return (np.asarray(x, dtype=np.float64) - POS_MEAN) / POS_SD


class NumpyEsn:
    """The ESN of eqs. (3)-(4) in double precision."""

    def __init__(self, w_s, w_h, w_a, leaking_rate: float):
        self.w_s = np.asarray(w_s, dtype=np.float64)
        self.w_h = np.asarray(w_h, dtype=np.float64)
        self.w_a = np.asarray(w_a, dtype=np.float64)
        self.beta = float(leaking_rate)
        n_h = self.w_h.shape[0]
        if self.w_h.shape != (n_h, n_h) or self.w_s.shape[0] != n_h or self.w_a.shape[1] != n_h:
            raise ValueError(f"inconsistent ESN shapes W_s {self.w_s.shape}, W_h {self.w_h.shape}, "
                             f"W_a {self.w_a.shape}")
        self.h = np.zeros(n_h)

    @classmethod
    def from_run(cls, run: "L.Run") -> "NumpyEsn":
        if run.theta_final is None:
            raise L.LogError(run.path, "theta_final is absent: no trained policy to plot")
        try:
            beta = float(run.config["policy.leaking_rate"])
        except (KeyError, ValueError):
            raise L.LogError(run.path, "config lacks a numeric policy.leaking_rate") from None
        return cls(run.block("W_s"), run.block("W_h"), run.block("W_a"), beta)

    @property
    def n_actions(self) -> int:
        return self.w_a.shape[0] // 2

    def reset(self) -> None:
        self.h = np.zeros_like(self.h)

    def step(self, s) -> np.ndarray:
        s = np.atleast_1d(np.asarray(s, dtype=np.float64))
        self.h = (1.0 - self.beta) * self.h + self.beta * np.tanh(self.w_h @ self.h + self.w_s @ s)
        return self.w_a @ self.h

    def gaussian(self, y):
        n_a = self.n_actions
        return y[:n_a], softplus(y[n_a:2 * n_a])


def mcc_step(x: float, v: float, action: float):
    """One Gymnasium MountainCarContinuous step; returns (x, v, reward, terminated)."""
    force = min(max(action, -1.0), 1.0)
    v += force * POWER - 0.0025 * math.cos(3 * x)
    v = min(max(v, -MAX_SPEED), MAX_SPEED)
    x += v
    x = min(max(x, MIN_POS), MAX_POS)
    if x == MIN_POS and v < 0:
        v = 0.0
    terminated = bool(x >= GOAL_POS and v >= GOAL_VEL)
    reward = (100.0 if terminated else 0.0) - 0.1 * action ** 2
    return x, v, reward, terminated


def simulate(esn: NumpyEsn, episodes: int, actions: str, seed: int):
    """Runs episodes; returns dict of arrays over visited steps (x, v, mean, sd, episode) and the
    episode returns. At each step the ESN consumes the current position, then acts."""
    rng = np.random.default_rng(seed)
    xs, vs, means, sds, eps, returns = [], [], [], [], [], []
    for e in range(episodes):
        x, v = float(rng.uniform(-0.6, -0.4)), 0.0
        esn.reset()
        total = 0.0
        for _ in range(MAX_STEPS):
            mean, sd = esn.gaussian(esn.step(standardise_position(x)))
            xs.append(x); vs.append(v); means.append(mean[0]); sds.append(sd[0]); eps.append(e)
            a = mean[0] if actions == "mean" else mean[0] + sd[0] * rng.standard_normal()
            a = min(max(float(a), -1.0), 1.0)
            x, v, r, done = mcc_step(x, v, a)
            total += r
            if done:
                break
        returns.append(total)
    return dict(x=np.array(xs), v=np.array(vs), mean=np.array(means), sd=np.array(sds),
                episode=np.array(eps)), np.array(returns)


def _phi(z):
    return 0.5 * (1.0 + np.vectorize(math.erf)(np.asarray(z) / math.sqrt(2.0)))


def clipped_mixture(means, sds, grid):
    """Mixture over components of N(mean, sd^2) clipped to [-1, 1]: the density on the open
    interval at `grid` and the point masses at -1 and +1."""
    means = np.asarray(means, dtype=np.float64)[:, None]
    sds = np.maximum(np.asarray(sds, dtype=np.float64)[:, None], 1e-12)
    pdf = np.exp(-0.5 * ((grid[None, :] - means) / sds) ** 2) / (sds * math.sqrt(2 * math.pi))
    lo = _phi((-1.0 - means[:, 0]) / sds[:, 0])
    hi = 1.0 - _phi((1.0 - means[:, 0]) / sds[:, 0])
    return pdf.mean(axis=0), float(np.mean(lo)), float(np.mean(hi))


def select_states(x_visited, target: float, tol: float, min_states: int = 5, nearest: int = 20):
    """Indices of visited states within tol of target; if fewer than min_states, the `nearest`
    closest ones."""
    d = np.abs(x_visited - target)
    idx = np.flatnonzero(d <= tol)
    if idx.size < min_states:
        idx = np.argsort(d)[:min(nearest, d.size)]
    return idx


def pick_run(runs: list) -> "L.Run":
    cands = [r for r in runs if r.config.get("policy.head") == "gaussian" and r.theta_final is not None
             and r.n_iterations > 0]
    if not cands:
        raise SystemExit("error: no log of a Gaussian-head policy with theta_final among the inputs")
    return max(cands, key=lambda r: float(np.mean(r.eval_return[-100:])))


def plot(run, esn, visited, returns, positions, tol, actions, out_path, fmt="png", dpi=120.0) -> None:
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.8), gridspec_kw=dict(width_ratios=[1.3, 1]))
    grid = np.linspace(-1, 1, 401)[1:-1]
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, p in enumerate(positions):
        idx = select_states(visited["x"], p, tol)
        if idx.size == 0:
            continue
        dens, m_lo, m_hi = clipped_mixture(visited["mean"][idx], visited["sd"][idx], grid)
        xr = visited["x"][idx]
        c = colors[i % len(colors)]
        ax.plot(grid, dens, color=c,
                label=f"x ≈ {p:+.2f}: {W.plural(idx.size, 'state')}, x∈[{xr.min():.2f}, {xr.max():.2f}]"
                      f"; P(a=-1)={m_lo:.2f}, P(a=+1)={m_hi:.2f}")
        top = max(float(np.max(dens)), 1e-9)
        for edge, mass in ((-1.0, m_lo), (1.0, m_hi)):
            if mass > 1e-3:  # offset a little per curve so the bars do not hide each other
                ax.vlines(edge - math.copysign(0.012 * i, edge), 0, mass * top, color=c, lw=2.5, alpha=0.7)
    ax.set_xlim(-1.08, 1.08)
    ax.set_xlabel("action (force), clipped to [-1, 1]")
    ax.set_ylabel("density (mixture over visited reservoir states)")
    ax.set_title("action density at selected positions", fontsize=10)
    ax.legend(fontsize=7, loc="upper center")
    ax.grid(alpha=0.3)
    sc = ax2.scatter(visited["x"], visited["mean"], c=visited["v"], s=4, cmap="coolwarm",
                     rasterized=True)
    fig.colorbar(sc, ax=ax2, label="velocity (hidden from the policy)")
    ax2.set_xlabel("position x (the policy's only input)")
    ax2.set_ylabel("mean action")
    ax2.set_title("mean action at visited states", fontsize=10)
    ax2.grid(alpha=0.3)
    fig.suptitle(f"Gaussian ESN policy, MountainCarContinuous: {run.method}, seed {run.seed} "
                 f"({os.path.basename(run.path)})", fontsize=11)
    caption = (f"{W.plural(len(returns), 'simulated episode')} ({actions} actions), returns "
               f"{np.mean(returns):.1f} ± {np.std(returns):.1f}. Each curve is a mixture of clipped "
               f"N(mean, sd²) over the visited states within {tol:g} of the position: the policy sees "
               f"the position only,\nso its action distribution there depends on the reservoir state, "
               f"which carries the missing velocity. Bars at ±1: the point masses of clipping "
               f"(height = mass × curve peak).")
    fig.text(0.01, 0.01, caption, fontsize=7, ha="left", va="bottom")
    fig.tight_layout(rect=(0, 0.08, 1, 0.95))
    FO.save(fig, out_path, fmt, dpi)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    L.add_log_arguments(ap)
    ap.add_argument("--episodes", type=int, default=5)
    ap.add_argument("--actions", choices=("sample", "mean"), default="sample",
                    help="drive the simulation with sampled (default) or mean actions")
    ap.add_argument("--positions", type=float, nargs="+", default=[-1.0, -0.5, 0.0, 0.4])
    ap.add_argument("--tolerance", type=float, default=0.05,
                    help="visited states within this distance of a position are mixed (default 0.05)")
    ap.add_argument("--seed", type=int, default=0, help="simulation RNG seed")
    FO.add_figure_arguments(ap)
    args = ap.parse_args(argv)
    FO.check_figure_arguments(ap, args)
    if args.episodes < 1:
        ap.error("--episodes must be >= 1")
    args.format = args.format or "png"
    runs = L.load_from_args(args)
    run = pick_run(runs)
    try:
        esn = NumpyEsn.from_run(run)
    except (L.LogError, ValueError) as e:
        raise SystemExit(f"error: {run.path}: {e}")
    if esn.w_s.shape[1] != 1 or esn.w_a.shape[0] != 2:
        raise SystemExit(f"error: {run.path}: expected a 1-input, 1-action Gaussian ESN "
                         f"(W_s {esn.w_s.shape}, W_a {esn.w_a.shape})")
    visited, returns = simulate(esn, args.episodes, args.actions, args.seed)
    os.makedirs(args.out, exist_ok=True)
    out = os.path.join(args.out, f"fig3b.{args.format}")
    plot(run, esn, visited, returns, args.positions, args.tolerance, args.actions, out,
         args.format, args.dpi)
    print(f"using {run.path} (seed {run.seed}, {run.method})", file=sys.stderr)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
