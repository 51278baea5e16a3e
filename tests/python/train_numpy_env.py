"""Trains tests/python/configs/mc_greedy.toml on the Python MountainCar (numpy_mountain_car.py)
with spsarl.train; run serially or as `mpirun -np P /usr/bin/python3 train_numpy_env.py OUT.h5`.
Prints the environment's own step time and the whole run's time per step on rank 0."""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import spsarl  # noqa: E402
from numpy_mountain_car import MountainCarPy  # noqa: E402

out = sys.argv[1]
sets = sys.argv[2:]
env = MountainCarPy()
t0 = time.perf_counter()
spsarl.train(os.path.join(os.path.dirname(os.path.abspath(__file__)), "configs", "mc_greedy.toml"), env=env,
             out=out, sets=sets, position_indices=[0], quiet=True, overwrite=True)
elapsed = time.perf_counter() - t0
print(f"rank {os.environ.get('OMPI_COMM_WORLD_RANK', '-')}: {env.steps} steps, env step "
      f"{1e6 * env.step_seconds / max(env.steps, 1):.2f} us, run {1e6 * elapsed / max(env.steps, 1):.2f} us/step")
