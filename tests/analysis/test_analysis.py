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

import compare_curves as CC  # noqa: E402
import curve_plot as CP  # noqa: E402
import curves as C  # noqa: E402
import gaussian_policy as G  # noqa: E402
import learning_curves as LC  # noqa: E402
import make_fake_logs as F  # noqa: E402
import return_range as R  # noqa: E402
import memory_table as MT  # noqa: E402
import spsarl_logs as L  # noqa: E402
import spsarl_stats as S  # noqa: E402
import summary_table as T  # noqa: E402
import wording as W  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402  (Agg: set by the scripts above)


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

    def test_reads_theta_best(self):
        theta = np.linspace(-1.0, 1.0, 1924)
        r = L.load_run(self.log("b.h5", "acrobot_stochastic", np.array([-5.0, -2.0, np.nan, -2.0]), theta_best=theta))
        self.assertTrue(r.best.found)
        self.assertEqual((r.best.iteration, r.best.eval_return, r.best.first_iteration, r.best.next_iteration),
                         (1, -2.0, 0, 4))
        np.testing.assert_array_equal(r.best.theta, theta)
        self.assertIsNone(L.load_run(self.log("old.h5", "acrobot_stochastic", np.arange(3.0))).best)
        none = L.load_run(self.log("nan.h5", "acrobot_stochastic", np.full(2, np.nan), theta_best=theta))
        self.assertFalse(none.best.found)
        self.assertEqual(none.best.theta.shape, (0,))

    def test_reads_v1_without_provenance(self):
        r = L.load_run(self.log("v1.h5", "acrobot_stochastic", np.arange(3.0)))
        self.assertEqual(r.schema_version, 1)
        self.assertEqual((r.provenance, r.sessions, r.config_resolved_toml), ({}, [], ""))

    def test_reads_v2_provenance_and_sessions(self):
        p = self.log("v2.h5", "acrobot_stochastic", np.arange(3.0))
        STR = h5py.string_dtype("utf-8")
        with h5py.File(p, "r+") as f:
            f.attrs["spsarl_schema_version"] = np.int64(2)
            g = f["runs"][list(f["runs"])[0]]
            for k, v in (("spsarl_git_commit", "a" * 40), ("host", "node-1"), ("command_line", "spsarl train"),
                         ("start_time_utc", "2026-12-16T09:55:42Z"), ("config_resolved_toml", "[run]\n")):
                g.attrs.create(k, v, dtype=STR)
            g.attrs["ranks"] = np.int64(2)
            s = g.create_group("sessions")
            s.create_dataset("host", data=["node-1", "node-2"], dtype=STR)
            s.create_dataset("first_iteration", data=np.array([0, 2], dtype="<i8"))
        r = L.load_run(p)
        self.assertEqual(r.schema_version, 2)
        self.assertEqual(r.provenance["ranks"], 2)
        self.assertEqual(r.provenance["host"], "node-1")
        self.assertEqual(r.config_resolved_toml, "[run]\n")
        self.assertEqual(r.sessions, [{"host": "node-1", "first_iteration": 0},
                                      {"host": "node-2", "first_iteration": 2}])
        with h5py.File(p, "r+") as f:
            f.attrs["spsarl_schema_version"] = np.int64(3)
        with self.assertRaises(L.LogError) as cm:
            L.load_run(p)
        self.assertIn("schema version 3", str(cm.exception))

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
        self.assertTrue(10.0 <= r["filtered_mean_ci_lo"] < r["filtered_mean_ci_hi"] <= 40.0)
        self.assertTrue(10.0 <= r["filtered_iqm_ci_lo"] < r["filtered_iqm_ci_hi"] <= 40.0)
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


def cfg(env_id, steps="default", **extra):
    c = {"env.id": env_id, "env.max_episode_steps": str(steps)}
    c.update(extra)
    return c


class ReturnRangeTest(TempDir):
    def test_bounds_per_env(self):
        self.assertEqual(R.return_range(cfg("Acrobot-v1")), (-500.0, 0.0))
        self.assertEqual(R.return_range(cfg("Acrobot-v1", 2000)), (-2000.0, 0.0))
        self.assertEqual(R.return_range(cfg("MountainCar-v0")), (-200.0, 0.0))
        self.assertEqual(R.return_range(cfg("CartPole-v1")), (0.0, 500.0))
        self.assertEqual(R.return_range(cfg("CartPole-v1", 100)), (0.0, 100.0))
        lo, hi = R.return_range(cfg("Pendulum-v1"))
        self.assertAlmostEqual(R.PENDULUM_MAX_COST, 16.2736044, places=7)
        self.assertAlmostEqual(lo, -16.2736044 * 200, places=4)
        self.assertEqual(hi, 0.0)
        lo, hi = R.return_range(cfg("MountainCarContinuous-v0"))
        self.assertAlmostEqual(lo, -0.1 * 999)
        self.assertEqual(hi, 100.0)
        self.assertEqual(R.return_range({"env.id": "MountainCar-v0"}), (-200.0, 0.0))  # key absent

    def test_custom_env_not_clipped_unless_stated(self):
        self.assertIsNone(R.return_range(cfg("MyMaze-v3")))
        self.assertIsNone(R.return_range(cfg("MyMaze-v3", 300)))
        self.assertIsNone(R.return_range(cfg("Acrobot-v1", "many")))  # unreadable limit
        self.assertEqual(R.return_range(cfg("MyMaze-v3", **{"env.return_min": "-5",
                                                           "env.return_max": "7.5"})), (-5.0, 7.5))
        self.assertIsNone(R.return_range(cfg("MyMaze-v3", **{"env.return_min": "1",
                                                             "env.return_max": "1"})))
        self.assertEqual(R.union_range([cfg("Acrobot-v1"), cfg("Acrobot-v1", 2000)]), (-2000.0, 0.0))
        self.assertIsNone(R.union_range([cfg("Acrobot-v1"), cfg("MyMaze-v3")]))

    def spread_runs(self, env_id):
        # Seeds at -1 and 0 and one at -3: the t-interval of the mean runs past 0.
        config = F.resolved_config("acrobot_deterministic", "spsa", "all", 0, 20,
                                   extra={"env.id": env_id})
        for seed, v in enumerate((0.0, -1.0, -3.0)):
            self.log(f"{env_id}-{seed}.h5", "acrobot_deterministic", np.full(20, v), seed=seed,
                     config=config)
        return L.load_runs([self.dir], warn=lambda m: None)

    def test_band_clipped_on_acrobot(self):
        runs = self.spread_runs("Acrobot-v1")
        self.assertEqual(R.union_range([r.config for r in runs]), (-2000.0, 0.0))
        free = C.build(runs, 1, value_range=None)
        self.assertGreater(np.nanmax(free.hi), 0.0)       # the unclipped band passes 0
        clipped = C.build(runs, 1)
        self.assertEqual(clipped.value_range, (-2000.0, 0.0))
        self.assertEqual(np.nanmax(clipped.hi), 0.0)
        np.testing.assert_allclose(clipped.lo, free.lo)   # the low side was inside the range
        given = C.build(runs, 1, value_range=(-2.0, -0.5))
        self.assertEqual((np.nanmin(given.lo), np.nanmax(given.hi)), (-2.0, -0.5))
        note = CP.notes([clipped], "mean", 0)
        self.assertIn("bands clipped to the achievable return range [-2000, 0]", note)

    def test_band_floor_of_the_authors_clip(self):
        config = F.resolved_config("acrobot_deterministic", "spsa", "all", 0, 20)
        for seed, v in enumerate((-400.0, -480.0, -1500.0)):
            self.log(f"p{seed}.h5", "acrobot_deterministic", np.full(20, v), seed=seed, config=config)
        runs = L.load_runs([self.dir], warn=lambda m: None)
        clip = lambda y: np.maximum(y, -500.0)  # noqa: E731
        free = C.build(runs, 1, transform=clip, value_range=None)
        self.assertLess(np.nanmin(free.lo), -500.0)
        curve = C.build(runs, 1, transform=clip, floor=-500.0)
        self.assertEqual(curve.value_range, (-500.0, 0.0))
        self.assertEqual(np.nanmin(curve.lo), -500.0)

    def test_custom_env_band_unclipped(self):
        runs = self.spread_runs("MyMaze-v3")
        curve = C.build(runs, 1)
        self.assertIsNone(curve.value_range)
        self.assertGreater(np.nanmax(curve.hi), 0.0)
        self.assertFalse(any("clipped" in n for n in CP.notes([curve], "mean", 0)))


PNG_SIG, PDF_SIG = b"\x89PNG\r\n\x1a\n", b"%PDF-"


def signature_ok(path, fmt):
    with open(path, "rb") as f:
        data = f.read()
    if fmt == "png":
        return data.startswith(PNG_SIG)
    if fmt == "pdf":
        return data.startswith(PDF_SIG) and data.rstrip().endswith(b"%%EOF")
    return data.lstrip().startswith(b"<?xml") and b"<svg" in data[:2000] and data.rstrip().endswith(b"</svg>")


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


class FormatTest(TempDir):
    def setUp(self):
        super().setUp()
        for seed in range(3):
            self.log(f"a{seed}.h5", "acrobot_stochastic", np.linspace(-2000, -150, 60) + seed, seed=seed)

    def test_learning_curves_each_format(self):
        for fmt in ("png", "pdf", "svg"):
            out = os.path.join(self.dir, fmt)
            quiet(LC.main, [self.dir, "--out", out, "--format", fmt, "--dpi", "60"])
            p = os.path.join(out, f"fig2_acrobot_stochastic.{fmt}")
            self.assertTrue(signature_ok(p, fmt), p)
            self.assertEqual(os.listdir(out), [os.path.basename(p)])

    def test_dpi_sets_png_pixels_and_output_is_reproducible(self):
        sizes = {}
        for dpi in (50, 100):
            out = os.path.join(self.dir, f"d{dpi}")
            quiet(LC.main, [self.dir, "--out", out, "--dpi", str(dpi)])
            sizes[dpi] = png_size(os.path.join(out, "fig2_acrobot_stochastic.png"))
        self.assertEqual(sizes[50], (350, 225))  # figsize 7 x 4.5 inches
        self.assertEqual(sizes[100], (700, 450))
        blobs = []
        for i in range(2):
            out = os.path.join(self.dir, f"svg{i}")
            quiet(LC.main, [self.dir, "--out", out, "--format", "svg"])
            with open(os.path.join(out, "fig2_acrobot_stochastic.svg"), "rb") as f:
                blobs.append(f.read())
        self.assertEqual(blobs[0], blobs[1])

    def test_compare_curves_format_from_extension_or_option(self):
        group = ["--group", "g", self.dir]
        p = os.path.join(self.dir, "c", "cmp.pdf")
        quiet(CC.main, group + ["--out", p])
        self.assertTrue(signature_ok(p, "pdf"))
        quiet(CC.main, group + ["--out", os.path.join(self.dir, "c", "cmp"), "--format", "svg"])
        self.assertTrue(signature_ok(os.path.join(self.dir, "c", "cmp.svg"), "svg"))
        with self.assertRaises(SystemExit) as cm:  # contradiction: refused, nothing written
            quiet(CC.main, group + ["--out", os.path.join(self.dir, "c", "x.png"), "--format", "svg"])
        self.assertEqual(cm.exception.code, 2)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "c", "x.png")))
        self.assertFalse(os.path.exists(os.path.join(self.dir, "c", "x.png.svg")))

    def test_bad_dpi_refused_before_writing(self):
        out = os.path.join(self.dir, "bad")
        for dpi in ("0", "-5"):
            with self.assertRaises(SystemExit) as cm:
                quiet(LC.main, [self.dir, "--out", out, "--dpi", dpi])
            self.assertEqual(cm.exception.code, 2)
        with self.assertRaises(SystemExit):
            quiet(LC.main, [self.dir, "--out", out, "--format", "jpg"])
        self.assertFalse(os.path.exists(out))

    def test_bad_curve_options_refused(self):
        out = os.path.join(self.dir, "bad")
        for extra in (["--return-range", "0", "-1"], ["--return-range", "-1", "0", "--no-band-clip"],
                      ["--bootstrap-resamples", "0"], ["--stat", "median"]):
            with self.assertRaises(SystemExit) as cm:
                quiet(LC.main, [self.dir, "--out", out] + extra)
            self.assertEqual(cm.exception.code, 2, extra)
        self.assertFalse(os.path.exists(out))
        quiet(LC.main, [self.dir, "--out", out, "--return-range", "-1000", "0", "--stat", "iqm",
                        "--bootstrap-resamples", "50", "--dpi", "40"])
        self.assertTrue(signature_ok(os.path.join(out, "fig2_acrobot_stochastic.png"), "png"))

    def test_gaussian_policy_svg(self):
        cfg_ = F.resolved_config("mountaincar_continuous", "spsa", "all", 0, 4, n_h=2)
        theta = F.pack_theta(np.array([[0.5], [-1.0]]), np.array([[0.1, 0.7], [-0.3, 0.2]]),
                             np.array([[1.0, -2.0], [0.5, 0.25]]))
        self.log("g.h5", "mountaincar_continuous", np.zeros(4), config=cfg_, layout=F.esn_layout(1, 2, 2),
                 theta_initial=np.zeros(theta.size), theta_final=theta)
        out = os.path.join(self.dir, "g")
        quiet(G.main, [os.path.join(self.dir, "g.h5"), "--out", out, "--episodes", "1",
                       "--format", "svg", "--dpi", "50"])
        self.assertTrue(signature_ok(os.path.join(out, "fig3b.svg"), "svg"))


class XModeTest(TempDir):
    def two_runs(self):
        """Run A takes 10 steps per iteration, run B 20; both return 'x' (cumulative steps)."""
        k = np.arange(1, 21, dtype=np.float64)
        self.log("a.h5", "mountaincar_deterministic", -200 + 10 * k, seed=0,
                 episode_steps=np.full(20, 10), wall_time=0.5 * k)
        self.log("b.h5", "mountaincar_deterministic", -200 + 20 * k[:10], seed=1,
                 episode_steps=np.full(10, 20), wall_time=2.0 * k[:10])
        return L.load_runs([self.dir], warn=lambda m: None)

    def test_x_of_a_run(self):
        a = [r for r in self.two_runs() if r.seed == 0][0]
        np.testing.assert_array_equal(C.run_x(a, "iterations"), np.arange(20))
        np.testing.assert_array_equal(C.run_x(a, "steps"), 10 * np.arange(1, 21))
        np.testing.assert_array_equal(C.run_x(a, "time"), 0.5 * np.arange(1, 21))

    def test_iterations_share_the_grid(self):
        curve = C.build(self.two_runs(), 1, "iterations", value_range=None)
        self.assertEqual(curve.interpolated, 0)
        np.testing.assert_array_equal(curve.x, np.arange(20))
        np.testing.assert_array_equal(curve.count, [2] * 10 + [1] * 10)
        self.assertAlmostEqual(curve.centre[0], -200 + 15)  # (10 + 20) / 2 at iteration 0

    def test_steps_interpolated_onto_common_grid(self):
        curve = C.build(self.two_runs(), 1, "steps", value_range=None)
        self.assertEqual(curve.interpolated, 20)       # as many points as the longest run
        self.assertEqual((curve.x[0], curve.x[-1]), (20.0, 200.0))  # latest start, last end
        both = curve.x <= 200.0
        # Both runs return -200 + steps: the interpolated mean is exactly that, where both exist.
        np.testing.assert_allclose(curve.centre[both], -200 + curve.x[both])
        self.assertTrue(np.all(curve.count == 2))      # B's steps span [20, 200] too
        self.assertTrue(any("interpolated" in n for n in CP.notes([curve], "mean", 0)))

    def test_time_interpolated_and_partial_coverage(self):
        curve = C.build(self.two_runs(), 1, "time", value_range=None)
        self.assertEqual((curve.x[0], curve.x[-1]), (2.0, 20.0))
        np.testing.assert_array_equal(curve.count, np.where(curve.x <= 10.0, 2, 1))
        # At time t run A has done 2t iterations (return -200 + 20 t), B t/2 (-200 + 10 t).
        inside = curve.x <= 10.0
        np.testing.assert_allclose(curve.centre[inside], -200 + 15 * curve.x[inside])

    def test_cli_x_modes(self):
        self.two_runs()
        for mode in ("iterations", "steps", "time"):
            out = os.path.join(self.dir, mode)
            quiet(LC.main, [self.dir, "--out", out, "--x", mode, "--smooth", "1", "--dpi", "40"])
            self.assertTrue(signature_ok(os.path.join(out, "fig2_mountaincar_deterministic.png"), "png"))
        with self.assertRaises(SystemExit):
            quiet(LC.main, [self.dir, "--out", out, "--x", "episodes"])


class IqmCiTest(unittest.TestCase):
    def test_constant_data_zero_width(self):
        self.assertEqual(S.stratified_iqm_ci([[3.0, 3.0, 3.0, 3.0]]), (3.0, 3.0))
        self.assertEqual(S.stratified_iqm_ci([[-1.0] * 5, [-1.0] * 3]), (-1.0, -1.0))

    def test_stratification_keeps_tasks_apart(self):
        # Constant within each task: every stratified resample has two 0s and two 10s, whose
        # IQM is 5; resampling the pooled runs instead mixes the tasks and gives a wide CI.
        self.assertEqual(S.stratified_iqm_ci([[0.0, 0.0], [10.0, 10.0]]), (5.0, 5.0))
        lo, hi = S.stratified_iqm_ci([[0.0, 0.0, 10.0, 10.0]])
        self.assertLess(lo, 5.0)
        self.assertGreater(hi, 5.0)

    def test_resamples_keep_per_task_counts(self):
        rng = np.random.default_rng(1)
        a, b = [1.0, 2.0, 3.0], [10.0, 20.0, 30.0, 40.0, 50.0]
        ra, rb = S.stratified_resamples([a, b], 500, rng)
        self.assertEqual(ra.shape, (500, 3))
        self.assertEqual(rb.shape, (500, 5))
        self.assertTrue(set(np.unique(ra)) <= set(a))
        self.assertTrue(set(np.unique(rb)) <= set(b))

    def test_known_quantiles(self):
        # Two scores 0, 1: the IQM of a resample (n=2: the mean) is 0, 0.5 or 1 with
        # probabilities 1/4, 1/2, 1/4, so the 2.5% and 97.5% quantiles are 0 and 1.
        self.assertEqual(S.stratified_iqm_ci([[0.0, 1.0]]), (0.0, 1.0))
        # Scores 0, 0, 0, 1: with j ones in a resample the IQM (mean of the middle two) is 0
        # for j <= 1 (P = 189/256), 0.5 for j = 2 (54/256), 1 for j >= 3 (13/256 = 5.1%).
        x = [[0.0, 0.0, 0.0, 1.0]]
        self.assertEqual(S.stratified_iqm_ci(x, level=0.95), (0.0, 1.0))   # 97.5% > 1 - 5.1%
        self.assertEqual(S.stratified_iqm_ci(x, level=0.80), (0.0, 0.5))   # 90% < 1 - 5.1%
        stats = S._iqm_rows(S.stratified_resamples(x, 20000, np.random.default_rng(0))[0])
        self.assertAlmostEqual(np.mean(stats == 1.0), 13 / 256, delta=0.006)

    def test_reproducible_and_configurable(self):
        x = [np.random.default_rng(5).normal(0, 1, 12)]
        self.assertEqual(S.stratified_iqm_ci(x, seed=3), S.stratified_iqm_ci(x, seed=3))
        self.assertNotEqual(S.stratified_iqm_ci(x, seed=3), S.stratified_iqm_ci(x, seed=4))
        self.assertNotEqual(S.stratified_iqm_ci(x, resamples=50), S.stratified_iqm_ci(x))
        self.assertTrue(all(math.isnan(v) for v in S.stratified_iqm_ci([[1.0]])))

    def test_band_equals_the_ci_per_point(self):
        m = np.random.default_rng(2).normal(0, 1, (7, 5))
        iqm, lo, hi = S.iqm_band(m, resamples=300, seed=9)
        for j in range(5):
            self.assertAlmostEqual(iqm[j], S.iqm(m[:, j]))
            self.assertEqual((lo[j], hi[j]), S.stratified_iqm_ci([m[:, j]], resamples=300, seed=9))
        m[3:, 4] = np.nan  # 3 runs present at the last point, 1 at none
        m[1:, 3] = np.nan
        iqm, lo, hi = S.iqm_band(m, resamples=300)
        self.assertAlmostEqual(iqm[4], S.iqm(m[:3, 4]))
        self.assertTrue(math.isnan(lo[3]) and math.isnan(hi[3]))
        self.assertEqual(iqm[3], m[0, 3])

    def test_table_labels_and_values(self):
        d = tempfile.mkdtemp(prefix="spsarl_iqm_")
        try:
            for seed, v in enumerate((10.0, 20.0, 30.0, 40.0, -5.0)):
                F.write_log(os.path.join(d, f"m{seed}.h5"), "mountaincar_continuous", np.full(150, v),
                            seed=seed)
            runs = L.load_runs([d], warn=lambda m: None)
            r = [x for x in T.build_rows(runs) if x["method"] == "all_spsa"][0]
            self.assertEqual((r["all_iqm_ci_lo"], r["all_iqm_ci_hi"]),
                             S.stratified_iqm_ci([[10.0, 20.0, 30.0, 40.0, -5.0]]))
            self.assertEqual((r["all_mean_ci_lo"], r["all_mean_ci_hi"]),
                             S.bootstrap_ci([10.0, 20.0, 30.0, 40.0, -5.0]))
            quiet(T.main, [d, "--out", d, "--bootstrap-resamples", "500", "--bootstrap-seed", "2"])
            with open(os.path.join(d, "fig3a.md")) as f:
                md = f.read()
            self.assertIn("IQM [IQM, 95% stratified bootstrap CI]", md)
            self.assertIn("mean, 95% bootstrap CI", md)
            self.assertNotIn("| (a) 95% CI |", md)
            lo, hi = S.stratified_iqm_ci([[10.0, 20.0, 30.0, 40.0, -5.0]], resamples=500, seed=2)
            self.assertIn(f"20.00 [{lo:.2f}, {hi:.2f}]", md)
            self.assertIn("500 resamples, seed 2", md)
        finally:
            shutil.rmtree(d, ignore_errors=True)


class IncompleteTest(TempDir):
    def runs(self):
        self.log("ok.h5", "acrobot_stochastic", np.full(200, -150.0), seed=0)
        self.log("div.h5", "acrobot_stochastic", np.full(200, -160.0), seed=1, status="diverged")
        short = F.resolved_config("acrobot_stochastic", "spsa", "all", 2, 1000)  # planned 1000
        self.log("short.h5", "acrobot_stochastic", np.full(120, -170.0), seed=2, config=short)
        return L.load_runs([self.dir], warn=lambda m: None)

    def test_run_flags(self):
        flags = {r.seed: (r.planned_iterations, r.incomplete) for r in self.runs()}
        self.assertEqual(flags, {0: (200, False), 1: (200, True), 2: (1000, True)})

    def test_curve_marks_incomplete(self):
        curve = C.build(self.runs(), 1)
        self.assertEqual((curve.n_runs, curve.n_incomplete), (3, 2))
        label = CP.legend_label("all_spsa", curve)
        self.assertEqual(label, "all_spsa (n=3; 2 of 3 runs incomplete)")
        fig, ax = plt.subplots()
        CP.draw(ax, curve, label)
        styles = [ln.get_linestyle() for ln in ax.get_lines()]
        self.assertEqual(styles, ["-", "--"])  # dashed after iteration 119: one run has stopped
        dashed = ax.get_lines()[1].get_ydata()
        self.assertTrue(np.all(np.isnan(dashed[:119])) and not np.isnan(dashed[119:]).any())
        self.assertIn("///", [c.get_hatch() for c in ax.collections])
        plt.close(fig)
        self.assertIn("dashed/hatched: not every run has data there", CP.notes([curve], "mean", 0))

    def test_complete_curve_has_no_marks(self):
        for seed in range(2):
            self.log(f"c{seed}.h5", "acrobot_stochastic", np.full(50, -100.0 - seed), seed=seed)
        curve = C.build(L.load_runs([self.dir], warn=lambda m: None), 1)
        self.assertEqual(CP.legend_label("x", curve), "x (n=2)")
        fig, ax = plt.subplots()
        CP.draw(ax, curve, "x")
        self.assertEqual([ln.get_linestyle() for ln in ax.get_lines()], ["-"])
        self.assertNotIn("///", [c.get_hatch() for c in ax.collections])
        plt.close(fig)

    def test_table_marks_incomplete(self):
        self.runs()
        out = os.path.join(self.dir, "t")
        quiet(T.main, [self.dir, "--out", out])
        with open(os.path.join(out, "fig3a.md")) as f:
            md = f.read()
        self.assertIn("| all_spsa (2 of 3 runs incomplete) |", md)
        with open(os.path.join(out, "fig3a.csv")) as f:
            row = [x for x in csv.DictReader(f) if x["method"] == "all_spsa"][0]
        self.assertEqual(row["n_incomplete"], "2")


class WordingTest(unittest.TestCase):
    def test_plurals(self):
        self.assertEqual(W.plural(1, "seed"), "1 seed")
        self.assertEqual(W.plural(0, "seed"), "0 seeds")
        self.assertEqual(W.plural(10, "seed"), "10 seeds")
        self.assertEqual(W.plural(2, "mouse", "mice"), "2 mice")
        self.assertEqual(W.count_range([1, 1], "seed"), "1 seed")
        self.assertEqual(W.count_range([3, 3], "seed"), "3 seeds")
        self.assertEqual(W.count_range([1, 3], "seed"), "1-3 seeds")
        self.assertEqual(W.count_range([], "seed"), "0 seeds")
        self.assertEqual(W.incomplete_note(1, 1), "1 of 1 run incomplete")
        self.assertEqual(W.incomplete_note(1, 10), "1 of 10 runs incomplete")
        self.assertEqual(W.incomplete_note(0, 10), "")

    def test_one_short_run_in_table(self):
        d = tempfile.mkdtemp(prefix="spsarl_words_")
        try:
            F.write_log(os.path.join(d, "one.h5"), "mountaincar_deterministic", np.full(50, -200.0))
            runs = L.load_runs([d], warn=lambda m: None)
            r = [x for x in T.build_rows(runs) if x["method"] == "all_spsa"][0]
            self.assertEqual(T.method_notes(r), "all_spsa (1 run with < 100 iterations)")
        finally:
            shutil.rmtree(d, ignore_errors=True)

    def test_figure_title_counts(self):
        d = tempfile.mkdtemp(prefix="spsarl_title_")
        titles = []
        real_save = LC.FO.save
        LC.FO.save = lambda fig, path, fmt, dpi: (titles.append(fig.axes[0].get_title()),
                                                  real_save(fig, path, fmt, dpi))[1]
        try:
            F.write_log(os.path.join(d, "one.h5"), "mountaincar_continuous", np.linspace(0, 50, 30))
            quiet(LC.main, [d, "--out", d])
        finally:
            LC.FO.save = real_save
            shutil.rmtree(d, ignore_errors=True)
        self.assertIn("1 seed per method", titles[0])
        self.assertNotIn("1 seeds", titles[0])


if __name__ == "__main__":
    unittest.main()


class MemoryTableTest(TempDir):
    """memory_table.py: seed means from the evaluate JSONs, every seed counted, steps and wall
    time from the logs, the zoo's RecurrentPPO numbers beside them."""

    def write(self, task, seed, eval_mean, returns_per_iter):
        logs, evals = os.path.join(self.dir, "logs"), os.path.join(self.dir, "evals")
        os.makedirs(os.path.join(logs, task), exist_ok=True)
        os.makedirs(evals, exist_ok=True)
        # As memory_tasks.sh lays them out: one sweep directory per task, file name = run name.
        F.write_log(os.path.join(logs, task, f"{task}-output-seed{seed}.h5"), task, returns_per_iter,
                    seed=seed, variant="output")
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
