#!/usr/bin/python3
"""Tests of experiments/analysis/policy_run_record.py and policies_table.py (experiments/policies.sh).

    /usr/bin/python3 -m unittest discover -s tests/analysis -p test_policies_table.py
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ANALYSIS = os.path.normpath(os.path.join(HERE, "..", "..", "experiments", "analysis"))
sys.path.insert(0, ANALYSIS)

import make_fake_logs as F  # noqa: E402
import policy_run_record as R  # noqa: E402

PY = "/usr/bin/python3"


class PoliciesTableTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="spsarl_policies_")
        for sub in ("logs", "runs", "evals", "out"):
            os.makedirs(os.path.join(self.dir, sub))

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def add_run(self, name: str, seed: int, mean: float, iterations: int = 40) -> dict:
        log = os.path.join(self.dir, "logs", name + ".h5")
        steps = np.full(iterations, 100 + seed)
        F.write_log(log, "cartpole", np.linspace(0, mean, iterations), seed=seed, episode_steps=steps,
                    wall_time=np.linspace(0.1, 2.0 + seed, iterations))
        subprocess.run([PY, os.path.join(ANALYSIS, "policy_run_record.py"), log,
                        os.path.join(self.dir, "runs", name + ".json"), "--points", "10"], check=True)
        with open(os.path.join(self.dir, "evals", name + ".json"), "w", encoding="utf-8") as f:
            json.dump({"mean": mean, "episodes": 100}, f)
        with open(os.path.join(self.dir, "runs", name + ".json"), encoding="utf-8") as f:
            return json.load(f)

    def table(self, *extra) -> list:
        subprocess.run([PY, os.path.join(ANALYSIS, "policies_table.py"), "--runs", os.path.join(self.dir, "runs"),
                        "--evals", os.path.join(self.dir, "evals"), "--out", os.path.join(self.dir, "out"), *extra],
                       check=True, capture_output=True)
        with open(os.path.join(self.dir, "out", "policies_table.json"), encoding="utf-8") as f:
            return json.load(f)

    def test_record_keeps_the_figures_and_a_thinned_curve(self):
        rec = self.add_run("point_mass-gru-all-seed3", 3, -20.0, iterations=40)
        self.assertEqual(rec["env_steps"], 40 * 103)
        self.assertAlmostEqual(rec["wall_s"], 5.0)
        self.assertEqual(rec["iterations"], 40)
        self.assertEqual(len(rec["curve"]), 10)
        self.assertEqual(rec["curve_iterations"][0], 0)
        self.assertEqual(rec["curve_iterations"][-1], 39)
        self.assertAlmostEqual(rec["curve"][-1], -20.0)

    def test_table_over_seeds_and_carried_rows(self):
        for seed, mean in ((0, -10.0), (1, -20.0), (2, -30.0)):
            self.add_run(f"point_mass-lstm-alternating-seed{seed}", seed, mean)
        rows = self.table()
        self.assertEqual(len(rows), 1)
        r = rows[0]
        self.assertEqual((r["task"], r["policy"], r["variant"]), ("point_mass", "lstm", "alternating"))
        self.assertAlmostEqual(r["mean"], -20.0)
        self.assertAlmostEqual(r["sd"], 10.0)
        self.assertEqual(r["seeds"], [0, 1, 2])
        self.assertFalse(r["carried"])
        self.assertTrue(os.path.exists(os.path.join(self.dir, "out", "curves_point_mass.png")))
        # A later sitting without those records keeps their row, marked, and adds its own cell.
        for name in os.listdir(os.path.join(self.dir, "runs")):
            os.remove(os.path.join(self.dir, "runs", name))
        self.add_run("point_mass-esn-all-seed0", 0, -5.0)
        rows = self.table()
        self.assertEqual([(r["policy"], r["variant"], r["carried"]) for r in rows],
                         [("esn", "all", False), ("lstm", "alternating", True)])
        self.assertAlmostEqual(rows[1]["mean"], -20.0)
        with open(os.path.join(self.dir, "out", "policies_table.md"), encoding="utf-8") as f:
            md = f.read()
        self.assertIn("| lstm | alternating † |", md)
        self.assertIn("† Measured by the same script", md)
        self.assertTrue(os.path.exists(os.path.join(self.dir, "out", "curves_point_mass_recorded.png")))

    def test_docs_block_is_replaced(self):
        self.add_run("point_mass-linear-all-seed0", 0, -80.0)
        docs = os.path.join(self.dir, "results.md")
        with open(docs, "w", encoding="utf-8") as f:
            f.write("intro\n<!-- policies-table:begin -->\nold table\n<!-- policies-table:end -->\nafter\n")
        self.table("--docs", docs)
        with open(docs, encoding="utf-8") as f:
            text = f.read()
        self.assertTrue(text.startswith("intro\n<!-- policies-table:begin -->\n| task | policy |"))
        self.assertNotIn("old table", text)
        self.assertIn("| PointMassNoVel-v0 | linear | all | -80.0 ± 0.0 |", text)
        self.assertTrue(text.endswith("<!-- policies-table:end -->\nafter\n"))

    def test_damaged_record_is_named_and_nothing_written(self):
        self.add_run("point_mass-esn-all-seed0", 0, -5.0)
        with open(os.path.join(self.dir, "runs", "point_mass-esn-all-seed0.json"), "w", encoding="utf-8") as f:
            f.write("{damaged")
        r = subprocess.run([PY, os.path.join(ANALYSIS, "policies_table.py"), "--runs", os.path.join(self.dir, "runs"),
                            "--evals", os.path.join(self.dir, "evals"), "--out", os.path.join(self.dir, "out")],
                           capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("point_mass-esn-all-seed0.json", r.stderr)
        self.assertNotIn("Traceback", r.stderr)
        self.assertEqual(os.listdir(os.path.join(self.dir, "out")), [])

    def test_a_run_without_evaluation_is_left_out(self):
        self.add_run("point_mass-mlp-all-seed0", 0, -50.0)
        self.add_run("point_mass-mlp-all-seed1", 1, -60.0)
        os.remove(os.path.join(self.dir, "evals", "point_mass-mlp-all-seed1.json"))
        rows = self.table()
        self.assertEqual(rows[0]["seeds"], [0])


if __name__ == "__main__":
    unittest.main()
