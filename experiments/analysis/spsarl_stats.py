#!/usr/bin/python3
"""Small statistics helpers for the analysis scripts (numpy only: no scipy on the target).

Conventions, used by learning_curves.py and summary_table.py:
- rolling_mean(x, w): trailing mean over the last w values; the first w-1 points average what
  exists so far (pandas' rolling(w, min_periods=1).mean()). From index w-1 on it equals
  pandas' rolling(w).mean(), which is what the authors' plotting code used.
- std: sample standard deviation (ddof=1); NaN for a single value.
- iqm: interquartile mean, scipy.stats.trim_mean(x, 0.25) / rliable convention: sort, drop
  floor(n/4) values at each end, average the rest (n < 4: the plain mean).
- bootstrap_ci: percentile bootstrap of the MEAN, 10000 resamples, numpy default_rng(0)
  (reproducible); NaN for fewer than 2 values. Not a CI of the IQM.
- stratified_iqm_ci: rliable's interval for the IQM (Agarwal et al. 2021): resample the runs
  of each task (stratum) with replacement, keeping each task's run count, take the IQM of all
  resampled scores pooled, repeat; percentile CI. Fixed seed, configurable resamples.
- iqm_band: per point of a runs x points matrix, the IQM and that CI (one stratum: the runs
  present at the point, resampled as whole runs).
- t_ci: mean +- t_{0.975, n-1} * sd / sqrt(n), per column (learning-curve bands).
"""
from __future__ import annotations

import math

import numpy as np

# Two-sided 95% Student t quantiles t_{0.975, df}, df = 1..30.
_T975 = [12.706205, 4.302653, 3.182446, 2.776445, 2.570582, 2.446912, 2.364624, 2.306004,
         2.262157, 2.228139, 2.200985, 2.178813, 2.160369, 2.144787, 2.131450, 2.119905,
         2.109816, 2.100922, 2.093024, 2.085963, 2.079614, 2.073873, 2.068658, 2.063899,
         2.059539, 2.055529, 2.051831, 2.048407, 2.045230, 2.042272]


def t975(df: int) -> float:
    """t_{0.975, df}: table for df <= 30, Cornish-Fisher expansion beyond (error < 1e-4)."""
    if df < 1:
        return math.nan
    if df <= 30:
        return _T975[df - 1]
    z = 1.959963984540054
    return (z + (z ** 3 + z) / (4 * df) + (5 * z ** 5 + 16 * z ** 3 + 3 * z) / (96 * df ** 2)
            + (3 * z ** 7 + 19 * z ** 5 + 17 * z ** 3 - 15 * z) / (384 * df ** 3))


def rolling_mean(x, window: int) -> np.ndarray:
    x = np.asarray(x, dtype=np.float64)
    if window <= 1 or x.size == 0:
        return x.copy()
    c = np.cumsum(np.insert(x, 0, 0.0))
    idx = np.arange(1, x.size + 1)
    lo = np.maximum(0, idx - window)
    return (c[idx] - c[lo]) / (idx - lo)


def std(x) -> float:
    x = np.asarray(x, dtype=np.float64)
    return float(np.std(x, ddof=1)) if x.size >= 2 else math.nan


def iqm(x) -> float:
    x = np.sort(np.asarray(x, dtype=np.float64))
    if x.size == 0:
        return math.nan
    k = x.size // 4
    return float(np.mean(x[k:x.size - k]))


def bootstrap_ci(x, resamples: int = 10000, seed: int = 0, level: float = 0.95):
    x = np.asarray(x, dtype=np.float64)
    if x.size < 2:
        return (math.nan, math.nan)
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, x.size, size=(resamples, x.size))
    means = x[idx].mean(axis=1)
    a = (1 - level) / 2
    return (float(np.quantile(means, a)), float(np.quantile(means, 1 - a)))


def t_ci(matrix):
    """Per-column mean and 95% t interval of a seeds x points matrix (NaN entries ignored).
    Returns (mean, lo, hi); lo/hi are NaN where fewer than 2 seeds have a value."""
    m = np.asarray(matrix, dtype=np.float64)
    n = np.sum(~np.isnan(m), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.nanmean(m, axis=0) if m.size else np.zeros(0)
        sd = np.sqrt(np.nansum((m - mean) ** 2, axis=0) / np.maximum(n - 1, 1))
        t = np.array([t975(int(k) - 1) if k >= 2 else math.nan for k in n])
        half = t * sd / np.sqrt(n)
    return mean, mean - half, mean + half


def stratified_resamples(strata, resamples: int, rng) -> list:
    """One (resamples x n_s) matrix per stratum: each row a resample of that stratum's values
    with replacement, of the stratum's own size (runs never move between tasks)."""
    out = []
    for values in strata:
        v = np.asarray(values, dtype=np.float64)
        out.append(v[rng.integers(0, v.size, size=(resamples, v.size))])
    return out


def _iqm_rows(m: np.ndarray) -> np.ndarray:
    """IQM of every row of a matrix (the iqm() convention along axis 1)."""
    m = np.sort(m, axis=1)
    k = m.shape[1] // 4
    return m[:, k:m.shape[1] - k].mean(axis=1)


def stratified_iqm_ci(strata, resamples: int = 10000, seed: int = 0, level: float = 0.95):
    """Percentile CI of the IQM of the pooled scores, by the stratified bootstrap: `strata` is
    a list of 1-D score arrays, one per task. NaN when fewer than 2 scores in all."""
    strata = [np.asarray(s, dtype=np.float64).reshape(-1) for s in strata]
    strata = [s for s in strata if s.size]
    if sum(s.size for s in strata) < 2:
        return (math.nan, math.nan)
    rng = np.random.default_rng(seed)
    pooled = np.concatenate(stratified_resamples(strata, resamples, rng), axis=1)
    stats = _iqm_rows(pooled)
    a = (1 - level) / 2
    return (float(np.quantile(stats, a)), float(np.quantile(stats, 1 - a)))


def iqm_band(matrix, resamples: int = 2000, seed: int = 0, level: float = 0.95, chunk: int = 64):
    """Per column of a runs x points matrix (NaN = run absent): IQM and the percentile CI of the
    IQM from resampling the present runs as whole curves. Returns (iqm, lo, hi); lo/hi NaN
    where fewer than 2 runs are present. Columns with the same runs present share one draw of
    resample indices, so a band is one resampling of runs, not of independent points."""
    m = np.asarray(matrix, dtype=np.float64)
    npts = m.shape[1] if m.ndim == 2 else 0
    centre, lo, hi = (np.full(npts, np.nan) for _ in range(3))
    if npts == 0:
        return centre, lo, hi
    present = ~np.isnan(m)
    patterns = {}
    for j in range(npts):
        patterns.setdefault(present[:, j].tobytes(), []).append(j)
    rng = np.random.default_rng(seed)
    a = (1 - level) / 2
    for key, cols in patterns.items():
        rows = np.flatnonzero(np.frombuffer(key, dtype=bool))
        if rows.size == 0:
            continue
        v = m[np.ix_(rows, cols)]
        centre[cols] = _iqm_rows(v.T)
        if rows.size < 2:
            continue
        idx = rng.integers(0, rows.size, size=(resamples, rows.size))
        for c0 in range(0, len(cols), chunk):
            block = v[:, c0:c0 + chunk]                   # runs x c
            res = np.sort(block[idx], axis=1)             # resamples x runs x c
            k = rows.size // 4
            stats = res[:, k:rows.size - k, :].mean(axis=1)
            q = np.quantile(stats, [a, 1 - a], axis=0)
            sel = cols[c0:c0 + chunk]
            lo[sel], hi[sel] = q[0], q[1]
    return centre, lo, hi
