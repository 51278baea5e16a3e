#!/usr/bin/python3
"""End to end: the log that `spsarl train` wrote has every part of schema v1 (README.md,
"Run log"), one row per iteration, a finite θ_final and status "completed".
usage: check_log_schema.py LOG.h5 ITERATIONS"""
import sys

import h5py
import numpy as np

path, iterations = sys.argv[1], int(sys.argv[2])
f = h5py.File(path, "r")
assert f.attrs["spsarl_schema_version"] == 1, "schema version"
runs = list(f["runs"])
assert len(runs) == 1, runs
r = f["runs"][runs[0]]
for a in ("name", "config_toml", "config_hash", "spsarl_version", "method", "variant", "seed", "status"):
    assert a in r.attrs, f"missing attribute {a}"
assert r.attrs["status"] == "completed", r.attrs["status"]
assert "[spsa]" in r.attrs["config_toml"]
assert r["config"].attrs["env.id"] == "CartPole-v1"
fields = {"iteration": np.int64, "l_k": np.float64, "c_k": np.float64, "f_plus": np.float64,
          "f_minus": np.float64, "eval_return": np.float64, "eval_steps": np.int64,
          "episode_steps": np.int64, "wall_time": np.float64, "active_block": np.int32,
          "gradient_norm": np.float64}
for name, dtype in fields.items():
    d = r["iterations"][name]
    assert d.dtype == dtype, f"{name}: {d.dtype}"
    assert d.shape == (iterations,), f"{name}: {d.shape}"
    assert d.maxshape == (None,), f"{name} is not extendible"
assert list(r["iterations"]["iteration"][:]) == list(range(iterations))
assert np.all(np.diff(r["iterations"]["wall_time"][:]) >= 0)
names = [n.decode() if isinstance(n, bytes) else n for n in r["theta_layout"]["names"][:]]
assert names == ["W_s", "W_h", "W_a"], names
n = int(sum(r["theta_layout"]["rows"][:] * r["theta_layout"]["cols"][:]))
assert r["theta_initial"].shape == (n,) and r["theta_final"].shape == (n,)
assert np.all(np.isfinite(r["theta_final"][:]))
assert not np.array_equal(r["theta_initial"][:], r["theta_final"][:]), "θ did not change"
print(f"{path}: schema v1 ok, {iterations} rows, {n} parameters")
