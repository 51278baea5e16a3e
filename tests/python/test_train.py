"""spsarl.train on a Python environment with Gymnasium's API: the Python MountainCar
(numpy_mountain_car.py) steps exactly as the C++ MountainCar-v0; training on it gives the C++
env's training, bit for bit; and under mpirun its log is the same at 1 and 2 ranks."""
import os
import signal
import subprocess
import sys
import time
import unittest
from types import SimpleNamespace

import numpy as np

import spsarl
from numpy_mountain_car import MountainCarPy
from support import HERE, MPIEXEC, SOURCE, TempDirTest, config, run, spsarl as spsarl_cli

COMPARE = os.path.join(SOURCE, "tests", "dist", "compare_logs.py")


class PythonEnvTest(TempDirTest):
    def test_python_env_steps_as_the_cpp_env(self):
        py, cpp = MountainCarPy(), spsarl.make("MountainCar-v0")
        rng = np.random.default_rng(5)
        for seed in (0, 1, 2**63 - 1, 12345):
            a, _ = py.reset(seed=seed)
            b, _ = cpp.reset(seed=seed)
            self.assertEqual(a.astype(np.float64).tobytes(), b.tobytes())
            total_py = total_cpp = 0.0
            for _ in range(200):
                action = int(rng.integers(3))
                a, ra, ta, _, _ = py.step(action)
                b, rb, tb, trb, _ = cpp.step(action)
                self.assertEqual(a.astype(np.float64).tobytes(), b.tobytes())
                self.assertEqual((ra, ta), (rb, tb))
                total_py, total_cpp = total_py + ra, total_cpp + rb
                if tb or trb:
                    break
            self.assertEqual(total_py, total_cpp)

    def test_training_equals_the_cpp_envs(self):
        cpp_log, py_log = self.path("cpp.h5"), self.path("py.h5")
        spsarl_cli("train", "--config", config("mc_greedy.toml"), "--out", cpp_log, "--quiet")
        env = MountainCarPy("MountainCarPyTrain-v0")
        self.assertEqual(spsarl.train(config("mc_greedy.toml"), env=env, out=py_log, position_indices=[0],
                                      quiet=True), py_log)
        self.assertGreater(env.steps, 0)
        run([sys.executable, COMPARE, cpp_log, py_log])  # iterations, θ_0, θ_final, θ_best, status
        r = spsarl.load_run(py_log)
        self.assertEqual(r.config["env.id"], "MountainCarPyTrain-v0")
        # Again in the same process, with a new object behind the same id, and a dict config.
        cfg = {"run": {"name": "py_mc_greedy", "iterations": 10, "seed": 3},
               "env": {"id": "MountainCar-v0", "observation": "positions", "max_episode_steps": 120},
               "policy": {"head": "greedy", "reservoir_size": 12, "input_connectivity": 0.5,
                          "reservoir_connectivity": 0.5},
               "spsa": {"variant": "all", "l": 1e-3, "c": 0.1, "L": 10, "directions": 2}}
        again = self.path("again.h5")
        spsarl.train(cfg, env=MountainCarPy("MountainCarPyTrain-v0"), out=again, position_indices=[0], quiet=True)
        run([sys.executable, COMPARE, cpp_log, again])

    def test_continuous_actions(self):
        # A Python object around the C++ MountainCarContinuous-v0: continuous actions go through
        # the bridge as float64 arrays, and the training is the C++ env's.
        class Delegate:
            def __init__(self, inner, env_id):
                self._env = spsarl.make(inner)
                self.observation_space, self.action_space = self._env.observation_space, self._env.action_space
                self.spec = SimpleNamespace(id=env_id, max_episode_steps=self._env.max_episode_steps)
                self.actions = []

            def reset(self, seed=None, options=None):
                return self._env.reset(seed=seed)

            def step(self, action):
                self.actions.append(action)
                return self._env.step(action)

        cpp_log, py_log = self.path("mcc-cpp.h5"), self.path("mcc-py.h5")
        spsarl_cli("train", "--config", config("mcc_gaussian.toml"), "--out", cpp_log, "--quiet")
        env = Delegate("MountainCarContinuous-v0", "MccDelegate-v0")
        spsarl.train(config("mcc_gaussian.toml"), env=env, out=py_log, position_indices=env._env.position_indices,
                     quiet=True)
        self.assertIsInstance(env.actions[0], np.ndarray)
        self.assertEqual((env.actions[0].dtype, env.actions[0].shape), (np.float64, (1,)))
        run([sys.executable, COMPARE, cpp_log, py_log])

    def test_interrupt(self):
        out = self.path("interrupted.h5")
        p = subprocess.Popen([sys.executable, os.path.join(HERE, "interrupt_train.py"), out],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 120
        while not os.path.exists(out + ".ckpt") and time.monotonic() < deadline and p.poll() is None:
            time.sleep(0.1)  # the first checkpoint: the run is under way
        p.send_signal(signal.SIGINT)
        stdout, stderr = p.communicate(timeout=120)
        self.assertEqual(p.returncode, 0, stderr)
        self.assertEqual(stdout.split(), ["KeyboardInterrupt", "interrupted", "True"], stderr)

    def test_bad_environments(self):
        with self.assertRaisesRegex(ValueError, "built-in"):
            spsarl.train(config("mc_greedy.toml"), env=MountainCarPy("MountainCar-v0"), out=self.path("x.h5"))
        with self.assertRaisesRegex(TypeError, "observation_space"):
            spsarl.train(config("mc_greedy.toml"), env=object(), out=self.path("x.h5"), max_episode_steps=5)

        class Broken(MountainCarPy):
            def step(self, action):
                raise RuntimeError("the broken env fails here")

        out = self.path("broken.h5")
        with self.assertRaises(spsarl.TrainError) as e:
            spsarl.train(config("mc_greedy.toml"), env=Broken("Broken-v0"), out=out, position_indices=[0], quiet=True)
        self.assertEqual(e.exception.exit_code, 1)

        class WrongObs(MountainCarPy):
            def reset(self, seed=None, options=None):
                return np.zeros(3), {}

        with self.assertRaises(spsarl.TrainError):
            spsarl.train(config("mc_greedy.toml"), env=WrongObs("WrongObs-v0"), out=self.path("w.h5"),
                         position_indices=[0], quiet=True)



class MpiTrainTest(TempDirTest):
    def test_rank_count_independence(self):
        script = os.path.join(HERE, "train_numpy_env.py")
        env = dict(os.environ, OMPI_MCA_rmaps_base_oversubscribe="1")
        logs = {}
        for ranks in (1, 2):
            logs[ranks] = self.path(f"np{ranks}.h5")
            p = subprocess.run([MPIEXEC, "--oversubscribe", "-np", str(ranks), sys.executable, script, logs[ranks]],
                               capture_output=True, text=True, env=env, timeout=300)
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
            print(p.stdout, end="")
        serial = self.path("serial.h5")
        run([sys.executable, script, serial])
        run([sys.executable, COMPARE, "--full", "--ignore-mpi", logs[1], logs[2]])
        run([sys.executable, COMPARE, "--full", "--ignore-mpi", serial, logs[2]])
        self.assertEqual(spsarl.load_run(logs[2]).provenance["ranks"], 2)


if __name__ == "__main__":
    unittest.main()
