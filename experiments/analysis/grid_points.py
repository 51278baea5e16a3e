#!/usr/bin/python3
"""The grid point of each run, so that the runs of a `spsarl sweep --grid ...` (or any set of
runs that differ in a config value) are grouped per point instead of being taken for repeats of
one another.

A run's grid point is an ordered {key: value text}, found in this order:

1. the sweep's manifest: `manifest.json` beside the log lists the log with its `grid`
   ({key: value as given on the command line});
2. the grid tag in the run name, `<run.name>-<variant|method>-<tag>-seed<k>` (spsarl sweep and
   `spsarl train --tag`): one `key=value` item per `--grid`, encoded as the main README's
   "Log names" describes; a tag that is not such a list is kept whole, as {"tag": TAG};
3. the logged configs themselves: among the runs of one task and method, every config key (of
   `config/`, present in all of them) whose value differs between runs is added to the point,
   except the keys that do not make a different experiment (IGNORED_KEYS: the seed, the run's
   name, method and variant, its planned length and the keys a resume may change).

So a grid point is never lost, even for logs copied out of their sweep directory or trained one
by one with `train --set`. Two runs are of the same point when their points have the same keys
with the same values in force (the logged `config/` value when the key is a config key, so
`1e-3` and `0.001` are one point).

`label(point)` words a point for a legend: `a=0.1 c=0.05` for {"spsa.a": "0.1", "spsa.c":
"0.05"} (the section is dropped unless two keys would then read alike).
"""
from __future__ import annotations

import json
import os
import warnings

MANIFEST = "manifest.json"
MANIFEST_FORMAT = "spsarl-sweep-manifest"
# Keys whose differences never make two runs different experiments (config-difference rule).
IGNORED_KEYS = frozenset({"run.seed", "run.name", "run.method", "spsa.variant", "run.iterations",
                          "run.flush_every", "run.checkpoint_every", "run.hash_check_every",
                          "run.mpi_schedule", "run.rank_timeout_s"})
_DECODE = {"_": "_", "e": "=", "m": "-", "p": "+"}


def decode_item(item: str):
    """The text of one encoded tag item (`spsa.l_e1e_m3` -> `spsa.l=1e-3`); None if the item is
    not in the encoding (a byte outside it, or a `_` escape that does not exist)."""
    out, i = bytearray(), 0
    while i < len(item):
        ch = item[i]
        if ch.isascii() and (ch.isalnum() or ch == "."):
            out += ch.encode()
            i += 1
            continue
        if ch != "_" or i + 1 >= len(item):
            return None
        nxt = item[i + 1]
        if nxt in _DECODE:
            out += _DECODE[nxt].encode()
            i += 2
        elif nxt == "x" and _is_hex(item[i + 2:i + 4]):
            out.append(int(item[i + 2:i + 4], 16))
            i += 4
        else:
            return None
    try:
        return out.decode("utf-8")
    except UnicodeDecodeError:
        return None


def _is_hex(s: str) -> bool:
    return len(s) == 2 and all(c in "0123456789abcdefABCDEF" for c in s)


def tag_of(run_name: str, config: dict, kind: str, seed: int) -> str:
    """The grid tag inside a run name (empty when the name has none)."""
    head = f"{config.get('run.name', '')}-{kind}-"
    tail = f"-seed{seed}"
    if not (run_name.startswith(head) and run_name.endswith(tail)):
        return ""
    return run_name[len(head):len(run_name) - len(tail)]


def point_of_tag(tag: str) -> dict:
    """{key: value} of a grid tag; {"tag": tag} when it is not a list of key=value items."""
    if not tag:
        return {}
    point = {}
    for item in tag.split("-"):
        text = decode_item(item)
        if text is None or "=" not in text or text.startswith("="):
            return {"tag": tag}
        key, value = text.split("=", 1)
        if key in point:
            return {"tag": tag}
        point[key] = value
    return point


_manifests: dict = {}


def manifest_grids(directory: str) -> dict:
    """{log file name: grid} from DIRECTORY/manifest.json ({} without a readable manifest; a
    damaged one is warned about, never fatal: the run names and configs still give the points)."""
    path = os.path.join(directory, MANIFEST)
    try:
        stamp = os.stat(path).st_mtime_ns
    except OSError:
        return {}
    cached = _manifests.get(path)
    if cached is not None and cached[0] == stamp:
        return cached[1]
    grids = {}
    try:
        with open(path, encoding="utf-8") as f:
            m = json.load(f)
        if m.get("format") != MANIFEST_FORMAT:
            raise ValueError(f"format is not {MANIFEST_FORMAT!r}")
        for r in m.get("runs", []):
            if isinstance(r.get("log"), str) and isinstance(r.get("grid"), dict):
                grids[r["log"]] = {str(k): str(v) for k, v in r["grid"].items()}
    except (OSError, ValueError, AttributeError) as e:
        warnings.warn(f"{path}: not a readable sweep manifest ({e}); grid points taken from the logs")
        grids = {}
    _manifests[path] = (stamp, grids)
    return grids


def given_point(run) -> dict:
    """The point the manifest or the run name states (rules 1 and 2), in --grid order."""
    from_name = point_of_tag(tag_of(run.name, run.config, run.variant or run.method_kind, run.seed))
    listed = manifest_grids(os.path.dirname(os.path.abspath(run.path))).get(os.path.basename(run.path))
    if listed is None:
        return from_name
    if set(listed) == set(from_name):  # the manifest's values, in the name's (--grid) order
        return {k: listed[k] for k in from_name}
    return listed


def assign(runs: list) -> None:
    """Sets run.grid on every run (rules 1-3 above)."""
    for r in runs:
        r.grid = given_point(r)
    by_series = {}
    for r in runs:
        by_series.setdefault((r.task, r.method), []).append(r)
    for group in by_series.values():
        shared = set.intersection(*(set(r.config) for r in group)) - IGNORED_KEYS
        differing = sorted(k for k in shared if len({r.config[k] for r in group}) > 1)
        for r in group:
            for k in differing:
                r.grid.setdefault(k, r.config[k])


def key(run) -> tuple:
    """What makes two runs the same point: each key with the value in force."""
    return tuple((k, run.config.get(k, v)) for k, v in run.grid.items())


def label(point: dict) -> str:
    """`a=0.1 c=0.05`: keys without their section where that stays unambiguous."""
    short = {k: k.rsplit(".", 1)[-1] for k in point}
    names = list(short.values())
    return " ".join(f"{short[k] if names.count(short[k]) == 1 else k}={v}" for k, v in point.items())


def sort_key(point: dict) -> tuple:
    """Orders points by their values, numbers numerically (0.05 before 0.1), then as text."""
    out = []
    for k, v in point.items():
        try:
            out.append((k, 0, float(v), v))
        except ValueError:
            out.append((k, 1, 0.0, v))
    return tuple(out)
