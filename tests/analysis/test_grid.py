#!/usr/bin/python3
"""Sweeps and grids in the analysis scripts: every grid point of a `spsarl sweep --grid` kept and
labelled (not dropped as duplicate seeds), neutral titles and file names for tasks that are not
the paper's, and the return range a custom environment declares in its log.

    /usr/bin/python3 -m unittest discover -s tests/analysis
"""
from __future__ import annotations

import contextlib
import csv
import io
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ANALYSIS = os.path.normpath(os.path.join(HERE, "..", "..", "experiments", "analysis"))
sys.path.insert(0, ANALYSIS)

import curve_plot as CP  # noqa: E402
import curves as C  # noqa: E402
import grid_points as GP  # noqa: E402
import learning_curves as LC  # noqa: E402
import make_fake_logs as F  # noqa: E402
import spsarl_logs as L  # noqa: E402
import summary_table as T  # noqa: E402

GRID = {"spsa.l": ["1e-3", "1e-2"], "spsa.c": ["0.05", "0.1"]}


def run_quietly(fn, *a):
    err = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        rc = fn(*a)
    return rc, err.getvalue()


def legends_and_titles(argv):
    """Runs learning_curves.main(argv); returns {file name: (title, [legend texts])}."""
    seen = {}
    real_save = LC.FO.save

    def save(fig, path, fmt, dpi):
        ax = fig.axes[0]
        seen[os.path.basename(path)] = (ax.get_title(), [t.get_text() for t in ax.get_legend().get_texts()])
        return real_save(fig, path, fmt, dpi)

    LC.FO.save = save
    try:
        run_quietly(LC.main, argv)
    finally:
        LC.FO.save = real_save
    return seen


class GridTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="spsarl_grid_")
        self.sweep = os.path.join(self.dir, "sweep")
        F.write_grid_sweep(self.sweep, "quickstart", GRID, variants=("all", "output"), seeds=(0, 1))

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_tag_decoding(self):
        self.assertEqual(GP.decode_item("spsa.l_e1e_m3"), "spsa.l=1e-3")
        self.assertEqual(GP.decode_item(F.encode_grid_item("env.id", "My_Env+v0 x")), "env.id=My_Env+v0 x")
        self.assertEqual(GP.point_of_tag("spsa.l_e1e_m3-spsa.c_e0.05"), {"spsa.l": "1e-3", "spsa.c": "0.05"})
        self.assertEqual(GP.point_of_tag("mytag"), {"tag": "mytag"})  # a free-form `train --tag`
        self.assertEqual(GP.label({"spsa.a": "0.1", "spsa.c": "0.05"}), "a=0.1 c=0.05")
        self.assertEqual(GP.label({"spsa.l": "1", "baseline.l": "2"}), "spsa.l=1 baseline.l=2")

    def test_every_grid_point_is_kept(self):
        warnings = []
        runs = L.load_runs([self.sweep], warn=warnings.append)
        self.assertEqual(len(runs), 16, warnings)
        self.assertEqual(warnings, [])
        series = L.group_series(runs)["quickstart"]
        self.assertEqual([s.label for s in series], [
            "all_spsa l=1e-3 c=0.05", "all_spsa l=1e-3 c=0.1", "all_spsa l=1e-2 c=0.05", "all_spsa l=1e-2 c=0.1",
            "output_spsa l=1e-3 c=0.05", "output_spsa l=1e-3 c=0.1", "output_spsa l=1e-2 c=0.05",
            "output_spsa l=1e-2 c=0.1"])
        self.assertTrue(all([r.seed for r in s.runs] == [0, 1] for s in series))

    def test_grid_points_without_the_manifest(self):
        # Logs copied out of their sweep directory: the run names still carry the grid tag.
        copied = os.path.join(self.dir, "copied")
        shutil.copytree(self.sweep, copied)
        os.remove(os.path.join(copied, "manifest.json"))
        runs = L.load_runs([copied], warn=lambda m: None)
        self.assertEqual(len(runs), 16)
        self.assertEqual(sorted({r.grid_label for r in runs}), ["l=1e-2 c=0.05", "l=1e-2 c=0.1",
                                                              "l=1e-3 c=0.05", "l=1e-3 c=0.1"])

    def test_grid_points_from_configs_alone(self):
        # Runs trained one by one with --set and no --tag: the differing config value is the point.
        d = os.path.join(self.dir, "set")
        os.makedirs(d)
        for c in ("0.05", "0.2"):
            for seed in (0, 1):
                cfg = F.resolved_config("quickstart", "spsa", "all", seed, 20, extra={"spsa.c": c})
                F.write_log(os.path.join(d, f"c{c}-{seed}.h5"), "quickstart", np.zeros(20), seed=seed, config=cfg)
        warnings = []
        runs = L.load_runs([d], warn=warnings.append)
        self.assertEqual((len(runs), warnings), (4, []))
        self.assertEqual([s.label for s in L.group_series(runs)["quickstart"]], ["all_spsa c=0.05", "all_spsa c=0.2"])

    def test_same_point_and_seed_is_still_a_duplicate(self):
        extra = os.path.join(self.dir, "again")
        F.write_grid_sweep(extra, "quickstart", {"spsa.l": ["1e-3"], "spsa.c": ["0.05"]}, seeds=(0,),
                           iterations=40)
        warnings = []
        runs = L.load_runs([self.sweep, extra], warn=warnings.append)
        self.assertEqual(len(runs), 16)
        self.assertEqual(len(warnings), 1)
        self.assertIn("l=1e-3 c=0.05", warnings[0])

    def test_learning_curves_legend_and_neutral_title(self):
        seen = legends_and_titles([self.sweep, "--out", self.dir])
        self.assertEqual(list(seen), ["learning_curves_quickstart.png"])
        title, legend = seen["learning_curves_quickstart.png"]
        self.assertIn("all_spsa l=1e-3 c=0.05 (n=2)", legend)
        self.assertEqual(len(legend), 8)
        self.assertIn("2 seeds per curve", title)
        for word in ("Fig", "paper", "spsa.l_e"):
            self.assertNotIn(word, title + " ".join(legend))
        self.assertFalse(os.path.exists(os.path.join(self.dir, "fig2_quickstart.png")))

    def test_paper_task_keeps_fig2_name(self):
        d = os.path.join(self.dir, "paper")
        os.makedirs(d)
        for seed in (0, 1):
            F.write_log(os.path.join(d, f"s{seed}.h5"), "acrobot_stochastic", np.full(20, -300.0), seed=seed)
        seen = legends_and_titles([d, "--out", self.dir])
        self.assertEqual(list(seen), ["fig2_acrobot_stochastic.png"])
        title, legend = seen["fig2_acrobot_stochastic.png"]
        self.assertEqual(legend, ["all_spsa (n=2)"])
        self.assertIn("Acrobot (stochastic softmax policy)\n2 seeds per method", title)

    def test_summary_table_rows_per_grid_point(self):
        out = os.path.join(self.dir, "table")
        rc, _ = run_quietly(T.main, [self.sweep, "--out", out, "--bootstrap-resamples", "50"])
        self.assertEqual(rc, 0)
        self.assertEqual(sorted(os.listdir(out)), ["summary.csv", "summary.md"])
        with open(os.path.join(out, "summary.md")) as f:
            md = f.read()
        self.assertNotIn("Fig. 3a", md)
        self.assertNotIn("paper", md.split("\n")[0].lower())
        self.assertIn("| all_spsa l=1e-2 c=0.1 |", md.replace(" (2 runs with < 100 iterations)", ""))
        with open(os.path.join(out, "summary.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 8)
        self.assertEqual({r["n_seeds"] for r in rows}, {"2"})
        self.assertEqual([r["grid"] for r in rows[:2]], ["spsa.l=1e-3 spsa.c=0.05", "spsa.l=1e-3 spsa.c=0.1"])
        # The default curve's level differs per point: each row has its own mean.
        self.assertEqual(len({r["all_mean"] for r in rows}), 8)

    def test_paper_tasks_keep_fig3a(self):
        d = os.path.join(self.dir, "mixed")
        os.makedirs(d)
        F.write_log(os.path.join(d, "a.h5"), "acrobot_stochastic", np.full(20, -300.0), seed=0)
        F.write_log(os.path.join(d, "q.h5"), "quickstart", np.full(20, -150.0), seed=0)
        out = os.path.join(self.dir, "t2")
        run_quietly(T.main, [d, "--out", out, "--bootstrap-resamples", "20"])
        self.assertEqual(sorted(os.listdir(out)), ["fig3a.csv", "fig3a.md", "summary.csv", "summary.md"])
        with open(os.path.join(out, "fig3a.md")) as f:
            paper = f.read()
        with open(os.path.join(out, "summary.md")) as f:
            other = f.read()
        self.assertIn("acrobot_stochastic", paper)
        self.assertNotIn("quickstart", paper)
        self.assertIn("quickstart", other)
        self.assertNotIn("acrobot", other)


class DeclaredRangeTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="spsarl_range_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def runs(self, declared):
        config = F.resolved_config("pointmass", "spsa", "all", 0, 20, extra={"env.id": "PointMass-v0"})
        for seed, v in enumerate((0.0, -1.0, -3.0)):
            F.write_log(os.path.join(self.dir, f"{seed}.h5"), "pointmass", np.full(20, v), seed=seed,
                        config=config, env_return_range=declared)
        return L.load_runs([self.dir], warn=lambda m: None)

    def test_declared_range_clips_the_band(self):
        runs = self.runs((-10.0, 0.0))
        self.assertEqual(runs[0].env_return_range, (-10.0, 0.0))
        curve = C.build(runs, 1)
        self.assertEqual(curve.value_range, (-10.0, 0.0))
        self.assertEqual(np.nanmax(curve.hi), 0.0)
        self.assertIn("bands clipped to the achievable return range [-10, 0]", CP.notes([curve], "mean", 0))

    def test_log_without_the_attribute_is_unclipped(self):
        runs = self.runs(None)
        self.assertIsNone(runs[0].env_return_range)
        self.assertIsNone(C.build(runs, 1).value_range)


if __name__ == "__main__":
    unittest.main()
