"""Run logs as Python objects: `load_run` and `load_runs` (docs/python.md).

The reading itself is experiments/analysis/spsarl_logs.py (shipped in this package as
spsarl.analysis.spsarl_logs): this module adds typed config values, every dataset of the run
group as a numpy array, manifests, and pandas frames.
"""
from __future__ import annotations

import json
import os
import sys
import tomllib
import warnings
from typing import Iterable, Optional, Union

import numpy as np

try:
    from .analysis import spsarl_logs as _logs
except SystemExit as e:  # the script's way of saying h5py is missing; a package raises ImportError
    raise ImportError(str(e)) from None

# One module object whichever way it is imported (the analysis scripts say `import spsarl_logs`),
# so that spsarl.LogError is the class the scripts raise too.
sys.modules.setdefault("spsarl_logs", _logs)

LogError = _logs.LogError
PathLike = Union[str, os.PathLike]


def _typed(text: str):
    """A config value's text as TOML reads it (int, float, bool), else the text itself."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def _typed_config(raw: "_logs.Run") -> dict:
    """{"section.key": value} with TOML types: from config_resolved_toml (schema v2), the keys it
    leaves out (a default env.max_episode_steps) and v1 logs from the config/ attribute texts."""
    out = {k: _typed(v) for k, v in raw.config.items()}
    if raw.config_resolved_toml:
        try:
            resolved = tomllib.loads(raw.config_resolved_toml)
        except tomllib.TOMLDecodeError as e:
            raise LogError(raw.path, f"config_resolved_toml is not valid TOML ({e})") from None
        for section, table in resolved.items():
            for key, value in table.items():
                out[f"{section}.{key}"] = value
    return out


def _datasets(path: str) -> dict:
    """Every dataset of the run group, by its path relative to the group (e.g.
    "iterations/eval_return", "theta_final", "sessions/ranks"), as a numpy array."""
    h5py = _logs.h5py
    out = {}
    try:
        with h5py.File(path, "r") as f:
            group = f["runs"][next(iter(f["runs"]))]

            def visit(name, obj):
                if isinstance(obj, h5py.Dataset):
                    value = obj[()]
                    if obj.dtype.kind == "O":  # variable-length strings
                        value = np.array([v.decode("utf-8") if isinstance(v, bytes) else v
                                          for v in np.asarray(value).reshape(-1)], dtype=object)
                    out[name] = np.asarray(value)

            group.visititems(visit)
    except (OSError, KeyError, ValueError, TypeError, RuntimeError, StopIteration) as e:
        raise LogError(path, f"damaged spsarl run log ({type(e).__name__}: {e})") from None
    return out


class Run:
    """One run log. Attributes of spsarl_logs.Run (name, status, seed, method, variant,
    iterations, theta_initial, theta_final, best, provenance, sessions, ...) are available
    directly; in addition:

    config      {"section.key": value} with TOML types (int, float, bool, str)
    config_text {"section.key": text} as stored in the log's config/ group
    datasets    {"relative/path": numpy array} for every dataset of the run group
    """

    def __init__(self, raw: "_logs.Run"):
        self._raw = raw
        self.config = _typed_config(raw)
        self.config_text = dict(raw.config)
        self._datasets = None

    def __getattr__(self, name):
        # Only called for names not found on Run itself: spsarl_logs.Run's fields.
        if name.startswith("__"):
            raise AttributeError(name)
        return getattr(self._raw, name)

    @property
    def raw(self) -> "_logs.Run":
        """The spsarl_logs.Run this wraps (what the analysis scripts work with)."""
        return self._raw

    @property
    def datasets(self) -> dict:
        if self._datasets is None:
            self._datasets = _datasets(self._raw.path)
        return self._datasets

    def to_pandas(self):
        """The iteration rows as a pandas DataFrame, one column per iterations/ dataset."""
        pd = _pandas()
        n = self._raw.n_iterations
        columns = {k: np.asarray(v)[:n] for k, v in self._raw.iterations.items() if np.ndim(v) == 1}
        frame = pd.DataFrame(columns)
        frame.attrs.update(run=self._raw.name, path=self._raw.path)
        return frame

    def __repr__(self) -> str:
        return (f"<spsarl.Run {self._raw.name!r} {self._raw.status} {self._raw.n_iterations} iterations "
                f"from {self._raw.path!r}>")


class Runs(list):
    """A list of Run with .to_pandas(): every run's iteration rows, with a `run` column."""

    def to_pandas(self):
        pd = _pandas()
        frames = []
        for r in self:
            f = r.to_pandas()
            f.insert(0, "run", r.name)
            frames.append(f)
        if not frames:
            return pd.DataFrame()
        return pd.concat(frames, ignore_index=True)


def _pandas():
    try:
        import pandas
    except ImportError as e:
        raise ImportError("to_pandas needs pandas: apt-get install python3-pandas") from e
    return pandas


def load_run(path: PathLike) -> Run:
    """Reads the run log at `path`. Raises FileNotFoundError for a missing file and
    spsarl.LogError (naming the file and the problem) for anything that is not a readable log."""
    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(2, "no such run log", path)
    if os.path.isdir(path):
        raise IsADirectoryError(21, "a directory, not a run log (use spsarl.load_runs)", path)
    return Run(_logs.load_run(path))


def _is_evaluation_file(path: str) -> bool:
    try:
        with _logs.h5py.File(path, "r") as f:
            return "spsarl_eval_schema_version" in f.attrs
    except OSError:
        return False


def _from_manifest(manifest: str) -> list:
    try:
        with open(manifest, encoding="utf-8") as f:
            plan = json.load(f)
        entries = plan["runs"]
        base = os.path.dirname(manifest)
        return [(os.path.join(base, e["log"]), e) for e in entries]
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise LogError(manifest, f"not a readable sweep manifest ({type(e).__name__}: {e})") from None


def load_runs(source: PathLike, strict: bool = True) -> Runs:
    """Every run log of a directory (its *.h5, recursively, in name order; evaluation files left
    out) or of a sweep's manifest.json (in plan order; runs still `planned` have no log yet and
    are left out). A bad or missing log raises spsarl.LogError, or with strict=False is skipped
    with a warning."""
    source = os.fspath(source)
    if not os.path.exists(source):
        raise FileNotFoundError(2, "no such directory or manifest", source)
    if os.path.isdir(source):
        files = [(p, None) for p in _logs.expand_paths([source]) if not _is_evaluation_file(p)]
        if not files and strict:
            raise LogError(source, "no run logs (*.h5) found")
    else:
        files = [(p, e) for p, e in _from_manifest(source)
                 if not (e.get("status") == "planned" and not os.path.exists(p))]
    runs = Runs()
    for path, entry in files:
        try:
            if not os.path.exists(path):
                raise LogError(path, "listed in the manifest but missing")
            run = Run(_logs.load_run(path))
        except LogError as e:
            if strict:
                raise
            warnings.warn(f"skipped: {e}", stacklevel=2)
            continue
        run.manifest_entry = entry
        runs.append(run)
    return runs
