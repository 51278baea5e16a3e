#!/usr/bin/python3
"""Tests of experiments/analysis/mcc_claims.py."""
from __future__ import annotations

import math
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.normpath(os.path.join(HERE, "..", "..", "experiments", "analysis")))

import make_fake_logs as F  # noqa: E402
import mcc_claims as M  # noqa: E402
import spsarl_logs as L  # noqa: E402


class MccClaims(unittest.TestCase):
    def test_sign_controller_needs_enough_force(self):
        # Full force reaches the goal in every episode, paying 0.1 per step; a tiny force cannot
        # pump enough energy in 999 steps, so it only pays the action cost.
        full = M.sign_controller_return(1.0, 5, 0)
        self.assertGreater(full, 85.0)
        self.assertLess(full, 95.0)
        self.assertLess(M.sign_controller_return(0.05, 5, 0), 0.0)
        a, score, scores = M.best_controller(5, 0)
        self.assertEqual(score, max(scores.values()))
        self.assertGreater(score, full)  # a gentler push beats full force

    def test_median_sd_of_a_zero_sd_readout_is_softplus_zero(self):
        d = tempfile.mkdtemp(prefix="mcc_claims_")
        try:
            layout = F.esn_layout(1, 6, 2)
            size = sum(r * c for _, _, r, c in layout)
            rng = np.random.default_rng(1)
            theta = rng.uniform(-0.5, 0.5, size)
            w_a = layout[2]
            theta[w_a[1]:] = 0.0  # mean and sd readouts zero: sd = softplus(0) everywhere
            path = F.write_log(os.path.join(d, "r.h5"), "mountaincar_continuous", np.zeros(5), n_h=6,
                               layout=layout, theta_initial=theta, theta_final=theta)
            self.assertAlmostEqual(M.median_sd(L.load_run(path), 1, 0), math.log(2.0))
        finally:
            shutil.rmtree(d)


if __name__ == "__main__":
    unittest.main()
