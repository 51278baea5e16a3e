"""A trained policy, stepped from Python: spsarl.Policy (docs/python.md)."""
from __future__ import annotations

import os
from typing import Optional

from . import _core
from .envs import Env


class Policy:
    """The ESN policy of a run log, acting through spsarl's C++ policy code.

    policy = spsarl.Policy.from_log("run.h5", theta="best")
    obs, _ = env.reset(seed=spsarl.evaluation_env_seed(S, i))
    policy.reset(S, episode=i)          # zero reservoir, the episode's action stream
    action = policy.act(obs)            # an int (discrete heads) or a float64 array

    With reset(S, episode=i) and the environment reset with evaluation_env_seed(S, i), the
    actions are those of episode i of `spsarl evaluate --log run.h5 --seed S`, bit for bit.
    """

    def __init__(self, core: "_core.Policy", path: str, theta: str, mode: str):
        self._core = core
        self.path, self.theta_name, self.mode = path, theta, mode

    @classmethod
    def from_log(cls, path, theta: str = "final", mode: str = "sample") -> "Policy":
        """theta: "final", "best" (theta_best, checked as `spsarl evaluate --theta best` checks it)
        or "initial"; mode: "sample" (stochastic heads sample) or "mean" (their mean action).
        Raises FileNotFoundError, or RuntimeError naming the log and the reason."""
        path = os.fspath(path)
        if not os.path.exists(path):
            raise FileNotFoundError(2, "no such run log", path)
        return cls(_core.Policy(path, theta, mode), path, theta, mode)

    def reset(self, seed: int, episode: int = 0) -> None:
        """Starts an episode: the reservoir state is zeroed and the action stream of a
        stochastic head is the one of episode `episode` of evaluation seed `seed`."""
        self._core.reset(int(seed), int(episode))

    def act(self, obs):
        """The action for observation `obs` (the environment's raw observation). Raises
        spsarl.PolicyDiverged if the ESN output is not finite."""
        return self._core.act(obs)

    def make_env(self) -> Env:
        """The run's environment (built-in or C++-registered), with the run's time limit."""
        return Env(self._core.env_id, self._core.max_episode_steps)

    head = property(lambda self: self._core.head)
    env_id = property(lambda self: self._core.env_id)
    run_name = property(lambda self: self._core.run_name)
    theta_iteration = property(lambda self: self._core.theta_iteration, doc="k of the θ_k acted with")
    theta = property(lambda self: self._core.theta, doc="the ESN θ acted with")

    def __repr__(self) -> str:
        return f"<spsarl.Policy {self.run_name} theta={self.theta_name} head={self.head} on {self.env_id}>"


def evaluation_env_seed(seed: int, episode: int) -> int:
    """The environment reset seed of episode `episode` of `spsarl evaluate --seed seed`."""
    return _core.evaluation_env_seed(int(seed), int(episode))
