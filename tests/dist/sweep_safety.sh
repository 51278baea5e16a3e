#!/usr/bin/env bash
# Sweeps never mistake another run's log for a finished run, never let two configs share a log,
# and never hang when the root cannot create the output directory. `train` refuses a checkpoint
# path that would overwrite its own log.
# usage: sweep_safety.sh SPSARL MPIEXEC WORKDIR CONFIG
set -uo pipefail
spsarl=$1 mpiexec=$2 work=$3 cfg=$4
rm -rf "$work" && mkdir -p "$work/a" "$work/b"
fail() { echo "FAIL: $*"; exit 1; }
cp "$cfg" "$work/a/run.toml"
sed 's/^directions = .*/directions = 3/' "$cfg" > "$work/b/run.toml"
small=(--set run.iterations=5)

out=$("$spsarl" sweep --config "$work/a/run.toml" --config "$work/b/run.toml" "${small[@]}" --out-dir "$work/o" 2>&1)
[ $? -eq 1 ] && grep -q "would both write" <<<"$out" || fail "configs of the same name were not refused: $out"

"$spsarl" sweep --config "$work/a/run.toml" "${small[@]}" --out-dir "$work/o" --quiet || fail "first sweep"
before=$(sha256sum "$work"/o/*)
out=$("$spsarl" sweep --config "$work/a/run.toml" "${small[@]}" --set spsa.c=0.3 --out-dir "$work/o" 2>&1)
[ $? -eq 1 ] && grep -q "plans another sweep" <<<"$out" || fail "a changed --set passed the manifest: $out"
[ "$before" = "$(sha256sum "$work"/o/*)" ] || fail "files changed"
# Without a manifest (a directory of an older sweep) the log itself still refuses it.
mv "$work/o/manifest.json" "$work/manifest.json"
before=$(sha256sum "$work"/o/*)
out=$("$spsarl" sweep --config "$work/a/run.toml" "${small[@]}" --set spsa.c=0.3 --out-dir "$work/o" 2>&1)
[ $? -eq 1 ] && grep -q "holds a run of another config" <<<"$out" || fail "a changed --set was taken as done: $out"
mv "$work/manifest.json" "$work/o/manifest.json"
out=$("$spsarl" sweep --config "$work/a/run.toml" "${small[@]}" --out-dir "$work/o" 2>&1)
[ $? -eq 0 ] && grep -q "already completed" <<<"$out" || fail "the same run was not skipped: $out"

touch "$work/afile"
timeout 30 "$mpiexec" --oversubscribe -np 2 "$spsarl" sweep --config "$work/a/run.toml" --out-dir "$work/afile/runs" \
  >"$work/mpi.txt" 2>&1
rc=$?
[ $rc -ne 0 ] && [ $rc -ne 124 ] || fail "unwritable --out-dir under MPI: exit $rc"
grep -q "cannot create directories" "$work/mpi.txt" || fail "no message: $(cat "$work/mpi.txt")"

"$spsarl" train --config "$work/a/run.toml" "${small[@]}" --out "$work/x.h5" --checkpoint "$work/x.h5" 2>"$work/err.txt"
[ $? -eq 1 ] && grep -q "would overwrite the log" "$work/err.txt" || fail "checkpoint over the log: $(cat "$work/err.txt")"
[ ! -e "$work/x.h5" ] || fail "x.h5 was created"
echo "ok: sweep and checkpoint safety"
