#!/usr/bin/env bash
# Errors from a user's environment code, through a user's executable (tests/app/faulty_env_main.cpp
# with Corridor-v0, tests/support/faulty_env.hpp): one CTest entry per `case` label below (label
# "env_errors"; the list is read by tests.cmake). Every case checks the exit code and the message.
# usage: env_errors.sh USER_EXE SPSARL MPIEXEC WORKDIR CASE
set -uo pipefail
exe=$1 spsarl=$2 mpiexec=$3 work=$4 case=$5
here=$(cd "$(dirname "$0")" && pwd)
cfg=$here/configs/corridor.toml
small=$here/configs/small.toml
compare="/usr/bin/python3 $here/../dist/compare_logs.py"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
out=$work/out.txt
fail() { echo "FAIL [$case]: $*"; exit 1; }
# expect RC CMD...: run CMD (a timeout of 120 s turns a hang into exit code 124), check its exit code.
expect() {
  local want=$1 rc=0
  shift
  timeout 120 "$@" >"$out" 2>&1 || rc=$?
  cat "$out"
  echo "[$case] exit code $rc"
  [ "$rc" = "$want" ] || fail "exit code $rc, expected $want"
}
says() { grep -qF -- "$1" "$out" || fail "the output lacks '$1'"; }
never_says() { if grep -qF -- "$1" "$out"; then fail "the output has '$1'"; fi; }
attr() { /usr/bin/python3 -c 'import h5py, sys; r = h5py.File(sys.argv[1], "r")["runs/corridor-all-seed3"]; v = r.attrs[sys.argv[2]] if len(sys.argv) < 4 else r[sys.argv[2]].attrs[sys.argv[3]]; print(v.decode() if isinstance(v, bytes) else v)' "$@"; }
train=("$exe" train --config "$cfg" --quiet)

case "$case" in
  nan_observation)
    expect 1 "${train[@]}" --set env.params.fault=1 --out r.h5
    says "environment 'Corridor-v0', step 3 of the episode with reset seed "
    says "observation component 1 is nan (a bug in the environment, not a diverged policy)"
    never_says "run diverged"
    [ "$(attr r.h5 status)" = failed ] || fail "log status $(attr r.h5 status), expected failed"
    attr r.h5 status_message >msg.txt
    grep -qF "observation component 1 is nan" msg.txt || fail "the log's status message lacks it" ;;
  step_throws)
    expect 1 "${train[@]}" --set env.params.fault=2 --out r.h5
    says "environment 'Corridor-v0', step 3 of the episode with reset seed "
    says "step threw: corridor: step failed on purpose" ;;
  reset_throws)
    expect 1 "${train[@]}" --set env.params.fault=3 --out r.h5
    says "environment 'Corridor-v0', reset of the episode with reset seed "
    says "reset threw: corridor: reset failed on purpose" ;;
  nan_reward)
    expect 1 "${train[@]}" --set env.params.fault=5 --out r.h5
    says "step 3 of the episode with reset seed "
    says "the reward is nan"
    never_says "run diverged" ;;
  baseline_step_throws)
    expect 1 "${train[@]}" --set run.method=q --set env.params.fault=2 --out r.h5
    says "environment 'Corridor-v0', step 3 of the episode with reset seed "
    says "step threw: corridor: step failed on purpose" ;;
  mpi_worker_throws)
    # Only rank 1 (a worker) has the fault: the job ends, with the message, instead of hanging.
    expect 1 "$mpiexec" --oversubscribe -np 2 "$exe" train --config "$cfg" --quiet --set env.params.fault=2 \
      --set env.params.fault_rank=1 --out r.h5
    says "rank 1 failed: environment 'Corridor-v0', step 3 of the episode with reset seed "
    says "step failed on purpose" ;;
  mpi_sweep_worker_throws)
    # Groups of one rank: the run on rank 1 fails (recorded in the manifest), the others finish,
    # and the job's exit code says so. Groups of two: the job ends, as a train under MPI does.
    expect 1 "$mpiexec" --oversubscribe -np 2 "$exe" sweep --config "$cfg" --quiet --seeds 0-3 --set env.params.fault=1 \
      --set env.params.fault_rank=1 --out-dir sweep
    says "observation component 1 is nan (a bug in the environment, not a diverged policy)"
    expect 1 "$mpiexec" --oversubscribe -np 2 "$exe" sweep --config "$cfg" --quiet --seeds 0-1 --group-size 2 \
      --set env.params.fault=2 --set env.params.fault_rank=1 --out-dir sweep2
    says "rank 1 failed: environment 'Corridor-v0', step 3 of the episode with reset seed " ;;
  out_of_bounds_warns_once)
    expect 0 "${train[@]}" --set env.params.fault=4 --out r.h5
    [ "$(grep -c "outside its declared bounds" "$out")" = 1 ] || fail "expected exactly one warning"
    says "spsarl: warning: environment 'Corridor-v0', step 3 of the episode with reset seed "
    # Under MPI: at most one per rank.
    expect 0 "$mpiexec" --oversubscribe -np 2 "$exe" train --config "$cfg" --quiet --set env.params.fault=4 --out mpi.h5
    n=$(grep -c "outside its declared bounds" "$out")
    [ "$n" -ge 1 ] && [ "$n" -le 2 ] || fail "expected one warning per rank at most, got $n" ;;
  point_mass_example)
    # experiments/custom_env as built here: its main registers through run_cli.
    expect 0 "$exe" check-env PointMassNoVel-v0 --episodes 3
    says "check-env PointMassNoVel-v0: passed (0 failed, 0 warnings)" ;;
  registration_duplicate)
    SPSARL_TEST_REGISTRATION=duplicate expect 1 "$exe" --help
    says "spsarl: error: register_env: 'Corridor-v0' is already registered" ;;
  registration_bad_spec)
    SPSARL_TEST_REGISTRATION=bad_spec expect 1 "$exe" train --config "$cfg" --out r.h5
    says "spsarl: error: environment 'BadSpec-v0': position index 7 is outside 0..1"
    [ ! -e r.h5 ] || fail "a log was written" ;;
  registration_old_form_duplicate)
    SPSARL_TEST_REGISTRATION=old_duplicate expect 1 "$exe" --help
    says "spsarl: error: register_env: 'Corridor-v0' is already registered"
    never_says "terminate called" ;;
  registration_old_form_bad_spec)
    SPSARL_TEST_REGISTRATION=old_bad_spec expect 1 "$exe" train --config "$cfg" --out r.h5
    says "position index 7 is outside 0..1" ;;
  check_env_builtins)
    for id in Acrobot-v1 MountainCar-v0 MountainCarContinuous-v0 CartPole-v1 Pendulum-v1; do
      expect 0 "$spsarl" check-env "$id" --episodes 3
      says "check-env $id: passed (0 failed, 0 warnings)"
    done ;;
  check_env_custom)
    expect 0 "$exe" check-env Corridor-v0
    says "check-env Corridor-v0 (2 observation components, 2 discrete actions, TimeLimit 40 steps, registered, params fault=0, fault_rank=-1, fault_step=3, length=5)"
    says "ok    determinism: "
    expect 1 "$exe" check-env Corridor-v0 --set env.params.fault=1 --seed 18446744073709551615 --episodes 2
    says "FAIL  observations: step 3 of the episode with reset seed 18446744073709551615: observation component 1 is nan"
    says "check-env Corridor-v0: FAILED (1 failed, 0 warnings)"
    expect 1 "$exe" check-env Corridor-v0 --set env.params.lenght=3
    says "FAIL  make: environment 'Corridor-v0' has no parameter 'lenght'"
    expect 0 "$exe" check-env --config "$cfg" --set env.params.length=3
    says "length=3"
    expect 1 "$spsarl" check-env Corridor-v0
    says "unknown environment id 'Corridor-v0'"
    expect 1 "$spsarl" check-env Acrobot-v1 --set run.seed=3
    says "check-env takes env.params.NAME=VALUE and env.max_episode_steps=N" ;;
  params)
    expect 0 "${train[@]}" --set env.params.length=3 --out three.h5
    [ "$(attr three.h5 config env.params.length)" = 3 ] || fail "config/env.params.length is not 3"
    attr three.h5 config_resolved_toml >resolved.toml
    grep -qx "params.length = 3" resolved.toml || fail "config_resolved_toml lacks params.length"
    # A run re-created from its log gets the parameter, and is the same run.
    expect 0 "$exe" train --config three.h5 --out again.h5 --quiet
    $compare --full three.h5 again.h5 || fail "the re-created run differs"
    # The parameter is real: the default length gives another run.
    expect 0 "${train[@]}" --out five.h5
    if $compare three.h5 five.h5 >/dev/null 2>&1; then fail "length=3 and length=5 gave the same run"; fi
    # In a config file too.
    printf '[run]\niterations = 2\n[env]\nid = "Corridor-v0"\n[env.params]\nlength = 3\n' >p.toml
    expect 0 "$exe" train --config p.toml --out file.h5 --quiet ;;
  params_refused)
    expect 1 "${train[@]}" --set env.params.lenght=3 --out r.h5
    says "--set env.params.lenght=3: env.params.lenght: unknown parameter of Corridor-v0 (did you mean length? its parameters: fault, fault_rank, fault_step, length)"
    expect 1 "${train[@]}" --set env.params.length=abc --out r.h5
    says "env.params.length: must be a number, got a string"
    expect 1 "${train[@]}" --set env.params.length=0.1 --out r.h5
    says "length must be > 0.5"
    expect 1 "$spsarl" train --config "$small" --set env.params.length=3 --out r.h5 --quiet
    says "env.params.length: MountainCar-v0 takes no parameters"
    [ ! -e r.h5 ] || fail "a log was written" ;;
  *) fail "unknown case" ;;
esac
echo "[$case] ok"
