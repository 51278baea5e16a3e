#!/usr/bin/env bash
# One workflow case (CTest "workflow.<case>", label "app"; the list is read from this file's
# `case` labels by tests.cmake): the sweep's live progress and final table, extending a sweep
# with more seeds, `evaluate`'s defaults, `export --csv`, and command-line errors in spsarl's
# voice. Every refusal must leave every file byte-identical.
# usage: workflow.sh SPSARL MPIEXEC WORKDIR CASE
set -uo pipefail
spsarl=$1 mpiexec=$2 work=$3 case=$4
here=$(cd "$(dirname "$0")" && pwd)
small=$here/configs/small.toml
compare=$here/../dist/compare_logs.py
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
# long.toml cut to 150 iterations: a run of a second or two, so a sweep shows its progress.
sed 's/^iterations = .*/iterations = 150/' "$here/configs/long.toml" >"$work.long.toml" && long=$work.long.toml
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
py() { /usr/bin/python3 -c "$@"; }
fail() { echo "FAIL [$case]: $*"; exit 1; }
snapshot() { find . -type f -print0 | LC_ALL=C sort -z | xargs -0 -r sha256sum; }
# expect RC MESSAGE CMD...: CMD's exit code and a substring of its output; no file changes.
expect() {
  local want_rc=$1 msg=$2 before rc=0
  shift 2
  before=$(snapshot)
  "$@" >"$work.out" 2>&1 || rc=$?
  cat "$work.out"
  [ "$rc" = "$want_rc" ] || fail "exit code $rc, expected $want_rc"
  grep -qF -- "$msg" "$work.out" || fail "output lacks '$msg'"
  [ "$before" = "$(snapshot)" ] || fail "files changed"
}
same_logs() {  # same_logs DIR_A DIR_B [OPTION]: every log of A equals B's of the same name, bit for bit
  local n=0
  for a in "$1"/*.h5; do
    /usr/bin/python3 "$compare" --full ${3:-} "$a" "$2/$(basename "$a")" || fail "$a differs from $2/$(basename "$a")"
    n=$((n + 1))
  done
  [ "$n" -gt 0 ] || fail "no logs in $1"
}
no_escapes() { ! grep -q $'[\r\x1b]' "$1" || fail "$1 has carriage returns or escape codes"; }

case "$case" in
  # --- sweep progress -------------------------------------------------------------------------
  sweep_progress_plain)  # stdout a file: plain lines, the counts, a running run's iteration, the table
    "$spsarl" sweep --config "$long" --seeds 0-2 --out-dir sw >out.txt 2>err.txt || fail "sweep failed: $(cat err.txt)"
    cat out.txt
    no_escapes out.txt
    grep -qE '^sweep: [0-9]+/3 runs done, [0-9]+ running, [0-9]+ left; ETA ' out.txt || fail "no progress line"
    grep -qE 'running: run [0-9]/3 app_long-alternating-seed[0-9]: iteration [0-9]+/150' out.txt ||
      fail "no running run's iteration"
    grep -q '^sweep: final scores (3 runs' out.txt || fail "no final table"
    [ "$(grep -cE '^app_long-alternating-seed[0-2] +completed +150/150 ' out.txt)" = 3 ] || fail "table rows"
    # The scores are the logs': the last eval_return and the mean of the last 100.
    py 'import h5py, sys, re
rows = {l.split()[0]: l.split() for l in open("out.txt") if l.startswith("app_long-")}
for name, r in rows.items():
    f = h5py.File(f"sw/{name}.h5", "r"); e = f["runs"][name]["iterations/eval_return"][:]
    assert abs(float(r[3]) - e[-1]) < 0.006 and abs(float(r[4]) - e[-100:].mean()) < 0.006, (r, e[-1], e[-100:].mean())' ||
      fail "the table's scores are not the logs'"
    "$spsarl" sweep --config "$long" --seeds 0-2 --out-dir quiet --quiet >q.txt || fail "quiet sweep"
    [ ! -s q.txt ] || fail "--quiet printed: $(cat q.txt)"
    same_logs sw quiet ;;
  sweep_progress_terminal)  # a pty: the block is redrawn in place; logs as without it
    script -qec "'$spsarl' sweep --config '$long' --seeds 0-1 --out-dir sw" /dev/null >tty.txt </dev/null ||
      fail "sweep under script failed"
    py 'import sys; t = open("tty.txt", "rb").read(); print(t[-1500:].decode(errors="replace"))
assert b"\x1b[" in t, "no redraw"; assert b"ETA" in t and b"iteration" in t and b"final scores" in t, "content"
assert t.count(b"final scores") == 1' || fail "terminal output"
    "$spsarl" sweep --config "$long" --seeds 0-1 --out-dir quiet --quiet || fail "quiet sweep"
    same_logs sw quiet ;;
  sweep_progress_closed_stdout)  # best effort: a closed or full stdout costs nothing
    "$spsarl" sweep --config "$long" --seeds 0-1 --out-dir closed >&- 2>err1.txt || fail "closed stdout: exit $?"
    "$spsarl" sweep --config "$long" --seeds 0-1 --out-dir full >/dev/full 2>err2.txt || fail "full stdout: exit $?"
    "$spsarl" sweep --config "$long" --seeds 0-1 --out-dir quiet --quiet || fail "quiet sweep"
    same_logs closed quiet
    same_logs full quiet ;;
  sweep_progress_mpi)  # under mpirun only the sweep root shows progress and the table, in plain lines
    [ -x "$mpiexec" ] || { echo "SKIP: no mpiexec"; exit 77; }
    # Two runs of 2000 iterations (10-30 s each here), one per group: the line after 10 s shows both.
    long_full=$here/configs/long.toml
    "$mpiexec" --oversubscribe -np 2 "$spsarl" sweep --config "$long_full" --seeds 0-1 --out-dir sw >out.txt 2>err.txt ||
      fail "sweep failed: $(cat err.txt)"
    cat out.txt
    no_escapes out.txt  # the root's stdout is OpenMPI's pseudo-terminal even into a file
    [ "$(grep -c '^sweep: final scores (2 runs' out.txt)" = 1 ] || fail "not exactly one final table"
    [ "$(grep -cE '^app_long-alternating-seed[01] +completed +2000/2000 ' out.txt)" = 2 ] || fail "table rows"
    # The root sees the other group's run too.
    grep -qE '^sweep: 0/2 runs done, 2 running, 0 left; .*running: run [12]/2 [^,]*: iteration [0-9]+/2000, run [12]/2 ' \
      out.txt || fail "the root does not show the other group's run"
    "$mpiexec" --oversubscribe -np 2 "$spsarl" sweep --config "$long_full" --seeds 0-1 --out-dir quiet --quiet ||
      fail "quiet sweep"
    same_logs sw quiet ;;
  # --- extending a sweep ----------------------------------------------------------------------
  sweep_extend)
    "$spsarl" sweep --config "$small" --seeds 0-1 --out-dir d --quiet || fail "first sweep"
    before=$(cd d && sha256sum ./*.h5 ./*.ckpt* | LC_ALL=C sort)
    expect 1 "pass --extend to add them" "$spsarl" sweep --config "$small" --seeds 0-3 --out-dir d
    "$spsarl" sweep --config "$small" --seeds 0-3 --out-dir d --extend >out.txt 2>&1 || { cat out.txt; fail "--extend"; }
    cat out.txt
    grep -q "run 1/4 app_small-all-seed0.h5 -> already completed" out.txt || fail "old run not reported as kept"
    after=$(cd d && sha256sum ./app_small-all-seed0.h5* ./app_small-all-seed1.h5* | LC_ALL=C sort)
    [ "$before" = "$after" ] || fail "the existing runs' files changed"
    py 'import json; m = json.load(open("d/manifest.json"))
assert [r["name"] for r in m["runs"]] == [f"app_small-all-seed{s}" for s in range(4)], m["runs"]
assert [r["index"] for r in m["runs"]] == [0, 1, 2, 3]
assert all(r["status"] == "completed" for r in m["runs"]), [r["status"] for r in m["runs"]]
assert m["run_count"] == 4 and m["seeds"] == "0-3"
x = m["extensions"]; assert len(x) == 1 and x[0]["seeds_before"] == "0-1" and x[0]["runs_added"] == 2, x
assert x[0]["run_count_before"] == 2 and x[0]["plan_hash_before"] != m["plan_hash"]' || fail "manifest"
    "$spsarl" sweep --config "$small" --seeds 0-3 --out-dir fresh --quiet || fail "fresh sweep"
    same_logs d fresh
    # Extended again, and the same plan once more (nothing to do): the manifest stays readable.
    "$spsarl" sweep --config "$small" --seeds 0-3,7 --out-dir d --extend --quiet || fail "second --extend"
    "$spsarl" sweep --config "$small" --seeds 0-3,7 --out-dir d --quiet || fail "repeat of the extended sweep"
    py 'import json; m = json.load(open("d/manifest.json")); x = m["extensions"]
assert len(x) == 2 and x[1]["seeds_before"] == "0-3" and x[1]["seeds"] == "0-3,7" and m["run_count"] == 5, x' ||
      fail "second extension not recorded" ;;
  sweep_extend_refusals)  # another config, grid, variant or a missing seed: refused, nothing changes
    "$spsarl" sweep --config "$small" --seeds 0-1 --out-dir d --quiet || fail "first sweep"
    expect 1 "--extend cannot add this one to it: its run app_small-all-seed0 has another config" \
      "$spsarl" sweep --config "$small" --seeds 0-3 --set spsa.l=2e-3 --out-dir d --extend
    expect 1 "is not another seed of its configs" \
      "$spsarl" sweep --config "$small" --config "$long" --seeds 0-1 --out-dir d --extend
    expect 1 "are not in this plan" "$spsarl" sweep --config "$small" --seeds 1-3 --out-dir d --extend
    expect 1 "--extend and --overwrite contradict each other" \
      "$spsarl" sweep --config "$small" --seeds 0-3 --out-dir d --extend --overwrite
    expect 1 "plans another sweep" "$spsarl" sweep --config "$small" --seeds 0-1 --grid spsa.c=0.1,0.2 --out-dir d --extend
    expect 1 "--extend cannot add" "$spsarl" sweep --config "$small" --seeds 0-1 --variants all,output --out-dir d --extend ;;
  sweep_extend_mpi)  # extended under mpirun: the same logs as one serial sweep of every seed
    [ -x "$mpiexec" ] || { echo "SKIP: no mpiexec"; exit 77; }
    "$mpiexec" --oversubscribe -np 2 "$spsarl" sweep --config "$small" --seeds 0-2 --out-dir d --quiet || fail "first"
    before=$(cd d && sha256sum ./*.h5 | LC_ALL=C sort)
    "$mpiexec" --oversubscribe -np 2 "$spsarl" sweep --config "$small" --seeds 0-5 --out-dir d --extend --quiet ||
      fail "--extend under mpirun"
    [ "$before" = "$(cd d && sha256sum ./app_small-all-seed[012].h5 | LC_ALL=C sort)" ] || fail "old logs changed"
    py 'import json; m = json.load(open("d/manifest.json"))
assert [r["status"] for r in m["runs"]] == ["completed"] * 6 and len(m["extensions"]) == 1' || fail "manifest"
    "$spsarl" sweep --config "$small" --seeds 0-5 --out-dir serial --quiet || fail "serial sweep"
    same_logs d serial --ignore-mpi ;;
  # --- evaluate defaults ----------------------------------------------------------------------
  evaluate_defaults)
    "$spsarl" train --config "$small" --out r.h5 --quiet || fail "fixture"
    "$spsarl" evaluate --help >help.txt || fail "--help"
    grep -q "Number of episodes K, 1 .. 1000000 (default 100)" help.txt || fail "--help lacks the --episodes default"
    grep -q "keyed by (S, i) (default 0)" help.txt || fail "--help lacks the --seed default"
    "$spsarl" evaluate --log r.h5 --json >a.json || fail "evaluate without --episodes/--seed"
    "$spsarl" evaluate --log r.h5 --episodes 100 --seed 0 --json >b.json || fail "evaluate with the defaults given"
    py 'import json; a = json.load(open("a.json")); b = json.load(open("b.json"))
assert a["episodes"] == 100 and a["seed"] == 0 and a == b, (a["episodes"], a["seed"])' || fail "defaults" ;;
  # --- export ---------------------------------------------------------------------------------
  export_csv)
    "$spsarl" train --config "$small" --out r.h5 --quiet || fail "fixture"
    "$spsarl" export --log r.h5 --csv out >msg.txt || fail "export failed"
    cat msg.txt; ls out
    py 'import csv, h5py, json, math, os
f = h5py.File("r.h5", "r"); run = f["runs"][list(f["runs"])[0]]
datasets = []
run.visititems(lambda n, o: datasets.append(n) if isinstance(o, h5py.Dataset) else None)
files = sorted(os.listdir("out")); assert len(files) == len(datasets) + 1, (files, datasets)
for n in datasets:
    rows = list(csv.reader(open("out/" + n.replace("/", ".") + ".csv", newline="")))
    assert rows[0] == [n.split("/")[-1]], (n, rows[0])
    want = run[n][()]
    assert len(rows) - 1 == len(want), (n, len(rows), len(want))
    for (got,), w in zip(rows[1:], want):
        if isinstance(w, bytes): assert got == w.decode(), (n, got, w)
        elif isinstance(w, str): assert got == w, (n, got, w)
        else: assert float(got) == w or (math.isnan(float(got)) and math.isnan(w)), (n, got, w)
m = json.load(open("out/metadata.json"))
a = m["attributes"]["/runs/" + run.name.split("/")[-1]]
assert a["config_toml"] == run.attrs["config_toml"] and a["seed"] == 5 and a["status"] == "completed", a
assert m["attributes"]["/"]["spsarl_schema_version"] == f.attrs["spsarl_schema_version"]
assert m["files"]["iterations.eval_return.csv"].endswith("/iterations/eval_return")
print("ok:", len(datasets), "datasets")' || fail "the CSV files are not the log's datasets" ;;
  export_refuses_overwrite)
    "$spsarl" train --config "$small" --out r.h5 --quiet || fail "fixture"
    "$spsarl" export --log r.h5 --csv out >/dev/null || fail "first export"
    expect 1 "exist already" "$spsarl" export --log r.h5 --csv out
    # One file in the way is enough: nothing is written, and it is left as it is.
    rm out/*.csv && echo mine >out/metadata.json
    expect 1 "1 of the files to write exist already (e.g. metadata.json); nothing was written" \
      "$spsarl" export --log r.h5 --csv out ;;
  export_bad_log)
    expect 1 "spsarl export: error:" "$spsarl" export --log missing.h5 --csv out
    grep -q "does not exist" "$work.out" || fail "no 'does not exist'"
    [ ! -e out ] || fail "the output directory was made"
    head -c 4000 /dev/urandom >junk.h5
    expect 1 "not an HDF5 file" "$spsarl" export --log junk.h5 --csv out
    "$spsarl" train --config "$small" --out r.h5 --quiet || fail "fixture"
    head -c 3000 r.h5 >cut.h5
    expect 1 "run log cut.h5: cannot open file: damaged or truncated HDF5 file" "$spsarl" export --log cut.h5 --csv out
    [ ! -e out ] || fail "the output directory was made" ;;
  # --- command-line errors --------------------------------------------------------------------
  cli_config_key_as_option)
    expect 2 "spsarl train: hint: --iterations is not an option; for the config key, use --set run.iterations=100" \
      "$spsarl" train --config "$small" --out x.h5 --iterations 100
    grep -q "^spsarl train: error: " "$work.out" || fail "no 'spsarl train: error:' prefix"
    expect 2 "use --set env.max_episode_steps=20" "$spsarl" sweep --config "$small" --out-dir d --max-episode-steps=20
    expect 2 "use --set env.max_episode_steps=VALUE" "$spsarl" evaluate --log x.h5 --max_episode_steps ;;
  cli_misspelt_option)
    expect 2 "--confg is not an option: did you mean --config?" "$spsarl" train --confg "$small" --out x.h5
    expect 2 "spsarl evaluate: error: --log is required" "$spsarl" evaluate --episodes 3
    grep -qF 'spsarl evaluate: hint: see `spsarl evaluate --help`' "$work.out" || fail "no hint"
    expect 2 "spsarl: error: A subcommand is required" "$spsarl" ;;
  *)
    echo "unknown case '$case'"
    exit 2 ;;
esac
echo "ok [$case]"
