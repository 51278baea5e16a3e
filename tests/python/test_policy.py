"""spsarl.Policy against `spsarl evaluate --out --trajectories`: each episode driven from Python
(the built-in env reset with the episode's evaluation seed, the policy reset with (S, i)) gives
the evaluation's actions, observations, return and length bit for bit, for a greedy, a sampled
softmax and a sampled Gaussian head, with theta final, best and initial, --mode mean, a
Q-learning baseline (its own readout), an LSTM policy, and a linear policy trained with
observation normalisation (θ_final's statistics, and θ_best's own)."""
import os
import unittest

import h5py
import numpy as np

import spsarl
from support import TempDirTest, config, spsarl as spsarl_cli

EPISODES = 4
SEED = 1234


class PolicyMatchesEvaluateTest(TempDirTest):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.logs = {}
        for name in ("mc_greedy", "acrobot_softmax", "mcc_gaussian", "cartpole_q", "acrobot_lstm",
                     "pendulum_linear_norm"):
            log = os.path.join(cls.tmp, f"{name}.h5")
            spsarl_cli("train", "--config", config(f"{name}.toml"), "--out", log, "--quiet")
            cls.logs[name] = log

    def evaluated(self, log, theta, mode):
        out = self.path(f"eval-{os.path.basename(log)}-{theta}-{mode}.h5")
        spsarl_cli("evaluate", "--log", log, "--theta", theta, "--mode", mode, "--episodes", EPISODES,
                   "--seed", SEED, "--out", out, "--trajectories", "--overwrite")
        with h5py.File(out, "r") as f:
            (g,) = f["evaluations"].values()
            t = g["trajectories"]
            return {k: g[k][()] for k in ("returns", "lengths")} | {k: t[k][()] for k in t}

    def check(self, name, theta="final", mode="sample"):
        ev = self.evaluated(self.logs[name], theta, mode)
        policy = spsarl.Policy.from_log(self.logs[name], theta=theta, mode=mode)
        env = policy.make_env()
        for i in range(EPISODES):
            obs, _ = env.reset(seed=spsarl.evaluation_env_seed(SEED, i))
            policy.reset(SEED, episode=i)
            actions, observations, total, steps = [], [], 0.0, 0
            while True:
                a = policy.act(obs)
                observations.append(np.array(obs))
                actions.append(np.atleast_1d(np.asarray(a, dtype=np.float64)))
                obs, reward, terminated, truncated, _ = env.step(a)
                total += reward
                steps += 1
                if terminated or truncated:
                    break
            rows = slice(ev["offsets"][i], ev["offsets"][i] + ev["lengths"][i])
            self.assertEqual(steps, ev["lengths"][i], f"{name} episode {i}")
            self.assertEqual(np.array(actions).tobytes(), ev["actions"][rows].tobytes(), f"{name} episode {i}")
            self.assertEqual(np.array(observations).tobytes(), ev["observations"][rows].tobytes())
            self.assertEqual(np.float64(total).tobytes(), ev["returns"][i].tobytes(), f"{name} episode {i}")
        return policy

    def test_greedy(self):
        p = self.check("mc_greedy")
        self.assertEqual(p.head, "greedy")
        self.assertIsInstance(p.act(np.zeros(2)), int)

    def test_softmax_sampled(self):
        self.check("acrobot_softmax")

    def test_softmax_mean(self):
        self.check("acrobot_softmax", mode="mean")

    def test_gaussian_sampled_best(self):
        p = self.check("mcc_gaussian", theta="best")
        self.assertEqual(p.theta_iteration, spsarl.load_run(self.logs["mcc_gaussian"]).best.iteration + 1)

    def test_gaussian_mean(self):
        self.check("mcc_gaussian", mode="mean")

    def test_q_baseline_readout(self):
        self.check("cartpole_q")

    def test_lstm_policy_type(self):
        self.check("acrobot_lstm")

    def test_normalised_observations(self):
        # Continuous actions on standardised inputs: the wrong statistics would change every bit.
        for theta in ("final", "best", "initial"):
            self.check("pendulum_linear_norm", theta=theta, mode="mean")
        self.assertLess(spsarl.load_run(self.logs["pendulum_linear_norm"]).best.iteration, 14)

    def test_theta_initial(self):
        self.check("mc_greedy", theta="initial")

    def test_bad_use(self):
        with self.assertRaises(FileNotFoundError):
            spsarl.Policy.from_log(self.path("absent.h5"))
        with self.assertRaisesRegex(ValueError, "theta"):
            spsarl.Policy.from_log(self.logs["mc_greedy"], theta="latest")
        with self.assertRaisesRegex(ValueError, "mode"):
            spsarl.Policy.from_log(self.logs["mc_greedy"], mode="greedy")
        garbage = self.path("garbage.h5")
        with open(garbage, "wb") as f:
            f.write(b"junk" * 64)
        with self.assertRaises(RuntimeError):
            spsarl.Policy.from_log(garbage)
        p = spsarl.Policy.from_log(self.logs["mc_greedy"])
        with self.assertRaisesRegex(RuntimeError, "reset"):
            p.act(np.zeros(2))
        p.reset(0)
        with self.assertRaisesRegex(ValueError, "observation"):
            p.act(np.zeros(3))


if __name__ == "__main__":
    unittest.main()
