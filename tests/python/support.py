"""What the Python package's tests share: the spsarl binary, the source tree, scratch directories
and small runs (tests/python/tests.cmake sets the environment)."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

SPSARL = os.environ.get("SPSARL_BINARY", "")
SOURCE = os.environ.get("SPSARL_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(__file__))))
MPIEXEC = os.environ.get("SPSARL_MPIEXEC", "mpiexec")
CONFIGS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "configs")
HERE = os.path.dirname(os.path.abspath(__file__))


def config(name):
    return os.path.join(CONFIGS, name)


def run(cmd, check=True, **kw):
    """Runs a command; on failure the test fails with its output."""
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if check and p.returncode != 0:
        raise AssertionError(f"{' '.join(map(str, cmd))} exited {p.returncode}\n{p.stdout}\n{p.stderr}")
    return p


def spsarl(*args, check=True):
    if not SPSARL:
        raise unittest.SkipTest("SPSARL_BINARY is not set")
    return run([SPSARL, *map(str, args)], check=check)


class TempDirTest(unittest.TestCase):
    """A scratch directory per test class, removed afterwards."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix=f"spsarl-{cls.__name__}-")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def path(self, *parts):
        return os.path.join(self.tmp, *parts)


def python():
    return sys.executable
