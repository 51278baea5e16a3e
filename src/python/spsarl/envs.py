"""spsarl's built-in environments with Gymnasium's API (`spsarl.make`), and the reading of a
Gymnasium-style environment's spaces (what spsarl.train needs to register one)."""
from __future__ import annotations

from typing import Optional

import numpy as np

from . import _core


class Box:
    """A Gymnasium-style Box: low, high (float64 arrays) and shape."""

    def __init__(self, low, high):
        self.low = np.asarray(low, dtype=np.float64)
        self.high = np.asarray(high, dtype=np.float64)
        self.shape = self.low.shape
        self.dtype = np.float64

    def __repr__(self) -> str:
        return f"Box({self.low}, {self.high}, {self.shape})"


class Discrete:
    """A Gymnasium-style Discrete(n)."""

    def __init__(self, n: int):
        self.n = int(n)
        self.shape = ()

    def __repr__(self) -> str:
        return f"Discrete({self.n})"


class Env:
    """A built-in (or C++-registered) spsarl environment: reset(seed=) -> (obs, info) and
    step(action) -> (obs, reward, terminated, truncated, info), the TimeLimit included. The
    episode of a seed is the one spsarl's training and `spsarl evaluate` run with that seed."""

    def __init__(self, env_id: str, max_episode_steps: Optional[int] = None):
        self._env = _core.Env(env_id, max_episode_steps)
        e = self._env
        self.observation_space = Box(e.observation_low, e.observation_high)
        self.action_space = Discrete(e.num_actions) if e.num_actions > 0 else Box(e.action_low, e.action_high)
        self.id = e.id
        self.max_episode_steps = e.max_episode_steps

    def reset(self, seed: Optional[int] = None, options=None):
        if seed is None:
            raise ValueError("spsarl environments are reset with an explicit seed (reset(seed=...))")
        return self._env.reset(int(seed))

    def step(self, action):
        return self._env.step(action)

    @property
    def state(self) -> np.ndarray:
        """The full internal state (Gymnasium's env.unwrapped.state)."""
        return self._env.state

    @property
    def position_indices(self) -> list:
        return self._env.position_indices

    def __repr__(self) -> str:
        return f"<spsarl.Env {self.id}>"


def make(env_id: str, max_episode_steps: Optional[int] = None) -> Env:
    """The environment `env_id` (a built-in one such as "MountainCar-v0", or one registered from
    C++), with an optional time limit."""
    return Env(env_id, max_episode_steps)


def space_spec(env) -> dict:
    """The spaces of a Gymnasium-API object as spsarl.train registers them: observation bounds
    (flattened), and Discrete(n) (`n`) or a Box of actions (`low`, `high`)."""
    obs = getattr(env, "observation_space", None)
    act = getattr(env, "action_space", None)
    if obs is None or act is None:
        raise TypeError("env needs observation_space and action_space (Gymnasium's API)")
    try:
        low = np.asarray(obs.low, dtype=np.float64).reshape(-1)
        high = np.asarray(obs.high, dtype=np.float64).reshape(-1)
    except AttributeError:
        raise TypeError("env.observation_space must be a Box (with low and high)") from None
    if low.shape != high.shape or low.size == 0:
        raise ValueError(f"env.observation_space: low {low.shape} and high {high.shape} must be non-empty and alike")
    if getattr(act, "n", None) is not None:
        if getattr(act, "start", 0) not in (0, None):
            raise ValueError("env.action_space: a Discrete space must start at 0")
        return dict(observation_low=low.tolist(), observation_high=high.tolist(), num_actions=int(act.n),
                    action_low=[], action_high=[])
    try:
        alow = np.asarray(act.low, dtype=np.float64).reshape(-1)
        ahigh = np.asarray(act.high, dtype=np.float64).reshape(-1)
    except AttributeError:
        raise TypeError("env.action_space must be Discrete (with n) or a Box (with low and high)") from None
    return dict(observation_low=low.tolist(), observation_high=high.tolist(), num_actions=0,
                action_low=alow.tolist(), action_high=ahigh.tolist())
