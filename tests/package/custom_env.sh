#!/usr/bin/env bash
# experiments/custom_env against an installed spsarl: configure with find_package, build, train
# PointMassNoVel-v0 under `mpirun -np 2` (a user environment with a 12-value observation),
# check the log, then stop a run with SIGUSR1, resume it, and compare it bit for bit with an
# uninterrupted run (tests/dist/compare_logs.py).
# usage: custom_env.sh BUILD_DIR SOURCE_DIR WORK_DIR
here=$(cd "$(dirname "$0")" && pwd)
source "$here/common.sh"
install_prefix "$work/prefix"
"$cmake" -S "$src/experiments/custom_env" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release "${consumer_flags[@]}" >"$work/configure.txt" || { cat "$work/configure.txt"; fail "configure"; }
"$cmake" --build "$work/build" -j 2 >"$work/build.txt" || { cat "$work/build.txt"; fail "build"; }
pm=$work/build/point_mass
cfg=$src/experiments/custom_env/point_mass.toml
mpi=("${SPSARL_MPIEXEC:-mpirun}" --oversubscribe -np 2 "$pm" train --config "$cfg" --quiet)
py() { /usr/bin/python3 -c "$@"; }

"$pm" --help | grep -q "train" || fail "point_mass --help lists no train command"
"$pm" train --config "$cfg" --set env.id=Nope-v0 --out "$work/bad.h5" 2>"$work/err.txt" && fail "unknown env accepted"
grep -q "PointMassNoVel-v0" "$work/err.txt" || fail "the unknown-id message does not list the registered env"

# Train under MPI and check the log: its run, its config, its rows.
"${mpi[@]}" --set run.iterations=20 --out "$work/pm.h5" || fail "mpirun train"
py 'import h5py, sys
f = h5py.File(sys.argv[1], "r")
runs = list(f["runs"])
assert runs == ["point_mass-all-seed1"], runs
g = f["runs"][runs[0]]
assert g.attrs["status"] == "completed", g.attrs["status"]
assert g["config"].attrs["env.id"] == "PointMassNoVel-v0", dict(g["config"].attrs)
assert g.attrs["mpi_ranks"] == 2, g.attrs["mpi_ranks"]
it = g["iterations"]
assert len(it["iteration"]) == 20 and list(it["iteration"][:3]) == [0, 1, 2]
assert all(s == 200 for s in it["eval_steps"][:]), "episodes are 200 steps"
# 11 inputs (the positions view: x and the 10 distractors) x 40 units in W_s
names = [n.decode() if isinstance(n, bytes) else n for n in g["theta_layout/names"][:]]
w_s = names.index("W_s")
assert g["theta_layout/cols"][w_s] == 11, g["theta_layout/cols"][:]
print("log ok:", runs[0], "eval_return first/last", it["eval_return"][0], it["eval_return"][-1])' "$work/pm.h5" \
  || fail "log check"

# Stop a long run cleanly (SIGUSR1 to mpirun, which forwards it), resume it to a few more
# iterations (--force: another length) and compare with a fresh run of that length.
"${mpi[@]}" --set run.iterations=1000000 --set run.checkpoint_every=5 --out "$work/r.h5" & pid=$!
for _ in $(seq 300); do [ -f "$work/r.h5.ckpt" ] && break; sleep 0.1; done
[ -f "$work/r.h5.ckpt" ] || fail "no checkpoint after 30 s"
kill -USR1 "$pid"; rc=0; wait "$pid" || rc=$?
echo "stopped: exit $rc"
n=$(py 'import h5py, sys
f = h5py.File(sys.argv[1], "r"); g = f["runs"][list(f["runs"])[0]]
assert g.attrs["status"] == "interrupted", g.attrs["status"]
print(len(g["iterations/iteration"]))' "$work/r.h5") || fail "the stopped run is not interrupted"
n=$((n + 7))
"${mpi[@]}" --set run.iterations=$n --set run.checkpoint_every=5 --resume --force --out "$work/r.h5" || fail "resume"
"${mpi[@]}" --set run.iterations=$n --set run.checkpoint_every=5 --out "$work/ref.h5" || fail "reference run"
/usr/bin/python3 "$src/tests/dist/compare_logs.py" "$work/r.h5" "$work/ref.h5" || fail "resumed run differs"
echo "package.custom_env ok"
