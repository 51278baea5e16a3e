#!/usr/bin/python3
"""One learning curve over a set of runs: the centre line and 95% band per x, on a chosen x axis.

- x = iterations: row k of every run is iteration k, so runs share the grid; runs with fewer
  rows stop contributing (NaN-padded).
- x = steps: cumulative environment steps, the running sum of the per-iteration
  `episode_steps` (every step of the iteration: perturbed episodes and evaluation).
- x = time: `wall_time`, seconds since the run started (already cumulative).
  Runs then have different x grids: each run's (smoothed) curve is interpolated linearly onto
  a common grid of as many points as the longest run has rows, from the latest first x to the
  last x of any run; a run contributes only inside its own x span (no extrapolation).
- stat = mean: mean over runs, band mean +- t_{0.975,n-1} sd/sqrt(n) (spsarl_stats.t_ci).
- stat = iqm: IQM over runs, band the percentile CI of the IQM from resampling whole runs
  (spsarl_stats.iqm_band, the stratified bootstrap with the task as the one stratum).
Bands are clipped to the task's achievable return range when it is known (return_range.py).
"""
from __future__ import annotations

import dataclasses
import os
import sys
import warnings
from typing import Callable, Optional

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import return_range as R  # noqa: E402
import spsarl_stats as S  # noqa: E402

X_MODES = ("iterations", "steps", "time")
X_LABELS = {"iterations": "iteration",
            "steps": "environment steps (cumulative, all episodes incl. evaluation)",
            "time": "wall-clock time since the run started (s)"}
STATS = ("mean", "iqm")


@dataclasses.dataclass
class Curve:
    x: np.ndarray
    centre: np.ndarray       # mean or IQM over the runs present at each x
    lo: np.ndarray           # band (NaN where fewer than 2 runs are present)
    hi: np.ndarray
    raw_centre: np.ndarray   # the same statistic of the unsmoothed curves
    count: np.ndarray        # runs present at each x
    n_runs: int
    n_incomplete: int
    interpolated: int        # size of the common grid, 0 when the runs share their x values
    value_range: Optional[tuple]  # the clip range of the band, None if unknown


def run_x(run, mode: str) -> np.ndarray:
    it = run.iterations
    if mode == "iterations":
        return np.arange(run.n_iterations, dtype=np.float64)
    if mode == "steps":
        return np.cumsum(np.asarray(it["episode_steps"], dtype=np.float64))
    if mode == "time":
        return np.asarray(it["wall_time"], dtype=np.float64)
    raise ValueError(f"unknown x mode {mode!r}")


def _on_grid(xs: list, ys: list, mode: str):
    """(grid, runs x grid matrix, interpolated grid size or 0)."""
    n = max(y.size for y in ys)
    if mode == "iterations" or all(x.size == xs[0].size and np.array_equal(x, xs[0]) for x in xs):
        m = np.full((len(ys), n), np.nan)
        for i, y in enumerate(ys):
            m[i, :y.size] = y
        longest = max(xs, key=lambda x: x.size)
        return longest, m, 0
    start, stop = max(x[0] for x in xs), max(x[-1] for x in xs)
    grid = np.linspace(start, stop, max(n, 2))
    m = np.full((len(ys), grid.size), np.nan)
    for i, (x, y) in enumerate(zip(xs, ys)):
        inside = (grid >= x[0]) & (grid <= x[-1])
        m[i, inside] = np.interp(grid[inside], x, y)
    return grid, m, grid.size


def _centre_band(m: np.ndarray, stat: str, resamples: int, seed: int):
    if stat == "mean":
        return S.t_ci(m)
    return S.iqm_band(m, resamples=resamples, seed=seed)


def _centre(m: np.ndarray, stat: str) -> np.ndarray:
    if stat == "mean":
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns stay NaN
            return np.nanmean(m, axis=0)
    return S.iqm_band(m, resamples=1)[0]  # the centre only; one resample is the cheapest


def build(runs: list, window: int, x_mode: str = "iterations", stat: str = "mean",
          transform: Callable = lambda y: y, resamples: int = 2000, seed: int = 0,
          value_range="auto", floor: Optional[float] = None) -> Optional[Curve]:
    """The curve of `runs` (None if no run has a row). transform is applied to each run's raw
    evaluation returns before smoothing (the authors' clip); floor is the value it clips at,
    so the band's range starts there. value_range "auto" derives the band's clip range from
    the logs, None disables clipping, a (lo, hi) pair is used as given."""
    runs = [r for r in runs if r.n_iterations > 0]
    if not runs:
        return None
    raw = [np.asarray(transform(r.eval_return.copy()), dtype=np.float64) for r in runs]
    smooth = [S.rolling_mean(y, window) for y in raw]
    xs = [run_x(r, x_mode) for r in runs]
    grid, m, interpolated = _on_grid(xs, smooth, x_mode)
    _, m_raw, _ = _on_grid(xs, raw, x_mode)
    centre, lo, hi = _centre_band(m, stat, resamples, seed)
    if value_range == "auto":
        value_range = R.union_run_range(runs)
        if value_range is not None and floor is not None:
            value_range = (max(value_range[0], floor), value_range[1])
    if value_range is not None:
        lo, hi = np.clip(lo, *value_range), np.clip(hi, *value_range)
    return Curve(x=grid, centre=centre, lo=lo, hi=hi, raw_centre=_centre(m_raw, stat),
                 count=np.sum(~np.isnan(m), axis=0), n_runs=len(runs),
                 n_incomplete=sum(r.incomplete for r in runs), interpolated=interpolated,
                 value_range=value_range)
