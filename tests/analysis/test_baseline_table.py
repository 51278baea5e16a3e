#!/usr/bin/python3
"""Tests of experiments/analysis/baseline_table.py on fake logs (make_fake_logs.py)."""
from __future__ import annotations

import contextlib
import io
import math
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.normpath(os.path.join(HERE, "..", "..", "experiments", "analysis")))

import baseline_table as B  # noqa: E402
import make_fake_logs as F  # noqa: E402
import spsarl_logs as L  # noqa: E402
import summary_table as T  # noqa: E402


class BaselineTable(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="baseline_table_")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def write(self, sub, seed, returns, status="completed", theta_final=None):
        os.makedirs(os.path.join(self.dir, sub), exist_ok=True)
        layout = F.esn_layout(2, 4, 3) + [("b_q", 4 * 2 + 16 + 12, 3, 1)]
        size = sum(r * c for _, _, r, c in layout)
        theta = np.zeros(size) if theta_final is None else theta_final
        return F.write_log(os.path.join(self.dir, sub, f"r{seed}.h5"), "mountaincar_deterministic",
                           np.asarray(returns, dtype=np.float64), method_kind="q", variant="", seed=seed,
                           status=status, layout=layout, theta_initial=np.zeros(size), theta_final=theta)

    def test_scores_skip_the_diverged_row_and_norms_skip_the_reservoir(self):
        size = 4 * 2 + 16 + 12 + 3
        theta = np.full(size, 100.0)
        theta[24:] = 1.0  # W_q and b_q: 15 ones, norm sqrt(15); the reservoir's 100s do not count
        self.write("a", 0, [-200.0] * 150 + [-120.0] * 100, theta_final=theta)
        with np.errstate(invalid="ignore"):  # the fake log's step count of a NaN return
            self.write("a", 1, [-200.0] * 120 + [math.nan], status="diverged")
        runs = L.load_runs([os.path.join(self.dir, "a")], strict=True)
        by_seed = {r.seed: r for r in runs}
        self.assertEqual(B.run_score(by_seed[0]), -120.0)
        self.assertEqual(B.run_score(by_seed[1]), -200.0)  # the NaN row of the diverged iteration is left out
        self.assertAlmostEqual(B.readout_norm(by_seed[0]), math.sqrt(15.0))
        s = B.summarise("a", runs)
        self.assertEqual(s["statuses"], {"completed": 1, "diverged": 1})
        self.assertAlmostEqual(s["mean"], -160.0)
        self.assertEqual(s["seeds"], "0 1")
        self.assertIn("1 completed, 1 diverged", B.table([s], paper=-150.7))
        self.assertIn("-150.7", B.table([s], paper=-150.7))

    def test_summary_table_scores_a_diverged_run_on_its_completed_iterations(self):
        self.write("s", 0, [-200.0] * 100 + [-150.0] * 100)
        with np.errstate(invalid="ignore"):
            self.write("s", 1, [-130.0] * 150 + [math.nan], status="diverged")
        runs = L.load_runs([os.path.join(self.dir, "s")], strict=True)
        row = T.summarise("mountaincar_deterministic", "output_q", runs)
        self.assertAlmostEqual(row["all_mean"], -140.0)  # not NaN: the diverged row has no return
        self.assertEqual(row["n_incomplete"], 1)

    def test_goal_episodes_count_training_returns_above_the_time_out(self):
        path = self.write("g", 0, [-200.0] * 10)
        run = L.load_run(path)
        run.iterations["f_plus"] = np.array([-200.0] * 7 + [-150.0, -199.0, -200.0])
        self.assertEqual(B.goal_episodes(run), 2)
        run.config["env.id"] = "Acrobot-v1"
        self.assertIsNone(B.goal_episodes(run))

    def test_pick_prints_the_best_group_last(self):
        self.write("worse", 0, [-200.0] * 100)
        self.write("better", 0, [-150.0] * 100)
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            B.main(["--group", f"w={self.dir}/worse", "--group", f"b={self.dir}/better", "--pick"])
        self.assertEqual(out.getvalue().strip().splitlines()[-1], "b")
        with self.assertRaises(SystemExit):
            with contextlib.redirect_stderr(io.StringIO()):
                B.main(["--group", "no-equals-sign"])


if __name__ == "__main__":
    unittest.main()
