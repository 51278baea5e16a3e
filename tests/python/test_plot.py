"""The analysis scripts as part of the package: `python3 -m spsarl.plot` is
experiments/analysis/learning_curves.py, and the package's copies are the sources'."""
import filecmp
import glob
import os
import subprocess
import sys
import unittest

import spsarl
from support import SOURCE, TempDirTest, config, run, spsarl as spsarl_cli

ANALYSIS = os.path.join(SOURCE, "experiments", "analysis")


class PlotTest(TempDirTest):
    def test_package_carries_the_analysis_scripts(self):
        package = os.path.join(os.path.dirname(spsarl.__file__), "analysis")
        sources = sorted(os.path.basename(p) for p in glob.glob(os.path.join(ANALYSIS, "*.py")))
        self.assertIn("learning_curves.py", sources)
        for name in sources:
            self.assertTrue(filecmp.cmp(os.path.join(ANALYSIS, name), os.path.join(package, name), shallow=False),
                            f"spsarl/analysis/{name} is not experiments/analysis/{name} (rebuild)")

    def test_plot_entry_point(self):
        logs, out = self.path("logs"), self.path("figures")
        spsarl_cli("sweep", "--config", config("mc_greedy.toml"), "--seeds", "0-1", "--out-dir", logs, "--quiet")
        p = run([sys.executable, "-m", "spsarl.plot", logs, "--out", out], cwd=self.tmp)
        figures = sorted(os.listdir(out))
        self.assertTrue(any(f.startswith("learning_curves_") and f.endswith(".png") for f in figures), (figures, p.stderr))
        # The same as the script itself writes.
        ref = self.path("ref")
        run([sys.executable, os.path.join(ANALYSIS, "learning_curves.py"), logs, "--out", ref])
        self.assertEqual(sorted(os.listdir(ref)), figures)
        for f in figures:
            self.assertTrue(filecmp.cmp(os.path.join(ref, f), os.path.join(out, f), shallow=False), f)

    def test_plot_usage_error(self):
        p = subprocess.run([sys.executable, "-m", "spsarl.plot"], capture_output=True, text=True, cwd=self.tmp)
        self.assertEqual(p.returncode, 2)
        self.assertIn("usage", p.stderr)


if __name__ == "__main__":
    unittest.main()
