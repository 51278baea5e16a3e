#!/usr/bin/python3
"""Tests of experiments/analysis (stdlib unittest; Debian's python3-h5py/numpy/matplotlib).

    /usr/bin/python3 -m unittest discover -s tests/analysis
"""
from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ANALYSIS = os.path.normpath(os.path.join(HERE, "..", "..", "experiments", "analysis"))
sys.path.insert(0, ANALYSIS)

import h5py  # noqa: E402

import gaussian_policy as G  # noqa: E402
import learning_curves as LC  # noqa: E402
import make_fake_logs as F  # noqa: E402
import memory_table as MT  # noqa: E402
import spsarl_logs as L  # noqa: E402
import spsarl_stats as S  # noqa: E402
import summary_table as T  # noqa: E402


def quiet(fn, *a, **kw):
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        return fn(*a, **kw)


class TempDir(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="spsarl_analysis_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def log(self, name, task, values, **kw):
        return F.write_log(os.path.join(self.dir, name), task, values, **kw)


class LoadTest(TempDir):
    def test_round_trip(self):
        p = self.log("a.h5", "acrobot_stochastic", np.arange(5.0), method_kind="spsa",
                     variant="alternating", seed=3, status="diverged")
        r = L.load_run(p)
        self.assertEqual(r.task, "acrobot_stochastic")
        self.assertEqual(r.method, "alternating_spsa")
        self.assertEqual(r.seed, 3)
        self.assertEqual(r.status, "diverged")
        self.assertEqual(r.config["env.id"], "Acrobot-v1")
        np.testing.assert_array_equal(r.eval_return, np.arange(5.0))
        self.assertEqual(set(L.ITERATION_FIELDS) - set(r.iterations), set())
        self.assertEqual([(b.name, b.rows, b.cols) for b in r.layout],
                         [("W_s", 40, 4), ("W_h", 40, 40), ("W_a", 3, 40)])

    def test_method_labels_and_task_fallback(self):
        self.assertEqual(L.method_label("spsa", "output"), "output_spsa")
        self.assertEqual(L.method_label("q", ""), "output_q")
        self.assertEqual(L.method_label("sarsa", ""), "output_sarsa")
        self.assertEqual(L.method_label("actor_critic", ""), "actor_critic")
        cfg = F.resolved_config("mountaincar_continuous", "actor_critic", "", 0, 10)
        del cfg["run.name"]
        p = self.log("ac.h5", "mountaincar_continuous", np.zeros(10), method_kind="actor_critic",
                     variant="", config=cfg)
        r = L.load_run(p)
        self.assertEqual((r.task, r.method), ("mountaincar_continuous", "actor_critic"))

    def test_garbage_file_names_the_file(self):
        p = os.path.join(self.dir, "garbage.h5")
        with open(p, "wb") as f:
            f.write(b"this is not hdf5" * 100)
        with self.assertRaises(L.LogError) as cm:
            L.load_run(p)
        self.assertIn(p, str(cm.exception))
        self.assertIn("not an HDF5 file", str(cm.exception))

    def test_truncated_file_names_the_file(self):
        good = self.log("good.h5", "acrobot_stochastic", np.zeros(300))
        with open(good, "rb") as f:
            data = f.read()
        p = os.path.join(self.dir, "cut.h5")
        with open(p, "wb") as f:
            f.write(data[:len(data) // 2])
        with self.assertRaises(L.LogError) as cm:
            L.load_run(p)
        self.assertTrue(str(cm.exception).startswith(p + ": "), str(cm.exception))

    def test_foreign_hdf5_file(self):
        p = os.path.join(self.dir, "other.h5")
        with h5py.File(p, "w") as f:
            f.create_dataset("x", data=[1, 2, 3])
        with self.assertRaises(L.LogError) as cm:
            L.load_run(p)
        self.assertIn("not an spsarl run log", str(cm.exception))
        self.assertIn(p, str(cm.exception))

    def test_missing_iteration_field(self):
        p = self.log("m.h5", "acrobot_stochastic", np.zeros(3))
        with h5py.File(p, "r+") as f:
            g = f["runs"][list(f["runs"])[0]]
            del g["iterations"]["gradient_norm"]
        with self.assertRaises(L.LogError) as cm:
            L.load_run(p)
        self.assertIn("gradient_norm", str(cm.exception))

    def test_batch_skips_with_warning_or_fails_when_strict(self):
        os.makedirs(os.path.join(self.dir, "sub"))
        self.log("sub/ok.h5", "acrobot_stochastic", np.zeros(3))
        bad = os.path.join(self.dir, "bad.h5")
        with open(bad, "wb") as f:
            f.write(b"\0" * 64)
        warnings = []
        runs = L.load_runs([self.dir], warn=warnings.append)
        self.assertEqual(len(runs), 1)  # found recursively in sub/
        self.assertEqual(len(warnings), 1)
        self.assertIn(bad, warnings[0])
        with self.assertRaises(L.LogError):
            L.load_runs([self.dir], strict=True)
        # The CLI: --strict exits with a message naming the file.
        with self.assertRaises(SystemExit) as cm:
            quiet(T.main, [self.dir, "--out", os.path.join(self.dir, "o"), "--strict"])
        self.assertIn(bad, str(cm.exception.code))

    def test_duplicates_keep_longer_run(self):
        self.log("d1.h5", "acrobot_stochastic", np.zeros(3), seed=1)
        self.log("d2.h5", "acrobot_stochastic", np.zeros(5), seed=1)
        warnings = []
        runs = L.load_runs([self.dir], warn=warnings.append)
        self.assertEqual([r.n_iterations for r in runs], [5])
        self.assertEqual(len(warnings), 1)

    def test_log_is_not_modified(self):
        p = self.log("ro.h5", "acrobot_stochastic", np.zeros(3))
        def content():
            with open(p, "rb") as f:
                return f.read()
        before = content()
        L.load_run(p)
        quiet(T.main, [p, "--out", os.path.join(self.dir, "o")])
        self.assertEqual(content(), before)


class StatsTest(unittest.TestCase):
    def test_helpers(self):
        self.assertEqual(S.iqm([5, 1, 100, 2, 3, 4, 6, 7]), 4.5)  # drops 1,2 and 7,100
        self.assertEqual(S.iqm([1, 2, 3]), 2.0)
        np.testing.assert_allclose(S.rolling_mean([1, 2, 3, 4], 2), [1, 1.5, 2.5, 3.5])
        self.assertTrue(math.isnan(S.std([1.0])))
        self.assertAlmostEqual(S.t975(9), 2.262157, places=6)
        self.assertAlmostEqual(S.t975(40), 2.021075, places=4)
        lo, hi = S.bootstrap_ci([1.0, 2.0, 3.0, 10.0])
        self.assertEqual((lo, hi), S.bootstrap_ci([1.0, 2.0, 3.0, 10.0]))  # reproducible
        self.assertTrue(1.0 <= lo < hi <= 10.0)
        mean, lo, hi = S.t_ci([[1.0, 2.0], [3.0, np.nan]])
        np.testing.assert_allclose(mean, [2.0, 2.0])
        self.assertAlmostEqual(hi[0] - mean[0], 12.706205 * math.sqrt(2) / math.sqrt(2))
        self.assertTrue(math.isnan(lo[1]))


class SummaryTest(TempDir):
    def rows(self):
        runs = L.load_runs([self.dir], warn=lambda m: None)
        return {(r["task"], r["method"]): r for r in T.build_rows(runs)}

    def test_mcc_constant_returns(self):
        values = [10.0, 20.0, 30.0, 40.0, -5.0]
        for seed, v in enumerate(values):
            self.log(f"mcc{seed}.h5", "mountaincar_continuous", np.full(200, v), seed=seed)
        r = self.rows()[("mountaincar_continuous", "all_spsa")]
        self.assertEqual(r["n_seeds"], 5)
        self.assertAlmostEqual(r["all_mean"], 19.0)
        self.assertAlmostEqual(r["all_std"], float(np.std(values, ddof=1)))
        self.assertAlmostEqual(r["all_iqm"], 20.0)  # drops -5 and 40
        self.assertEqual((r["n_kept"], r["n_failed"], r["failed_seeds"]), (4, 1, "4"))
        self.assertAlmostEqual(r["filtered_mean"], 25.0)
        self.assertAlmostEqual(r["filtered_std"], float(np.std([10, 20, 30, 40], ddof=1)))
        self.assertAlmostEqual(r["filtered_iqm"], 25.0)
        self.assertAlmostEqual(r["paper_style_filtered"], 25.0)
        self.assertAlmostEqual(r["paper_style_all"], 19.0)
        self.assertEqual(r["paper"], 85.34)
        self.assertTrue(10.0 <= r["filtered_ci_lo"] < r["filtered_ci_hi"] <= 40.0)
        # Methods in the paper's table without runs still get a row.
        self.assertEqual(self.rows()[("mountaincar_continuous", "actor_critic")]["n_seeds"], 0)

    def test_acrobot_clip_smoothing_and_filter(self):
        self.log("good.h5", "acrobot_deterministic", np.full(1000, -100.0), seed=0)
        self.log("fail.h5", "acrobot_deterministic", np.full(1000, -600.0), seed=1)
        late = np.concatenate([np.full(900, -1000.0), np.full(100, -100.0)])
        self.log("late.h5", "acrobot_deterministic", late, seed=2)
        r = self.rows()[("acrobot_deterministic", "all_spsa")]
        self.assertAlmostEqual(r["all_mean"], (-100 - 600 - 100) / 3)
        self.assertEqual((r["n_kept"], r["failed_seeds"]), (2, "1"))  # -600 clips to -500: failed
        self.assertAlmostEqual(r["filtered_mean"], -100.0)
        # "late": clipped to -500 then rolling mean 200; over its last 100 iterations the window
        # holds j = 1..100 values of -100 and 200 - j of -500: mean (-100*50.5 - 500*149.5)/200.
        late_score = (-100 * 50.5 - 500 * 149.5) / 200
        self.assertAlmostEqual(late_score, -399.0)
        self.assertAlmostEqual(r["paper_style_filtered"], (-100.0 + late_score) / 2)
        self.assertAlmostEqual(r["paper_style_all"], (-100.0 + late_score - 500.0) / 3)

    def test_mountaincar_deterministic_not_filtered(self):
        self.log("a.h5", "mountaincar_deterministic", np.full(50, -200.0), seed=0)
        self.log("b.h5", "mountaincar_deterministic", np.full(50, -120.0), seed=1)
        r = self.rows()[("mountaincar_deterministic", "all_spsa")]
        self.assertEqual((r["n_kept"], r["n_failed"]), (2, 0))
        self.assertIn("no filter", r["filter_rule"])
        self.assertAlmostEqual(r["filtered_mean"], -160.0)
        self.assertEqual(r["n_short"], 2)

    def test_outputs(self):
        for seed in range(3):
            self.log(f"s{seed}.h5", "acrobot_stochastic", np.full(300, -150.0 - seed), seed=seed)
        out = os.path.join(self.dir, "out")
        quiet(T.main, [self.dir, "--out", out])
        with open(os.path.join(out, "fig3a.md")) as f:
            md = f.read()
        self.assertIn("-121.83", md)  # the paper's all_spsa value
        self.assertIn("(a) all seeds", md)
        with open(os.path.join(out, "fig3a.csv")) as f:
            rows = list(csv.DictReader(f))
        r = [x for x in rows if x["method"] == "all_spsa"][0]
        self.assertAlmostEqual(float(r["all_mean"]), -151.0)
        self.assertEqual(r["n_seeds"], "3")


class CurvesTest(TempDir):
    def test_pngs_written(self):
        for seed in range(3):
            self.log(f"a{seed}.h5", "acrobot_stochastic", np.linspace(-2000, -150, 120) + seed, seed=seed)
        self.log("m.h5", "mountaincar_continuous", np.linspace(-10, 80, 60), seed=0)  # one seed
        out = os.path.join(self.dir, "out")
        quiet(LC.main, [self.dir, "--out", out, "--smooth", "5"])
        for task in ("acrobot_stochastic", "mountaincar_continuous"):
            p = os.path.join(out, f"fig2_{task}.png")
            self.assertGreater(os.path.getsize(p), 1000)
            with open(p, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        quiet(LC.main, [self.dir, "--out", out, "--paper-smoothing"])
        self.assertGreater(os.path.getsize(os.path.join(out, "fig2_acrobot_stochastic.png")), 1000)


class GaussianPolicyTest(TempDir):
    def tiny_run(self):
        w_s = np.array([[0.5], [-1.0]])
        w_h = np.array([[0.1, 0.7], [-0.3, 0.2]])  # not symmetric: catches a transposed W_h
        w_a = np.array([[1.0, -2.0], [0.5, 0.25]])
        layout = F.esn_layout(1, 2, 2)
        theta = F.pack_theta(w_s, w_h, w_a)
        cfg = F.resolved_config("mountaincar_continuous", "spsa", "all", 0, 4, n_h=2, leaking_rate=0.25)
        p = self.log("tiny.h5", "mountaincar_continuous", np.zeros(4), config=cfg, layout=layout,
                     theta_initial=np.zeros(theta.size), theta_final=theta)
        return L.load_run(p)

    def test_forward_pass_by_hand(self):
        esn = G.NumpyEsn.from_run(self.tiny_run())
        self.assertEqual(esn.beta, 0.25)
        # Step 1, h0 = 0, s = 2: pre = W_s s = (1, -2).
        y = esn.step(2.0)
        h1 = (0.25 * math.tanh(1.0), 0.25 * math.tanh(-2.0))
        np.testing.assert_allclose(esn.h, h1, rtol=1e-14)
        np.testing.assert_allclose(y, [h1[0] - 2 * h1[1], 0.5 * h1[0] + 0.25 * h1[1]], rtol=1e-14)
        # Step 2, s = -1: pre = W_h h1 + W_s s.
        y = esn.step(-1.0)
        p0 = 0.1 * h1[0] + 0.7 * h1[1] - 0.5
        p1 = -0.3 * h1[0] + 0.2 * h1[1] + 1.0
        h2 = (0.75 * h1[0] + 0.25 * math.tanh(p0), 0.75 * h1[1] + 0.25 * math.tanh(p1))
        np.testing.assert_allclose(esn.h, h2, rtol=0, atol=1e-15)
        y_expected = (h2[0] - 2 * h2[1], 0.5 * h2[0] + 0.25 * h2[1])
        mean, sd = esn.gaussian(y)
        self.assertAlmostEqual(mean[0], y_expected[0], places=14)
        self.assertAlmostEqual(sd[0], math.log(1 + math.exp(y_expected[1])), places=14)
        esn.reset()
        np.testing.assert_array_equal(esn.h, [0.0, 0.0])

    def test_environment_and_standardisation(self):
        x, v, r, done = G.mcc_step(-0.5, 0.0, 1.0)
        v_exp = 0.0015 - 0.0025 * math.cos(-1.5)
        self.assertAlmostEqual(v, v_exp, places=15)
        self.assertAlmostEqual(x, -0.5 + v_exp, places=15)
        self.assertAlmostEqual(r, -0.1)
        self.assertFalse(done)
        x, v, _, _ = G.mcc_step(-1.199, -0.01, 5.0)  # hits the left wall; force clipped to 1
        self.assertEqual((x, v), (-1.2, 0.0))
        _, _, r, done = G.mcc_step(0.449, 0.05, 0.0)
        self.assertTrue(done)
        self.assertEqual(r, 100.0)
        self.assertAlmostEqual(float(G.standardise_position(0.6)), 0.9 / (1.8 / math.sqrt(12)))

    def test_clipped_mixture_mass(self):
        grid = np.linspace(-1, 1, 20001)[1:-1]
        dens, lo, hi = G.clipped_mixture([0.0, 0.8], [0.5, 0.3], grid)
        total = np.sum(dens) * (grid[1] - grid[0]) + lo + hi
        self.assertAlmostEqual(total, 1.0, places=3)
        self.assertAlmostEqual(hi, 0.5 * (G._phi(-2.0) + G._phi(-0.2 / 0.3 * 1.0)), places=10)

    def test_png_written_best_seed(self):
        self.tiny_run()
        for seed, v in ((1, 10.0), (2, 90.0)):
            self.log(f"mcc{seed}.h5", "mountaincar_continuous", np.full(20, v), seed=seed)
        self.log("acro.h5", "acrobot_stochastic", np.zeros(5))  # ignored: not Gaussian
        runs = L.load_runs([self.dir], warn=lambda m: None)
        self.assertEqual(G.pick_run(runs).seed, 2)
        out = os.path.join(self.dir, "out")
        quiet(G.main, [self.dir, "--out", out, "--episodes", "2"])
        self.assertGreater(os.path.getsize(os.path.join(out, "fig3b.png")), 1000)


if __name__ == "__main__":
    unittest.main()


class MemoryTableTest(TempDir):
    """memory_table.py: seed means from the evaluate JSONs, every seed counted, steps and wall
    time from the logs, the zoo's RecurrentPPO numbers beside them."""

    def write(self, task, seed, eval_mean, returns_per_iter):
        logs, evals = os.path.join(self.dir, "logs"), os.path.join(self.dir, "evals")
        os.makedirs(logs, exist_ok=True)
        os.makedirs(evals, exist_ok=True)
        F.write_log(os.path.join(logs, f"{task}-seed{seed}.h5"), task, returns_per_iter, seed=seed,
                    variant="output")
        with open(os.path.join(evals, f"{task}-seed{seed}.json"), "w") as f:
            json.dump({"mean": eval_mean, "std": 0.0, "iqm": eval_mean, "episodes": 4, "steps": 40,
                       "returns": [eval_mean] * 4}, f)
        return logs, evals

    def test_table(self):
        means = [90.0, 95.0, -10.0, 93.0]  # one failed seed: counted, no filter
        for s, m in enumerate(means):
            logs, evals = self.write("mountaincar_continuous_novel", s, m, [-50.0, 20.0, 80.0])
        out = os.path.join(self.dir, "out")
        self.assertEqual(quiet(MT.main, ["--logs", logs, "--evals", evals, "--out", out]), 0)
        rows = json.load(open(os.path.join(out, "memory_table.json")))
        self.assertEqual(len(rows), 1)
        r = rows[0]
        self.assertEqual(r["seeds"], [0, 1, 2, 3])
        self.assertAlmostEqual(r["spsarl_mean"], np.mean(means))
        self.assertAlmostEqual(r["spsarl_sd"], np.std(means, ddof=1))
        self.assertAlmostEqual(r["spsarl_iqm"], np.mean([90.0, 93.0]))
        self.assertEqual(r["rppo_score"], 91.5)
        self.assertEqual(r["rppo_budget_steps"], 300000)
        # make_fake_logs: episode_steps = 3 * max(1, |return|) per iteration; wall_time 0.01 (k + 1).
        self.assertAlmostEqual(r["spsarl_env_steps_per_seed"], 3 * (50 + 20 + 80))
        self.assertAlmostEqual(r["spsarl_train_wall_s_median"], 0.03)
        self.assertAlmostEqual(r["spsarl_train_wall_s_total"], 0.12)
        with open(os.path.join(out, "memory_table.csv")) as f:
            c = list(csv.DictReader(f))
        self.assertEqual(c[0]["seeds"], "4")
        self.assertEqual(list(c[0]), list(MT.COLUMNS))
        md = open(os.path.join(out, "memory_table.md")).read()
        self.assertIn("MountainCarContinuousNoVel-v0 | 91.5 ± 1.8 | 300k", md)
        self.assertIn("| 67.0 ± 51.4 | 91.5 | 4 × 4 | 450 | 0.03 s per seed (0.12 s all seeds) |", md)

    def test_missing_evaluation_is_an_error(self):
        logs, evals = self.write("cartpole_novel", 0, 500.0, [10.0, 500.0])
        os.remove(os.path.join(evals, "cartpole_novel-seed0.json"))
        out = os.path.join(self.dir, "out")
        self.assertEqual(quiet(MT.main, ["--logs", logs, "--evals", evals, "--out", out]), 1)
        self.assertFalse(os.path.exists(out))

    def test_no_logs_is_an_error(self):
        self.assertEqual(quiet(MT.main, ["--logs", self.dir, "--evals", self.dir, "--out", self.dir + "/o"]), 1)
