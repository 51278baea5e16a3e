"""spsarl.train: `spsarl train` from Python, on a built-in environment or on a Python object with
Gymnasium's API (docs/python.md). Works under `mpirun -np P /usr/bin/python3 script.py`: every
rank calls it with the same arguments and the log (written by rank 0) is the same for any P."""
from __future__ import annotations

import math
import os
import sys
import tempfile
from typing import Iterable, Mapping, Optional, Sequence, Union

from . import _core
from .envs import space_spec

PathLike = Union[str, os.PathLike]

# `spsarl train`'s exit codes (docs: "Using it").
EXIT_DIVERGED = 3
EXIT_INTERRUPTED = 130


class TrainError(RuntimeError):
    """spsarl train failed (bad input, an I/O error, an error of the Python environment); the
    reason was printed on stderr. `exit_code` is the command's exit code."""

    def __init__(self, exit_code: int, out: str):
        super().__init__(f"spsarl train --out {out} failed with exit code {exit_code} (the reason is on stderr)")
        self.exit_code = exit_code


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        escaped = value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
        return f'"{escaped}"'
    raise TypeError(f"config value {value!r}: expected a bool, int, float or str")


def config_toml(config: Mapping) -> str:
    """{section: {key: value}} as a config file's text."""
    lines = []
    for section, table in config.items():
        if not isinstance(table, Mapping):
            raise TypeError(f"config[{section!r}] must be a table {{key: value}}")
        lines.append(f"[{section}]")
        lines.extend(f"{key} = {_toml_value(v)}" for key, v in table.items())
        lines.append("")
    return "\n".join(lines)


def _register(env, env_id: Optional[str], max_episode_steps: Optional[int],
              position_indices: Optional[Sequence[int]]) -> str:
    spec = getattr(env, "spec", None)
    env_id = env_id or getattr(spec, "id", None) or "PythonEnv-v0"
    if env_id in _core.builtin_ids():
        raise ValueError(f"env_id {env_id!r} is a built-in environment's; give the Python environment "
                         "another id (env_id=...)")
    steps = max_episode_steps or getattr(spec, "max_episode_steps", None)
    if not steps:
        raise ValueError("the Python environment's time limit is unknown: pass max_episode_steps=N "
                         "(or give env a spec.max_episode_steps)")
    spaces = space_spec(env)
    n_obs = len(spaces["observation_low"])
    positions = list(range(n_obs)) if position_indices is None else [int(i) for i in position_indices]
    _core.register_env(env_id, spaces["observation_low"], spaces["observation_high"], positions,
                       spaces["num_actions"], spaces["action_low"], spaces["action_high"], int(steps), env)
    return env_id


def train(config: Union[PathLike, Mapping], env=None, out: PathLike = None, *,
          sets: Iterable[str] = (), seed: Optional[int] = None, variant: Optional[str] = None,
          method: Optional[str] = None, tag: str = "", env_id: Optional[str] = None,
          max_episode_steps: Optional[int] = None, position_indices: Optional[Sequence[int]] = None,
          overwrite: bool = False, quiet: bool = False, checkpoint: Optional[PathLike] = None,
          resume: bool = False, resume_from: Optional[PathLike] = None, force: bool = False) -> str:
    """Trains as `spsarl train --config CONFIG --out OUT` does and returns OUT.

    config: a TOML config file, a run log (its config again), or {section: {key: value}}.
    env: None (the config's env.id), or an object with Gymnasium's API (reset(seed=) ->
      (obs, info), step(a) -> (obs, reward, terminated, truncated, info), observation_space
      and action_space with low/high or n). It is registered as `env_id` (default: env.spec.id,
      else "PythonEnv-v0"; never a built-in id) and the config's env.id is set to it. Its
      reset must depend on the seed alone for the log to be the same for any rank count.
    max_episode_steps: the Python environment's default time limit (env.spec.max_episode_steps
      if it has one); env.max_episode_steps in the config still overrides it.
    position_indices: the components `env.observation = "positions"` keeps (default: all).
    The other keywords are the command's options (--set, --seed, --variant, ...).

    Returns OUT also when the run diverged (exit 3: the log's status says so). Raises
    TrainError on any other failure, KeyboardInterrupt when a signal stopped the run (the log
    then says interrupted, and a checkpoint allows resume=True)."""
    if out is None:
        raise TypeError("train() needs out=PATH (the HDF5 run log to write)")
    out = os.fspath(out)
    sets = list(sets)
    if env is not None:
        sets.append(f"env.id={_register(env, env_id, max_episode_steps, position_indices)}")
    tmp = None
    try:
        if isinstance(config, Mapping):
            tmp = tempfile.NamedTemporaryFile("w", suffix=".toml", prefix="spsarl-config-", delete=False)
            with tmp:
                tmp.write(config_toml(config))
            config_path = tmp.name
        else:
            config_path = os.fspath(config)
        command = " ".join([sys.executable] + sys.argv)
        rc = _core.train(config_path, out, sets=sets, variant=variant, seed=seed, method=method, tag=tag,
                         overwrite=overwrite, quiet=quiet, checkpoint=os.fspath(checkpoint or ""), resume=resume,
                         resume_from=os.fspath(resume_from or ""), force=force, command_line=command)
    finally:
        if tmp is not None:
            os.unlink(tmp.name)
    if rc in (0, EXIT_DIVERGED):
        return out
    if rc == EXIT_INTERRUPTED:
        raise KeyboardInterrupt(f"spsarl train --out {out} was interrupted")
    raise TrainError(rc, out)
