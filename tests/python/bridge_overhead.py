"""What spsarl.train's bridge to a Python environment costs per step, against the environment's
own Python cost, on the Python MountainCar (numpy_mountain_car.py):

    PYTHONPATH=build/release/python /usr/bin/python3 tests/python/bridge_overhead.py [ITERATIONS]

  env      its reset/step called from a Python loop (what any Python driver pays anyway)
  bridge   (training on it − training on the C++ MountainCar-v0) / steps − env: the calls from
           C++ into Python and the conversions of observations, rewards and flags
Times are CPU times of this process (time.process_time), so that other work on the machine
counts less; and the same for a null environment (step returns one prepared tuple: almost no cost of its
own), which shows the bridge alone.
"""
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import spsarl  # noqa: E402
from numpy_mountain_car import MountainCarPy  # noqa: E402

CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "configs", "mc_greedy.toml")


class NullEnv(MountainCarPy):
    """MountainCar's spaces; reset and step return prepared values."""

    def __init__(self, env_id):
        super().__init__(env_id, timed=False)
        self._obs = np.array([-0.5, 0.0], dtype=np.float32)
        self._step = (self._obs, -1.0, False, False, {})

    def reset(self, seed=None, options=None):
        return self._obs, {}

    def step(self, action):
        self.steps += 1
        return self._step


def env_loop_seconds_per_step(steps: int, make) -> float:
    env, rng = make(), np.random.default_rng(0)
    actions = rng.integers(3, size=steps).tolist()
    seed = 0
    t0 = time.process_time()
    env.reset(seed=seed)
    for i, a in enumerate(actions):
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated or i % 120 == 119:  # the config's time limit
            seed += 1
            env.reset(seed=seed)
    return (time.process_time() - t0) / steps


def train_seconds(env, out: str, iterations: int) -> float:
    t0 = time.process_time()
    spsarl.train(CONFIG, env=env, out=out, position_indices=[0], quiet=True, overwrite=True,
                 sets=[f"run.iterations={iterations}"])
    return time.process_time() - t0


def measure(name, env, make, iterations) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        train_seconds(env, os.path.join(tmp, "warm.h5"), 2)
        best = {}
        for _ in range(5):  # the best of five: the machine may be shared
            env.steps = 0
            t_py = train_seconds(env, os.path.join(tmp, "py.h5"), iterations)
            steps = env.steps
            t_cpp = train_seconds(None, os.path.join(tmp, "cpp.h5"), iterations)
            t_env = env_loop_seconds_per_step(steps, make)
            for k, v in (("py", t_py), ("cpp", t_cpp), ("env", t_env)):
                best[k] = min(best.get(k, v), v)
    per_step = 1e6 * (best["py"] - best["cpp"]) / steps
    env_us = 1e6 * best["env"]
    print(f"{name}: {steps} steps ({iterations} iterations of {os.path.basename(CONFIG)}), best of 5")
    print(f"train on the C++ env   {best['cpp']:.3f} s")
    print(f"train on the Python env {best['py']:.3f} s  -> +{per_step:.2f} us/step")
    print(f"env's own Python cost   {env_us:.2f} us/step (reset/step from a Python loop)")
    print(f"bridge overhead         {per_step - env_us:.2f} us/step ({(per_step - env_us) / env_us:.0%} of the env's cost)")


def main() -> None:
    iterations = int(sys.argv[1]) if len(sys.argv) > 1 else 100
    measure("Python MountainCar", MountainCarPy("MountainCarBench-v0", timed=False),
            lambda: MountainCarPy(timed=False), iterations)
    measure("null env", NullEnv("NullBench-v0"), lambda: NullEnv("NullBench2-v0"), iterations)


if __name__ == "__main__":
    main()
