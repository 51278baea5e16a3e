#!/usr/bin/env bash
# The sweep manifest under mpirun -np 2 (two groups of one rank): all runs planned at the start,
# interrupted runs marked "interrupted" (exit 130) with never-started ones still "planned" after
# a SIGUSR1, every run "completed" after `sweep --resume`; a sweep of another plan into the
# directory is refused and changes nothing; after a kill -9 the runs left "running" become
# "interrupted" and the resume completes them.
# usage: sweep_manifest.sh SPSARL MPIEXEC WORKDIR CONFIG
set -uo pipefail
spsarl=$1 mpiexec=$2 work=$3 cfg=$4
rm -rf "$work" && mkdir -p "$work"
# A rank killed by SIGKILL cannot unlink its shared-memory segment: keep OpenMPI's segments in
# $work (removed with it) instead of leaving them in /dev/shm.
export OMPI_MCA_btl_vader_backing_directory=$work
fail() { echo "FAIL: $*"; exit 1; }
d=$work/m
cmd=("$mpiexec" --oversubscribe -np 2 "$spsarl" sweep --config "$cfg" --seeds 0-3 --out-dir "$d" --quiet)
sweep() { "${cmd[@]}" "$@"; }
statuses() {  # statuses [EXPECTED_COUNTS_PY_EXPR]: prints status per run, checks the expression
  /usr/bin/python3 - "$d/manifest.json" "$1" <<'PY'
import collections, json, sys
m = json.load(open(sys.argv[1]))
runs = m["runs"]
c = collections.Counter(r["status"] for r in runs)
print({r["name"]: (r["status"], r["exit_code"], r["message"]) for r in runs})
ok = eval("(" + sys.argv[2] + ")", {"c": c, "runs": runs, "m": m})
sys.exit(0 if ok else f"FAIL: manifest statuses {dict(c)} do not satisfy {sys.argv[2]}")
PY
}
wait_for_checkpoint() {
  for _ in $(seq 1 1500); do
    compgen -G "$d/*.ckpt" >/dev/null && return 0
    sleep 0.02
  done
  return 1
}

"${cmd[@]}" &  # mpirun itself in the background (not a function's subshell), so the signal reaches it
pid=$!
wait_for_checkpoint || fail "no checkpoint appeared"
statuses 'c["running"] >= 1 and len(runs) == 4' || exit 1
kill -USR1 $pid
wait $pid
rc=$?
echo "interrupted sweep exited $rc"
[ "$rc" -ne 0 ] || fail "the sweep finished before the interrupt; nothing was tested"
statuses 'c["interrupted"] >= 1 and c["running"] == 0 and c["completed"] + c["interrupted"] + c["planned"] == 4 and
          all(r["exit_code"] == 130 and r["message"] for r in runs if r["status"] == "interrupted")' || exit 1

# Another plan (more seeds) into the same directory: refused before anything is touched.
before=$(cd "$d" && sha256sum ./*)
out=$("$spsarl" sweep --config "$cfg" --seeds 0-4 --out-dir "$d" --resume 2>&1)
[ $? -eq 1 ] && grep -q "plans another sweep" <<<"$out" || fail "another plan was not refused: $out"
[ "$before" = "$(cd "$d" && sha256sum ./*)" ] || fail "the refused sweep changed files"

sweep --resume || fail "resumed sweep"
statuses 'c["completed"] == 4 and all(r["exit_code"] in (0, None) for r in runs)' || exit 1

# kill -9 of the whole job: its runs stay "running" until the next sweep marks them.
rm -rf "$d"
"${cmd[@]}" &
pid=$!
wait_for_checkpoint || fail "no checkpoint appeared (kill -9 case)"
ranks=$(pgrep -P $pid) || true
kill -KILL $pid ${ranks:-} 2>/dev/null
wait $pid 2>/dev/null
sleep 1
statuses 'c["running"] >= 1' || exit 1
sweep --resume >"$work/after_kill.txt" 2>&1 || { cat "$work/after_kill.txt"; fail "resume after kill -9"; }
cat "$work/after_kill.txt"
grep -q "were still 'running' in its manifest" "$work/after_kill.txt" || fail "runs of the killed job not marked interrupted"
statuses 'c["completed"] == 4' || exit 1
echo "ok: sweep manifest"
