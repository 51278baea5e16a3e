#!/usr/bin/env bash
# A multi-node `spsarl sweep` under SLURM that survives its time limit: SLURM sends SIGUSR1 to
# this batch shell 120 s before the limit, the shell forwards it to the srun step, every spsarl
# rank stops cleanly between two iterations (final checkpoint, status "interrupted"), and the
# job requeues itself; the next launch runs the same `sweep --resume`, which skips completed runs
# and continues the interrupted ones bit-identically. See experiments/slurm/README.md.
#
# usage: sbatch [--nodes N --ntasks-per-node T ...] experiments/slurm/sweep.sbatch SWEEP_OPTIONS...
#   e.g. sbatch --nodes 4 experiments/slurm/sweep.sbatch --config experiments/configs/acrobot_stochastic.toml \
#          --variants all,output --seeds 0-31 --group-size 2 --out-dir /shared/runs/acrobot
# environment: SPSARL (default build/release/spsarl in the submit directory), SPSARL_GROUP_SIZE
#   (used when the options have no --group-size), SPSARL_MAX_RESTARTS (default 20), SRUN (the
#   launcher and its options, split on spaces; default srun, e.g. "srun --mpi=pmix" where the
#   site's MpiDefault is none; the local test puts an mpirun shim here).
#SBATCH --job-name=spsarl-sweep
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=16
#SBATCH --time=04:00:00
#SBATCH --signal=B:USR1@120
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=spsarl-sweep-%j.out
set -uo pipefail
cd "${SLURM_SUBMIT_DIR:-.}" || exit 1
spsarl=${SPSARL:-build/release/spsarl}
read -r -a srun_cmd <<<"${SRUN:-srun}"
max_restarts=${SPSARL_MAX_RESTARTS:-20}
[ -x "$spsarl" ] || { echo "sweep.sbatch: $spsarl is not an executable (set SPSARL)" >&2; exit 1; }

out_dir="" has_group=0 prev=""
for a in "$@"; do
  case $prev in --out-dir) out_dir=$a ;; esac
  case $a in --out-dir=*) out_dir=${a#--out-dir=} ;; --group-size|--group-size=*) has_group=1 ;; esac
  prev=$a
done
[ -n "$out_dir" ] || { echo "sweep.sbatch: the sweep options need --out-dir DIR on a filesystem every node shares" >&2; exit 1; }
group=()
[ "$has_group" = 1 ] || group=(--group-size "${SPSARL_GROUP_SIZE:-1}")

# The signal reaches this shell only (B:); a trap runs once the foreground command returns, so
# srun runs in the background and the shell waits for it, forwarding the signal to the step.
stopping=0 step=""
on_time_limit() {
  stopping=1
  echo "sweep.sbatch: $(date -u +%FT%TZ) time limit near: asking every rank to stop after its current iteration"
  [ -n "$step" ] && kill -USR1 "$step" 2>/dev/null
}
trap on_time_limit USR1
trap 'stopping=0; [ -n "$step" ] && kill -TERM "$step" 2>/dev/null' TERM  # scancel: stop, no requeue

echo "sweep.sbatch: job ${SLURM_JOB_ID:-?} launch $((${SLURM_RESTART_COUNT:-0} + 1)), ${SLURM_NTASKS:-?} ranks, logs and manifest in $out_dir"
# --resume from the first launch on: a fresh directory has nothing to resume, and a requeued
# launch must not start completed or checkpointed runs again.
"${srun_cmd[@]}" --kill-on-bad-exit=1 "$spsarl" sweep --resume "${group[@]}" "$@" &
step=$!
rc=0
while true; do
  wait "$step"
  rc=$?
  # wait returns early (status > 128) when a trapped signal arrives; the step is still running.
  kill -0 "$step" 2>/dev/null || break
done
echo "sweep.sbatch: srun exited $rc"

unfinished() { grep -Eq '"status": "(planned|running|interrupted)"' "$out_dir/manifest.json" 2>/dev/null; }
if [ "$stopping" = 1 ] && unfinished; then
  if [ "${SLURM_RESTART_COUNT:-0}" -ge "$max_restarts" ]; then
    echo "sweep.sbatch: $max_restarts restarts already; not requeueing (resubmit to continue)" >&2
    exit 1
  fi
  echo "sweep.sbatch: requeueing job ${SLURM_JOB_ID:-?}; its next launch resumes the sweep"
  scontrol requeue "${SLURM_JOB_ID:?}" && exit 0
  echo "sweep.sbatch: scontrol requeue failed; resubmit with the same command to resume" >&2
  exit 1
fi
exit "$rc"
