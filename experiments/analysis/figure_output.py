#!/usr/bin/python3
"""Figure file options shared by every plotting script: --format png|pdf|svg and --dpi.

PDF and SVG are vector formats (dpi then only sets the resolution of rasterised parts and the
figure's pixel size hint); PNG is rendered at --dpi. Files are written reproducibly: no
creation date in PDF/SVG metadata and a fixed SVG id salt, so re-running on the same logs
gives the same bytes and committed figures only change when their content does.
"""
from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FORMATS = ("png", "pdf", "svg")
# matplotlib's own metadata keys per format; None removes the entry.
_METADATA = {"png": {"Software": None}, "pdf": {"CreationDate": None, "Producer": None},
             "svg": {"Date": None}}


def add_figure_arguments(parser, default_dpi: int = 120) -> None:
    parser.add_argument("--format", choices=FORMATS, default=None,
                        help="figure file format (default: png, or the extension of an --out file)")
    parser.add_argument("--dpi", type=float, default=default_dpi,
                        help=f"resolution in dots per inch (default {default_dpi}); PNG pixel size")


def check_figure_arguments(parser, args) -> None:
    """Validates before anything is written (argparse exits with status 2)."""
    if not args.dpi > 0 or args.dpi > 2400:
        parser.error(f"--dpi must be in (0, 2400], got {args.dpi:g}")


def output_file(parser, path: str, fmt) -> tuple:
    """For a script given one output file: (path, format). The format comes from --format or
    the file's extension (png when it has none of the known ones); a contradiction is an error."""
    ext = os.path.splitext(path)[1].lower().lstrip(".")
    if fmt is None:
        fmt = ext if ext in FORMATS else "png"
    if ext in FORMATS and ext != fmt:
        parser.error(f"--out {path} has extension .{ext} but --format is {fmt}")
    if ext != fmt:
        path = f"{path}.{fmt}"
    return path, fmt


def save(fig, path: str, fmt: str, dpi: float) -> str:
    plt.rcParams["svg.hashsalt"] = "spsarl"
    fig.savefig(path, format=fmt, dpi=dpi, metadata=_METADATA[fmt])
    plt.close(fig)
    return path
