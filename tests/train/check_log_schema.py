#!/usr/bin/python3
"""End to end: the log that `spsarl train` wrote has every part of schema v2
(experiments/analysis/LOG_SCHEMA.md), one row per iteration, a finite θ_final and status
"completed": provenance attributes of the right types, int64 counts, `units` and `description`
on every dataset, and (with RANKS, a log written under MPI) the MPI extras' dtypes.
usage: check_log_schema.py LOG.h5 ITERATIONS [RANKS]"""
import re
import sys

import h5py
import numpy as np

path, iterations = sys.argv[1], int(sys.argv[2])
ranks = int(sys.argv[3]) if len(sys.argv) > 3 else None
f = h5py.File(path, "r")
assert f.attrs["spsarl_schema_version"] == 2, "schema version"
assert f.attrs["spsarl_schema_version"].dtype == np.int64
runs = list(f["runs"])
assert len(runs) == 1, runs
r = f["runs"][runs[0]]
for a in ("name", "config_toml", "config_hash", "spsarl_version", "method", "variant", "seed", "status"):
    assert a in r.attrs, f"missing attribute {a}"
assert r.attrs["status"] == "completed", r.attrs["status"]
# Provenance of the creating session (sessions/ has one entry per session).
for a in ("config_resolved_toml", "spsarl_git_commit", "spsarl_git_describe", "build_type", "compiler",
          "command_line", "host", "start_time_utc"):
    assert isinstance(r.attrs.get(a), str) and r.attrs[a], f"{a}: {r.attrs.get(a)!r}"
assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", r.attrs["start_time_utc"]), r.attrs["start_time_utc"]
assert re.fullmatch(r"[0-9a-f]{40}|unknown", r.attrs["spsarl_git_commit"]), r.attrs["spsarl_git_commit"]
assert " train " in r.attrs["command_line"] and "--out" in r.attrs["command_line"], r.attrs["command_line"]
assert r.attrs["ranks"].dtype == np.int64 and r.attrs["ranks"] == (ranks or 1), r.attrs["ranks"]
assert r.attrs["seed"].dtype == np.uint64 and r.attrs["status_iteration"].dtype == np.int64
s = r["sessions"]
assert list(s["first_iteration"][()]) == [0] and s["ranks"].dtype == np.int64
assert s["host"][0].decode() == r.attrs["host"]
# Every dataset says what it holds.
undescribed = []
def visit(name, obj):
    if isinstance(obj, h5py.Dataset) and not (isinstance(obj.attrs.get("units"), str) and obj.attrs.get("description")):
        undescribed.append(name)
r.visititems(visit)
assert not undescribed, f"datasets without units/description: {undescribed}"
# Integers are integers: no count is stored as a float.
if ranks is not None:
    for a in ("mpi_ranks", "wire_iterations", "load_makespan_static_steps", "load_makespan_dynamic_estimate_steps"):
        assert r.attrs[a].dtype == np.int64, f"{a}: {r.attrs[a].dtype}"
    assert r.attrs["mpi_ranks"] == ranks
    for d in ("wire_bytes_sent_per_rank", "wire_bytes_received_per_rank"):
        assert r[d].dtype == np.int64 and r[d].shape == (ranks,), f"{d}: {r[d].dtype} {r[d].shape}"
    for a in ("wire_root_bytes_per_iteration", "load_imbalance_static", "load_makespan_ideal_steps"):
        assert r.attrs[a].dtype == np.float64, a
else:
    assert "mpi_ranks" not in r.attrs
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
# theta_best: the θ_{k+1} of the first highest eval_return, with its row and the rows considered.
b, ret = r["theta_best"], r["iterations"]["eval_return"][:]
assert b.shape == (n,) and b.dtype == np.float64 and np.all(np.isfinite(b[:])), b
k = int(np.nanargmax(ret))
assert b.attrs["best_iteration"] == k and b.attrs["best_iteration"].dtype == np.int64, b.attrs["best_iteration"]
assert b.attrs["best_eval_return"] == ret[k] and b.attrs["best_eval_return"].dtype == np.float64
assert b.attrs["first_iteration"] == 0 and b.attrs["next_iteration"] == iterations, dict(b.attrs)
print(f"{path}: schema v2 ok, {iterations} rows, {n} parameters")
