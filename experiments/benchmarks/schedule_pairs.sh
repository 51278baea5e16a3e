#!/usr/bin/env bash
# Static against dynamic schedule (run.mpi_schedule), paired: each repetition runs
# `mpirun -np 2 spsarl train` (Acrobot det., N = 16) under static, dynamic, and both again with
# `--mca mpi_yield_when_idle 1`, in an order rotated from one repetition to the next, and prints
# one line per run ("repR NAME MILLISECONDS MEASURED_IMBALANCE"), then the per-repetition ratios
# dynamic/static and their medians. Ratios within a repetition are what to read on a loaded machine.
# usage: experiments/benchmarks/schedule_pairs.sh [--build DIR] [--reps N] [--iterations K] [--mca "ARGS"]
#   --mca: extra mpirun arguments for every run (e.g. "--mca osc pt2pt")
set -euo pipefail
cd "$(dirname "$0")/../.."
build=build/release reps=8 iterations=500 mca=""
source experiments/lib/script.sh
parse_options schedule_pairs build reps iterations mca -- "$@"
positive --reps "$reps"
positive --iterations "$iterations"
need_binary "$build/spsarl"
allow_mpi_as_root
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=(train --config experiments/configs/acrobot_deterministic.toml --set spsa.directions=16
      --set run.iterations="$iterations" --quiet)
read -r -a extra <<<"$mca"
run() {  # run REP NAME SCHEDULE [MPIRUN_ARG...]
  local rep=$1 name=$2 schedule=$3
  shift 3
  local t0
  t0=$(date +%s%N)
  mpirun --oversubscribe -np 2 ${extra[@]+"${extra[@]}"} "$@" "$build/spsarl" "${args[@]}" \
    --set run.mpi_schedule="$schedule" --out "$work/$name.h5"
  local ms=$(( ($(date +%s%N) - t0) / 1000000 ))
  local b
  b=$(/usr/bin/python3 -c 'import h5py, sys; f = h5py.File(sys.argv[1], "r"); r = f["runs"][list(f["runs"])[0]]
print("%.3f" % r.attrs["load_imbalance_measured"])' "$work/$name.h5")
  echo "rep$rep $name $ms $b" | tee -a "$work/times.txt"
  rm -f "$work/$name.h5"*
}
variants=(static dynamic static_yield dynamic_yield)
for rep in $(seq "$reps"); do
  for j in 0 1 2 3; do
    case ${variants[$(((j + rep) % 4))]} in
      static) run "$rep" static static ;;
      dynamic) run "$rep" dynamic dynamic ;;
      static_yield) run "$rep" static_yield static --mca mpi_yield_when_idle 1 ;;
      dynamic_yield) run "$rep" dynamic_yield dynamic --mca mpi_yield_when_idle 1 ;;
    esac
  done
done
/usr/bin/python3 - "$work/times.txt" <<'PY'
import collections, statistics, sys
t = collections.defaultdict(dict)
for line in open(sys.argv[1]):
    rep, name, ms, _ = line.split()
    t[rep][name] = int(ms) / 1000
d = [v["dynamic"] / v["static"] for v in t.values()]
y = [v["dynamic_yield"] / v["static_yield"] for v in t.values()]
print("dynamic/static per repetition:", " ".join(f"{x:.3f}" for x in d), f"(median {statistics.median(d):.3f})")
print("with mpi_yield_when_idle:     ", " ".join(f"{x:.3f}" for x in y), f"(median {statistics.median(y):.3f})")
for k in ("static", "dynamic", "static_yield", "dynamic_yield"):
    print(f"median {k}: {statistics.median(v[k] for v in t.values()):.2f} s")
PY
