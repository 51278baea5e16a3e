#!/usr/bin/python3
"""Tests of experiments/analysis/cells_table.py (the before/after table of paper_cells.sh)."""
from __future__ import annotations

import contextlib
import io
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.normpath(os.path.join(HERE, "..", "..", "experiments", "analysis")))

import cells_table as CT  # noqa: E402
import make_fake_logs as F  # noqa: E402
import plateau_tuning as PT  # noqa: E402


class CellsTableTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="spsarl_cells_")
        for which, base in (("before", -200.0), ("after", -120.0)):
            os.makedirs(os.path.join(self.dir, which))
            for seed in range(3):
                # Last 100 iterations at base + seed: per-seed scores base, base + 1, base + 2.
                y = np.concatenate([np.full(50, -500.0), np.full(100, base + seed)])
                F.write_log(os.path.join(self.dir, which, f"s{seed}.h5"), "mountaincar_deterministic", y,
                            variant="alternating", seed=seed)
            # Another method in the same directory must not be counted.
            F.write_log(os.path.join(self.dir, which, "other.h5"), "mountaincar_deterministic",
                        np.zeros(150), variant="all", seed=0)

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def run_main(self, *extra):
        out = os.path.join(self.dir, "cells.md")
        args = ["--out", out, *extra, "--cell", "mountaincar_deterministic", "alternating_spsa",
                "plain", os.path.join(self.dir, "before"), "escape", os.path.join(self.dir, "after")]
        with contextlib.redirect_stdout(io.StringIO()):
            CT.main(args)
        with open(out, encoding="utf-8") as f:
            return f.read()

    def test_scores_over_all_seeds(self):
        text = self.run_main()
        row = next(line for line in text.splitlines() if line.startswith("| mountaincar_deterministic"))
        self.assertIn("| -124.7 |", row)  # the paper's value
        self.assertIn("-199.0 ± 1.0", row)
        self.assertIn("-119.0 ± 1.0", row)
        self.assertIn("| plain | escape |", row)
        self.assertIn("before (plain): 0: -200.0 1: -199.0 2: -198.0", text)

    def test_refuses_to_overwrite(self):
        self.run_main()
        with contextlib.redirect_stderr(io.StringIO()), self.assertRaises(SystemExit):
            self.run_main()
        self.assertIn("-119.0", self.run_main("--overwrite"))

    def test_missing_method_is_an_error(self):
        with contextlib.redirect_stdout(io.StringIO()), self.assertRaises(SystemExit) as e:
            CT.main(["--out", os.path.join(self.dir, "x.md"), "--cell", "mountaincar_deterministic",
                     "output_spsa", "a", os.path.join(self.dir, "before"), "b", os.path.join(self.dir, "after")])
        self.assertIn("no output_spsa runs", str(e.exception))
        self.assertFalse(os.path.exists(os.path.join(self.dir, "x.md")))


class PlateauTuningTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="spsarl_tuning_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def write(self, sub, patience, max_scale, seeds, score):
        os.makedirs(os.path.join(self.dir, sub), exist_ok=True)
        for seed in seeds:
            extra = {"spsa.plateau_patience": str(patience), "spsa.plateau_max_scale": str(max_scale)}
            config = F.resolved_config("mountaincar_deterministic", "spsa", "alternating", seed, 120, extra=extra)
            F.write_log(os.path.join(self.dir, sub, f"s{seed}.h5"), "mountaincar_deterministic",
                        np.full(120, score(seed)), variant="alternating", seed=seed, config=config)

    def test_groups_by_the_logged_settings(self):
        self.write("plain", 0, 64, [1, 2], lambda s: -200.0 if s == 2 else -120.0)
        self.write("grid", 50, 8, [1, 2], lambda s: -125.0)
        out = os.path.join(self.dir, "t.md")
        with contextlib.redirect_stdout(io.StringIO()):
            PT.main([os.path.join(self.dir, "plain"), os.path.join(self.dir, "grid"), "--out", out, "--watch", "2"])
        text = open(out, encoding="utf-8").read()
        self.assertIn("| alternating_spsa | 0 |  | -160.00 ± 56.57 | -200.0 (seed 2) | -200.0 |", text)
        self.assertIn("| alternating_spsa | 50 | 8 | -125.00 ± 0.00 | -125.0 (seed 1) | -125.0 |", text)

    def test_refuses_groups_with_different_seeds(self):
        self.write("plain", 0, 64, [1, 2], lambda s: -120.0)
        self.write("grid", 50, 8, [1], lambda s: -125.0)
        with contextlib.redirect_stdout(io.StringIO()), self.assertRaises(SystemExit) as e:
            PT.main([self.dir, "--out", os.path.join(self.dir, "t.md")])
        self.assertIn("different seeds", str(e.exception))


if __name__ == "__main__":
    unittest.main()
