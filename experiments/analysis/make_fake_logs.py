#!/usr/bin/python3
"""Write synthetic spsarl run logs in exactly the v1 schema of include/spsarl/runlog/run_log.hpp (v2 readers still read it).

For developing and testing the analysis scripts before (or without) real trainer output. The
curves are made up: a saturating learning curve per method plus noise, with a few failed seeds.

    /usr/bin/python3 experiments/analysis/make_fake_logs.py --out /tmp/fake_logs --seeds 10

`write_log` is also used by tests/analysis/test_analysis.py to write logs with known values.
"""
from __future__ import annotations

import argparse
import itertools
import json
import math
import os
import sys
import zlib

import numpy as np
import h5py

# Per task: env id, head, n_in (after the velocity filter), n_out, iterations, return range.
TASK_SPECS = {
    "acrobot_deterministic": dict(env="Acrobot-v1", head="greedy", n_in=4, n_out=3, iters=1000,
                                  start=-2000.0, end=-105.0, steps=2000, ic=0.7, rc=0.7, os=0.1),
    "mountaincar_deterministic": dict(env="MountainCar-v0", head="greedy", n_in=1, n_out=3,
                                      iters=1000, start=-200.0, end=-122.0, steps=None,
                                      ic=0.3, rc=0.3, os=0.1),
    "acrobot_stochastic": dict(env="Acrobot-v1", head="softmax", n_in=4, n_out=3, iters=1000,
                               start=-2000.0, end=-122.0, steps=2000, ic=0.3, rc=0.7, os=1e-5),
    "mountaincar_continuous": dict(env="MountainCarContinuous-v0", head="gaussian", n_in=1,
                                   n_out=2, iters=200, start=-30.0, end=85.0, steps=None,
                                   ic=0.7, rc=0.7, os=1e-2),
}

_STR = h5py.string_dtype("utf-8")


def resolved_config(task: str, method_kind: str, variant: str, seed: int, iterations: int,
                    n_h: int = 40, leaking_rate: float = 0.3, extra: dict | None = None) -> dict:
    spec = TASK_SPECS.get(task, TASK_SPECS["mountaincar_continuous"])
    cfg = {
        "run.name": task,
        "run.iterations": str(iterations),
        "run.seed": str(seed),
        "run.method": method_kind,
        "run.flush_every": "10",
        "run.checkpoint_every": "0",
        "run.hash_check_every": "0",
        "env.id": spec["env"],
        "env.max_episode_steps": str(spec["steps"]) if spec["steps"] else "default",
        "env.observation": "positions",
        "policy.head": spec["head"],
        "policy.reservoir_size": str(n_h),
        "policy.input_connectivity": repr(spec["ic"]),
        "policy.reservoir_connectivity": repr(spec["rc"]),
        "policy.spectral_radius": "1",
        "policy.leaking_rate": repr(leaking_rate),
        "policy.output_scaling": repr(spec["os"]),
        "spsa.variant": variant,
        "spsa.l": "0.001",
        "spsa.c": "0.1",
        "spsa.L": "10",
        "spsa.alpha": "0.602",
        "spsa.gamma": "0.101",
        "spsa.directions": "1",
        "spsa.episodes_per_evaluation": "1",
        "spsa.common_random_numbers": "false",
        "spsa.keep_sparsity": "false",
        "spsa.schedule": "paper",
        "spsa.evaluation_episodes": "1",
    }
    if extra:
        cfg.update(extra)
    return dict(sorted(cfg.items()))


def esn_layout(n_in: int, n_h: int, n_out: int) -> list:
    """[(name, offset, rows, cols)] in theta order W_s, W_h, W_a."""
    out, off = [], 0
    for name, r, c in (("W_s", n_h, n_in), ("W_h", n_h, n_h), ("W_a", n_out, n_h)):
        out.append((name, off, r, c))
        off += r * c
    return out


def pack_theta(w_s: np.ndarray, w_h: np.ndarray, w_a: np.ndarray) -> np.ndarray:
    """Stacks the blocks column-major, as the trainer does."""
    return np.concatenate([np.asarray(m, dtype=np.float64).ravel(order="F") for m in (w_s, w_h, w_a)])


def write_log(path: str, task: str, eval_return, *, method_kind: str = "spsa", variant: str = "all",
              seed: int = 0, status: str = "completed", config: dict | None = None,
              layout: list | None = None, theta_initial=None, theta_final=None,
              n_h: int | None = None, rng: np.random.Generator | None = None,
              episode_steps=None, wall_time=None, theta_best=None, tag: str = "",
              env_return_range=None) -> str:
    """Writes one run log. eval_return: one value per iteration. The layout defaults to the
    task's ESN shape; theta_initial/theta_final default to random values of that size;
    episode_steps (per iteration) and wall_time (cumulative seconds) to made-up values.
    theta_best (a θ) is written as theta_best with the attributes of eval_return's argmax.
    tag: a grid tag, put in the run name before the seed as `spsarl sweep --grid` does.
    env_return_range (lo, hi): the env_return_min/max run attributes of a declaring env."""
    rng = rng or np.random.default_rng(seed)
    spec = TASK_SPECS.get(task, TASK_SPECS["mountaincar_continuous"])
    eval_return = np.asarray(eval_return, dtype=np.float64)
    n = eval_return.shape[0]
    if layout is None:
        layout = esn_layout(spec["n_in"], n_h or 40, spec["n_out"])
    n_h = layout[1][2]
    if config is None:
        config = resolved_config(task, method_kind, variant, seed, n, n_h=n_h)
    size = sum(r * c for _, _, r, c in layout)
    if theta_initial is None:
        theta_initial = rng.uniform(-0.5, 0.5, size)
    if theta_final is None:
        theta_final = rng.uniform(-0.5, 0.5, size)
    # spsarl's run name: <run.name>-<variant>-seed<k>, or <run.name>-<method>-seed<k> for a baseline.
    kind = variant if method_kind == "spsa" else method_kind
    name = f"{config.get('run.name', task)}-{kind}-{tag + '-' if tag else ''}seed{seed}"
    toml = f'[run]\nname = "{task}"\nseed = {seed}\n'
    with h5py.File(path, "w", libver="earliest") as f:
        f.attrs.create("spsarl_schema_version", np.int64(1))
        f.attrs.create("spsarl_version", "0.0.0-fake", dtype=_STR)
        g = f.create_group("runs").create_group(name)
        for k, v in (("name", name), ("config_toml", toml), ("config_hash", "%016x" % (seed + 1)),
                     ("spsarl_version", "0.0.0-fake"), ("method", method_kind),
                     ("variant", variant)):
            g.attrs.create(k, v, dtype=_STR)
        g.attrs.create("seed", np.uint64(seed))
        if env_return_range is not None:
            g.attrs.create("env_return_min", np.float64(env_return_range[0]))
            g.attrs.create("env_return_max", np.float64(env_return_range[1]))
        g.attrs.create("status", status, dtype=_STR)
        g.attrs.create("status_message", "", dtype=_STR)
        g.attrs.create("status_iteration", np.int64(n - 1 if status != "running" else -1))
        c = g.create_group("config", track_order=True)
        for k, v in config.items():
            c.attrs.create(k, v, dtype=_STR)
        lg = g.create_group("theta_layout")
        lg.create_dataset("names", data=[b[0] for b in layout], dtype=_STR)
        lg.create_dataset("offsets", data=np.array([b[1] for b in layout], dtype="<i8"))
        lg.create_dataset("rows", data=np.array([b[2] for b in layout], dtype="<i8"))
        lg.create_dataset("cols", data=np.array([b[3] for b in layout], dtype="<i8"))
        g.create_dataset("theta_initial", data=np.asarray(theta_initial, dtype="<f8"))
        if theta_final is not False:
            g.create_dataset("theta_final", data=np.asarray(theta_final, dtype="<f8"))
        if theta_best is not None:
            finite = not np.all(np.isnan(eval_return))
            best = int(np.nanargmax(eval_return)) if finite else -1
            d = g.create_dataset("theta_best", data=np.asarray(theta_best if finite else [], dtype="<f8"))
            d.attrs["best_iteration"] = np.int64(best)
            d.attrs["best_eval_return"] = np.float64(eval_return[best] if finite else np.nan)
            d.attrs["first_iteration"] = np.int64(0)
            d.attrs["next_iteration"] = np.int64(n)
        it = g.create_group("iterations")
        k = np.arange(n)
        steps = np.maximum(1, np.abs(eval_return)).astype(np.int64)
        fields = {
            "iteration": k.astype("<i8"),
            "l_k": (1e-3 / (10 + k + 1) ** 0.602).astype("<f8"),
            "c_k": (0.1 / (k + 1) ** 0.101).astype("<f8"),
            "f_plus": (eval_return + rng.normal(0, 1, n)).astype("<f8"),
            "f_minus": (eval_return + rng.normal(0, 1, n)).astype("<f8"),
            "eval_return": eval_return.astype("<f8"),
            "eval_steps": steps.astype("<i8"),
            "episode_steps": np.asarray(3 * steps if episode_steps is None else episode_steps).astype("<i8"),
            "wall_time": np.asarray(0.01 * (k + 1) if wall_time is None else wall_time).astype("<f8"),
            "active_block": np.full(n, -1 if variant != "alternating" else 0, dtype="<i4"),
            "gradient_norm": np.abs(rng.normal(1, 0.1, n)).astype("<f8"),
        }
        if variant == "alternating":
            fields["active_block"] = (k % 3).astype("<i4")
        for fname, data in fields.items():
            it.create_dataset(fname, data=data, maxshape=(None,), chunks=(256,))
    return path


def encode_grid_item(key: str, value: str) -> str:
    """One item of a grid tag, as spsarl encodes it (src/run/sweep_grid.cpp)."""
    out = []
    for b in f"{key}={value}".encode():
        ch = chr(b)
        if ch.isascii() and (ch.isalnum() or ch == "."):
            out.append(ch)
        else:
            out.append({"_": "__", "=": "_e", "-": "_m", "+": "_p"}.get(ch, f"_x{b:02x}"))
    return "".join(out)


def write_grid_sweep(out: str, task: str, grid: dict, variants=("all",), seeds=(0, 1),
                     iterations: int = 30, manifest: bool = True, curve=None) -> list:
    """A sweep directory as `spsarl sweep --grid K=v1,v2 ...` writes it: one log per variant x
    grid point x seed named <run.name>-<variant>-<tag>-seed<k>.h5, the grid values in each
    config, and (manifest=True) manifest.json listing every log with its grid. grid is
    {key: [value text, ...]} in --grid order; curve(variant, point, seed) gives eval_return
    (default: a level that depends on the point). Returns the log paths in plan order."""
    os.makedirs(out, exist_ok=True)
    keys = list(grid)
    entries, paths = [], []
    for variant in variants:
        for values in itertools.product(*(grid[k] for k in keys)):
            point = dict(zip(keys, values))
            tag = "-".join(encode_grid_item(k, v) for k, v in point.items())
            for seed in seeds:
                level = -100.0 + 10.0 * (len(entries) // len(seeds))  # one level per variant and point
                y = curve(variant, point, seed) if curve else np.full(iterations, level)
                extra = {k: v for k, v in point.items()}
                config = resolved_config(task, "spsa", variant, seed, len(y), extra=extra)
                name = f"{config['run.name']}-{variant}-{tag}-seed{seed}"
                p = write_log(os.path.join(out, name + ".h5"), task, y, variant=variant, seed=seed,
                              config=config, tag=tag)
                entries.append({"index": len(entries), "name": name, "log": name + ".h5", "variant": variant,
                                "grid": dict(sorted(point.items())), "seed": seed, "status": "completed",
                                "config_hash": "%016x" % (seed + 1), "exit_code": 0, "message": ""})
                paths.append(p)
    if manifest:
        with open(os.path.join(out, "manifest.json"), "w") as f:
            json.dump({"format": "spsarl-sweep-manifest", "format_version": 1, "run_count": len(entries),
                       "runs": entries}, f, indent=1)
    return paths


_METHOD_QUALITY = {"all_spsa": 1.0, "alternating_spsa": 0.95, "output_spsa": 0.9,
                   "output_q": 0.8, "output_sarsa": 0.75, "actor_critic": 0.7}
_TASK_METHODS = {
    "acrobot_deterministic": ["all_spsa", "alternating_spsa", "output_spsa", "output_q", "output_sarsa"],
    "mountaincar_deterministic": ["all_spsa", "alternating_spsa", "output_spsa", "output_q", "output_sarsa"],
    "acrobot_stochastic": ["all_spsa", "alternating_spsa", "output_spsa", "actor_critic"],
    "mountaincar_continuous": ["all_spsa", "alternating_spsa", "output_spsa", "actor_critic"],
}


def fake_curve(task: str, method: str, seed: int, failed: bool) -> np.ndarray:
    spec = TASK_SPECS[task]
    rng = np.random.default_rng([zlib.crc32(f"{task}/{method}".encode()), seed])
    n = spec["iters"]
    k = np.arange(n)
    q = _METHOD_QUALITY[method]
    end = spec["end"] * q if spec["end"] > 0 else spec["end"] / q
    if failed:
        end = spec["start"]
    curve = spec["start"] + (end - spec["start"]) * (1 - np.exp(-k / (0.15 * n)))
    noise = 0.08 * abs(spec["end"] - spec["start"]) * rng.standard_normal(n)
    out = curve + noise
    if task.startswith("acrobot"):
        out = np.clip(np.round(out), -spec["steps"], -60)
    elif task == "mountaincar_deterministic":
        out = np.clip(np.round(out), -200, -85)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True, help="directory for the fake logs")
    ap.add_argument("--seeds", type=int, default=10)
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    count = 0
    for task, methods in _TASK_METHODS.items():
        for method in methods:
            kind = "spsa" if method.endswith("_spsa") else {"output_q": "q", "output_sarsa": "sarsa",
                                                            "actor_critic": "actor_critic"}[method]
            variant = method[:-5] if kind == "spsa" else ""
            for seed in range(args.seeds):
                failed = seed == 7 and task != "mountaincar_deterministic"
                ret = fake_curve(task, method, seed, failed)
                # The file stem is the run name, as `spsarl sweep` names its logs.
                p = os.path.join(args.out, f"{task}-{variant or kind}-seed{seed}.h5")
                write_log(p, task, ret, method_kind=kind, variant=variant, seed=seed)
                count += 1
    print(f"wrote {count} fake logs to {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
