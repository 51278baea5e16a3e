#!/usr/bin/python3
"""Compare two spsarl run logs bit for bit: every iteration field except wall_time, θ_initial,
θ_final and the status. Exit 0 when identical, 1 with the first differences otherwise."""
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
    if a.attrs["status"] != b.attrs["status"]:
        problems.append(f"status: {a.attrs['status']} vs {b.attrs['status']}")
    if problems:
        print(f"{a_path} and {b_path} differ:")
        for p in problems:
            print("  " + p)
        return 1
    print(f"identical: {a_path} {b_path} ({len(a['iterations']['iteration'])} iterations)")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: compare_logs.py A.h5 B.h5")
    sys.exit(main(sys.argv[1], sys.argv[2]))
