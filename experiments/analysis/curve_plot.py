#!/usr/bin/python3
"""Draws a curves.Curve and words its caption, the same way in learning_curves.py and
compare_curves.py.

Where not every run of a curve has data (a run stopped early, or incomplete), the line is
dashed and the band hatched, and the legend says how many runs are incomplete: a mean over
fewer runs must not look like a mean over all of them.
"""
from __future__ import annotations

import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import curves as C  # noqa: E402
import wording as W  # noqa: E402

BAND_TEXT = {"mean": "line: mean, band: 95% t-interval over runs",
             "iqm": "line: IQM, band: IQM, 95% stratified bootstrap CI"}


def legend_label(name: str, curve: "C.Curve", extra: str = "") -> str:
    parts = [f"n={curve.n_runs}"]
    note = W.incomplete_note(curve.n_incomplete, curve.n_runs)
    if note:
        parts.append(note)
    if extra:
        parts.append(extra)
    return f"{name} ({'; '.join(parts)})"


def draw(ax, curve: "C.Curve", label: str, color=None, faint_raw: bool = False):
    """Line (solid where every run is present, dashed elsewhere), band (hatched where not every
    run is present), and optionally the faint unsmoothed centre. Returns the line's colour."""
    full = curve.count == curve.n_runs
    partial = ~full
    # The dashed part starts at the last full point, so solid and dashed pieces join.
    joined = partial | np.concatenate([partial[1:], [False]])
    line, = ax.plot(curve.x, np.where(full, curve.centre, np.nan), lw=1.6, color=color, label=label)
    color = line.get_color()
    if partial.any():
        ax.plot(curve.x, np.where(joined, curve.centre, np.nan), lw=1.4, ls="--", color=color)
    if faint_raw:
        ax.plot(curve.x, curve.raw_centre, lw=0.5, alpha=0.25, color=color)
    if curve.n_runs >= 2:
        ax.fill_between(curve.x, curve.lo, curve.hi, where=full, color=color, alpha=0.2,
                        lw=0)
        if partial.any():
            ax.fill_between(curve.x, curve.lo, curve.hi, where=joined, facecolor="none",
                            edgecolor=color, alpha=0.5, hatch="///", lw=0)
    return color


def notes(curves: list, stat: str, resamples: int) -> list:
    """Caption fragments: band meaning, interpolation, clipping, dashed parts."""
    curves = [c for c in curves if c is not None]
    out = [BAND_TEXT[stat] + (f" ({resamples} resamples)" if stat == "iqm" else "")]
    grids = sorted({c.interpolated for c in curves if c.interpolated})
    if grids:
        out.append("runs interpolated linearly onto a common x grid ("
                   + "/".join(str(g) for g in grids) + " points)")
    ranges = {c.value_range for c in curves if c.value_range is not None}
    if len(ranges) == 1:
        lo, hi = next(iter(ranges))
        out.append(f"bands clipped to the achievable return range [{lo:g}, {hi:g}]")
    elif ranges:
        out.append("bands clipped to each task's achievable return range")
    if any((c.count < c.n_runs).any() for c in curves):
        out.append("dashed/hatched: not every run has data there")
    return out


def add_curve_arguments(parser) -> None:
    parser.add_argument("--x", choices=C.X_MODES, default="iterations", dest="x_mode",
                        help="x axis: iteration, cumulative environment steps, or wall-clock time "
                             "(steps/time: runs interpolated onto a common grid)")
    parser.add_argument("--stat", choices=C.STATS, default="mean",
                        help="mean with a 95%% t-interval band (default), or IQM with its 95%% "
                             "stratified bootstrap CI")
    parser.add_argument("--bootstrap-resamples", type=int, default=2000,
                        help="resamples of the IQM band (--stat iqm; default 2000)")
    parser.add_argument("--bootstrap-seed", type=int, default=0,
                        help="seed of the bootstrap's numpy generator (default 0)")
    parser.add_argument("--return-range", type=float, nargs=2, metavar=("LO", "HI"),
                        help="clip bands to [LO, HI] instead of the range derived from the logs "
                             "(for an env id the scripts do not know)")
    parser.add_argument("--no-band-clip", action="store_true",
                        help="draw bands unclipped, even where no return can be")


def check_curve_arguments(parser, args) -> None:
    if args.bootstrap_resamples < 1:
        parser.error("--bootstrap-resamples must be >= 1")
    if args.return_range is not None:
        if args.no_band_clip:
            parser.error("--return-range and --no-band-clip contradict each other")
        if not args.return_range[0] < args.return_range[1]:
            parser.error("--return-range needs LO < HI")


def value_range(args):
    """What curves.build takes: None (no clipping), a (lo, hi) pair, or "auto"."""
    if args.no_band_clip:
        return None
    return tuple(args.return_range) if args.return_range is not None else "auto"
