#!/usr/bin/env bash
# Parallel efficiency against what this machine can give. In one script, medians of REPS:
#   T1    one serial `spsarl train` (Acrobot det., N = 16, 1000 iterations)
#   Tind  P = 2 independent serial runs side by side (the machine's throughput for 2 processes)
#   Tmpi  `mpirun -np 2 spsarl train` of the same run (static split, run.mpi_schedule = "static")
#   Tdyn  the same under the dynamic schedule (run.mpi_schedule = "dynamic": a free rank takes
#         the next episode from a shared counter); Tmpi and Tdyn run back to back, in alternating
#         order from one repetition to the next, so neither always follows the serial runs
#   Tup   `mpirun -np 2 true` (mpirun start-up and tear-down alone)
#   Tyield `mpirun -np 2 --mca mpi_yield_when_idle 1 spsarl train`: a rank waiting in a
#         collective yields its core instead of spinning, which matters when ranks share cores
#         with other work
# The runs of a repetition follow each other, repetition after repetition, so a change of
# the machine's load hits every measure alike,
# and reports the MPI speed-up end to end (T1/Tmpi) and without start-up (T1/(Tmpi-Tup)), each
# as a fraction of the independent-process speed-up 2*T1/Tind, the same fraction for Tdyn, the
# ratio Tdyn/Tmpi within each repetition, plus the load imbalance (environment steps) of the
# static split, a first-free-rank estimate and the dynamic run's measured one, from the MPI logs.
# Writes OUT (JSON) and prints a Markdown table.
# usage: experiments/benchmarks/parallel_efficiency.sh [--build DIR] [--reps N] [--iterations K] [--out FILE]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=build/release reps=3 iterations=1000 out=experiments/results/scale/parallel_efficiency.json
source experiments/lib/script.sh
parse_options parallel_efficiency build reps iterations out -- "$@"
positive --reps "$reps"
positive --iterations "$iterations"
need_binary "$build/spsarl"
allow_mpi_as_root
mkdir -p "$(dirname "$out")"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
spsarl=$build/spsarl
args=(train --config experiments/configs/acrobot_deterministic.toml --set spsa.directions=16
      --set run.iterations=$iterations --quiet)
ms() { echo $(( ($(date +%s%N) - $1) / 1000000 )); }
t1=() tind=() tmpi=() tup=() tyield=() tdyn=()
static_run() {
  t0=$(date +%s%N)
  mpirun --oversubscribe -np 2 "$spsarl" "${args[@]}" --set run.mpi_schedule=static --out "$work/mpi.h5"
  tmpi+=("$(ms $t0)")
}
dynamic_run() {
  t0=$(date +%s%N)
  mpirun --oversubscribe -np 2 "$spsarl" "${args[@]}" --set run.mpi_schedule=dynamic --out "$work/dyn.h5"
  tdyn+=("$(ms $t0)")
}
for rep in $(seq "$reps"); do
  rm -rf "$work"/*.h5*
  t0=$(date +%s%N); mpirun --oversubscribe -np 2 true; tup+=("$(ms $t0)")
  t0=$(date +%s%N); "$spsarl" "${args[@]}" --out "$work/serial.h5"; t1+=("$(ms $t0)")
  t0=$(date +%s%N)
  "$spsarl" "${args[@]}" --out "$work/ind0.h5" & a=$!
  "$spsarl" "${args[@]}" --out "$work/ind1.h5" & b=$!
  wait $a $b; tind+=("$(ms $t0)")
  if [ $((rep % 2)) -eq 1 ]; then static_run; dynamic_run; else dynamic_run; static_run; fi
  t0=$(date +%s%N)
  mpirun --oversubscribe --mca mpi_yield_when_idle 1 -np 2 "$spsarl" "${args[@]}" --set run.mpi_schedule=static \
    --out "$work/yield.h5"
  tyield+=("$(ms $t0)")
done
/usr/bin/python3 - "$out" "$work/mpi.h5" "$work/dyn.h5" "${t1[*]}" "${tind[*]}" "${tmpi[*]}" "${tup[*]}" \
  "${tyield[*]}" "${tdyn[*]}" <<'PY'
import json, statistics, sys, h5py
out, log, dyn_log = sys.argv[1:4]
t1, tind, tmpi, tup, tyield, tdyn = ([float(x) / 1000 for x in a.split()] for a in sys.argv[4:10])
m = statistics.median
def run_of(path):
    runs = h5py.File(path, "r")["runs"]
    return runs[list(runs)[0]]
run, dyn = run_of(log), run_of(dyn_log)
r = {"T1_s": m(t1), "Tind_s": m(tind), "Tmpi_s": m(tmpi), "Tup_s": m(tup),
     "Tyield_s": m(tyield), "Tdyn_s": m(tdyn),
     "raw": {"T1": t1, "Tind": tind, "Tmpi": tmpi, "Tup": tup, "Tyield": tyield, "Tdyn": tdyn},
     "load_imbalance_static": float(run.attrs["load_imbalance_static"]),
     "load_imbalance_dynamic_estimate": float(run.attrs["load_imbalance_dynamic_estimate"]),
     "load_imbalance_measured_static_run": float(run.attrs["load_imbalance_measured"]),
     "load_imbalance_measured_dynamic_run": float(dyn.attrs["load_imbalance_measured"]),
     "wire_root_bytes_per_iteration": float(run.attrs["wire_root_bytes_per_iteration"]),
     "wire_root_bytes_per_iteration_dynamic": float(dyn.attrs["wire_root_bytes_per_iteration"])}
r["speedup_independent"] = 2 * r["T1_s"] / r["Tind_s"]
r["speedup_mpi_end_to_end"] = r["T1_s"] / r["Tmpi_s"]
r["speedup_mpi_without_startup"] = (r["T1_s"] - r["Tup_s"]) / (r["Tmpi_s"] - r["Tup_s"])
r["fraction_end_to_end"] = r["speedup_mpi_end_to_end"] / r["speedup_independent"]
r["fraction_without_startup"] = r["speedup_mpi_without_startup"] / r["speedup_independent"]
r["fraction_yield_end_to_end"] = r["T1_s"] / r["Tyield_s"] / r["speedup_independent"]
# Per repetition (the runs of one repetition saw the same load): MPI / independent throughput.
r["fraction_per_rep"] = [b / (2 * c) for b, c in zip(tind, tmpi)]  # (T1/Tmpi) / (2 T1/Tind)
r["fraction_dynamic_end_to_end"] = r["T1_s"] / r["Tdyn_s"] / r["speedup_independent"]
r["fraction_dynamic_without_startup"] = ((r["T1_s"] - r["Tup_s"]) / (r["Tdyn_s"] - r["Tup_s"])
                                         / r["speedup_independent"])
r["fraction_dynamic_per_rep"] = [b / (2 * c) for b, c in zip(tind, tdyn)]
r["dynamic_over_static_per_rep"] = [d / s for d, s in zip(tdyn, tmpi)]
r["dynamic_over_static_median"] = m(r["dynamic_over_static_per_rep"])
json.dump(r, open(out, "w"), indent=1)
print("| measure | median |\n|---|---:|")
print(f"| T1, one serial run | {r['T1_s']:.2f} s |")
print(f"| Tind, 2 independent serial runs side by side | {r['Tind_s']:.2f} s (speed-up {r['speedup_independent']:.3f}x) |")
print(f"| Tmpi, mpirun -np 2 | {r['Tmpi_s']:.2f} s (speed-up {r['speedup_mpi_end_to_end']:.3f}x end to end) |")
print(f"| Tup, mpirun -np 2 true | {r['Tup_s']:.2f} s |")
print(f"| MPI speed-up without start-up | {r['speedup_mpi_without_startup']:.3f}x |")
print(f"| MPI / independent, end to end | {100 * r['fraction_end_to_end']:.1f} % |")
print(f"| MPI / independent, without start-up | {100 * r['fraction_without_startup']:.1f} % |")
print(f"| Tyield, mpirun -np 2 --mca mpi_yield_when_idle 1 | {r['Tyield_s']:.2f} s ({100 * r['fraction_yield_end_to_end']:.1f} % of independent) |")
print(f"| MPI / independent per repetition | {' / '.join(f'{100 * x:.1f}' for x in r['fraction_per_rep'])} % |")
print(f"| Tdyn, mpirun -np 2, run.mpi_schedule = dynamic | {r['Tdyn_s']:.2f} s ({100 * r['fraction_dynamic_end_to_end']:.1f} % of independent end to end, {100 * r['fraction_dynamic_without_startup']:.1f} % without start-up) |")
print(f"| dynamic / independent per repetition | {' / '.join(f'{100 * x:.1f}' for x in r['fraction_dynamic_per_rep'])} % |")
print(f"| Tdyn / Tmpi per repetition (median) | {' / '.join(f'{x:.3f}' for x in r['dynamic_over_static_per_rep'])} ({r['dynamic_over_static_median']:.3f}) |")
print(f"| load imbalance: static / dynamic estimate | {r['load_imbalance_static']:.3f}x / {r['load_imbalance_dynamic_estimate']:.3f}x |")
print(f"| load imbalance measured: static run / dynamic run | {r['load_imbalance_measured_static_run']:.3f}x / {r['load_imbalance_measured_dynamic_run']:.3f}x |")
print(f"| wire bytes per iteration (root): static / dynamic | {r['wire_root_bytes_per_iteration']:.0f} / {r['wire_root_bytes_per_iteration_dynamic']:.0f} |")
PY
