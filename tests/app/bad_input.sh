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
    # A 64 KiB tmpfs: the log's first rows do not fit. What may remain is this run's own new
    # log (mishap.disk_full_at_any_point checks every fill level, and that nothing is lost).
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
    fixture && sed -i '2s/^format_version [0-9]*$/format_version 7/' run.h5.ckpt
    expect 1 "written by a newer spsarl: format 7 > 4" run --config "$small" --out run.h5 --resume ;;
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
  diverged_readout_norm)
    # A baseline readout past baseline.max_readout_norm is a divergence, not a completed run.
    allow_changes=1
    expect 3 "the Q readout's norm" run --config "$small" --method q --set env.id=MountainCar-v0 \
      --set baseline.max_readout_norm=1.0 --out d.h5
    py 'import h5py, numpy as np; f=h5py.File("d.h5","r"); g=f["runs"][list(f["runs"])[0]]; s=g.attrs["status"]; m=g.attrs["status_message"]; print(s, m); assert s=="diverged" and "exceeds baseline.max_readout_norm = 1" in m; t=g["theta_final"][:]; assert np.linalg.norm(t[-33:]) <= 1.0' || exit 1 ;;
  # --- issue 10 mishaps (items 4, 5, 6, 9, 10): each failed on the code before the fix -------
  # unreadable, oversized, non-regular, binary and empty configs
  config_read_error)
    expect 1 "/proc/self/mem: error while reading config file" run --config /proc/self/mem --out x.h5 ;;
  config_empty)
    : >c.toml
    expect 1 "c.toml: the config file holds no settings" run --config c.toml --out x.h5
    grep -qF "[run]" "$out_txt" || { echo "FAIL: the message does not say how to ask for the defaults"; exit 1; } ;;
  config_comments_only)
    printf '# nothing here\n  \n\t# still nothing\n' >c.toml
    expect 1 "c.toml: the config file holds no settings" run --config c.toml --out x.h5 ;;
  config_dev_zero)
    expect 1 "/dev/zero: is not a regular file" run --config /dev/zero --out x.h5 ;;
  config_fifo)
    mkfifo f.toml
    expect 1 "f.toml: is not a regular file" timeout 20 "$spsarl" train --quiet --config f.toml --out x.h5 ;;
  config_too_large)
    cp "$small" c.toml && py 'open("c.toml","a").write(("#" + "x" * 1023 + "\n") * 1100)'
    expect 1 "c.toml: larger than 1048576 bytes (1 MiB)" run --config c.toml --out x.h5 ;;
  sweep_config_is_run_log)
    # `train --config RUN.h5` runs a log's config again; a sweep takes TOML configs only.
    fixture
    expect 1 "run.h5: is an HDF5 file (a run log?), not a TOML config" "$spsarl" sweep --quiet --config run.h5 --out-dir sw ;;
  config_log_truncated)
    fixture && head -c 3000 run.h5 >cut.h5
    expect 1 "run log cut.h5: cannot open file: damaged or truncated HDF5 file" run --config cut.h5 --out x.h5 ;;
  config_log_renamed_damaged)
    # Recognised by its signature, not its name: a damaged log is reported as one.
    fixture && head -c 3000 run.h5 >cut.toml
    expect 1 "run log cut.toml: cannot open file: damaged or truncated" run --config cut.toml --out x.h5 ;;
  config_log_wrong_run)
    fixture
    expect 1 "run log run.h5 holds run 'app_small-all-seed5', not 'app_small-all-seed6' (--run)" \
      run --config run.h5 --run app_small-all-seed6 --out x.h5 ;;
  config_log_without_runs)
    py 'import h5py, numpy as np; f = h5py.File("other.h5", "w"); f.attrs["spsarl_schema_version"] = np.int64(2); f["data"] = [1.0]'
    expect 1 "run log other.h5: not an spsarl run log (no spsarl_schema_version or /runs)" run --config other.h5 --out x.h5 ;;
  config_log_empty_runs)
    py 'import h5py, numpy as np; f = h5py.File("none.h5", "w"); f.attrs["spsarl_schema_version"] = np.int64(2); f.create_group("runs")'
    expect 1 "run log none.h5: expected exactly one run under /runs, found 0" run --config none.h5 --out x.h5 ;;
  config_log_foreign_hdf5)
    py 'import h5py; h5py.File("foreign.h5", "w")["x"] = [1, 2, 3]'
    expect 1 "run log foreign.h5: not an spsarl run log" run --config foreign.h5 --out x.h5 ;;
  config_log_future_schema)
    fixture && py 'import h5py, numpy as np; h5py.File("run.h5", "r+").attrs["spsarl_schema_version"] = np.int64(99)'
    expect 1 "run log run.h5: spsarl run log schema version 99 is not supported" run --config run.h5 --out x.h5 ;;
  config_log_is_out)
    fixture
    expect 1 "--out run.h5 is the config file --config run.h5" run --config run.h5 --out run.h5 --overwrite ;;
  run_name_without_log)
    expect 1 "--run app_small-all-seed5 needs --config to be a run log (an HDF5 file)" \
      run --config "$small" --run app_small-all-seed5 --out x.h5 ;;
  config_nul_bytes)
    printf '[run]\nname = "a"\n\0\0\n' >c.toml
    expect 1 "c.toml: is not a text file (a NUL byte at offset 17)" run --config c.toml --out x.h5 ;;
  sweep_config_empty)
    : >c.toml
    expect 1 "spsarl sweep: error: c.toml: the config file holds no settings" "$spsarl" sweep --quiet --config c.toml --out-dir sw ;;
  # a sweep's whole plan is checked before any run starts, each error once
  sweep_bad_variant_before_any_run)
    expect 1 "spsarl sweep: error: --variants bogus: spsa.variant: 'bogus' is not one of" \
      "$spsarl" sweep --quiet --config "$small" --variants all,bogus --seeds 0-2 --out-dir sw
    [ "$(grep -c "bogus" "$out_txt")" = 1 ] || { echo "FAIL: the error is not reported exactly once"; exit 1; }
    ! grep -q "spsarl train" "$out_txt" || { echo "FAIL: a sweep error in train's voice"; exit 1; } ;;
  sweep_bad_set_reported_once)
    expect 1 "spsarl sweep: error: --set spsa.c=0: spsa.c: must be positive" \
      "$spsarl" sweep --quiet --config "$small" --set spsa.c=0 --seeds 0-4 --out-dir sw
    [ "$(grep -c "spsa.c" "$out_txt")" = 1 ] || { echo "FAIL: the error is not reported exactly once"; exit 1; } ;;
  sweep_second_config_bad)
    printf '[run]\niterations = 0\n' >bad.toml
    expect 1 "bad.toml: run.iterations: must be at least 1" \
      "$spsarl" sweep --quiet --config "$small" --config bad.toml --out-dir sw ;;
  sweep_resume_with_overwrite)
    expect 1 "--resume and --overwrite contradict each other" \
      "$spsarl" sweep --quiet --config "$small" --resume --overwrite --out-dir sw ;;
  sweep_set_seed)
    expect 1 "--set run.seed=3: a sweep sets run.seed from --seeds" \
      "$spsarl" sweep --quiet --config "$small" --set run.seed=3 --out-dir sw ;;
  sweep_duplicate_seed)
    expect 1 "--seeds 1,0-2: seed 1 is listed twice" "$spsarl" sweep --quiet --config "$small" --seeds 1,0-2 --out-dir sw ;;
  sweep_duplicate_variant)
    expect 1 "--variants: 'all' is listed twice" "$spsarl" sweep --quiet --config "$small" --variants all,all --out-dir sw ;;
  sweep_out_dir_is_file)
    echo x >sw
    expect 1 "--out-dir sw exists and is not a directory" "$spsarl" sweep --quiet --config "$small" --out-dir sw ;;
  # oversized sweeps and seeds
  sweep_seeds_overflow)
    expect 1 "--seeds: 99999999999999999999 is out of range: a seed is 0 .. 9223372036854775807" \
      "$spsarl" sweep --quiet --config "$small" --seeds 99999999999999999999 --out-dir sw ;;
  sweep_seeds_huge_range)
    # 1 GB of address space is far more than a refusal needs; the unfixed sweep grew to 2.1 GB.
    # AddressSanitizer reserves terabytes of shadow memory at start-up, so no ulimit -v fits it.
    if [ "$(ldd "$spsarl" 2>/dev/null | grep -c libasan)" != 0 ]; then echo "SKIP: ulimit -v and ASan exclude each other"; exit 77; fi
    expect 1 "more than the 100000 runs a sweep may have" \
      bash -c 'ulimit -v 1000000; exec "$@"' _ "$spsarl" sweep --quiet --config "$small" --seeds 0-999999999999 --out-dir sw ;;
  sweep_too_many_runs)
    expect 1 "3 variants x 40001 seeds = 120003 runs, more than the 100000" \
      "$spsarl" sweep --quiet --config "$small" --variants output,all,alternating --seeds 0-40000 --out-dir sw ;;
  sweep_seed_range_overflow)
    expect 1 "--seeds: 18446744073709551616 is out of range" \
      "$spsarl" sweep --quiet --config "$small" --seeds 0-18446744073709551616 --out-dir sw ;;
  # --grid: every value checked through the key table before anything is written
  sweep_grid_unknown_key)
    expect 1 "--grid spsa.bogus=1: spsa.bogus: unknown key" \
      "$spsarl" sweep --quiet --config "$small" --grid spsa.bogus=1,2 --grid spsa.c=0.1,0.2 --out-dir sw
    [ "$(grep -c "unknown key" "$out_txt")" = 1 ] || { echo "FAIL: not reported once"; exit 1; } ;;
  sweep_grid_bad_value)
    expect 1 "--grid spsa.c=0: spsa.c: must be positive" \
      "$spsarl" sweep --quiet --config "$small" --grid spsa.l=1e-3,1e-2 --grid spsa.c=0.1,0,-1 --seeds 0-2 --out-dir sw
    grep -qF -- "--grid spsa.c=-1: spsa.c: must be positive" "$out_txt" || { echo "FAIL: -1 not reported"; exit 1; }
    [ "$(grep -c "must be positive" "$out_txt")" = 2 ] || { echo "FAIL: not reported once each"; exit 1; } ;;
  sweep_grid_wrong_type)
    expect 1 "--grid run.iterations=ten: run.iterations: expected an integer" \
      "$spsarl" sweep --quiet --config "$small" --grid run.iterations=5,ten --out-dir sw ;;
  sweep_grid_no_values)
    expect 1 "--grid spsa.c=: no values" "$spsarl" sweep --quiet --config "$small" --grid spsa.c= --out-dir sw ;;
  sweep_grid_no_equals)
    expect 1 "--grid spsa.c: expected section.key=value1,value2" \
      "$spsarl" sweep --quiet --config "$small" --grid spsa.c --out-dir sw ;;
  sweep_grid_empty_value)
    expect 1 "--grid spsa.c=0.1,,0.2: an empty value" \
      "$spsarl" sweep --quiet --config "$small" --grid spsa.c=0.1,,0.2 --out-dir sw ;;
  sweep_grid_duplicate_key)
    expect 1 "--grid spsa.c is given twice" \
      "$spsarl" sweep --quiet --config "$small" --grid spsa.c=0.1 --grid spsa.c=0.2 --out-dir sw ;;
  sweep_grid_duplicate_value)
    expect 1 "the value 0.1 is listed twice" "$spsarl" sweep --quiet --config "$small" --grid spsa.c=0.1,0.1 --out-dir sw ;;
  sweep_grid_same_value_spelled_twice)
    expect 1 "--grid: spsa.l=1e-3 and spsa.l=0.001 give the same config" \
      "$spsarl" sweep --quiet --config "$small" --grid spsa.l=1e-3,0.001 --out-dir sw ;;
  sweep_grid_and_set_same_key)
    expect 1 "--grid spsa.c=0.1,0.2 and --set spsa.c=0.3 both set spsa.c" \
      "$spsarl" sweep --quiet --config "$small" --grid spsa.c=0.1,0.2 --set spsa.c=0.3 --out-dir sw ;;
  sweep_grid_seed)
    expect 1 "a sweep sets run.seed from --seeds; use --seeds" \
      "$spsarl" sweep --quiet --config "$small" --grid run.seed=1,2 --out-dir sw ;;
  sweep_grid_too_large)
    expect 1 "1 configs x 1 variants x 400 grid points x 300 seeds = 120000 runs, more than the 100000" \
      "$spsarl" sweep --quiet --config "$small" --grid "spsa.l=$(seq -s, 1 20)" --grid "spsa.c=$(seq -s, 1 20)" \
      --seeds 0-299 --out-dir sw ;;
  sweep_grid_huge_product)
    # Counted, never enumerated: 10^12 grid points are refused at once in little memory.
    list=$(seq -s, 1 10000)
    # Under AddressSanitizer (terabytes of shadow memory) no ulimit -v fits: check without it.
    limit='ulimit -v 1000000;'
    [ "$(ldd "$spsarl" 2>/dev/null | grep -c libasan)" != 0 ] && limit=''
    expect 1 "1000000000000 grid points x 1 seeds = 1000000000000 runs" \
      bash -c "$limit"' exec "$@"' _ "$spsarl" sweep --quiet --config "$small" --grid "spsa.l=$list" \
      --grid "spsa.c=$list" --grid "spsa.L=$list" --out-dir sw ;;
  # the manifest of a sweep directory is never replaced by another plan's
  sweep_manifest_other_plan)
    "$spsarl" sweep --quiet --config "$small" --seeds 0-1 --out-dir sw || { echo "fixture failed"; exit 1; }
    expect 1 "sw/manifest.json plans another sweep (2 runs" \
      "$spsarl" sweep --quiet --config "$small" --seeds 0-2 --out-dir sw --resume ;;
  sweep_manifest_other_plan_overwrite)
    "$spsarl" sweep --quiet --config "$small" --seeds 0-1 --out-dir sw || { echo "fixture failed"; exit 1; }
    expect 1 "plans another sweep" "$spsarl" sweep --quiet --config "$small" --grid spsa.c=0.2,0.3 --out-dir sw --overwrite ;;
  sweep_manifest_damaged)
    mkdir sw && printf '{"format": "spsarl-sweep-manifest", "runs": [' >sw/manifest.json
    expect 1 "sweep manifest sw/manifest.json: malformed JSON" "$spsarl" sweep --quiet --config "$small" --out-dir sw ;;
  sweep_manifest_not_ours)
    mkdir sw && printf '{"runs": []}\n' >sw/manifest.json
    expect 1 "not an spsarl sweep manifest" "$spsarl" sweep --quiet --config "$small" --out-dir sw ;;
  sweep_tag_bad_characters)
    expect 1 "--tag a/b: may contain only letters, digits" run --config "$small" --tag a/b --out x.h5 ;;
  # messages that name the real cause and its source
  cli_seed_negative)
    expect 2 "--seed: '-1' is not a seed" "$spsarl" train --config "$small" --out x.h5 --seed -1 ;;
  cli_seed_above_toml_range)
    expect 2 "9223372036854775808 is out of range: a seed is 0 .. 9223372036854775807" \
      "$spsarl" train --config "$small" --out x.h5 --seed 9223372036854775808 ;;
  cli_unknown_command)
    expect 2 "unknown command 'trian' (did you mean train?)" "$spsarl" trian --config "$small" ;;
  set_invalid_toml_value)
    expect 1 "--set spsa.c=[1,: spsa.c: the value '[1,' is not valid TOML" run --config "$small" --set 'spsa.c=[1,' --out x.h5 ;;
  set_type_error_blames_set)
    expect 1 "--set run.iterations=ten: run.iterations: expected an integer" run --config "$small" --set run.iterations=ten --out x.h5 ;;
  set_range_error_blames_set)
    expect 1 "--set policy.leaking_rate=2: policy.leaking_rate: must be in (0, 1]" run --config "$small" --set policy.leaking_rate=2 --out x.h5 ;;
  set_integer_overflow)
    expect 1 "--set run.iterations=99999999999999999999: run.iterations: 99999999999999999999 is out of range" \
      run --config "$small" --set run.iterations=99999999999999999999 --out x.h5 ;;
  set_unknown_key_suggestion)
    expect 1 "--set spsa.cc=1: spsa.cc: unknown key (did you mean spsa.c?" run --config "$small" --set spsa.cc=1 --out x.h5 ;;
  set_unknown_section_blames_set)
    expect 1 "--set polcy.head=greedy: polcy: unknown section (did you mean policy?" run --config "$small" --set polcy.head=greedy --out x.h5 ;;
  config_unknown_key_suggestion)
    printf '[spsa]\nalpah = 0.6\n' >c.toml
    expect 1 "c.toml: spsa.alpah: unknown key (did you mean spsa.alpha?" run --config c.toml --out x.h5 ;;
  out_name_too_long)
    expect 1 "longer than the 255 a file name may have (NAME_MAX)" run --config "$small" --out "$(printf 'a%.0s' $(seq 300)).h5" ;;
  checkpoint_sibling_name_too_long)
    # The checkpoint's own name fits, its .ckpt.tmp sibling does not: refused before the log exists.
    expect 1 "longer than the 255 a file name may have" run --config "$small" --out x.h5 --checkpoint "$(printf 'c%.0s' $(seq 248)).ckpt" ;;
  out_sibling_name_too_long)
    # x.h5 fits in 255 bytes, its default checkpoint x.h5.ckpt.prev does not.
    expect 1 "longer than the 255 a file name may have" run --config "$small" --out "$(printf 'o%.0s' $(seq 246)).h5" ;;
  out_path_too_long)
    long=$(printf 'd%.0s' $(seq 250)); p=.; for _ in $(seq 18); do p=$p/$long; done
    expect 1 "longer than the 4095 a path may have (PATH_MAX)" run --config "$small" --out "$p/x.h5" ;;
  # accepted in silence before: now an error, or a one-line warning where nothing is wrong
  resume_with_overwrite)
    fixture
    expect 1 "--resume and --overwrite contradict each other" run --config "$small" --out run.h5 --resume --overwrite ;;
  force_without_resume)
    expect 1 "--force only applies with --resume" run --config "$small" --out x.h5 --force ;;
  seed_and_set_seed)
    expect 1 "--seed 3 and --set run.seed=4 both set run.seed" run --config "$small" --out x.h5 --seed 3 --set run.seed=4 ;;
  variant_and_set_variant)
    expect 1 "--variant all and --set spsa.variant=output both set spsa.variant" run --config "$small" --out x.h5 --variant all --set spsa.variant=output ;;
  method_and_set_method)
    expect 1 "--method q and --set run.method=spsa both set run.method" run --config "$small" --out x.h5 --method q --set run.method=spsa ;;
  out_is_config)
    cp "$small" c.toml
    expect 1 "--out c.toml is the config file --config c.toml" run --config c.toml --out c.toml --overwrite ;;
  checkpoint_is_config)
    cp "$small" c.toml
    expect 1 "--checkpoint ./c.toml is the config file" run --config c.toml --out x.h5 --checkpoint ./c.toml --overwrite ;;
  gains_step_underflow)
    expect 1 "--set spsa.alpha=1e300: spsa.alpha: l_0 = l/(L+k+1)^alpha = 0" run --config "$small" --set spsa.alpha=1e300 --out x.h5 ;;
  gains_perturbation_underflow)
    expect 1 "spsa.gamma: c_11 = c/(k+1)^gamma = 0" run --config "$small" --set spsa.gamma=1e300 --out x.h5 ;;
  sweep_group_size_serial)
    allow_changes=1
    expect 0 "spsarl sweep: warning: --group-size 2 has no effect without an MPI launch" \
      "$spsarl" sweep --quiet --config "$small" --group-size 2 --out-dir sw ;;
  sweep_group_size_above_ranks)
    [ -n "${SPSARL_MPIEXEC:-}" ] || { echo "SKIP: no mpiexec"; exit 77; }
    allow_changes=1
    expect 0 "spsarl sweep: warning: --group-size 3 is larger than the 2 ranks" \
      "$SPSARL_MPIEXEC" --oversubscribe -np 2 "$spsarl" sweep --quiet --config "$small" --group-size 3 --out-dir sw
    [ "$(grep -c "warning" "$out_txt")" = 1 ] || { echo "FAIL: the warning is not printed exactly once"; exit 1; } ;;
  sweep_group_size_not_dividing)
    [ -n "${SPSARL_MPIEXEC:-}" ] || { echo "SKIP: no mpiexec"; exit 77; }
    allow_changes=1
    expect 0 "spsarl sweep: warning: --group-size 2 does not divide the 3 ranks: the last group has 1 rank(s)" \
      "$SPSARL_MPIEXEC" --oversubscribe -np 3 "$spsarl" sweep --quiet --config "$small" --seeds 0-2 --group-size 2 --out-dir sw ;;
  gym_check_index_missing_file)
    # A warning, not an error: a partial copy of the reference set is legitimate.
    cp -r "$here/../data/gym-reference" g && sed -i '2,3s/,acrobot.csv,/,acrobat.csv,/' g/episodes.csv
    expect 0 "warning: episodes.csv:2, column 2 (file): names 'acrobat.csv', which is not a file" "$spsarl" gym-check g
    [ "$(grep -c "acrobat" "$out_txt")" = 1 ] || { echo "FAIL: the warning is not printed once"; exit 1; } ;;
  gym_check_index_absurd_seed)
    cp -r "$here/../data/gym-reference" g && sed -i '3s/^Acrobot-v1,acrobot.csv,1,1,/Acrobot-v1,acrobot.csv,1,-7,/' g/episodes.csv
    expect 1 "episodes.csv:3, column 4 (reset_seed): '-7' is not a seed" "$spsarl" gym-check g ;;
  overwrite_not_a_run_log)  # --overwrite replaces a run log only: anything else is refused, named, unchanged
    fixture run.h5
    "$spsarl" evaluate --log run.h5 --episodes 2 --seed 0 --out ev.h5 >/dev/null || { echo "FAIL: evaluate fixture"; exit 1; }
    echo "my notes" >notes.txt; cp "$small" c.toml
    py 'import h5py; h5py.File("data.h5", "w")["x"] = [1, 2]'
    expect 1 "notes.txt: exists and is a text file, not an spsarl run log" run --config "$small" --out notes.txt --overwrite
    expect 1 "c.toml: exists and is a TOML file" run --config "$small" --out c.toml --overwrite
    expect 1 "ev.h5: exists and is an spsarl evaluation file" run --config "$small" --out ev.h5 --overwrite
    expect 1 "run.h5.ckpt: exists and is an spsarl checkpoint" run --config "$small" --out run.h5.ckpt --overwrite --checkpoint o.ckpt
    expect 1 "data.h5: exists and is an HDF5 file of another kind, not an spsarl run log" run --config "$small" --out data.h5 --overwrite
    # A sweep's --overwrite goes the same way: its run is refused, the file at the log's name kept
    # (the sweep writes its manifest).
    allow_changes=1
    mkdir sw && echo "not a log" >sw/app_small-all-seed0.h5
    expect 1 "sw/app_small-all-seed0.h5: exists and is a text file" \
      "$spsarl" sweep --quiet --config "$small" --seeds 0 --out-dir sw --overwrite
    [ "$(cat sw/app_small-all-seed0.h5)" = "not a log" ] || { echo "FAIL: the sweep replaced a text file"; exit 1; }
    # A run log (and an empty file: nothing to lose) is still replaced.
    run --config "$small" --out run.h5 --overwrite || { echo "FAIL: a run log was not replaced"; exit 1; }
    : >empty.h5; run --config "$small" --out empty.h5 --overwrite || { echo "FAIL: an empty file was not replaced"; exit 1; } ;;
  memory_directions_huge)  # 10^9 directions: refused by the memory estimate before any file, not OOM-killed
    expect 1 "work items" run --config "$small" --set spsa.directions=1000000000 --out d.h5
    grep -qF "spsa.directions (1000000000)" "$out_txt" || { echo "FAIL: the message does not name spsa.directions"; exit 1; }
    [ ! -e d.h5 ] || { echo "FAIL: a log was written"; exit 1; } ;;
  *)
    echo "unknown case '$case'"
    exit 2 ;;
esac
echo "ok [$case]"
