#!/usr/bin/python3
"""Small statistics helpers for the analysis scripts (numpy only: no scipy on the target).

Conventions, used by learning_curves.py and summary_table.py:
- rolling_mean(x, w): trailing mean over the last w values; the first w-1 points average what
  exists so far (pandas' rolling(w, min_periods=1).mean()). From index w-1 on it equals
  pandas' rolling(w).mean(), which is what the authors' plotting code used.
- std: sample standard deviation (ddof=1); NaN for a single value.
- iqm: interquartile mean, scipy.stats.trim_mean(x, 0.25) / rliable convention: sort, drop
  floor(n/4) values at each end, average the rest (n < 4: the plain mean).
- bootstrap_ci: percentile bootstrap of the mean, 10000 resamples, numpy default_rng(0)
  (reproducible); NaN for fewer than 2 values.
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
