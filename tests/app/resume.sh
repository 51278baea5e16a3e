#!/usr/bin/env bash
# Exact resume: a run killed (kill -9 or SIGTERM) at various iterations and resumed from its
# checkpoint ends with a log and θ bit-identical to an uninterrupted run (compare_logs.py:
# every iteration field but wall_time, θ_initial, θ_final, status). After each kill -9,
# kill_at.py checks that h5py opens the dead writer's log as it is.
# usage: resume.sh SPSARL MPIEXEC WORKDIR CONFIG MODE
#   MODE serial:  kill -9 three times in one run (chain), plus a run with other flush/checkpoint
#                 periods resumed without --config
#   MODE mpi:     the same under `mpirun -np 2`, killing mpirun and all its ranks at once
#   MODE mpi_dynamic: MODE mpi under the dynamic schedule (run.mpi_schedule = "dynamic")
#   MODE sigterm: SIGTERM → clean stop (exit 130, status interrupted), then resume
#   MODE mpi_sigterm: the same under `mpirun -np 2`, SIGTERM to every rank (as a scheduler does)
set -euo pipefail
spsarl=$1 mpiexec=$2 work=$3 cfg=$4 mode=$5
here=$(cd "$(dirname "$0")" && pwd)
compare() { /usr/bin/python3 "$here/../dist/compare_logs.py" "$@"; }
status_of() {
  /usr/bin/python3 -c 'import h5py,sys; f=h5py.File(sys.argv[1],"r"); g=f["runs"][list(f["runs"])[0]]; print(g.attrs["status"])' "$1"
}
# mpi_dynamic is mpi with the dynamic schedule in every launch (and in the serial reference, where
# it changes nothing, so the two logs record the same config).
sets=()
if [ "$mode" = mpi_dynamic ]; then
  mode=mpi sets=(--set run.mpi_schedule=dynamic)
fi
rm -rf "$work" && mkdir -p "$work"
# A rank killed by SIGKILL cannot unlink its shared-memory segment: keep OpenMPI's segments in
# $work (removed with it) instead of leaving them in /dev/shm.
export OMPI_MCA_btl_vader_backing_directory=$work
"$spsarl" train --config "$cfg" ${sets[@]+"${sets[@]}"} --out "$work/ref.h5" --quiet

pid=
# Starts `spsarl train ARGS...` in the background.
launch() {
  if [ "$mode" = mpi ] || [ "$mode" = mpi_sigterm ]; then
    "$mpiexec" --oversubscribe -np 2 "$spsarl" train ${sets[@]+"${sets[@]}"} "$@" --quiet >>"$work/out.txt" 2>&1 &
  else
    "$spsarl" train ${sets[@]+"${sets[@]}"} "$@" --quiet >>"$work/out.txt" 2>&1 &
  fi
  pid=$!
}
# kill_at OUT ROWS SIGNAL: signal the launched run at >= ROWS log rows; sets rc to its exit code.
rc=0
kill_at() {
  local group=
  [ "$mode" = mpi ] || [ "$mode" = mpi_sigterm ] && group=--group
  /usr/bin/python3 "$here/kill_at.py" "$1" "$pid" "$2" "$3" $group
  rc=0
  wait "$pid" 2>/dev/null || rc=$?
}
expect_rc() {  # expect_rc GOT WANT WHAT
  [ "$1" = "$2" ] || { echo "FAIL: $3: exit code $1, expected $2"; cat "$work/out.txt"; exit 1; }
}

case "$mode" in
  serial | mpi)
    out=$work/chain.h5
    launch --config "$cfg" --out "$out"
    targets="60 700 1400"
    [ "$mode" = mpi ] && targets="40 600"
    for t in $targets; do
      kill_at "$out" "$t" KILL
      expect_rc "$rc" 137 "kill -9 at $t rows"
      [ -f "$out.ckpt" ] || { echo "FAIL: no checkpoint after kill -9 at $t rows"; exit 1; }
      launch --config "$cfg" --out "$out" --resume
    done
    rc=0
    wait "$pid" || rc=$?
    expect_rc "$rc" 0 "final resume"
    compare "$work/ref.h5" "$out"
    # Everything else is the same too; sessions/ lists the creating session and each resume,
    # while the run attributes keep the creating session's provenance.
    # (ref.h5 is serial: under MPI the rank counts and MPI extras differ by nature.)
    mpi_items=
    [ "$mode" = mpi ] && mpi_items=--ignore-mpi
    compare --full --ignore sessions $mpi_items "$work/ref.h5" "$out"
    /usr/bin/python3 - "$out" "$(echo $targets | wc -w)" <<'PY'
import sys, h5py
f = h5py.File(sys.argv[1], "r")
r = f["runs"][list(f["runs"])[0]]
s = r["sessions"]
first = list(s["first_iteration"][()])
assert len(first) == 1 + int(sys.argv[2]), first
assert first[0] == 0 and all(a < b for a, b in zip(first, first[1:])), first
assert s["start_time_utc"][0].decode() == r.attrs["start_time_utc"], (s["start_time_utc"][()], r.attrs["start_time_utc"])
assert all(c.decode().endswith("--resume --quiet") for c in s["command_line"][1:]), s["command_line"][()]
assert "--resume" not in r.attrs["command_line"], r.attrs["command_line"]
print("sessions:", first)
PY

    if [ "$mode" = serial ]; then
      # Other periods (flush every 5 rows, checkpoint every 13): after the kill the log may hold
      # rows past the checkpoint, which the resume drops and recomputes. The resume omits
      # --config: the checkpoint's own config is used.
      out=$work/periods.h5
      launch --config "$cfg" --set run.flush_every=5 --set run.checkpoint_every=13 --out "$out"
      kill_at "$out" 333 KILL
      expect_rc "$rc" 137 "kill -9 at 333 rows"
      rc=0
      "$spsarl" train --resume --out "$out" --quiet || rc=$?
      expect_rc "$rc" 0 "resume without --config"
      compare "$work/ref.h5" "$out"
    fi
    ;;
  sigterm | mpi_sigterm)
    out=$work/term.h5
    launch --config "$cfg" --out "$out"
    kill_at "$out" 500 TERM
    expect_rc "$rc" 130 "SIGTERM"
    [ "$(status_of "$out")" = interrupted ] || { echo "FAIL: status $(status_of "$out") after SIGTERM"; exit 1; }
    rc=0
    launch --config "$cfg" --out "$out" --resume "$out.ckpt"
    wait "$pid" || rc=$?
    expect_rc "$rc" 0 "resume after SIGTERM"
    compare "$work/ref.h5" "$out"
    ;;
  *)
    echo "unknown mode $mode"
    exit 2
    ;;
esac
echo "ok: resume ($mode) is bit-identical to the uninterrupted run"
