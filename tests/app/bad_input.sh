#!/usr/bin/env bash
# One bad-input case of `spsarl train` (CTest label "bad_input"; the list is in tests.cmake).
# Every case checks the exit code, a substring of the message, and that every file that existed
# before (the config, a previous run's log and checkpoints, ...) is byte-identical afterwards
# (sha256) and that no file was added, unless the case says otherwise.
# usage: bad_input.sh SPSARL WORKDIR CASE
set -uo pipefail
spsarl=$1 work=$2 case=$3
here=$(cd "$(dirname "$0")" && pwd)
small=$here/configs/small.toml
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
out_txt=$work.out  # the command's output, kept outside the snapshot

# A completed 12-iteration run: run.h5, run.h5.ckpt (iteration 12), run.h5.ckpt.prev (8).
fixture() { "$spsarl" train --config "$small" --out "${1:-run.h5}" --quiet "${@:2}" || { echo "fixture failed"; exit 1; }; }
snapshot() { find . -type f -print0 | LC_ALL=C sort -z | xargs -0 -r sha256sum; }
py() { /usr/bin/python3 -c "$@"; }
flip_byte() {  # flip_byte FILE OFFSET_FROM_END
  py 'import sys; p=sys.argv[1]; b=bytearray(open(p,"rb").read()); i=len(b)-int(sys.argv[2]); b[i]^=0x04; open(p,"wb").write(b)' "$1" "$2"
}
allow_changes=0
# expect RC MESSAGE CMD...: run CMD; check its exit code, message and the files around it.
expect() {
  local want_rc=$1 msg=$2
  shift 2
  local before after rc=0
  before=$(snapshot)
  "$@" >"$out_txt" 2>&1 || rc=$?
  after=$(snapshot)
  cat "$out_txt"
  echo "[$case] exit code $rc"
  [ "$rc" = "$want_rc" ] || { echo "FAIL [$case]: exit code $rc, expected $want_rc"; exit 1; }
  grep -qF -- "$msg" "$out_txt" || { echo "FAIL [$case]: message lacks '$msg'"; exit 1; }
  if [ "$allow_changes" = 0 ] && [ "$before" != "$after" ]; then
    echo "FAIL [$case]: files changed:"
    diff <(echo "$before") <(echo "$after")
    exit 1
  fi
}
run() { "$spsarl" train --quiet "$@"; }

case "$case" in
  # --- configs -------------------------------------------------------------------------------
  config_unknown_key)
    printf '[run]\nbogus = 1\n' >c.toml
    expect 1 "run.bogus: unknown key" run --config c.toml --out x.h5 ;;
  config_wrong_type)
    printf '[run]\niterations = "ten"\n' >c.toml
    expect 1 "run.iterations: expected an integer" run --config c.toml --out x.h5 ;;
  config_negative_gain)
    expect 1 "spsa.l: must be positive" run --config "$small" --set spsa.l=-1e-3 --out x.h5 ;;
  config_zero_perturbation)
    expect 1 "spsa.c: must be positive" run --config "$small" --set spsa.c=0 --out x.h5 ;;
  config_connectivity_zero)
    expect 1 "policy.input_connectivity: must be in (0, 1]" run --config "$small" --set policy.input_connectivity=0 --out x.h5 ;;
  config_connectivity_above_one)
    expect 1 "policy.reservoir_connectivity: must be in (0, 1]" run --config "$small" --set policy.reservoir_connectivity=1.5 --out x.h5 ;;
  config_reservoir_zero)
    expect 1 "policy.reservoir_size: must be at least 1" run --config "$small" --set policy.reservoir_size=0 --out x.h5 ;;
  config_iterations_zero)
    expect 1 "run.iterations: must be at least 1" run --config "$small" --set run.iterations=0 --out x.h5 ;;
  config_checkpoint_every_zero)
    expect 1 "run.checkpoint_every: must be at least 1" run --config "$small" --set run.checkpoint_every=0 --out x.h5 ;;
  config_unknown_env)
    expect 1 "unknown environment id 'Nope-v0'" run --config "$small" --set env.id=Nope-v0 --out x.h5 ;;
  config_unknown_head)
    expect 1 "policy.head: 'argmax' is not one of" run --config "$small" --set policy.head=argmax --out x.h5 ;;
  config_unknown_variant)
    expect 1 "spsa.variant: 'sideways' is not one of" run --config "$small" --variant sideways --out x.h5 ;;
  config_invalid_toml)
    printf '[run\nname = \n' >c.toml
    expect 1 "invalid TOML" run --config c.toml --out x.h5 ;;
  config_missing)
    expect 1 "nope.toml: config file not found" run --config nope.toml --out x.h5 ;;
  config_is_directory)
    mkdir d
    expect 1 "is a directory, not a config file" run --config d --out x.h5 ;;
  set_empty)
    expect 1 "expected section.key=value" run --config "$small" --set "" --out x.h5 ;;
  set_without_value)
    expect 1 "--set spsa.c: expected section.key=value" run --config "$small" --set spsa.c --out x.h5 ;;
  set_unknown_key)
    expect 1 "spsa.bogus: unknown key" run --config "$small" --set spsa.bogus=1 --out x.h5 ;;
  no_config)
    expect 1 "--config is required" run --out x.h5 ;;
  # --- command line ----------------------------------------------------------------------------
  cli_unknown_option)
    expect 2 "--bogus" "$spsarl" train --config "$small" --out x.h5 --bogus ;;
  cli_seed_not_a_number)
    expect 2 "--seed" "$spsarl" train --config "$small" --out x.h5 --seed abc ;;
  cli_missing_out)
    expect 2 "--out is required" "$spsarl" train --config "$small" ;;
  # --- outputs ---------------------------------------------------------------------------------
  output_exists_other_run)
    fixture other.h5 --seed 6
    expect 1 "file exists; pass --overwrite" run --config "$small" --out other.h5 --checkpoint mine.ckpt ;;
  checkpoint_exists_without_log)
    fixture && rm run.h5
    expect 1 "run.h5.ckpt exists; pass --resume" run --config "$small" --out run.h5 ;;
  output_directory_missing)
    expect 1 "directory nodir does not exist" run --config "$small" --out nodir/x.h5 ;;
  output_in_proc)
    expect 1 "run log /proc/x.h5: cannot create file" run --config "$small" --out /proc/x.h5 --checkpoint c.ckpt ;;
  output_is_dev_full)
    expect 1 "output /dev/full exists and is not a regular file" run --config "$small" --out /dev/full --overwrite --checkpoint c.ckpt
    [ -c /dev/full ] || { echo "FAIL: /dev/full is no longer a device"; exit 1; } ;;
  checkpoint_is_dev_full)
    expect 1 "checkpoint /dev/full exists and is not a regular file" run --config "$small" --out x.h5 --checkpoint /dev/full
    [ -c /dev/full ] || { echo "FAIL: /dev/full is no longer a device"; exit 1; } ;;
  disk_full_tmpfs)
    # A 64 KiB tmpfs: the log cannot even be created. The partial log may remain (new file).
    mkdir tiny
    mount -t tmpfs -o size=64k tmpfs tiny 2>/dev/null || { echo "SKIP: cannot mount a tmpfs here"; exit 77; }
    trap 'umount "$work/tiny"' EXIT
    allow_changes=1
    expect 1 "No space left on device" run --config "$small" --out tiny/r.h5 --checkpoint c.ckpt ;;
  checkpoint_disk_full_tmpfs)
    # The log fits, the checkpoint does not: the run fails at its first checkpoint, says so in
    # the log's status, and the rows written so far stay readable.
    mkdir tiny
    mount -t tmpfs -o size=8k tmpfs tiny 2>/dev/null || { echo "SKIP: cannot mount a tmpfs here"; exit 77; }
    trap 'umount "$work/tiny"' EXIT
    head -c 6144 /dev/zero >tiny/filler
    allow_changes=1
    expect 1 "No space left on device" run --config "$small" --out r.h5 --checkpoint tiny/c.ckpt
    [ ! -e tiny/c.ckpt ] || { echo "FAIL: a partial checkpoint was left"; exit 1; }
    py 'import h5py; f=h5py.File("r.h5","r"); g=f["runs"][list(f["runs"])[0]]; s=g.attrs["status"]; n=len(g["iterations/iteration"]); print("status", s, "rows", n); assert s=="failed" and n==4, (s, n)' || exit 1 ;;
  # --- resume ----------------------------------------------------------------------------------
  resume_changed_config)
    fixture
    expect 1 "spsa.c: 0.1 -> 0.2" run --config "$small" --set spsa.c=0.2 --out run.h5 --resume
    grep -qF -- "--force" "$out_txt" || { echo "FAIL: the message does not mention --force"; exit 1; } ;;
  resume_changed_config_force)
    # Not an error: --force accepts the change (here: 4 more iterations), warns and records it.
    fixture
    allow_changes=1
    expect 0 "warning: --force: run.iterations: 12 -> 16" run --config "$small" --set run.iterations=16 --out run.h5 --resume --force
    py 'import h5py; f=h5py.File("run.h5","r"); g=f["runs"][list(f["runs"])[0]]; n=len(g["iterations/iteration"]); a=g.attrs["resume_forced_config_changes"]; print(n, a); assert n==16 and "run.iterations" in a' || exit 1 ;;
  resume_missing_checkpoint)
    fixture && rm run.h5.ckpt
    expect 1 "run.h5.ckpt: no such file" run --config "$small" --out run.h5 --resume ;;
  resume_checkpoint_is_directory)
    fixture && mkdir d.ckpt
    expect 1 "is a directory, not a checkpoint" run --config "$small" --out run.h5 --resume d.ckpt ;;
  resume_truncated_checkpoint)
    fixture && truncate -s 2000 run.h5.ckpt
    expect 1 "truncated checkpoint: payload has" run --config "$small" --out run.h5 --resume ;;
  resume_corrupted_checkpoint)
    fixture && flip_byte run.h5.ckpt 100
    expect 1 "corrupted checkpoint: payload checksum" run --config "$small" --out run.h5 --resume ;;
  resume_random_bytes)
    fixture && head -c 4096 /dev/urandom >run.h5.ckpt
    expect 1 "not an spsarl checkpoint" run --config "$small" --out run.h5 --resume ;;
  resume_newer_format)
    fixture && sed -i '2s/^format_version 1$/format_version 7/' run.h5.ckpt
    expect 1 "written by a newer spsarl: format 7 > 1" run --config "$small" --out run.h5 --resume ;;
  resume_checkpoint_of_other_run)
    fixture && fixture other.h5 --seed 6
    expect 1 "belongs to another run" run --config "$small" --out run.h5 --resume other.h5.ckpt ;;
  resume_log_of_other_run)
    # The log at --out is another run's (seed 6) while the checkpoint is ours.
    fixture && fixture other.h5 --seed 6
    expect 1 "is the log of run 'app_small-all-seed6'" run --config "$small" --out other.h5 --resume run.h5.ckpt ;;
  resume_log_missing)
    fixture && rm run.h5
    expect 1 "the run log run.h5 does not exist" run --config "$small" --out run.h5 --resume ;;
  resume_log_not_hdf5)
    fixture && echo "not a log" >run.h5
    expect 1 "run log run.h5" run --config "$small" --out run.h5 --resume ;;
  # --- divergence ------------------------------------------------------------------------------
  diverged_nan)
    allow_changes=1
    SPSARL_TEST_NAN_AT=5 expect 3 "run diverged at iteration 5" run --config "$small" --out d.h5
    py 'import h5py, numpy as np; f=h5py.File("d.h5","r"); g=f["runs"][list(f["runs"])[0]]; s=g.attrs["status"]; t=g["theta_final"][:]; print(s, g.attrs["status_iteration"]); assert s=="diverged" and np.all(np.isfinite(t)) and g.attrs["status_iteration"]==5' || exit 1 ;;
  *)
    echo "unknown case '$case'"
    exit 2 ;;
esac
echo "ok [$case]"
