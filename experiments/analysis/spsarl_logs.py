#!/usr/bin/python3
"""Read spsarl HDF5 run logs (schema v2, and v1; see LOG_SCHEMA.md beside this file).

One file holds exactly one run under /runs/<name>. Files are opened read-only and never
modified. Run with Debian's /usr/bin/python3 (python3-h5py, python3-numpy).

    import spsarl_logs
    run = spsarl_logs.load_run("logs/acrobot_stochastic-all-seed3.h5")
    runs = spsarl_logs.load_runs(["logs/"])          # recursive *.h5, bad files skipped
    runs = spsarl_logs.load_runs(["logs/"], strict=True)  # bad file -> LogError
"""
from __future__ import annotations

import dataclasses
import glob
import os
import sys
import warnings
from typing import Callable, Iterable, Optional

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import grid_points  # noqa: E402

# Read-only access: do not take HDF5's file lock, so logs of runs still being written (the
# trainer holds a lock while it has the file open) can be read; an explicit setting wins.
os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")

try:
    import h5py
except ImportError as e:  # pragma: no cover - environment problem, not a log problem
    raise SystemExit(
        "spsarl_logs needs h5py: run the analysis scripts with /usr/bin/python3 "
        "(Debian's python3-h5py), not the python3 on PATH") from e

SCHEMA_VERSION = 2
# v1 lacks the provenance, sessions/, config_resolved_toml and the datasets' units/description,
# and stores counts (mpi_ranks, wire_*) as float64: it reads the same, with those left empty.
READABLE_SCHEMA_VERSIONS = (1, 2)
# Provenance attributes of the run group (the session that created the run).
PROVENANCE_KEYS = ("spsarl_git_commit", "spsarl_git_describe", "build_type", "compiler", "command_line",
                   "host", "start_time_utc", "ranks")

ITERATION_FIELDS = ("iteration", "l_k", "c_k", "f_plus", "f_minus", "eval_return", "eval_steps",
                    "episode_steps", "wall_time", "active_block", "gradient_norm")

# The four experiments of Table 1, in the paper's column order.
TASKS = ("acrobot_deterministic", "mountaincar_deterministic", "acrobot_stochastic",
         "mountaincar_continuous")
TASK_TITLES = {
    "acrobot_deterministic": "Acrobot (deterministic greedy policy)",
    "mountaincar_deterministic": "MountainCar (deterministic greedy policy)",
    "acrobot_stochastic": "Acrobot (stochastic softmax policy)",
    "mountaincar_continuous": "MountainCarContinuous (stochastic Gaussian policy)",
}
# Fallback when a log's config has no run.name: (env.id, policy.head) -> task.
TASK_BY_ENV_HEAD = {
    ("Acrobot-v1", "greedy"): "acrobot_deterministic",
    ("MountainCar-v0", "greedy"): "mountaincar_deterministic",
    ("Acrobot-v1", "softmax"): "acrobot_stochastic",
    ("MountainCarContinuous-v0", "gaussian"): "mountaincar_continuous",
}
# Method labels in the paper's row order.
METHODS = ("all_spsa", "alternating_spsa", "output_spsa", "output_q", "output_sarsa",
           "actor_critic")
METHOD_BY_KIND = {"q": "output_q", "sarsa": "output_sarsa", "actor_critic": "actor_critic"}


class LogError(Exception):
    """A file is not a readable spsarl run log. The message starts with the file's path."""

    def __init__(self, path: str, what: str):
        super().__init__(f"{path}: {what}")
        self.path = path
        self.what = what


@dataclasses.dataclass
class Block:
    name: str
    offset: int
    rows: int
    cols: int

    def extract(self, theta: np.ndarray) -> np.ndarray:
        """The block as a rows x cols matrix (stored column-major in theta)."""
        flat = np.asarray(theta, dtype=np.float64)[self.offset:self.offset + self.rows * self.cols]
        if flat.size != self.rows * self.cols:
            raise ValueError(f"theta too short for block {self.name}")
        return flat.reshape((self.rows, self.cols), order="F")


@dataclasses.dataclass
class Run:
    path: str
    name: str             # run group name, e.g. "acrobot_stochastic-all-seed3"
    task: str             # run.name of the config (or the env/head fallback)
    method: str           # label: all_spsa, alternating_spsa, output_spsa, output_q, ...
    method_kind: str      # the raw attribute: "spsa", "q", "sarsa", "actor_critic"
    variant: str          # "all", "output", "alternating" or ""
    seed: int
    status: str
    status_message: str
    config: dict          # resolved config key -> value text
    config_toml: str
    config_hash: str
    spsarl_version: str
    iterations: dict      # field -> 1-D numpy array, all of the same length
    layout: list          # [Block]
    theta_initial: np.ndarray
    theta_final: Optional[np.ndarray]
    truncated: bool = False  # iteration datasets were uneven; the common prefix is kept
    schema_version: int = SCHEMA_VERSION
    config_resolved_toml: str = ""  # every value in force as TOML (v2; "" in a v1 log)
    provenance: dict = dataclasses.field(default_factory=dict)  # PROVENANCE_KEYS present (v2)
    sessions: list = dataclasses.field(default_factory=list)    # one dict per session (v2)
    best: Optional["BestTheta"] = None  # theta_best and its attributes (None: a log before it)
    # The return range the environment declares (run attributes env_return_min/max; None when
    # it declares none, and in logs before them): return_range.py clips bands to it.
    env_return_range: Optional[tuple] = None
    # The run's grid point, {key: value text} (grid_points.py; set by load_runs, {} otherwise).
    grid: dict = dataclasses.field(default_factory=dict)

    @property
    def grid_label(self) -> str:
        """The grid point as a legend reads it (`a=0.1 c=0.05`), empty without one."""
        return grid_points.label(self.grid)

    @property
    def n_iterations(self) -> int:
        return int(self.iterations["eval_return"].shape[0])

    @property
    def eval_return(self) -> np.ndarray:
        return self.iterations["eval_return"]

    @property
    def planned_iterations(self) -> Optional[int]:
        """run.iterations of the config (None if absent or unreadable)."""
        try:
            return int(self.config["run.iterations"])
        except (KeyError, ValueError):
            return None

    @property
    def incomplete(self) -> bool:
        """Not a finished run: status other than completed, or fewer rows than planned."""
        planned = self.planned_iterations
        return self.status != "completed" or (planned is not None and self.n_iterations < planned)

    def block(self, name: str, final: bool = True) -> np.ndarray:
        theta = self.theta_final if final else self.theta_initial
        if theta is None:
            raise LogError(self.path, "theta_final is absent (the run did not finish)")
        for b in self.layout:
            if b.name == name:
                return b.extract(theta)
        raise LogError(self.path, f"theta_layout has no block {name!r}")


@dataclasses.dataclass
class BestTheta:
    """theta_best of a log (LOG_SCHEMA.md): the θ_{k+1} of the first highest eval_return among
    rows first_iteration .. next_iteration-1; iteration -1 and an empty theta while there is none."""
    theta: np.ndarray
    iteration: int
    eval_return: float
    first_iteration: int
    next_iteration: int

    @property
    def found(self) -> bool:
        return self.iteration >= 0


def _best(g) -> Optional[BestTheta]:
    if "theta_best" not in g:
        return None
    d = g["theta_best"]
    return BestTheta(theta=np.asarray(d[()], dtype=np.float64), iteration=int(d.attrs["best_iteration"]),
                     eval_return=float(d.attrs["best_eval_return"]),
                     first_iteration=int(d.attrs["first_iteration"]), next_iteration=int(d.attrs["next_iteration"]))


def _text(v) -> str:
    if isinstance(v, bytes):
        return v.decode("utf-8")
    if isinstance(v, np.ndarray) and v.shape == ():
        return _text(v[()])
    return str(v)


def method_label(method_kind: str, variant: str) -> str:
    """"<variant>_spsa" for method spsa; output_q / output_sarsa / actor_critic otherwise."""
    if method_kind == "spsa":
        return f"{variant or 'all'}_spsa"
    return METHOD_BY_KIND.get(method_kind, method_kind)


def task_of(config: dict) -> str:
    """The config's run.name; without one, the task Table 1 runs on that env and head."""
    name = config.get("run.name", "")
    if name:
        return name
    key = (config.get("env.id", ""), config.get("policy.head", ""))
    if key in TASK_BY_ENV_HEAD:
        return TASK_BY_ENV_HEAD[key]
    return f"{key[0] or 'unknown'}-{key[1] or 'unknown'}"


def load_run(path: str) -> Run:
    """Reads the single run of the log at `path`. Raises LogError naming the file."""
    path = os.fspath(path)
    if not os.path.exists(path):
        raise LogError(path, "no such file")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        hint = " (a writer holds the file lock: set HDF5_USE_FILE_LOCKING=FALSE)" if "lock" in str(e) else ""
        raise LogError(path, f"not an HDF5 file or damaged ({e}){hint}") from None
    try:
        with f:
            return _read(path, f)
    except LogError:
        raise
    except (OSError, KeyError, ValueError, TypeError, RuntimeError) as e:
        raise LogError(path, f"damaged spsarl run log ({type(e).__name__}: {e})") from None


def _read(path: str, f) -> Run:
    if "spsarl_schema_version" not in f.attrs:
        raise LogError(path, "not an spsarl run log (no spsarl_schema_version attribute on /)")
    version = int(np.asarray(f.attrs["spsarl_schema_version"]).reshape(-1)[0])
    if version not in READABLE_SCHEMA_VERSIONS:
        raise LogError(path, f"spsarl run log schema version {version}; this reader knows "
                             f"versions {', '.join(map(str, READABLE_SCHEMA_VERSIONS))}")
    if "runs" not in f or not isinstance(f["runs"], h5py.Group):
        raise LogError(path, "not an spsarl run log (no /runs group)")
    names = list(f["runs"].keys())
    if len(names) != 1:
        raise LogError(path, f"expected exactly one run under /runs, found {len(names)}")
    g = f["runs"][names[0]]
    a = g.attrs
    for key in ("name", "method", "variant", "seed", "status"):
        if key not in a:
            raise LogError(path, f"/runs/{names[0]} lacks attribute {key!r}")
    config = {}
    if "config" in g:
        config = {k: _text(v) for k, v in g["config"].attrs.items()}
    if "iterations" not in g:
        raise LogError(path, f"/runs/{names[0]}/iterations is missing")
    it = g["iterations"]
    missing = [k for k in ITERATION_FIELDS if k not in it]
    if missing:
        raise LogError(path, "iteration datasets missing: " + ", ".join(missing))
    arrays = {k: np.asarray(it[k][()]) for k in it.keys() if isinstance(it[k], h5py.Dataset)}
    lengths = {arrays[k].shape[0] for k in ITERATION_FIELDS}
    n = min(lengths)
    truncated = len(lengths) > 1
    if truncated:
        warnings.warn(f"{path}: iteration datasets differ in length; using the first {n} rows")
        arrays = {k: v[:n] for k, v in arrays.items()}
    arrays["eval_return"] = arrays["eval_return"].astype(np.float64)
    layout = []
    if "theta_layout" in g:
        lg = g["theta_layout"]
        bn = [_text(x) for x in lg["names"][()]]
        offs, rows, cols = (np.asarray(lg[k][()], dtype=np.int64) for k in ("offsets", "rows", "cols"))
        layout = [Block(bn[i], int(offs[i]), int(rows[i]), int(cols[i])) for i in range(len(bn))]
    theta_initial = np.asarray(g["theta_initial"][()], dtype=np.float64) if "theta_initial" in g else np.zeros(0)
    theta_final = np.asarray(g["theta_final"][()], dtype=np.float64) if "theta_final" in g else None
    method_kind = _text(a["method"])
    variant = _text(a["variant"])
    provenance = {k: (int(a[k]) if k == "ranks" else _text(a[k])) for k in PROVENANCE_KEYS if k in a}
    return Run(
        path=path,
        name=_text(a["name"]),
        task=task_of(config),
        method=method_label(method_kind, variant),
        method_kind=method_kind,
        variant=variant,
        seed=int(np.asarray(a["seed"]).reshape(-1)[0]),
        status=_text(a["status"]),
        status_message=_text(a.get("status_message", "")),
        config=config,
        config_toml=_text(a.get("config_toml", "")),
        config_hash=_text(a.get("config_hash", "")),
        spsarl_version=_text(a.get("spsarl_version", "")),
        iterations=arrays,
        layout=layout,
        theta_initial=theta_initial,
        theta_final=theta_final,
        truncated=truncated,
        schema_version=version,
        config_resolved_toml=_text(a.get("config_resolved_toml", "")),
        provenance=provenance,
        sessions=_sessions(g),
        best=_best(g),
        env_return_range=_declared_range(a),
    )


def _declared_range(a):
    """(low, high) of the run attributes env_return_min/env_return_max, if both are there."""
    if "env_return_min" not in a or "env_return_max" not in a:
        return None
    lo, hi = (float(np.asarray(a[k]).reshape(-1)[0]) for k in ("env_return_min", "env_return_max"))
    return (lo, hi) if np.isfinite(lo) and np.isfinite(hi) and lo < hi else None


def _sessions(g) -> list:
    """sessions/ as one dict per session (text decoded, numbers as int); [] in a v1 log."""
    if "sessions" not in g:
        return []
    columns = {k: g["sessions"][k][()] for k in g["sessions"].keys()}
    n = min((len(v) for v in columns.values()), default=0)
    return [{k: (_text(v[i]) if v.dtype.kind in "OSU" else int(v[i])) for k, v in columns.items()}
            for i in range(n)]


def expand_paths(paths: Iterable[str]) -> list:
    """Files as given; directories searched recursively for *.h5 (sorted)."""
    out = []
    for p in paths:
        p = os.fspath(p)
        if os.path.isdir(p):
            out.extend(sorted(glob.glob(os.path.join(p, "**", "*.h5"), recursive=True)))
        else:
            out.append(p)
    return out


def _warn(msg: str) -> None:
    print(f"warning: {msg}", file=sys.stderr)


def load_runs(paths: Iterable[str], strict: bool = False,
              warn: Callable[[str], None] = _warn, dedupe: bool = True) -> list:
    """Loads every log under `paths`. A bad file is skipped with a warning, or raises LogError
    when strict. Every run's grid point is set (grid_points.py). With dedupe, two logs of the
    same (task, method, grid point, seed) keep the one with more iterations (the other is
    reported), so no seed is counted twice; runs of different grid points are all kept."""
    runs = []
    files = expand_paths(paths)
    if not files:
        msg = "no run logs (*.h5) found in " + ", ".join(map(str, paths))
        if strict:
            raise LogError(", ".join(map(str, paths)), "no run logs (*.h5) found")
        warn(msg)
    for p in files:
        try:
            runs.append(load_run(p))
        except LogError as e:
            if strict:
                raise
            warn(f"skipped: {e}")
    grid_points.assign(runs)
    if dedupe:
        best = {}
        for r in runs:
            key = (r.task, r.method, grid_points.key(r), r.seed)
            if key in best:
                keep, drop = (r, best[key]) if r.n_iterations > best[key].n_iterations else (best[key], r)
                point = f", {r.grid_label}" if r.grid else ""
                warn(f"duplicate run {(r.task, r.method, r.seed)}{point}: using {keep.path}, ignoring {drop.path}")
                best[key] = keep
            else:
                best[key] = r
        runs = [r for r in runs if best[(r.task, r.method, grid_points.key(r), r.seed)] is r]
    return runs


def group_runs(runs: Iterable[Run]) -> dict:
    """{task: {method: [runs sorted by seed]}} (every grid point of a method together; see
    group_series to keep them apart)."""
    out = {}
    for r in runs:
        out.setdefault(r.task, {}).setdefault(r.method, []).append(r)
    for t in out.values():
        for m in t:
            t[m].sort(key=lambda r: r.seed)
    return out


@dataclasses.dataclass
class Series:
    """The runs of one task, method and grid point: one curve, one table row."""
    task: str
    method: str
    grid: dict          # the point's {key: value text} ({} without a grid)
    runs: list          # sorted by seed

    @property
    def grid_label(self) -> str:
        return grid_points.label(self.grid)

    @property
    def label(self) -> str:
        """`all_spsa`, or `all_spsa a=0.1 c=0.05` for a grid point."""
        return f"{self.method} {self.grid_label}" if self.grid else self.method


def group_series(runs: Iterable[Run]) -> dict:
    """{task: [Series]}: methods in the paper's order, then sorted; within a method the grid
    points by their values (numbers numerically, in --grid key order)."""
    out = {}
    for r in runs:
        by_key = out.setdefault(r.task, {})
        k = (r.method, grid_points.key(r))
        if k not in by_key:
            by_key[k] = Series(task=r.task, method=r.method, grid=dict(r.grid), runs=[])
        by_key[k].runs.append(r)
    result = {}
    for task, by_key in out.items():
        methods = ordered({m for m, _ in by_key}, METHODS)
        series = sorted(by_key.values(), key=lambda s: (methods.index(s.method), grid_points.sort_key(s.grid)))
        for s in series:
            s.runs.sort(key=lambda r: r.seed)
        result[task] = series
    return result


def ordered(keys: Iterable[str], preferred: Iterable[str]) -> list:
    """Keys in the preferred order first, then the rest sorted."""
    keys = list(keys)
    pref = [k for k in preferred if k in keys]
    return pref + sorted(k for k in keys if k not in pref)


def add_log_arguments(parser) -> None:
    parser.add_argument("logs", nargs="+", metavar="LOGS",
                        help="run log files (.h5) or directories (searched recursively for *.h5)")
    parser.add_argument("--out", required=True, help="output directory (created if missing)")
    parser.add_argument("--strict", action="store_true",
                        help="fail on the first unreadable log instead of skipping it")


def load_from_args(args) -> list:
    try:
        return load_runs(args.logs, strict=args.strict)
    except LogError as e:
        raise SystemExit(f"error: {e}")
