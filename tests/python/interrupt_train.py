"""Trains the Python MountainCar for a very long time; test_train.py stops it with SIGINT and
reads what this prints: KeyboardInterrupt, the log's status, and Python's SIGINT handler back."""
import os
import signal
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import spsarl  # noqa: E402
from numpy_mountain_car import MountainCarPy  # noqa: E402

signal.signal(signal.SIGINT, signal.default_int_handler)
try:
    spsarl.train(os.path.join(os.path.dirname(os.path.abspath(__file__)), "configs", "mc_greedy.toml"),
                 env=MountainCarPy(), out=sys.argv[1], position_indices=[0], sets=["run.iterations=10000000", "run.checkpoint_every=2"],
                 quiet=True)
except KeyboardInterrupt:
    print("KeyboardInterrupt", spsarl.load_run(sys.argv[1]).status,
          signal.getsignal(signal.SIGINT) is signal.default_int_handler)
