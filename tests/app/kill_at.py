#!/usr/bin/python3
"""Send SIGNAL to a running `spsarl train` once its log has at least ROWS iteration rows, then
(for SIGKILL) check that h5py opens the log of the dead writer as it is, before any resume.

usage: kill_at.py LOG PID ROWS SIGNAL(KILL|TERM|USR1|...) [--group]
With --group SIGKILL goes to PID and all its descendants at once (an mpirun and its ranks:
OpenMPI puts each rank in a process group of its own, and ranks outlive a killed mpirun, so
neither a process-group kill nor killing mpirun alone would stop them); SIGTERM goes to the
descendants only (every rank, as a batch scheduler's SIGTERM); so does any other signal.
Prints the row count seen after the signal; exit 1 if the run ended before ROWS rows."""
import os
import signal
import sys
import time

os.environ["HDF5_USE_FILE_LOCKING"] = "FALSE"  # the writer holds a lock while it is alive
import h5py  # noqa: E402


def rows_and_status(path):
    with h5py.File(path, "r") as f:
        g = f["runs"][list(f["runs"])[0]]
        return len(g["iterations"]["iteration"]), g.attrs["status"]


def state(pid):
    """(state letter, parent pid) of a live process, None when gone. A zombie counts as gone:
    the killed process is the shell's child, not ours, so we cannot reap it."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return None if fields[0] in "ZX" else (fields[0], int(fields[1]))
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return None


def tree(pid):
    """pid and its live descendants."""
    parent = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            st = state(int(entry))
            if st is not None:
                parent[int(entry)] = st[1]
    out, frontier = [pid], [pid]
    while frontier:
        frontier = [p for p, pp in parent.items() if pp in frontier]
        out += frontier
    return out


def send(pids, signum):
    for p in pids:
        try:
            os.kill(p, signum)
        except ProcessLookupError:
            pass


def main(log, pid, target, sig, group):
    pid, target = int(pid), int(target)
    signum = getattr(signal, "SIG" + sig)
    deadline = time.time() + 120
    while True:
        if time.time() > deadline:
            sys.exit(f"timeout waiting for {target} rows in {log}")
        try:
            n, status = rows_and_status(log)
        except (OSError, KeyError, IndexError, RuntimeError, ValueError):
            # Not created yet, or read in the middle of a flush (a live file without SWMR can
            # show half-written metadata, e.g. h5py's "addr overflow"): retry.
            n, status = -1, ""
        if n >= target:
            break
        if status not in ("", "running") or (n >= 0 and state(pid) is None):
            sys.exit(f"the run ended ({status!r}, {n} rows) before reaching {target} rows")
        time.sleep(0.002)
    # SIGTERM (any signal but SIGKILL) under --group goes to the ranks only (mpirun's
    # descendants), as a batch scheduler signals every task of a job; mpirun's own SIGTERM
    # handling is not what is tested.
    if group:
        victims = tree(pid) if signum == signal.SIGKILL else tree(pid)[1:]
    else:
        victims = [pid]
    send(victims, signum)
    if signum == signal.SIGKILL:
        # h5py must open the log of the killed writer as is (no h5clear, no SWMR).
        t_end = time.time() + 30
        while any(state(p) is not None for p in victims) and time.time() < t_end:
            time.sleep(0.01)
        if any(state(p) is not None for p in victims):
            sys.exit(f"processes {victims} still alive 30 s after kill -9")
        n_after, status = rows_and_status(log)
        print(f"kill -9 at >= {target} rows: log opens after the kill with {n_after} rows, status {status}")
    else:
        print(f"SIG{sig} sent at >= {target} rows")


if __name__ == "__main__":
    if len(sys.argv) not in (5, 6):
        sys.exit(__doc__)
    main(*sys.argv[1:5], group=len(sys.argv) == 6 and sys.argv[5] == "--group")
