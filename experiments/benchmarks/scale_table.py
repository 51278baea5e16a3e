#!/usr/bin/python3
"""scale.sh's table: one row per (n, kind) from scale.jsonl, and per column the growth
exponent b of a least-squares fit t ~ a * n^b over n >= 200 (n = 40 is all fixed costs)."""
import json
import math
import sys

COLUMNS = [  # (key, header, scale, unit format)
    ("init_s", "init", 1e3, "{:.1f} ms"),
    ("init_cpu_s", "init CPU", 1e3, "{:.1f} ms"),
    ("esn_step_s", "ESN step", 1e6, "{:.2f} µs"),
    ("rollout_s", "rollouts / it", 1e3, "{:.1f} ms"),
    ("delta_s", "δ + θ± / it", 1e3, "{:.2f} ms"),
    ("update_s", "update / it", 1e3, "{:.2f} ms"),
    ("log_s", "log row / it", 1e3, "{:.2f} ms"),
    ("hash_s", "θ hash", 1e3, "{:.2f} ms"),
    ("peak_rss_bytes", "peak RSS", 2**-20, "{:.0f} MiB"),
    ("estimate_bytes", "estimate", 2**-20, "{:.0f} MiB"),
    ("checkpoint_bytes", "checkpoint", 2**-20, "{:.1f} MiB"),
    ("checkpoint_s", "ckpt write", 1e3, "{:.0f} ms"),
    ("checkpoint_load_s", "ckpt read", 1e3, "{:.0f} ms"),
    ("wire_root_bytes_per_iteration", "wire B / it", 1, "{:.0f}"),
]


def slope(rows, key):
    pts = [(math.log(r["n"]), math.log(r[key])) for r in rows if r["n"] >= 200 and r[key] > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx


def main(path):
    rows = [json.loads(line) for line in open(path) if line.strip()]
    print("| n | kind | dim θ | kernel | " + " | ".join(c[1] for c in COLUMNS) + " |")
    print("|---:|---|---:|---|" + "---:|" * len(COLUMNS))
    for r in rows:
        cells = [c[3].format(r[c[0]] * c[2]) for c in COLUMNS]
        kernel = "sparse" if r["sparse_kernel"] else "dense"
        print(f"| {r['n']} | {r['kind']} | {r['dim']:,} | {kernel} | " + " | ".join(cells) + " |")
    for kind in ("dense", "sparse"):
        sub = [r for r in rows if r["kind"] == kind]
        exps = [slope(sub, c[0]) for c in COLUMNS]
        print(f"| exponent b | {kind} | {slope(sub, 'dim'):.2f} | | " + " | ".join(f"{e:.2f}" for e in exps) + " |")
    wires = {r["wire_root_bytes_per_iteration"] for r in rows}
    print()
    print(f"Wire bytes per iteration over all rows: {sorted(wires)} ({'flat in n' if len(wires) == 1 else 'NOT flat'}).")


if __name__ == "__main__":
    main(sys.argv[1])
