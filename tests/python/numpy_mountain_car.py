"""MountainCar-v0 written in Python with Gymnasium's API (Gymnasium itself is not installed):
the dynamics of gymnasium/envs/classic_control/mountain_car.py, float64 state, float32
observations. Only the initial state is not drawn here: Gymnasium's np_random cannot give
spsarl's keyed draw, so reset(seed) takes the start state that spsarl's own MountainCar-v0 draws
for that seed (its reset, then its state), which makes the episodes of a seed the C++ env's."""
import math
import time
from types import SimpleNamespace

import numpy as np

import spsarl


class MountainCarPy:
    min_position, max_position, max_speed = -1.2, 0.6, 0.07
    goal_position, goal_velocity, force, gravity = 0.5, 0.0, 0.001, 0.0025

    def __init__(self, env_id="MountainCarPy-v0", timed=True):
        self.timed = timed
        low = np.array([self.min_position, -self.max_speed], dtype=np.float32)
        high = np.array([self.max_position, self.max_speed], dtype=np.float32)
        self.observation_space = spsarl.Box(low, high)
        self.action_space = spsarl.Discrete(3)
        self.spec = SimpleNamespace(id=env_id, max_episode_steps=200)
        self._start = spsarl.make("MountainCar-v0")
        self.state = None
        self.step_seconds = 0.0  # time spent inside step (the env's own Python cost)
        self.steps = 0

    def reset(self, seed=None, options=None):
        self._start.reset(seed=seed)
        position, velocity = (float(x) for x in self._start.state)
        self.state = (position, velocity)
        return np.array(self.state, dtype=np.float32), {}

    def step(self, action):
        t0 = time.perf_counter() if self.timed else 0.0
        position, velocity = self.state
        velocity += (action - 1) * self.force + math.cos(3 * position) * (-self.gravity)
        velocity = float(np.clip(velocity, -self.max_speed, self.max_speed))
        position += velocity
        position = float(np.clip(position, self.min_position, self.max_position))
        if position == self.min_position and velocity < 0:
            velocity = 0.0
        terminated = bool(position >= self.goal_position and velocity >= self.goal_velocity)
        self.state = (position, velocity)
        obs = np.array(self.state, dtype=np.float32)
        if self.timed:
            self.step_seconds += time.perf_counter() - t0
        self.steps += 1
        return obs, -1.0, terminated, False, {}
