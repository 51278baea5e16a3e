#!/usr/bin/env bash
# experiments/slurm/sweep.sbatch without SLURM: shellcheck/bash -n, then its command lines run
# locally with a fake `srun` (mpirun -np $SLURM_NTASKS) and a fake `scontrol` that records the
# requeue. SIGUSR1 to the batch shell mid-run (what `--signal=B:USR1@120` does) must stop every
# rank cleanly and requeue; the "requeued" launch resumes and ends with logs bit-identical to an
# uninterrupted sweep and a manifest of completed runs.
# usage: slurm_sweep.sh SPSARL MPIEXEC WORKDIR SBATCH_SCRIPT CONFIG
set -uo pipefail
spsarl=$1 mpiexec=$2 work=$3 script=$4 cfg=$5
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work/bin"
fail() { echo "FAIL: $*"; exit 1; }
bash -n "$script" || fail "bash -n"
if command -v shellcheck >/dev/null; then shellcheck -S warning "$script" || fail "shellcheck"; fi
grep -q '^#SBATCH --signal=B:USR1@' "$script" && grep -q '^#SBATCH --requeue' "$script" || fail "SBATCH directives"

# srun [--opt=... | -n N]... PROGRAM ARGS...: mpirun with SLURM_NTASKS ranks.
cat >"$work/bin/srun" <<SH
#!/usr/bin/env bash
while [ \$# -gt 0 ]; do case \$1 in -n) shift 2 ;; -*) shift ;; *) break ;; esac; done
exec "$mpiexec" --oversubscribe -np "\${SLURM_NTASKS:-2}" "\$@"
SH
cat >"$work/bin/scontrol" <<SH
#!/usr/bin/env bash
echo "\$*" >>"$work/scontrol.txt"
SH
chmod +x "$work/bin/srun" "$work/bin/scontrol"
opts=(--config "$cfg" --seeds 0-3 --group-size 1)
# job RESTART_COUNT: the batch script as SLURM would start it (an array, so the background job
# below is the batch shell itself and not a function's subshell).
job() {
  launch=(env PATH="$work/bin:$PATH" SLURM_JOB_ID=4242 SLURM_NTASKS=2 SLURM_SUBMIT_DIR="$work"
          SLURM_RESTART_COUNT="$1" SPSARL="$spsarl" bash "$script" "${opts[@]}" --out-dir "$work/shared/runs")
}

"$mpiexec" --oversubscribe -np 2 "$spsarl" sweep "${opts[@]}" --out-dir "$work/reference" --quiet || fail "reference"

job 0
"${launch[@]}" >"$work/launch1.txt" 2>&1 &
pid=$!
for _ in $(seq 1 1500); do compgen -G "$work/shared/runs/*.ckpt" >/dev/null && break; sleep 0.02; done
kill -USR1 $pid
wait $pid
rc=$?
cat "$work/launch1.txt"
[ "$rc" -eq 0 ] || fail "first launch exited $rc"
grep -q "^requeue 4242$" "$work/scontrol.txt" 2>/dev/null || fail "no requeue"
grep -q "srun exited 130" "$work/launch1.txt" || fail "the ranks did not stop with 130"
grep -Eq '"status": "interrupted"' "$work/shared/runs/manifest.json" || fail "no interrupted run in the manifest"

rm -f "$work/scontrol.txt"
job 1
"${launch[@]}" >"$work/launch2.txt" 2>&1 || { cat "$work/launch2.txt"; fail "second launch"; }
cat "$work/launch2.txt"
[ ! -e "$work/scontrol.txt" ] || fail "a finished sweep requeued itself"
for ref in "$work"/reference/*.h5; do
  /usr/bin/python3 "$here/compare_logs.py" "$ref" "$work/shared/runs/$(basename "$ref")" || fail "$(basename "$ref") differs"
done
n=$(grep -c '"status": "completed"' "$work/shared/runs/manifest.json")
[ "$n" = 4 ] || fail "$n of 4 runs completed in the manifest"
echo "ok: sbatch script: signal, requeue, resume"
