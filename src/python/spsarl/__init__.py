"""spsarl from Python (docs/python.md): run logs, trained policies, training.

    import spsarl
    run = spsarl.load_run("runs/quickstart.h5")         # numpy arrays, config, provenance
    runs = spsarl.load_runs("runs/sweep/")              # a directory or a manifest.json
    policy = spsarl.Policy.from_log("runs/quickstart.h5", theta="best")
    spsarl.train("experiments/configs/quickstart.toml", env=my_gym_env, out="runs/mine.h5")
"""
from . import _core
from ._core import PolicyDiverged, __version__, builtin_ids, registered_ids
from .envs import Box, Discrete, Env, make
from .logs import LogError, Run, Runs, load_run, load_runs
from .policy import Policy, evaluation_env_seed
from .train import TrainError, train

__all__ = ["Box", "Discrete", "Env", "LogError", "Policy", "PolicyDiverged", "Run", "Runs", "TrainError",
           "__version__", "builtin_ids", "evaluation_env_seed", "load_run", "load_runs", "make",
           "registered_ids", "train"]
