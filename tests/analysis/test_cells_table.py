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


if __name__ == "__main__":
    unittest.main()
