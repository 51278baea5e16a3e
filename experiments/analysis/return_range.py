#!/usr/bin/python3
"""The range of episode returns a task can produce, so that confidence bands are not drawn
where no return can be (past 0 on Acrobot, below -200 on MountainCar).

The bounds follow from each environment's reward per step and its time limit T
(`env.max_episode_steps` of the log's config; `default` is Gymnasium's limit):

- Acrobot-v1 (T 500): -1 per step, 0 on the step that reaches the goal: [-T, 0].
- MountainCar-v0 (T 200): -1 per step: [-T, 0].
- CartPole-v1 (T 500): +1 per step: [0, T].
- Pendulum-v1 (T 200): -(th^2 + 0.1 thdot^2 + 0.001 u^2) per step, at least
  -(pi^2 + 0.1 * 8^2 + 0.001 * 2^2) = -16.2736044: [-16.2736044 T, 0].
- MountainCarContinuous-v0 (T 999): -0.1 a^2 per step (a clipped to [-1, 1] by both spsarl
  policies) and +100 on the goal step: [-0.1 T, 100].

The bounds are those of the reward, not always reachable (MountainCar cannot score 0): a band
clipped to them never hides a possible return. An env id not listed here (users can register
their own) gets no clipping unless its range is known from the log: the run attributes
`env_return_min`/`env_return_max`, which spsarl writes when the environment's EnvSpec declares
`return_range` (`Run.env_return_range`; LOG_SCHEMA.md), or config keys `env.return_min` and
`env.return_max` (not written by spsarl itself; a custom writer may add them; they win over the
attributes), or the caller's --return-range.
"""
from __future__ import annotations

import math

# Gymnasium's TimeLimit per env id (gymnasium/envs/__init__.py registrations).
GYMNASIUM_MAX_EPISODE_STEPS = {
    "Acrobot-v1": 500,
    "MountainCar-v0": 200,
    "CartPole-v1": 500,
    "Pendulum-v1": 200,
    "MountainCarContinuous-v0": 999,
}

# Pendulum's largest cost per step: angle normalised to [-pi, pi], |thdot| <= 8, |u| <= 2.
PENDULUM_MAX_COST = math.pi ** 2 + 0.1 * 8.0 ** 2 + 0.001 * 2.0 ** 2  # 16.2736044...
# MountainCarContinuous: action bound (the Box [-1, 1]; both spsarl policies clip to it), the
# action cost factor and the goal bonus.
MCC_MAX_ACTION = 1.0
MCC_ACTION_COST = 0.1
MCC_GOAL_REWARD = 100.0


def _per_env(env_id: str, t: int):
    if env_id in ("Acrobot-v1", "MountainCar-v0"):
        return (-float(t), 0.0)
    if env_id == "CartPole-v1":
        return (0.0, float(t))
    if env_id == "Pendulum-v1":
        return (-PENDULUM_MAX_COST * t, 0.0)
    if env_id == "MountainCarContinuous-v0":
        return (-MCC_ACTION_COST * MCC_MAX_ACTION ** 2 * t, MCC_GOAL_REWARD)
    return None


def max_episode_steps(config: dict):
    """The episode time limit in force: the config's value, Gymnasium's for `default`/absent;
    None when unknown (a custom env without an explicit limit, or an unreadable value)."""
    text = str(config.get("env.max_episode_steps", "default")).strip()
    if text in ("", "default"):
        return GYMNASIUM_MAX_EPISODE_STEPS.get(config.get("env.id", ""))
    try:
        steps = int(text)
    except ValueError:
        return None
    return steps if steps > 0 else None


def _stated(config: dict):
    lo, hi = config.get("env.return_min"), config.get("env.return_max")
    if lo is None or hi is None:
        return None
    try:
        lo, hi = float(lo), float(hi)
    except ValueError:
        return None
    return (lo, hi) if lo < hi else None


def return_range(config: dict, declared=None):
    """(low, high) of a run's episode return, or None when it is not known. `declared` is the
    range the log's environment declares (Run.env_return_range), used when the config states none."""
    stated = _stated(config)
    if stated is not None:
        return stated
    if declared is not None:
        return tuple(declared)
    t = max_episode_steps(config)
    if t is None:
        return None
    return _per_env(config.get("env.id", ""), t)


def union_range(configs):
    """The range covering every run (runs of one curve may differ in T); None if any run's
    range is unknown or there are no runs."""
    lo, hi = math.inf, -math.inf
    for c in configs:
        r = return_range(c)
        if r is None:
            return None
        lo, hi = min(lo, r[0]), max(hi, r[1])
    return (lo, hi) if lo < hi else None


def union_run_range(runs):
    """union_range over spsarl_logs.Run objects, each with its declared range."""
    lo, hi = math.inf, -math.inf
    for run in runs:
        r = return_range(run.config, getattr(run, "env_return_range", None))
        if r is None:
            return None
        lo, hi = min(lo, r[0]), max(hi, r[1])
    return (lo, hi) if lo < hi else None
