#!/usr/bin/env bash
# experiments/slurm/sweep.sbatch on a real one-node SLURM cluster started here (as root): munged,
# slurmctld and slurmd with a generated slurm.conf, munge key, state, spool, logs and pid files,
# all in WORKDIR, on ports no system SLURM uses. srun launches the ranks (--mpi=pmix). Two
# scenarios, each submitted with `sbatch --wait`, must end with logs bit-identical to an
# uninterrupted sweep and a manifest of completed runs:
#   requeue:    `scontrol requeue` of the running job (SIGTERM to every rank, SLURM requeues it);
#   time limit: `--time=1 --signal=B:USR1@59`: SLURM signals the batch shell, the script stops the
#               ranks and requeues its own job.
# Exits 77 (skipped) when the cluster cannot be started: not root, slurm-wlm or munge missing,
# no PMIx support in srun, or a daemon that does not come up. Every daemon it started is stopped
# by pid on exit, also on failure.
# usage: slurm_real.sh SPSARL MPIEXEC WORKDIR SBATCH_SCRIPT CONFIG
set -uo pipefail
spsarl=$1 mpiexec=$2 work=$3 script=$4 cfg=$5
here=$(cd "$(dirname "$0")" && pwd)
start_s=$SECONDS
skip() { echo "SKIP: $*"; exit 77; }
[ "$(id -u)" = 0 ] || skip "not root: the case runs munged, slurmctld and slurmd itself"
export PATH="$PATH:/usr/sbin:/sbin"
for c in munged mungekey munge unmunge slurmctld slurmd sbatch srun scontrol squeue sinfo; do
  command -v "$c" >/dev/null || skip "$c not found (apt-get install slurm-wlm munge)"
done
# A job around the test (CI under SLURM) must not leak into this cluster's commands.
while read -r v; do unset "$v"; done < <(compgen -e | grep '^SLURM_')

rm -rf "$work" && mkdir -p "$work"/{etc,state,spool,log,run,munge-run} || exit 1
work=$(cd "$work" && pwd)
mkdir -m 700 "$work/munge" && chmod 755 "$work/munge-run"
dump() {
  for f in "$work"/*/spsarl-sweep-*.out; do [ -e "$f" ] && { echo "--- $f"; cat "$f"; }; done
  for f in "$work"/log/*.log "$work"/log/*.txt; do [ -s "$f" ] && { echo "--- $f (end)"; tail -n 25 "$f"; }; done
}
fail() { echo "FAIL: $*"; dump; exit 1; }

pids=() sbatch_pids=()
declare -A daemon_of  # pid -> name, for the messages
cleanup() {
  local p
  for p in "${sbatch_pids[@]}"; do kill "$p" 2>/dev/null; done
  if [ -n "${ctld_pid:-}" ] && kill -0 "$ctld_pid" 2>/dev/null; then
    local jobs
    jobs=$(squeue -h -o %i 2>/dev/null)
    if [ -n "$jobs" ]; then
      # shellcheck disable=SC2086
      scancel $jobs 2>/dev/null
      for _ in $(seq 1 60); do [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break; sleep 0.5; done
    fi
  fi
  # Reverse start order: slurmd, slurmctld, munged.
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill -TERM "${pids[i]}" 2>/dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$p" 2>/dev/null
    wait "$p" 2>/dev/null
  done
}
trap cleanup EXIT
trap 'exit 143' TERM INT  # through the EXIT trap

# Two free TCP ports (slurmctld, slurmd), away from SLURM's defaults 6817/6818.
ports=$(/usr/bin/python3 - <<'PY'
import socket
for base in range(26817, 27817, 2):
    socks = []
    try:
        for p in (base, base + 1):
            s = socket.socket(); s.bind(("", p)); socks.append(s)
        print(base, base + 1); break
    except OSError:
        pass
    finally:
        for s in socks: s.close()
PY
)
read -r ctld_port slurmd_port <<<"$ports"
[ -n "${slurmd_port:-}" ] || skip "no free port pair in 26817-27817"
node=$(hostname -s)
cpus=$(slurmd -C 2>/dev/null | sed -n 's/.* CPUs=\([0-9]*\).*/\1/p' | head -n 1)
[ -n "$cpus" ] || skip "slurmd -C reports no CPU count"

# munge: a fresh key; the socket's directory must be searchable by all (munged checks it).
sock=$work/munge-run/munge.socket
mungekey -c -k "$work/munge/munge.key" >"$work/log/mungekey.txt" 2>&1 || skip "mungekey failed: $(cat "$work/log/mungekey.txt")"
munged -F --socket="$sock" --key-file="$work/munge/munge.key" --pid-file="$work/run/munged.pid" \
       --log-file="$work/log/munged.log" --seed-file="$work/munge/munged.seed" >"$work/log/munged.txt" 2>&1 &
pids+=($!)
daemon_of[$!]=munged
for _ in $(seq 1 50); do munge -n -S "$sock" 2>/dev/null | unmunge -S "$sock" >/dev/null 2>&1 && break; sleep 0.1; done
munge -n -S "$sock" 2>/dev/null | unmunge -S "$sock" >/dev/null 2>&1 || { dump; skip "munged did not start"; }

# No cgroups (a container may have none): processes tracked by parent pid, no task binding,
# no accounting. The node is this host at 127.0.0.1 (no DNS needed) with `slurmd -C`'s CPUs.
# cred_expire=5: a requeued job may start again after 6 s (the default is 120 s);
# sched_interval=1: the scheduler notices that at once (default 60 s). MinJobAge=10: `sbatch
# --wait` polls every 2 s, then every 8 s (it waits longer only when jobs are kept longer).
export SLURM_CONF=$work/etc/slurm.conf
cat >"$SLURM_CONF" <<EOF
ClusterName=spsarltest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock,cred_expire=5
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/run/slurmctld.pid
SlurmdPidFile=$work/run/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
SchedulerParameters=sched_interval=1
ReturnToService=2
KillWait=10
MinJobAge=10
InactiveLimit=0
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=spsarl Nodes=$node Default=YES MaxTime=INFINITE State=UP OverSubscribe=FORCE:4
EOF
slurmctld -D -f "$SLURM_CONF" >"$work/log/slurmctld.txt" 2>&1 &
ctld_pid=$!
pids+=("$ctld_pid")
daemon_of[$ctld_pid]=slurmctld
slurmd -D -N "$node" -f "$SLURM_CONF" >"$work/log/slurmd.txt" 2>&1 &
pids+=($!)
daemon_of[$!]=slurmd
for _ in $(seq 1 60); do
  [ "$(sinfo -h -n "$node" -o %T 2>/dev/null)" = idle ] && break
  for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null || { dump; skip "${daemon_of[$p]} exited at start (its log is above)"; }; done
  sleep 0.5
done
[ "$(sinfo -h -n "$node" -o %T 2>/dev/null)" = idle ] || { dump; skip "node $node not idle after 30 s: $(sinfo -h -N 2>&1)"; }
srun --mpi=list 2>&1 | grep -q pmix || skip "srun has no PMIx plugin (srun --mpi=list: $(srun --mpi=list 2>&1 | tr '\n' ' '))"
echo "cluster up: $node, $cpus CPUs, ports $ctld_port/$slurmd_port, in $((SECONDS - start_s)) s"

# SLURM checks time limits every 30 s (PERIODIC_TIMEOUT) and signals a job at the first check
# within warn + 30 s of its limit: with --time=1 --signal=B:USR1@59, at the first check after
# the start. This probe's signal shows when the checks happen; the time-limit scenario is
# submitted so that a check falls a few seconds into its sweep. It sleeps meanwhile (and the
# requeue scenario and the reference sweep run).
sbatch --parsable --time=1 --signal=B:USR1@59 -o "$work/log/probe.txt" -J probe \
  --wrap 'trap "date +%s.%N; exit 0" USR1; sleep 120 & wait' >"$work/log/probe_id.txt" || fail "probe submit"

opts=(--config "$cfg" --seeds 0-3 --group-size 1 --set run.iterations=2000)

export SPSARL=$spsarl SRUN="srun --mpi=pmix"
# submit NAME SBATCH_OPTIONS...: sbatch --wait in the background in $work/NAME; sets job, sb_pid.
submit() {
  local name=$1
  shift
  mkdir -p "$work/$name"
  (cd "$work/$name" && exec sbatch --wait --parsable --nodes=1 --ntasks-per-node=2 "$@" "$script" \
     "${opts[@]}" --out-dir "$work/$name/runs" >sbatch.txt 2>sbatch.err) &
  sb_pid=$!
  sbatch_pids+=("$sb_pid")
  job=""
  for _ in $(seq 1 100); do job=$(head -n 1 "$work/$name/sbatch.txt" 2>/dev/null); [ -n "$job" ] && break; sleep 0.1; done
  [[ $job =~ ^[0-9]+$ ]] || fail "$name: no job id from sbatch: $(cat "$work/$name/sbatch.err")"
}
# job_field JOB FIELD [FILE]: a field of `scontrol show job` (live, or as saved in FILE).
job_field() {
  { if [ -n "${3:-}" ]; then cat "$3"; else scontrol show job "$1" 2>/dev/null; fi; } |
    tr ' ' '\n' | sed -n "s/^$2=//p" | head -n 1
}
# finish NAME: wait for sbatch --wait; save the job's record before SLURM forgets it.
finish() {
  wait "$sb_pid"
  rc=$?
  scontrol show job "$job" >"$work/$1/job.txt" 2>&1
  [ "$rc" = 0 ] || fail "$1: sbatch --wait exited $rc"
}
# check NAME: the job ran twice and its sweep matches the reference.
check() {
  local name=$1 out=$work/$1/spsarl-sweep-$job.out rec=$work/$1/job.txt n
  [ -f "$out" ] || fail "$name: no $out"
  grep -q "launch 1," "$out" && grep -q "launch 2," "$out" || fail "$name: not two launches"
  ! grep -q "launch 3," "$out" || fail "$name: a third launch"
  [ "$(job_field "$job" Restarts "$rec")" = 1 ] || fail "$name: Restarts $(job_field "$job" Restarts "$rec"), not 1"
  sed -n '/launch 1,/,/launch 2,/p' "$out" | grep -q -- '-> interrupted' || fail "$name: no run was interrupted mid-run"
  # Resumed, not restarted (a rerun from scratch would also give identical logs): a log whose
  # second session (sessions/first_iteration) began past iteration 0, and none with three.
  /usr/bin/python3 - "$work/$name"/runs/*.h5 <<'PY' || fail "$name: launch 2 did not continue a run from its checkpoint"
import sys, h5py
resumed = 0
for path in sys.argv[1:]:
    with h5py.File(path, "r") as h:
        for run in h["runs"].values():
            first = [int(i) for i in run["sessions"]["first_iteration"][()]]
            print(f"  {run.name[6:]}: sessions start at iterations {first}")
            if len(first) > 2:
                sys.exit(1)
            resumed += len(first) == 2 and first[1] > 0
sys.exit(0 if resumed else 1)
PY
  for ref in "$work"/reference/*.h5; do
    /usr/bin/python3 "$here/compare_logs.py" "$ref" "$work/$name/runs/$(basename "$ref")" || fail "$name: $(basename "$ref") differs"
  done
  n=$(grep -c '"status": "completed"' "$work/$name/runs/manifest.json")
  [ "$n" = 4 ] || fail "$name: $n of 4 runs completed in the manifest"
  [ "$(job_field "$job" JobState "$rec")" = COMPLETED ] || fail "$name: job state $(job_field "$job" JobState "$rec")"
  echo "ok: $name: completed in two launches, logs identical and 4 runs completed, at $((SECONDS - start_s)) s"
}

# 1. scontrol requeue of the running job, once the sweep has written a checkpoint.
submit requeue
for _ in $(seq 1 600); do compgen -G "$work/requeue/runs/*.ckpt" >/dev/null && break; sleep 0.1; done
compgen -G "$work/requeue/runs/*.ckpt" >/dev/null || fail "requeue: no checkpoint after 60 s"
[ "$(job_field "$job" JobState)" = RUNNING ] || fail "requeue: job $job is $(job_field "$job" JobState)"
scontrol requeue "$job" || fail "scontrol requeue $job"
finish requeue
grep -q "by SIGTERM" "$work/requeue/spsarl-sweep-$job.out" || fail "requeue: the ranks did not stop on SIGTERM"

# The uninterrupted sweep, run while the time-limit scenario waits for SLURM's next check.
"$mpiexec" --oversubscribe -np 2 "$spsarl" sweep "${opts[@]}" --out-dir "$work/reference" --quiet || fail "reference"
echo "reference sweep (mpirun) done at $((SECONDS - start_s)) s"
check requeue

# 2. The time limit: SLURM's own --signal. Wait for the probe, then submit ~5 s before a check.
for _ in $(seq 1 700); do [ -s "$work/log/probe.txt" ] && break; sleep 0.1; done
t_check=$(head -n 1 "$work/log/probe.txt")
[[ $t_check =~ ^[0-9]+\.[0-9]+$ ]] || fail "the probe job was not signalled within 70 s"
delay=$(awk -v c="$t_check" -v now="$(date +%s.%N)" -v lead=5 \
  'BEGIN { t = c - lead; while (t < now + 0.2) t += 30; printf "%.2f", t - now }')
echo "time-limit checks at $t_check + 30 k; submitting in $delay s"
sleep "$delay"
submit timelimit --time=1 --signal=B:USR1@59
out=$work/timelimit/spsarl-sweep-$job.out
# Once the script has requeued the job, its second launch gets a limit it cannot reach.
for _ in $(seq 1 900); do [ "$(job_field "$job" Restarts)" = 1 ] && break; sleep 0.1; done
[ "$(job_field "$job" Restarts)" = 1 ] || fail "timelimit: job $job not requeued after 90 s"
scontrol update JobId="$job" TimeLimit=10 || fail "scontrol update TimeLimit"
finish timelimit
grep -q "time limit near" "$out" || fail "timelimit: the batch shell got no SIGUSR1"
grep -q "srun exited 130" "$out" || fail "timelimit: the ranks did not stop with 130"
grep -q "requeueing job $job" "$out" || fail "timelimit: the script did not requeue"
check timelimit
echo "ok: sweep.sbatch on a real SLURM: requeue and time-limit signal, resumed bit-identically ($((SECONDS - start_s)) s)"
