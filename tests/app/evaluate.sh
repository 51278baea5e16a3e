#!/usr/bin/env bash
# One case of `spsarl evaluate` (CTest label "evaluate"; one test per `case` label, see tests.cmake).
# Good cases check the printed figures against the JSON and the --out file (h5py); bad-input cases
# check the exit code, the message, and that no file was added or changed (sha256).
# usage: evaluate.sh SPSARL WORKDIR CASE   (SPSARL_MPIEXEC: mpiexec for the rank-count cases)
set -uo pipefail
spsarl=$1 work=$2 case=$3
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
umount "$work/disk" 2>/dev/null  # bad_out_disk_full_mpi's tmpfs, if a timeout cut its trap short
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
out_txt=$work.out
py() { /usr/bin/python3 -c "$@"; }
fail() { echo "FAIL [$case]: $*"; exit 1; }
snapshot() { find . -type f -print0 | LC_ALL=C sort -z | xargs -0 -r sha256sum; }

# Short trained logs: the quickstart (MountainCar, greedy), CartPole softmax, and a Q-learning run.
quickstart() { "$spsarl" train --quiet --config "$repo/experiments/configs/quickstart.toml" --set run.iterations=20 --out "${1:-qs.h5}" "${@:2}" || fail "training the fixture"; }
softmax() { "$spsarl" train --quiet --config "$repo/tests/dist/configs/cartpole_softmax.toml" --set spsa.directions=2 --out "${1:-soft.h5}" || fail "training the fixture"; }
ev() { "$spsarl" evaluate "$@"; }
# linear_toml: lin.toml, a linear Pendulum policy on the full observation with observation
# normalisation (continuous actions: any change of its inputs changes the returns' bits).
linear_toml() {
  cat > lin.toml <<'TOML'
[run]
name = "lin"
iterations = 15
seed = 4
[env]
id = "Pendulum-v1"
observation = "full"
[policy]
type = "linear"
head = "deterministic"
[spsa]
l = 1e-3
c = 0.05
directions = 3
perturbation = "gaussian"
normalize_observations = true
TOML
}

# blocks LOG NAMES: the log's θ layout is exactly NAMES (comma-separated).
blocks() {
  py 'import h5py, sys
with h5py.File(sys.argv[1]) as f:
    (run,) = f["runs"].values()
    names = ",".join(n.decode() for n in run["theta_layout/names"][...])
assert names == sys.argv[2], names' "$1" "$2" || fail "$1: θ blocks are not $2"
}
# set_block LOG COPY BLOCK VALUES: COPY is LOG with block BLOCK of theta_final set to VALUES (a
# comma-separated column-major list; one value fills the block).
set_block() {
  cp "$1" "$2" && py 'import h5py, sys, numpy as np
with h5py.File(sys.argv[1], "r+") as f:
    (run,) = f["runs"].values()
    names = [n.decode() for n in run["theta_layout/names"][...]]
    i = names.index(sys.argv[2])
    off, n = int(run["theta_layout/offsets"][i]), int(run["theta_layout/rows"][i] * run["theta_layout/cols"][i])
    t = run["theta_final"][...]
    t[off:off + n] = np.array([float(v) for v in sys.argv[3].split(",")]) * np.ones(n)
    run["theta_final"][...] = t' "$2" "$3" "$4" || fail "editing $3"
}
# short_episodes JSON MAXLEN: every episode at most MAXLEN steps (a constant action fails fast).
short_episodes() {
  py 'import json, sys; d = json.load(open(sys.argv[1])); assert max(d["lengths"]) <= int(sys.argv[2]), d["lengths"]' "$1" "$2" \
    || fail "$1: the bias did not decide the actions"
}

# expect RC MESSAGE CMD...: the exit code, the message, and no file added or changed.
expect() {
  local want_rc=$1 msg=$2 rc=0 before after
  shift 2
  before=$(snapshot)
  "$@" >"$out_txt" 2>&1 || rc=$?
  after=$(snapshot)
  cat "$out_txt"
  [ "$rc" = "$want_rc" ] || fail "exit code $rc, expected $want_rc"
  grep -qF -- "$msg" "$out_txt" || fail "message lacks '$msg'"
  [ "$before" = "$after" ] || { diff <(echo "$before") <(echo "$after"); fail "files changed"; }
}

# check_json FILE K: one JSON object whose statistics match its own returns (exact sums in order).
check_json() {
  py '
import json, sys, math, functools, operator, statistics
d = json.load(open(sys.argv[1]))
k = int(sys.argv[2])
for key in ["mean", "std", "iqm", "min", "max", "episodes", "steps", "returns", "lengths", "theta", "mode", "seed", "log", "run"]:
    assert key in d, key
r, n = d["returns"], d["lengths"]
assert d["episodes"] == k == len(r) == len(n), (d["episodes"], len(r))
assert d["mean"] == functools.reduce(operator.add, r) / k, d["mean"]
assert d["steps"] == sum(n) and d["mean_length"] == sum(n) / k
assert d["min"] == min(r) and d["max"] == max(r)
s, cut = sorted(r), k // 4
assert d["iqm"] == functools.reduce(operator.add, s[cut:k - cut]) / (k - 2 * cut)
if k > 1: assert math.isclose(d["std"], statistics.stdev(r), rel_tol=1e-12, abs_tol=1e-12)
print("json ok:", d["run"], d["mean"], d["iqm"])
' "$1" "$2" || fail "JSON check"
}

# check_best LOG [FIRST]: theta_best and its attributes follow the definition over the log's rows
# (the θ_{k+1} of the first highest non-NaN eval_return among iterations FIRST .. next_iteration-1;
# -1 and [0] if none), and it holds one value per parameter. Prints "k next_iteration".
check_best() {
  py '
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
g = f["runs"][list(f["runs"])[0]]
b, first = g["theta_best"], int(sys.argv[2])
a = {k: b.attrs[k] for k in ("best_iteration", "best_eval_return", "first_iteration", "next_iteration")}
assert a["best_iteration"].dtype == np.int64 and a["best_eval_return"].dtype == np.float64, a
assert b.attrs["units"] == "theta units" and b.attrs["description"], dict(b.attrs)
nxt, r = int(a["next_iteration"]), g["iterations/eval_return"][()]
assert a["first_iteration"] == first and first <= nxt <= len(r), (a, len(r))
window = r[first:nxt]
if np.all(np.isnan(window)):
    assert a["best_iteration"] == -1 and b.shape == (0,), (a, b.shape)
else:
    k = first + int(np.nanargmax(window))  # the first of equal maxima
    assert a["best_iteration"] == k and a["best_eval_return"].tobytes() == r[k].tobytes(), (a, k, r[k])
    assert b.shape == g["theta_initial"].shape and b.dtype == np.float64, b.shape
print(int(a["best_iteration"]), nxt)
' "$1" "${2:-0}" || fail "theta_best of $1 does not follow the definition"
}

# same_best A B: the two logs hold the same theta_best, bit for bit, with the same attributes.
same_best() {
  py '
import sys, h5py
a, b = (h5py.File(p, "r") for p in sys.argv[1:3])
x, y = (f["runs"][list(f["runs"])[0]]["theta_best"] for f in (a, b))
assert x[()].tobytes() == y[()].tobytes(), "theta_best values differ"
for k in ("best_iteration", "best_eval_return", "first_iteration", "next_iteration"):
    assert x.attrs[k].tobytes() == y.attrs[k].tobytes(), (k, x.attrs[k], y.attrs[k])
print("same theta_best: iteration", x.attrs["best_iteration"], "of", x.attrs["next_iteration"])
' "$1" "$2" || fail "theta_best of $1 and $2 differ"
}

# same_result A.json B.json: two evaluations agree in everything but the log path.
same_result() {
  py 'import json, sys; a, b = (json.load(open(p)) for p in sys.argv[1:3]); a.pop("log"); b.pop("log"); assert a == b, (a, b)' "$1" "$2" ||
    fail "$1 and $2 differ"
}

case "$case" in
  quickstart_table)
    quickstart
    ev --log qs.h5 --episodes 10 --seed 3 >"$out_txt" || fail "evaluate failed"
    cat "$out_txt"
    grep -q "quickstart-all-seed1" "$out_txt" || fail "no row for the run"
    grep -q "IQM" "$out_txt" || fail "no IQM column"
    ev --log qs.h5 --episodes 10 --seed 3 --json >j.json || fail "evaluate --json failed"
    check_json j.json 10
    # The table prints the JSON's mean.
    mean=$(py 'import json; print("%.4f" % json.load(open("j.json"))["mean"])')
    grep -qF -- "$mean" "$out_txt" || fail "table lacks the mean $mean" ;;
  json_only_object)
    quickstart
    ev --log qs.h5 --episodes 7 --seed 0 --json >j.json 2>err.txt || fail "evaluate failed"
    [ "$(wc -l <j.json)" = 1 ] || fail "stdout is not one line"
    check_json j.json 7
    py 'import json; d=json.load(open("j.json")); assert d["theta"]=="final" and d["mode"]=="sample" and d["seed"]==0 and d["run"]=="quickstart-all-seed1", d' || fail "fields" ;;
  greedy_deterministic)
    # CartPole with a greedy head: episode lengths vary with the start state.
    "$spsarl" train --quiet --config "$repo/tests/dist/configs/cartpole_softmax.toml" --set policy.head=greedy \
      --set spsa.directions=2 --out greedy.h5 || fail "training the fixture"
    ev --log greedy.h5 --episodes 8 --seed 9 --json >a.json && ev --log greedy.h5 --episodes 8 --seed 9 --json >b.json || fail "evaluate"
    cmp a.json b.json || fail "two evaluations differ"
    check_json a.json 8
    # The greedy head ignores --mode; another seed is another set of episodes.
    ev --log greedy.h5 --episodes 8 --seed 9 --mode mean --json >m.json || fail "evaluate --mode mean"
    cmp a.json <(sed 's/"mode":"mean"/"mode":"sample"/' m.json) || fail "--mode mean changed a greedy policy"
    ev --log greedy.h5 --episodes 8 --seed 10 --json >c.json || fail "evaluate seed 10"
    py 'import json; a=json.load(open("a.json")); c=json.load(open("c.json")); assert a["lengths"]!=c["lengths"], "seeds 9 and 10 gave the same episodes"' || fail "seeds"
    # A shorter time limit (--set) cuts the episodes.
    ev --log greedy.h5 --episodes 8 --seed 9 --set env.max_episode_steps=20 --json >s.json || fail "evaluate --set"
    py 'import json; d=json.load(open("s.json")); assert d["max_episode_steps"]==20 and max(d["lengths"])<=20 and d["lengths"]!=json.load(open("a.json"))["lengths"], d' || fail "--set" ;;
  mean_vs_sample)
    softmax
    ev --log soft.h5 --episodes 12 --seed 2 --json >s.json && ev --log soft.h5 --episodes 12 --seed 2 --json --mode mean >m.json || fail "evaluate"
    ev --log soft.h5 --episodes 12 --seed 2 --json --mode mean >m2.json || fail "evaluate"
    cmp m.json m2.json || fail "--mode mean is not deterministic"
    check_json s.json 12 && check_json m.json 12
    py 'import json; s=json.load(open("s.json")); m=json.load(open("m.json")); assert s["head"]=="softmax" and m["mode"]=="mean"; assert s["lengths"]!=m["lengths"], "sampling equals the argmax"' || fail "mean vs sample" ;;
  out_file)
    softmax
    ev --log soft.h5 --episodes 5 --seed 4 --out e.h5 --trajectories --json >j.json || fail "evaluate --out"
    py '
import h5py, json
d = json.load(open("j.json"))
with h5py.File("e.h5", "r") as f:
    assert f.attrs["spsarl_eval_schema_version"] == 1 and f.attrs["episodes"] == 5 and f.attrs["seed"] == 4
    assert f.attrs["theta"] == "final" and f.attrs["mode"] == "sample" and f.attrs["spsarl_version"]
    g = f["evaluations"][d["run"]]
    assert g["returns"].shape == (5,) and list(g["returns"][...]) == d["returns"]
    assert list(g["lengths"][...]) == d["lengths"] and g.attrs["log"] == "soft.h5"
    t, n = g["trajectories"], sum(d["lengths"])
    assert t["observations"].shape == (n, 4) and t["states"].shape == (n, 4), t["observations"].shape
    assert t["agent_inputs"].shape == (n, 2) and t["actions"].shape == (n, 1) and t["rewards"].shape == (n,)
    assert list(t["offsets"][...]) == [sum(d["lengths"][:i]) for i in range(5)]
    for i in range(5):
        o = t["offsets"][i]
        assert abs(t["rewards"][o:o + d["lengths"][i]].sum() - d["returns"][i]) < 1e-9
print("out file ok")
' || fail "evaluation file"
    # Never overwritten without --overwrite; --overwrite replaces an evaluation file.
    expect 1 "file exists; pass --overwrite" ev --log soft.h5 --episodes 3 --seed 4 --out e.h5
    ev --log soft.h5 --episodes 3 --seed 4 --out e.h5 --overwrite >/dev/null || fail "--overwrite"
    py 'import h5py; f=h5py.File("e.h5","r"); assert f.attrs["episodes"]==3' || fail "not replaced"
    # --overwrite never replaces a run log.
    cp soft.h5 other.h5
    expect 1 "not an spsarl evaluation file" ev --log soft.h5 --episodes 3 --seed 4 --out other.h5 --overwrite ;;
  rank_count_independence)
    [ -n "${SPSARL_MPIEXEC:-}" ] || { echo "SKIP: no mpiexec"; exit 77; }
    softmax
    ev --log soft.h5 --episodes 11 --seed 5 --json --out e1.h5 --trajectories >serial.json || fail "serial"
    for np in 2 3; do
      "$SPSARL_MPIEXEC" --oversubscribe -np $np "$spsarl" evaluate --log soft.h5 --episodes 11 --seed 5 --json \
        --out e$np.h5 --trajectories >np$np.json || fail "np $np"
      cmp serial.json np$np.json || { diff serial.json np$np.json; fail "np $np differs from serial"; }
    done
    py '
import h5py, numpy as np
def load(p):
    with h5py.File(p, "r") as f:
        out = {}
        f.visititems(lambda k, v: out.__setitem__(k, v[...]) if isinstance(v, h5py.Dataset) else None)
        return out
a = load("e1.h5")
for p in ["e2.h5", "e3.h5"]:
    b = load(p)
    assert a.keys() == b.keys()
    for k in a: assert np.array_equal(a[k], b[k]), (p, k)
print("files identical:", sorted(a))
' || fail "evaluation files differ across rank counts" ;;
  sweep_directory)
    "$spsarl" sweep --quiet --config "$repo/tests/app/configs/small.toml" --seeds 1,2 --set env.id=CartPole-v1 \
      --set env.max_episode_steps=100 --out-dir sw || fail "sweep"
    ev --log sw --episodes 4 --seed 0 >"$out_txt" || fail "evaluate dir"
    cat "$out_txt"
    [ "$(grep -c 'app_small-all-seed' "$out_txt")" = 2 ] || fail "not one row per run"
    ev --log sw --episodes 4 --seed 0 --json >j.json || fail "evaluate dir --json"
    py '
import json
d = json.load(open("j.json"))
assert [r["run"] for r in d["runs"]] == ["app_small-all-seed1", "app_small-all-seed2"], d["runs"]
assert all(len(r["returns"]) == 4 for r in d["runs"]) and d["episodes"] == 4
' || fail "sweep JSON"
    ev --log sw --run app_small-all-seed2 --episodes 4 --seed 0 --json >one.json || fail "--run in a directory"
    py 'import json; a=json.load(open("one.json")); d=json.load(open("j.json")); assert a["returns"]==d["runs"][1]["returns"]' || fail "--run"
    ev --log sw --episodes 2 --seed 0 --out sw.h5 >/dev/null || fail "--out of a directory"
    py 'import h5py; f=h5py.File("sw.h5","r"); assert sorted(f["evaluations"])==["app_small-all-seed1","app_small-all-seed2"]' || fail "sweep file"
    # An evaluation file kept in the directory is not taken for a run.
    ev --log sw --episodes 2 --seed 0 --out sw/eval.h5 >/dev/null || fail "--out into the directory"
    ev --log sw --episodes 4 --seed 0 --json >j2.json || fail "evaluate dir with an evaluation file in it"
    cmp j.json j2.json || fail "the evaluation file changed the directory's result" ;;
  sweep_grid_groups)
    # A --grid sweep (2 variants x 2 grid points x 2 seeds = 8 runs): evaluate DIR groups the runs by variant
    # and grid point, from the manifest or (logs copied without it) from the configs; the analysis
    # scripts keep every grid point too (no run dropped as a duplicate seed).
    "$spsarl" sweep --quiet --config "$repo/tests/app/configs/small.toml" --set env.id=CartPole-v1 \
      --set env.max_episode_steps=60 --set run.iterations=4 --grid spsa.c=0.05,0.2 --variants all,output \
      --seeds 0-1 --out-dir sw || fail "sweep"
    ev --log sw --episodes 3 --seed 0 >"$out_txt" || fail "evaluate dir"
    cat "$out_txt"
    [ "$(grep -cE '^app_small +(all|output) c=0\.(05|2) +2 ' "$out_txt")" = 4 ] || fail "not one group line per variant and grid point"
    ev --log sw --episodes 3 --seed 0 --json >j.json || fail "evaluate dir --json"
    mkdir plain && cp sw/*.h5 plain/ && ev --log plain --episodes 3 --seed 0 --json >p.json || fail "evaluate a copy without the manifest"
    py '
import json, math, statistics
for path in ("j.json", "p.json"):
    d = json.load(open(path))
    runs = {r["run"]: r for r in d["runs"]}
    groups = d["groups"]
    assert [g["label"] for g in groups] == ["all c=0.05", "all c=0.2", "output c=0.05", "output c=0.2"], groups
    for g in groups:
        assert g["task"] == "app_small" and g["method"] == "spsa" and g["n"] == 2 and len(g["runs"]) == 2, g
        tag = "spsa.c_e" + g["grid"]["spsa.c"]
        assert g["grid"] == {"spsa.c": g["label"].split("=")[1]}, g
        variant = g["variant"]
        assert g["runs"] == [f"app_small-{variant}-{tag}-seed{k}" for k in (0, 1)], g["runs"]
        means = [runs[n]["mean"] for n in g["runs"]]
        assert g["mean"] == (means[0] + means[1]) / 2 and g["min"] == min(means) and g["max"] == max(means), g
        assert math.isclose(g["std"], statistics.stdev(means), rel_tol=1e-12, abs_tol=1e-12), g
print("groups ok:", [(g["label"], g["mean"]) for g in groups])
' || fail "groups"
    # The analysis scripts on the same sweep: a curve and a row per variant and grid point.
    /usr/bin/python3 "$repo/experiments/analysis/learning_curves.py" sw --out fig 2>lc.err || { cat lc.err; fail "learning_curves"; }
    /usr/bin/python3 "$repo/experiments/analysis/summary_table.py" sw --out tab --bootstrap-resamples 50 2>st.err || { cat st.err; fail "summary_table"; }
    ! grep -q duplicate lc.err st.err || { cat lc.err st.err; fail "grid runs taken for duplicates"; }
    [ -s fig/learning_curves_app_small.png ] && [ ! -e fig/fig2_app_small.png ] || fail "figure name"
    py '
import csv
rows = list(csv.DictReader(open("tab/summary.csv")))
assert [(r["method"], r["grid"], r["n_seeds"]) for r in rows] == [
    ("all_spsa", "spsa.c=0.05", "2"), ("all_spsa", "spsa.c=0.2", "2"),
    ("output_spsa", "spsa.c=0.05", "2"), ("output_spsa", "spsa.c=0.2", "2")], rows
print("summary rows ok")
' || fail "summary table" ;;
  baselines)
    # Every baseline with the default readout bias (b_* blocks) is acted with: the greedy head on
    # [W_q | b_q] [h; 1] (Q, SARSA), the actor's [W | b] (actor-critic; the critic is dropped).
    # That these act exactly as the run's own evaluation did is tests/baselines/evaluate_policy_test.
    "$spsarl" train --quiet --config "$repo/tests/dist/configs/cartpole_q.toml" --set run.iterations=5 --out q.h5 || fail "train q"
    blocks q.h5 "W_s,W_h,W_q,b_q"
    ev --log q.h5 --episodes 3 --seed 1 --json >q.json || fail "evaluate q"
    check_json q.json 3
    "$spsarl" train --quiet --config "$repo/tests/dist/configs/cartpole_q.toml" --method sarsa --set run.iterations=5 --out sarsa.h5 || fail "train sarsa"
    blocks sarsa.h5 "W_s,W_h,W_q,b_q"
    ev --log sarsa.h5 --episodes 3 --seed 1 --json >sarsa.json || fail "evaluate sarsa"
    check_json sarsa.json 3
    "$spsarl" train --quiet --config "$repo/tests/dist/configs/cartpole_softmax.toml" --method actor_critic \
      --set run.iterations=5 --out ac.h5 || fail "train actor_critic"
    blocks ac.h5 "W_s,W_h,W_logits,b_logits,W_v,b_v"
    ev --log ac.h5 --episodes 3 --seed 1 --json --mode mean >ac.json || fail "evaluate actor_critic"
    check_json ac.json 3
    "$spsarl" train --quiet --config "$repo/tests/dist/configs/mcc_gaussian.toml" --method actor_critic \
      --set run.iterations=3 --out gauss.h5 || fail "train gaussian actor_critic"
    blocks gauss.h5 "W_s,W_h,W_mu,b_mu,W_sd,b_sd,W_v,b_v"
    ev --log gauss.h5 --episodes 2 --seed 1 --json >g.json || fail "evaluate gaussian actor_critic"
    check_json g.json 2 ;;
  baseline_bias_q)
    # The default Q log (baseline.readout_bias = true) acts with y = [W_q | b_q] [h; 1].
    "$spsarl" train --quiet --config "$repo/tests/dist/configs/cartpole_q.toml" --set run.iterations=5 --out q.h5 || fail "train q"
    blocks q.h5 "W_s,W_h,W_q,b_q"
    ev --log q.h5 --episodes 4 --seed 2 --json >q.json || fail "evaluate q"
    check_json q.json 4
    # A bias that dwarfs W_q h pushes the cart one way at every step: CartPole falls within ~12 steps.
    for b in "1e6,-1e6" "-1e6,1e6"; do
      set_block q.h5 qb.h5 b_q "$b"
      ev --log qb.h5 --episodes 4 --seed 2 --json >qb.json || fail "evaluate the edited q log"
      check_json qb.json 4
      short_episodes qb.json 15
    done
    # Without the bias (the layout of older logs) θ_0 is the same policy: W_q = θ_0's W_a, b_q = 0.
    "$spsarl" train --quiet --config "$repo/tests/dist/configs/cartpole_q.toml" --set run.iterations=5 \
      --set baseline.readout_bias=false --out plain.h5 || fail "train q without the bias"
    blocks plain.h5 "W_s,W_h,W_q"
    ev --log plain.h5 --episodes 4 --seed 2 --json >p.json || fail "evaluate q without the bias"
    check_json p.json 4
    ev --log q.h5 --theta initial --episodes 6 --seed 5 --json >qi.json || fail "evaluate q θ_0"
    ev --log plain.h5 --theta initial --episodes 6 --seed 5 --json >pi.json || fail "evaluate plain θ_0"
    py 'import json; a, b = (json.load(open(f)) for f in ("qi.json", "pi.json")); assert a["returns"] == b["returns"] and a["lengths"] == b["lengths"], (a, b)' \
      || fail "θ_0 with a zero bias acts differently from θ_0 without one" ;;
  baseline_bias_actor_critic)
    # Softmax actor-critic, bias on (default) and off: [W_logits | b_logits] acts, the critic not.
    "$spsarl" train --quiet --config "$repo/tests/dist/configs/cartpole_softmax.toml" --method actor_critic \
      --set run.iterations=5 --out ac.h5 || fail "train actor_critic"
    blocks ac.h5 "W_s,W_h,W_logits,b_logits,W_v,b_v"
    ev --log ac.h5 --episodes 3 --seed 1 --json >ac.json || fail "evaluate actor_critic"
    check_json ac.json 3
    set_block ac.h5 acb.h5 b_logits "1e3,-1e3"  # softmax ≈ (1, 0): sampling always pushes left
    ev --log acb.h5 --episodes 3 --seed 1 --json >acb.json || fail "evaluate the edited log"
    short_episodes acb.json 15
    set_block ac.h5 acv.h5 b_v 1e3  # the critic is not part of the policy
    ev --log acv.h5 --episodes 3 --seed 1 --json >acv.json || fail "evaluate the critic-edited log"
    py 'import json; a, b = (json.load(open(f)) for f in ("ac.json", "acv.json")); assert a["returns"] == b["returns"], (a, b)' \
      || fail "the critic's bias changed the policy"
    "$spsarl" train --quiet --config "$repo/tests/dist/configs/cartpole_softmax.toml" --method actor_critic \
      --set run.iterations=5 --set baseline.readout_bias=false --out acp.h5 || fail "train actor_critic without the bias"
    blocks acp.h5 "W_s,W_h,W_logits,W_v"
    ev --log acp.h5 --episodes 3 --seed 1 --json --mode mean >acp.json || fail "evaluate actor_critic without the bias"
    check_json acp.json 3
    # Gaussian: b_mu = 1e3 (clipped to the bound +1) and b_sd = -50 (σ ≈ 2e-22) is the constant
    # action +1, which never reaches MountainCarContinuous' goal: every step costs 0.1 · 1².
    "$spsarl" train --quiet --config "$repo/tests/dist/configs/mcc_gaussian.toml" --method actor_critic \
      --set run.iterations=3 --out g.h5 || fail "train gaussian actor_critic"
    blocks g.h5 "W_s,W_h,W_mu,b_mu,W_sd,b_sd,W_v,b_v"
    ev --log g.h5 --episodes 2 --seed 1 --json >g.json || fail "evaluate gaussian actor_critic"
    check_json g.json 2
    set_block g.h5 g1.h5 b_mu 1e3 && set_block g1.h5 g2.h5 b_sd -50
    ev --log g2.h5 --episodes 2 --seed 1 --json >g2.json || fail "evaluate the edited gaussian log"
    check_json g2.json 2
    py 'import json, functools, operator
d = json.load(open("g2.json"))
for r, n in zip(d["returns"], d["lengths"]):
    assert n == d["max_episode_steps"] and r == functools.reduce(operator.add, [-0.1] * n, 0.0), (r, n)' \
      || fail "the Gaussian bias did not decide the actions"
    "$spsarl" train --quiet --config "$repo/tests/dist/configs/mcc_gaussian.toml" --method actor_critic \
      --set run.iterations=3 --set baseline.readout_bias=false --out gp.h5 || fail "train gaussian without the bias"
    blocks gp.h5 "W_s,W_h,W_mu,W_sd,W_v"
    ev --log gp.h5 --episodes 2 --seed 1 --json --mode mean >gp.json || fail "evaluate gaussian without the bias"
    check_json gp.json 2 ;;
  theta_best_fresh)
    # A fresh SPSA log's theta_best follows the definition; --theta best acts with exactly it (the
    # episodes of a copy of the log whose theta_final is theta_best), and says which θ it was.
    softmax
    read -r k next <<<"$(check_best soft.h5)"
    [ "$next" = 12 ] || fail "theta_best considered $next iterations, expected 12"
    ev --log soft.h5 --theta best --episodes 6 --seed 2 --json --out b.h5 >b.json || fail "evaluate --theta best"
    check_json b.json 6
    cp soft.h5 as_final.h5
    py 'import h5py; f=h5py.File("as_final.h5","r+"); g=f["runs"][list(f["runs"])[0]]; t=g["theta_best"][()]; del g["theta_final"]; g["theta_final"]=t' || fail "fixture"
    ev --log as_final.h5 --episodes 6 --seed 2 --json >f.json || fail "evaluate the copy"
    py '
import json, sys, h5py
b, f, k = json.load(open("b.json")), json.load(open("f.json")), int(sys.argv[1])
assert b["returns"] == f["returns"] and b["lengths"] == f["lengths"], (b["returns"], f["returns"])
g = h5py.File("soft.h5", "r")["runs"][b["run"]]
assert b["theta"] == "best" and b["theta_iteration"] == k + 1 and "best" not in f, b
assert b["best"] == {"iteration": k, "eval_return": float(g["iterations/eval_return"][k]), "first_iteration": 0, "next_iteration": 12}, b["best"]
e = h5py.File("b.h5", "r")
r = e["evaluations"][b["run"]]
assert e.attrs["theta"] == "best" and r.attrs["theta_iteration"] == k + 1 and r.attrs["best_iteration"] == k
assert r.attrs["best_eval_return"] == b["best"]["eval_return"] and r.attrs["best_next_iteration"] == 12
print("theta best: iteration", k)
' "$k" || fail "--theta best result"
    ev --log soft.h5 --theta best --episodes 6 --seed 2 >"$out_txt" || fail "evaluate --theta best (table)"
    cat "$out_txt"
    grep -qF "θ_best = θ_$((k + 1)) (eval_return" "$out_txt" || fail "the table does not name θ_best's iteration"
    # MountainCar's greedy quickstart: equal returns keep the earliest (check_best's argmax).
    quickstart
    check_best qs.h5 >/dev/null ;;
  theta_best_baselines)
    # The baselines track θ_best the same way (their θ_{k+1} after iteration k's update); their
    # readout bias (the default) is acted with.
    "$spsarl" train --quiet --config "$repo/tests/dist/configs/cartpole_q.toml" --set run.iterations=8 --out q.h5 || fail "train q"
    read -r k next <<<"$(check_best q.h5)"
    [ "$next" = 8 ] || fail "q: $next iterations considered"
    ev --log q.h5 --theta best --episodes 3 --seed 1 --json >q.json || fail "evaluate q --theta best"
    check_json q.json 3
    py 'import json, sys; d=json.load(open("q.json")); assert d["best"]["iteration"] == int(sys.argv[1]) and d["theta_iteration"] == int(sys.argv[1]) + 1, d' "$k" || fail "q best"
    "$spsarl" train --quiet --config "$repo/tests/dist/configs/cartpole_softmax.toml" --method actor_critic \
      --set run.iterations=6 --out ac.h5 || fail "train actor_critic"
    check_best ac.h5 >/dev/null
    ev --log ac.h5 --theta best --episodes 3 --seed 1 --json >ac.json || fail "evaluate actor_critic --theta best"
    check_json ac.json 3 ;;
  theta_best_old_log)
    # A log written before θ_best was tracked (no theta_best) is refused, naming the alternatives.
    quickstart
    py 'import h5py; f=h5py.File("qs.h5","r+"); del f["runs/quickstart-all-seed1/theta_best"]' || fail "fixture"
    expect 1 "has no theta_best: its log was written by an spsarl that did not record θ_best" \
      ev --log qs.h5 --theta best --episodes 3 --seed 0 --out e.h5
    grep -qF -- "--theta final" "$out_txt" || fail "no --theta final hint"
    ev --log qs.h5 --episodes 3 --seed 0 --json >j.json || fail "--theta final of an old log"
    check_json j.json 3 ;;
  theta_best_unusable)
    # No best yet (e.g. killed while θ_best was rewritten), or a theta_best that does not match
    # its row: refused, nothing written.
    quickstart
    cp qs.h5 none.h5
    py 'import h5py; f=h5py.File("none.h5","r+"); f["runs/quickstart-all-seed1/theta_best"].attrs["best_iteration"]=-1' || fail "fixture"
    expect 1 "has no θ_best yet" ev --log none.h5 --theta best --episodes 3 --seed 0 --out e.h5
    grep -qF -- "spsarl train --resume --out none.h5" "$out_txt" || fail "no resume hint"
    py 'import h5py; f=h5py.File("qs.h5","r+"); f["runs/quickstart-all-seed1/theta_best"].attrs["best_eval_return"]=12.5' || fail "fixture"
    expect 1 "does not match the log's iterations/eval_return" ev --log qs.h5 --theta best --episodes 3 --seed 0 --out e.h5 ;;
  theta_best_interrupted)
    # Stopped by SIGUSR1, the log has the θ_best of every row so far (evaluate uses it); resumed,
    # the run ends with the θ_best of the uninterrupted run, bit for bit.
    cfg=$repo/tests/app/configs/long.toml
    "$spsarl" train --quiet --config "$cfg" --set run.iterations=600 --out ref.h5 || fail "reference run"
    "$spsarl" train --quiet --config "$cfg" --set run.iterations=600 --out int.h5 & pid=$!
    /usr/bin/python3 "$here/kill_at.py" int.h5 "$pid" 150 USR1 || fail "kill_at"
    rc=0; wait "$pid" || rc=$?
    [ "$rc" = 130 ] || fail "exit code $rc after SIGUSR1, expected 130"
    rows=$(py 'import h5py; f=h5py.File("int.h5","r"); g=f["runs"][list(f["runs"])[0]]; assert g.attrs["status"]=="interrupted"; print(len(g["iterations/iteration"]))') || fail "not interrupted"
    read -r k next <<<"$(check_best int.h5)"
    [ "$next" = "$rows" ] && [ "$rows" -lt 600 ] || fail "interrupted at $rows rows, theta_best considered $next"
    ev --log int.h5 --theta best --episodes 2 --seed 0 --json >int.json || fail "--theta best of the interrupted run"
    "$spsarl" train --quiet --config "$cfg" --set run.iterations=600 --out int.h5 --resume || fail "resume"
    check_best int.h5 >/dev/null
    same_best ref.h5 int.h5
    ev --log ref.h5 --theta best --episodes 2 --seed 0 --json >a.json && ev --log int.h5 --theta best --episodes 2 --seed 0 --json >b.json || fail "evaluate"
    same_result a.json b.json ;;
  theta_best_killed)
    # After kill -9 the log keeps the θ_best written with the last checkpoint (evaluate uses it);
    # the resume ends with the uninterrupted run's θ_best.
    cfg=$repo/tests/app/configs/long.toml
    "$spsarl" train --quiet --config "$cfg" --set run.iterations=600 --out ref.h5 || fail "reference run"
    "$spsarl" train --quiet --config "$cfg" --set run.iterations=600 --out k.h5 & pid=$!
    /usr/bin/python3 "$here/kill_at.py" k.h5 "$pid" 200 KILL || fail "kill_at"
    wait "$pid" 2>/dev/null
    read -r k next <<<"$(check_best k.h5)"
    [ $((next % 7)) = 0 ] && [ "$next" -ge 196 ] || fail "theta_best after kill -9 considered $next iterations (checkpoint_every 7)"
    ev --log k.h5 --theta best --episodes 2 --seed 0 --json >k.json || fail "--theta best of the killed run"
    "$spsarl" train --quiet --config "$cfg" --set run.iterations=600 --out k.h5 --resume || fail "resume"
    same_best ref.h5 k.h5 ;;
  theta_best_mpi)
    # Under mpirun -np 2 the root tracks θ_best of the same iterations: the same as serially.
    [ -n "${SPSARL_MPIEXEC:-}" ] || { echo "SKIP: no mpiexec"; exit 77; }
    softmax
    "$SPSARL_MPIEXEC" --oversubscribe -np 2 "$spsarl" train --quiet --config "$repo/tests/dist/configs/cartpole_softmax.toml" \
      --set spsa.directions=2 --out mpi.h5 || fail "training under MPI"
    check_best mpi.h5 >/dev/null
    same_best soft.h5 mpi.h5
    ev --log soft.h5 --theta best --episodes 5 --seed 3 --json >a.json && ev --log mpi.h5 --theta best --episodes 5 --seed 3 --json >b.json || fail "evaluate"
    same_result a.json b.json ;;
  theta_best_old_checkpoint)
    # A run resumed from a checkpoint that did not track θ_best (format 2) tracks it from there
    # on (first_iteration); --theta best accepts it only if no earlier row did as well.
    "$spsarl" train --quiet --config "$repo/tests/dist/configs/cartpole_softmax.toml" --set spsa.directions=2 \
      --set run.iterations=6 --out old.h5 || fail "first session"
    /usr/bin/python3 "$here/downgrade_checkpoint.py" old.h5.ckpt v2.ckpt && mv v2.ckpt old.h5.ckpt || fail "downgrade"
    grep -aq "^format_version 2$" old.h5.ckpt || fail "not format 2"
    "$spsarl" train --quiet --resume --out old.h5 --force --set run.iterations=12 || fail "resume from format 2"
    read -r k next <<<"$(check_best old.h5 6)"
    [ "$next" = 12 ] || fail "theta_best considered up to $next"
    cp old.h5 low.h5
    py 'import h5py; f=h5py.File("low.h5","r+"); g=f["runs"][list(f["runs"])[0]]; r=g["iterations/eval_return"]; r[0:6]=-1e9' || fail "fixture"
    ev --log low.h5 --theta best --episodes 2 --seed 0 --json >low.json || fail "earlier rows all lower: accepted"
    py 'import json, sys; d=json.load(open("low.json")); assert d["best"]["first_iteration"] == 6 and d["best"]["iteration"] == int(sys.argv[1]), d["best"]' "$k" || fail "best"
    py 'import h5py; f=h5py.File("old.h5","r+"); g=f["runs"][list(f["runs"])[0]]; g["iterations/eval_return"][2]=1e9' || fail "fixture"
    expect 1 "θ_best was tracked from iteration 6 on only" ev --log old.h5 --theta best --episodes 2 --seed 0 --out e.h5
    grep -qF "iteration 2 before that" "$out_txt" || fail "the earlier iteration is not named" ;;
  theta_best_normalised)
    # With observation normalisation θ_best keeps the statistics of its own evaluation: --theta best
    # acts exactly as --theta final on a copy of the log whose theta_final and observation_stats are
    # θ_best's, not as θ_best with θ_final's statistics; export-policy --theta best carries them.
    linear_toml
    "$spsarl" train --quiet --config lin.toml --out norm.h5 || fail "training"
    read -r k next <<<"$(check_best norm.h5)"
    [ "$k" -lt 14 ] || fail "θ_best is the last θ ($k): the fixture cannot tell the statistics apart"
    cp norm.h5 as_final.h5 && cp norm.h5 wrong.h5
    py 'import h5py
for name, own in (("as_final.h5", True), ("wrong.h5", False)):
    with h5py.File(name, "r+") as f:
        (g,) = f["runs"].values()
        s, t = g["theta_best_observation_stats"][()], g["observation_stats"][()]
        assert len(s) == len(t) and 2 <= s[0] < t[0], (s, t)
        g["theta_final"][...] = g["theta_best"][()]
        if own: g["observation_stats"][...] = s' || fail "fixture"
    for log in norm as_final wrong; do
      th=final && [ $log = norm ] && th=best
      ev --log $log.h5 --theta $th --mode mean --episodes 4 --seed 2 --json >$log.json || fail "evaluate $log.h5"
    done
    "$spsarl" export-policy --log norm.h5 --theta best --out best_policy.h5 || fail "export-policy --theta best"
    ev --linear-policy best_policy.h5 --mode mean --episodes 4 --seed 2 --json >exported.json || fail "evaluate the export"
    py 'import json, sys
b, f, w, x = (json.load(open(n + ".json")) for n in ("norm", "as_final", "wrong", "exported"))
assert b["theta"] == "best" and b["best"]["iteration"] == int(sys.argv[1]), b
assert b["returns"] == f["returns"] == x["returns"], (b["returns"], f["returns"], x["returns"])
assert w["returns"] != b["returns"], w["returns"]' "$k" || fail "--theta best does not act with θ_best's statistics"
    # A θ_best found by an spsarl that did not keep its statistics is refused by name.
    cp norm.h5 old.h5
    py 'import h5py; f = h5py.File("old.h5", "r+"); (g,) = f["runs"].values(); del g["theta_best_observation_stats"]' || fail "fixture"
    expect 1 "the statistics in force at θ_best's iteration are not recorded" ev --log old.h5 --theta best --episodes 2 --seed 0
    ev --log old.h5 --episodes 2 --seed 0 >/dev/null || fail "--theta final of the same log"
    # Statistics of another size than the filter's (a damaged log) are refused, naming the log.
    cp norm.h5 short.h5
    py 'import h5py; f = h5py.File("short.h5", "r+"); (g,) = f["runs"].values(); del g["theta_best_observation_stats"]; g["theta_best_observation_stats"] = [5.0, 0.1, 2.0]' || fail "fixture"
    expect 1 "short.h5: run 'lin-all-seed4': the observation statistics of theta_best have 1 components, its observation filter keeps 3" \
      ev --log short.h5 --theta best --episodes 2 --seed 0
    # A checkpoint of format 3 (before the statistics) resumes; a θ_best found after the resume
    # has the uninterrupted run's statistics.
    "$spsarl" train --quiet --config lin.toml --set run.iterations=3 --out v3.h5 || fail "first session"
    /usr/bin/python3 "$here/downgrade_checkpoint.py" --to 3 v3.h5.ckpt c3.ckpt && mv c3.ckpt v3.h5.ckpt || fail "downgrade"
    grep -aq "^format_version 3$" v3.h5.ckpt || fail "not format 3"
    "$spsarl" train --quiet --resume --out v3.h5 --force --set run.iterations=15 || fail "resume from format 3"
    read -r k3 _ <<<"$(check_best v3.h5)"
    [ "$k3" = "$k" ] && [ "$k" -ge 3 ] || fail "θ_best after the resume is row $k3, the uninterrupted run's $k (after row 3?)"
    py 'import h5py
x, y = (list(h5py.File(n)["runs"].values())[0]["theta_best_observation_stats"][()] for n in ("norm.h5", "v3.h5"))
assert x.tobytes() == y.tobytes()' || fail "θ_best's statistics differ from the uninterrupted run's" ;;
  # --- bad input: clear message, exit 1 (2 for command-line syntax), no file written ----------
  bad_missing_log)
    expect 1 "no such file or directory" ev --log nope.h5 --episodes 3 --seed 0 --out e.h5 ;;
  bad_corrupt_log)
    quickstart
    head -c 3000 qs.h5 >cut.h5
    expect 1 "cannot read the run log" ev --log cut.h5 --episodes 3 --seed 0 --out e.h5
    echo "not hdf5" >text.h5
    expect 1 "not an HDF5 file" ev --log text.h5 --episodes 3 --seed 0 ;;
  bad_run_name)
    quickstart
    expect 1 "holds no such run (it has: quickstart-all-seed1)" ev --log qs.h5 --run other --episodes 3 --seed 0 --out e.h5 ;;
  bad_stdout_full)
    # The JSON object is the result: a stdout that cannot take it (a full disk) fails the command.
    quickstart
    rc=0; ev --log qs.h5 --episodes 3 --seed 0 --json >/dev/full 2>err.txt || rc=$?
    cat err.txt; [ "$rc" = 1 ] || fail "exit code $rc, expected 1"
    grep -qF "could not write the JSON result" err.txt || fail "message lacks 'could not write the JSON result'"
    # So is the table; and a closed stdout (which spsarl points at /dev/null, so that no file it
    # opens becomes descriptor 1) loses the result just the same.
    rc=0; ev --log qs.h5 --episodes 3 --seed 0 >/dev/full 2>err.txt || rc=$?
    cat err.txt; [ "$rc" = 1 ] || fail "table to a full stdout: exit code $rc, expected 1"
    grep -qF "could not write the result table to stdout" err.txt || fail "message lacks 'could not write the result table'"
    for j in "" --json; do
      rc=0; ev --log qs.h5 --episodes 3 --seed 0 $j --out "closed$j.h5" >&- 2>err.txt || rc=$?
      cat err.txt; [ "$rc" = 1 ] || fail "closed stdout ($j): exit code $rc, expected 1"
      grep -qF "(the evaluation file closed$j.h5 is written)" err.txt || fail "message does not say the file is written"
      py 'import h5py, sys; (r,) = h5py.File(sys.argv[1])["evaluations"].values(); assert len(r["returns"]) == 3' "closed$j.h5" || fail "closed$j.h5 lacks its 3 returns"
    done
    rc=0; "$spsarl" config-keys >/dev/full 2>err.txt || rc=$?
    cat err.txt; [ "$rc" = 1 ] || fail "config-keys to a full stdout: exit code $rc, expected 1"
    grep -qF "could not write the reference" err.txt || fail "config-keys message lacks 'could not write the reference'"
    # A stdout that takes the result still passes when stderr is closed or full.
    ev --log qs.h5 --episodes 3 --seed 0 --json 2>&- >ok.json || fail "closed stderr failed the command"
    ev --log qs.h5 --episodes 3 --seed 0 2>/dev/full >ok.txt || fail "full stderr failed the command"
    grep -q "quickstart-all-seed1" ok.txt || fail "the table lacks the run" ;;
  bad_out_disk_full_mpi)
    # Rank 0 writes --out; when the disk is full at that moment every rank fails (exit 1), not
    # only rank 0 (under srun each task's code is the job's), and no partial file is left. With
    # 0 KiB free the file cannot even start; with 16 KiB it fills during the write, where HDF5
    # 1.10, writing to disk itself, used to crash at exit (rank 0: 139).
    [ -n "${SPSARL_MPIEXEC:-}" ] || { echo "SKIP: no mpiexec"; exit 77; }
    [ "$(id -u)" = 0 ] || { echo "SKIP: needs root to mount a tmpfs"; exit 77; }
    quickstart
    mkdir disk && mount -t tmpfs -o size=256k tmpfs disk 2>/dev/null || { echo "SKIP: cannot mount a tmpfs here"; exit 77; }
    trap 'umount "$work/disk" 2>/dev/null' EXIT
    for free in 0 16; do
      rm -f disk/* err.* rc.*
      if [ "$free" = 0 ]; then
        dd if=/dev/zero of=disk/filler bs=4k 2>/dev/null  # until ENOSPC
      else
        dd if=/dev/zero of=disk/filler bs=1k count=$((256 - free)) 2>/dev/null
      fi
      "$SPSARL_MPIEXEC" --oversubscribe -np 2 sh -c \
        '"$0" evaluate --log qs.h5 --episodes 20 --seed 0 --out disk/e.h5 --trajectories 2>>err.$OMPI_COMM_WORLD_RANK; echo $? >rc.$OMPI_COMM_WORLD_RANK' \
        "$spsarl" >/dev/null 2>&1
      cat err.0 err.1 2>/dev/null
      [ "$(cat rc.0 2>/dev/null)" = 1 ] || fail "$free KiB free: rank 0 exited $(cat rc.0 2>/dev/null), expected 1"
      [ "$(cat rc.1 2>/dev/null)" = 1 ] || fail "$free KiB free: rank 1 exited $(cat rc.1 2>/dev/null), expected 1"
      grep -q "evaluation file disk/e.h5: cannot write file: No space left on device" err.0 ||
        fail "$free KiB free: rank 0 does not name the evaluation file and the failure"
      ! grep -q "spsarl" err.1 || fail "rank 1 printed a message of its own (only the root reports)"
      [ "$(ls disk)" = filler ] || fail "$free KiB free: a partial evaluation file was left: $(ls disk)"
    done ;;
  bad_ranks_disagree_mpi)
    # A rank that cannot read what rank 0 can (here: a different --log, through mpirun's MPMD
    # syntax; in practice a directory listed while a sweep writes into it) must not leave the
    # others waiting in a collective: every rank exits 1, within seconds, and nothing is written.
    [ -n "${SPSARL_MPIEXEC:-}" ] || { echo "SKIP: no mpiexec"; exit 77; }
    quickstart
    args=(evaluate --episodes 4 --seed 0 --out e.h5)
    rc=0
    timeout 60 "$SPSARL_MPIEXEC" --oversubscribe -np 1 "$spsarl" "${args[@]}" --log qs.h5 : \
      -np 1 "$spsarl" "${args[@]}" --log missing.h5 >out.txt 2>err.txt || rc=$?
    cat err.txt
    [ "$rc" != 124 ] || fail "the ranks hung (timeout)"
    [ "$rc" != 0 ] || fail "exit code 0"
    grep -qF "another rank could not read the logs and check --out" err.txt || fail "rank 0 does not say another rank failed"
    [ ! -e e.h5 ] || fail "e.h5 was written" ;;
  bad_episodes)
    quickstart
    expect 1 "--episodes 0: must be 1 .. 1000000" ev --log qs.h5 --episodes 0 --seed 0 --out e.h5
    expect 1 "--episodes -4: must be 1" ev --log qs.h5 --episodes -4 --seed 0
    expect 1 "--episodes 1000000000: must be 1 .. 1000000" ev --log qs.h5 --episodes 1000000000 --seed 0
    expect 2 "episodes" ev --log qs.h5 --episodes many --seed 0
    expect 1 "--trajectories: " ev --log qs.h5 --episodes 1000000 --seed 0 --out e.h5 --trajectories ;;
  bad_theta_mode)
    quickstart
    expect 1 "--theta latest: expected final, initial or best" ev --log qs.h5 --theta latest --episodes 3 --seed 0 --out e.h5
    expect 1 "--mode greedy: expected one of sample, mean" ev --log qs.h5 --mode greedy --episodes 3 --seed 0 ;;
  bad_set)
    quickstart
    expect 1 "--set policy.head=softmax: evaluate may change only env.max_episode_steps" ev --log qs.h5 --set policy.head=softmax --episodes 3 --seed 0 --out e.h5
    expect 1 "evaluate may change only env.max_episode_steps" ev --log qs.h5 --set env.observation=full --episodes 3 --seed 0
    expect 1 "--set env.max_episod_steps=5: unknown key (did you mean env.max_episode_steps?)" ev --log qs.h5 --set env.max_episod_steps=5 --episodes 3 --seed 0
    expect 1 "env.max_episode_steps" ev --log qs.h5 --set env.max_episode_steps=-3 --episodes 3 --seed 0 ;;
  bad_killed_run)
    quickstart
    py 'import h5py; f=h5py.File("qs.h5","r+"); del f["runs/quickstart-all-seed1/theta_final"]; f["runs/quickstart-all-seed1"].attrs["status"]="running"' || fail "fixture"
    expect 1 "has no theta_final (status 'running'" ev --log qs.h5 --episodes 3 --seed 0 --out e.h5
    grep -qF -- "--theta initial" "$out_txt" || fail "no --theta initial hint"
    ev --log qs.h5 --theta initial --episodes 3 --seed 0 --json >j.json || fail "--theta initial"
    check_json j.json 3 ;;
  bad_outputs)
    quickstart
    expect 1 "is the run log being evaluated" ev --log qs.h5 --episodes 3 --seed 0 --out qs.h5 --overwrite
    expect 1 "--trajectories needs --out" ev --log qs.h5 --episodes 3 --seed 0 --trajectories
    expect 1 "does not exist" ev --log qs.h5 --episodes 3 --seed 0 --out nodir/e.h5
    touch e.h5
    expect 1 "file exists; pass --overwrite" ev --log qs.h5 --episodes 3 --seed 0 --out e.h5
    mkdir empty
    expect 1 "holds no run log" ev --log empty --episodes 3 --seed 0 ;;
  linear_policy_replay)
    # A linear run exported and replayed through --linear-policy gives the log's returns, bit for
    # bit on the full observation (with observation normalisation), to rounding on positions
    # (the hidden components become zero columns); an ARS-convention file (W only) plays too.
    linear_toml
    "$spsarl" train --quiet --config lin.toml --out lin.h5 || fail "training"
    "$spsarl" train --quiet --config lin.toml --set env.observation=positions --set spsa.normalize_observations=false \
      --set env.max_episode_steps=120 --out pos.h5 || fail "training"
    "$spsarl" export-policy --log lin.h5 --out lin_policy.h5 || fail "export"
    "$spsarl" export-policy --log pos.h5 --out pos_policy.h5 || fail "export"
    ev --log lin.h5 --mode mean --episodes 4 --seed 9 --json >a.json || fail "evaluate --log"
    ev --linear-policy lin_policy.h5 --mode mean --episodes 4 --seed 9 --json >b.json || fail "evaluate --linear-policy"
    py 'import json; a, b = (json.load(open(f)) for f in ("a.json", "b.json")); assert a["returns"] == b["returns"], (a["returns"], b["returns"]); assert b["method"] == "linear-policy"' \
      || fail "the exported full-observation policy does not replay bit for bit"
    ev --log pos.h5 --mode mean --episodes 4 --seed 9 --json >c.json || fail "evaluate --log"
    ev --linear-policy pos_policy.h5 --mode mean --episodes 4 --seed 9 --json >d.json || fail "evaluate --linear-policy"
    py 'import json, math; a, b = (json.load(open(f))["returns"] for f in ("c.json", "d.json")); assert all(math.isclose(x, y, rel_tol=1e-9) for x, y in zip(a, b)), (a, b)' \
      || fail "the exported positions policy does not replay"
    # The run's time limit travels with the file (its env_settings) and --set still overrides it.
    py 'import h5py; assert h5py.File("pos_policy.h5")["/"].attrs["env_settings"] == "env.max_episode_steps=120\n"' \
      || fail "pos_policy.h5 does not carry the run's env settings"
    py 'import json; d = json.load(open("d.json")); assert set(d["lengths"]) == {120}, d["lengths"]' || fail "the replay's time limit"
    ev --linear-policy pos_policy.h5 --set env.max_episode_steps=50 --mode mean --episodes 2 --seed 9 --json >d50.json || fail "--set over the file's"
    py 'import json; d = json.load(open("d50.json")); assert set(d["lengths"]) == {50}, d["lengths"]' || fail "--set does not override the file's env settings"
    py 'import h5py, numpy as np
with h5py.File("ars.h5", "w") as f:
    f["W"] = np.array([[-0.5, 0.1, -0.8]])
    f["obs_mean"] = np.zeros(3); f["obs_std"] = np.ones(3)' || fail "writing an ARS file"
    ev --linear-policy ars.h5 --env Pendulum-v1 --episodes 2 --seed 1 --json >e.json || fail "an ARS-convention file"
    check_json e.json 2 ;;
  bad_linear_policy)
    "$spsarl" train --quiet --config "$repo/experiments/configs/quickstart.toml" --set run.iterations=3 --out esn.h5 || fail "fixture"
    py 'import h5py, numpy as np
def write(name, **ds):
    with h5py.File(name, "w") as f:
        for k, v in ds.items(): f[k] = np.asarray(v, dtype=float)
write("ok.h5", W=[[0.1, 0.2, 0.3]])
write("no_w.h5", b=[1.0])
write("shape.h5", W=[[0.1, 0.2]])
write("nan.h5", W=[[0.1, np.nan, 0.3]])
write("std0.h5", W=[[0.1, 0.2, 0.3]], obs_std=[1.0, 0.0, 1.0])
write("short_mean.h5", W=[[0.1, 0.2, 0.3]], obs_mean=[1.0])
write("settings.h5", W=[[0.1, 0.2, 0.3]])
with h5py.File("settings.h5", "r+") as f: f.attrs["env_settings"] = "env.max_episode_steps=9\nrun.seed=3\n"
write("bad_param.h5", W=[[0.1, 0.2, 0.3]])
with h5py.File("bad_param.h5", "r+") as f: f.attrs["env_settings"] = "env.params.nope=1\n"
write("no_name.h5", W=[[0.1, 0.2, 0.3]])
with h5py.File("no_name.h5", "r+") as f: f.attrs["env_settings"] = "env.params.=1\n"' || fail "fixtures"
    echo junk >junk.h5
    printf '[run]\nname = "lin"\niterations = 2\n[env]\nid = "Pendulum-v1"\n[policy]\ntype = "linear"\nhead = "deterministic"\n' >lin.toml
    "$spsarl" train --quiet --config lin.toml --out lin.h5 || fail "fixture"
    "$spsarl" train --quiet --config lin.toml --set policy.head=gaussian --out lin_gauss.h5 || fail "fixture"
    expect 1 "does not name its environment: give --env ID" ev --linear-policy ok.h5 --episodes 2
    expect 1 "has no dataset W" ev --linear-policy no_w.h5 --env Pendulum-v1 --episodes 2
    expect 1 "W is 1 × 2, Pendulum-v1 needs 1 × 3" ev --linear-policy shape.h5 --env Pendulum-v1 --episodes 2
    expect 1 "W holds a value that is not finite" ev --linear-policy nan.h5 --env Pendulum-v1 --episodes 2
    expect 1 "obs_std must be > 0" ev --linear-policy std0.h5 --env Pendulum-v1 --episodes 2
    expect 1 "obs_mean has 1 values" ev --linear-policy short_mean.h5 --env Pendulum-v1 --episodes 2
    expect 1 "@env_settings: 'run.seed=3' is not env.max_episode_steps=N or env.params.NAME=VALUE" ev --linear-policy settings.h5 --env Pendulum-v1 --episodes 2
    expect 1 "bad_param.h5 @env_settings env.params.nope=1" ev --linear-policy bad_param.h5 --env Pendulum-v1 --episodes 2
    expect 1 "@env_settings: 'env.params.=1' is not" ev --linear-policy no_name.h5 --env Pendulum-v1 --episodes 2
    expect 1 "not an HDF5 file" ev --linear-policy junk.h5 --env Pendulum-v1 --episodes 2
    expect 1 "no such file" ev --linear-policy missing.h5 --env Pendulum-v1 --episodes 2
    expect 1 "--env NoSuch-v0" ev --linear-policy ok.h5 --env NoSuch-v0 --episodes 2
    expect 1 "only env.max_episode_steps and env.params.NAME" ev --linear-policy ok.h5 --env Pendulum-v1 --set policy.head=gaussian --episodes 2
    expect 1 "env.params" ev --linear-policy ok.h5 --env Pendulum-v1 --set env.params.nope=1 --episodes 2
    expect 1 "a --linear-policy file holds one policy" ev --linear-policy ok.h5 --env Pendulum-v1 --theta best --episodes 2
    expect 2 "excludes" ev --linear-policy ok.h5 --log esn.h5 --episodes 2
    expect 2 "--log is required (or --linear-policy FILE.h5)" ev --episodes 2
    expect 1 "--env goes with --linear-policy" ev --log esn.h5 --env Pendulum-v1 --episodes 2
    expect 1 "is not an SPSA run of policy.type 'linear'" "$spsarl" export-policy --log esn.h5 --out p.h5
    expect 1 "file exists; it is never replaced" "$spsarl" export-policy --log lin.h5 --out ok.h5
    expect 1 "acts with the 'gaussian' head" "$spsarl" export-policy --log lin_gauss.h5 --out g.h5 ;;
  *) echo "unknown case $case"; exit 2 ;;
esac
echo "PASS [$case]"
