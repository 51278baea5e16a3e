"""spsarl.load_run / load_runs against logs written by `spsarl train` and `spsarl sweep`:
every dataset as numpy, typed config, provenance, pandas frames, manifests, and bad files."""
import os
import shutil
import unittest
import warnings

import h5py
import numpy as np

import spsarl
from support import TempDirTest, config, spsarl as spsarl_cli


class LoadRunTest(TempDirTest):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.log = os.path.join(cls.tmp, "run.h5")
        spsarl_cli("train", "--config", config("mc_greedy.toml"), "--out", cls.log, "--quiet")

    def test_datasets_are_the_files_arrays(self):
        run = spsarl.load_run(self.log)
        with h5py.File(self.log, "r") as f:
            g = f["runs"][run.name]
            for field in g["iterations"]:
                np.testing.assert_array_equal(run.iterations[field], g["iterations"][field][()])
                np.testing.assert_array_equal(run.datasets[f"iterations/{field}"], g["iterations"][field][()])
            np.testing.assert_array_equal(run.theta_final, g["theta_final"][()])
            np.testing.assert_array_equal(run.datasets["theta_initial"], g["theta_initial"][()])
            self.assertEqual(list(run.datasets["theta_layout/names"]),
                             [n.decode() for n in g["theta_layout/names"][()]])
        self.assertEqual(run.n_iterations, 10)
        self.assertIsInstance(run.iterations["eval_return"], np.ndarray)

    def test_config_and_provenance_are_python_values(self):
        run = spsarl.load_run(self.log)
        self.assertEqual(run.config["run.iterations"], 10)
        self.assertEqual(run.config["env.max_episode_steps"], 120)
        self.assertEqual(run.config["env.id"], "MountainCar-v0")
        self.assertEqual(run.config["spsa.l"], 1e-3)
        self.assertEqual(run.config_text["run.iterations"], "10")
        self.assertIsInstance(run.config["spsa.c"], float)
        self.assertEqual(run.provenance["ranks"], 1)
        self.assertIn("spsarl_git_commit", run.provenance)
        self.assertEqual(run.status, "completed")
        self.assertEqual(run.seed, 3)
        self.assertEqual(run.sessions[0]["ranks"], 1)

    def test_to_pandas(self):
        try:
            import pandas  # noqa: F401
        except ImportError:
            self.skipTest("pandas is not installed")
        frame = spsarl.load_run(self.log).to_pandas()
        self.assertEqual(len(frame), 10)
        np.testing.assert_array_equal(frame["eval_return"].to_numpy(), spsarl.load_run(self.log).eval_return)
        self.assertEqual(list(frame["iteration"]), list(range(10)))

    def test_missing_and_bad_files(self):
        with self.assertRaises(FileNotFoundError):
            spsarl.load_run(self.path("absent.h5"))
        with self.assertRaises(IsADirectoryError):
            spsarl.load_run(self.tmp)
        garbage = self.path("garbage.h5")
        with open(garbage, "wb") as f:
            f.write(b"not hdf5 at all" * 100)
        with self.assertRaises(spsarl.LogError) as e:
            spsarl.load_run(garbage)
        self.assertIn(garbage, str(e.exception))
        truncated = self.path("truncated.h5")
        with open(self.log, "rb") as src, open(truncated, "wb") as dst:
            dst.write(src.read()[:3000])
        with self.assertRaises(spsarl.LogError):
            spsarl.load_run(truncated)
        other = self.path("other.h5")
        with h5py.File(other, "w") as f:
            f.create_dataset("x", data=[1, 2])
        with self.assertRaisesRegex(spsarl.LogError, "not an spsarl run log"):
            spsarl.load_run(other)


class LoadRunsTest(TempDirTest):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.sweep = os.path.join(cls.tmp, "sweep")
        spsarl_cli("sweep", "--config", config("mc_greedy.toml"), "--seeds", "0-2", "--out-dir", cls.sweep, "--quiet")

    def test_directory_and_manifest(self):
        runs = spsarl.load_runs(self.sweep)
        self.assertEqual(sorted(r.seed for r in runs), [0, 1, 2])
        by_manifest = spsarl.load_runs(os.path.join(self.sweep, "manifest.json"))
        self.assertEqual([r.seed for r in by_manifest], [0, 1, 2])  # plan order
        self.assertEqual(by_manifest[0].manifest_entry["status"], "completed")
        try:
            import pandas  # noqa: F401
        except ImportError:
            return
        frame = runs.to_pandas()
        self.assertEqual(len(frame), 30)
        self.assertEqual(sorted(set(frame["run"])), sorted(r.name for r in runs))

    def test_evaluation_files_are_not_runs(self):
        d = self.path("with_eval")
        shutil.copytree(self.sweep, d)
        log = sorted(p for p in os.listdir(d) if p.endswith(".h5"))[0]
        spsarl_cli("evaluate", "--log", os.path.join(d, log), "--episodes", "2", "--seed", "1",
                   "--out", os.path.join(d, "eval.h5"))
        self.assertEqual(len(spsarl.load_runs(d)), 3)

    def test_bad_log_in_directory(self):
        d = self.path("bad")
        shutil.copytree(self.sweep, d)
        with open(os.path.join(d, "zz-broken.h5"), "wb") as f:
            f.write(b"\x89HDF\r\n\x1a\n" + b"\0" * 100)
        with self.assertRaisesRegex(spsarl.LogError, "zz-broken.h5"):
            spsarl.load_runs(d)
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            runs = spsarl.load_runs(d, strict=False)
        self.assertEqual(len(runs), 3)
        self.assertTrue(any("zz-broken.h5" in str(x.message) for x in w))

    def test_manifest_problems(self):
        d = self.path("manifest_missing_log")
        shutil.copytree(self.sweep, d)
        os.remove(os.path.join(d, sorted(p for p in os.listdir(d) if p.endswith(".h5"))[0]))
        with self.assertRaisesRegex(spsarl.LogError, "missing"):
            spsarl.load_runs(os.path.join(d, "manifest.json"))
        bad = self.path("bad.json")
        with open(bad, "w") as f:
            f.write("{not json")
        with self.assertRaisesRegex(spsarl.LogError, "manifest"):
            spsarl.load_runs(bad)
        with self.assertRaises(FileNotFoundError):
            spsarl.load_runs(self.path("nowhere"))
        empty = self.path("empty")
        os.mkdir(empty)
        with self.assertRaises(spsarl.LogError):
            spsarl.load_runs(empty)


if __name__ == "__main__":
    unittest.main()
