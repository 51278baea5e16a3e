#!/usr/bin/python3
"""Compare two spsarl run logs bit for bit: every iteration field except wall_time, θ_initial,
θ_final, θ_best (values and attributes, when either log has it) and the status. Exit 0 when identical, 1 with the first differences otherwise.

With --full, everything else too: every group, dataset (dtype, shape, bytes) and attribute
(type and value) of both files, except what differs between two sessions of the same run by
nature: the values of iterations/wall_time, the run attributes command_line, host and
start_time_utc, and the same columns of sessions/. --ignore PATH (repeatable) leaves out more:
an attribute as GROUP@NAME (e.g. /runs/x@ranks, or @NAME in any group), a dataset or group by
its path relative to the run group (e.g. sessions/ranks, wire_bytes_sent_per_rank).
--ignore-mpi leaves out what a serial and an MPI log of one run differ in: the rank counts and
the MPI extras (wire_*, load_*, mpi_ranks).

usage: compare_logs.py [--full] [--ignore-mpi] [--ignore PATH]... A.h5 B.h5"""
import sys

import h5py
import numpy as np


def run_group(path):
    f = h5py.File(path, "r")
    runs = list(f["runs"])
    if len(runs) != 1:
        sys.exit(f"{path}: expected one run, found {runs}")
    return f, f["runs"][runs[0]]


def main(a_path, b_path):
    _, a = run_group(a_path)
    _, b = run_group(b_path)
    problems = []
    fields = sorted(set(a["iterations"]) | set(b["iterations"]))
    for field in fields:
        if field == "wall_time":
            continue
        if field not in a["iterations"] or field not in b["iterations"]:
            problems.append(f"iterations/{field}: missing in one log")
            continue
        x, y = a["iterations"][field][:], b["iterations"][field][:]
        if x.shape != y.shape:
            problems.append(f"iterations/{field}: {x.shape} rows vs {y.shape}")
        elif x.tobytes() != y.tobytes():
            i = int(np.argmax(x != y)) if np.any(x != y) else -1
            problems.append(f"iterations/{field}: first difference at row {i}: {x[i]!r} vs {y[i]!r}")
    for ds in ("theta_initial", "theta_final"):
        if ds not in a or ds not in b:
            problems.append(f"{ds}: missing in one log")
        elif a[ds][:].tobytes() != b[ds][:].tobytes():
            problems.append(f"{ds}: differs (max |diff| {np.max(np.abs(a[ds][:] - b[ds][:]))})")
    # Observation normalisation's filters: θ_final's, and θ_best's own.
    for ds in ("observation_stats", "theta_best_observation_stats"):
        if ds in a or ds in b:
            if ds not in a or ds not in b:
                problems.append(f"{ds}: missing in one log")
            elif a[ds][:].tobytes() != b[ds][:].tobytes():
                problems.append(f"{ds}: values differ")
    if "theta_best" in a or "theta_best" in b:
        if "theta_best" not in a or "theta_best" not in b:
            problems.append("theta_best: missing in one log")
        else:
            x, y = a["theta_best"], b["theta_best"]
            if x[()].tobytes() != y[()].tobytes():
                problems.append("theta_best: values differ")
            for key in ("best_iteration", "best_eval_return", "first_iteration", "next_iteration"):
                if np.asarray(x.attrs.get(key)).tobytes() != np.asarray(y.attrs.get(key)).tobytes():
                    problems.append(f"theta_best@{key}: {x.attrs.get(key)!r} vs {y.attrs.get(key)!r}")
    if a.attrs["status"] != b.attrs["status"]:
        problems.append(f"status: {a.attrs['status']} vs {b.attrs['status']}")
    if problems:
        print(f"{a_path} and {b_path} differ:")
        for p in problems:
            print("  " + p)
        return 1
    n = len(a["iterations"]["iteration"])
    print(f"identical: {a_path} {b_path} ({n} iteration{'' if n == 1 else 's'})")
    return 0


# What only a log written under MPI has, or has other values of (--ignore-mpi).
MPI_ITEMS = ("@ranks", "sessions/ranks", "@mpi_ranks", "@wire_iterations", "@wire_root_bytes_per_iteration",
             "@load_imbalance_static", "@load_imbalance_dynamic_estimate", "@load_makespan_static_steps",
             "@load_makespan_ideal_steps", "@load_makespan_dynamic_estimate_steps",
             "@load_imbalance_measured", "@load_makespan_measured_steps",
             "wire_bytes_sent_per_rank", "wire_bytes_received_per_rank")

# Differ between any two sessions of one run: when, where and by which command it ran.
SESSION_ATTRIBUTES = ("command_line", "host", "start_time_utc")


def _same_value(x, y):
    if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
        x, y = np.asarray(x), np.asarray(y)
        return x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes()
    return type(x) is type(y) and (x == y or (x != x and y != y)) and getattr(x, "dtype", None) == getattr(y, "dtype", None)


def full_differences(a_path, b_path, ignore):
    fa, ra = run_group(a_path)
    fb, rb = run_group(b_path)
    if ra.name != rb.name:
        return [f"run groups differ: {ra.name} vs {rb.name}"]
    problems = []

    def ignored_attr(obj, key):
        if f"@{key}" in ignore or f"{obj.name}@{key}" in ignore:
            return True
        return obj.name == ra.name and key in SESSION_ATTRIBUTES

    def ignored_object(rel):
        return rel in ignore or (rel.startswith("sessions/") and rel[len("sessions/"):] in SESSION_ATTRIBUTES)

    def compare_attrs(x, y):
        for key in sorted(set(x.attrs) | set(y.attrs)):
            if ignored_attr(x, key):
                continue
            if key not in x.attrs or key not in y.attrs:
                problems.append(f"{x.name}@{key}: only in {'A' if key in x.attrs else 'B'}")
                continue
            vx, vy = x.attrs[key], y.attrs[key]
            tx, ty = x.attrs.get_id(key).dtype, y.attrs.get_id(key).dtype
            if tx != ty:
                problems.append(f"{x.name}@{key}: type {tx} vs {ty}")
            elif not _same_value(vx, vy):
                problems.append(f"{x.name}@{key}: {vx!r} vs {vy!r}")

    def walk(x, y):
        compare_attrs(x, y)
        if not isinstance(x, h5py.Group):
            return
        for key in sorted(set(x) | set(y)):
            absolute = x.name.rstrip("/") + "/" + key
            rel = absolute[len(ra.name) + 1:] if absolute.startswith(ra.name + "/") else absolute
            if ignored_object(rel):
                continue
            if key not in x or key not in y:
                problems.append(f"{x.name}/{key}: only in {'A' if key in x else 'B'}")
                continue
            cx, cy = x[key], y[key]
            if isinstance(cx, h5py.Dataset) != isinstance(cy, h5py.Dataset):
                problems.append(f"{cx.name}: a dataset in one log, a group in the other")
                continue
            if isinstance(cx, h5py.Dataset):
                if cx.dtype != cy.dtype or cx.shape != cy.shape:
                    problems.append(f"{cx.name}: {cx.dtype} {cx.shape} vs {cy.dtype} {cy.shape}")
                elif rel != "iterations/wall_time" and cx[()].tobytes() != cy[()].tobytes() \
                        and not (cx.dtype.kind == "O" and list(cx[()]) == list(cy[()])):
                    problems.append(f"{cx.name}: values differ")
            walk(cx, cy)

    walk(fa, fb)
    return problems


def main_full(a_path, b_path, ignore):
    problems = full_differences(a_path, b_path, set(ignore))
    if problems:
        print(f"{a_path} and {b_path} differ (--full):")
        for p in problems:
            print("  " + p)
        return 1
    print(f"identical (--full, except wall_time and session provenance): {a_path} {b_path}")
    return 0


if __name__ == "__main__":
    args = sys.argv[1:]
    full = "--full" in args
    ignore = list(MPI_ITEMS) if "--ignore-mpi" in args else []
    args = [x for x in args if x not in ("--full", "--ignore-mpi")]
    while "--ignore" in args:
        i = args.index("--ignore")
        if i + 1 >= len(args):
            sys.exit("--ignore needs a PATH")
        ignore.append(args[i + 1])
        del args[i:i + 2]
    if len(args) != 2:
        sys.exit("usage: compare_logs.py [--full] [--ignore-mpi] [--ignore PATH]... A.h5 B.h5")
    sys.exit(main_full(args[0], args[1], ignore) if full else main(args[0], args[1]))
