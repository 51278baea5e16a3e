#!/usr/bin/env bash
# python.install: `cmake --install BUILD --component python --prefix P` gives a package that
# /usr/bin/python3 imports from P alone (another working directory, no build tree on the path):
# reading a log, a policy, a training run on a Python env, and `python3 -m spsarl.plot`.
set -euo pipefail
build=$1 work=$2 spsarl=$3 source=$4
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --component python --prefix "$work/prefix" >"$work/install.log"
site=$(echo "$work"/prefix/lib/python3*/dist-packages)
[ -f "$site/spsarl/__init__.py" ] && ls "$site"/spsarl/_core*.so >/dev/null && [ -f "$site/spsarl/analysis/learning_curves.py" ] \
  || { echo "FAIL: the installed package is incomplete:"; find "$work/prefix"; exit 1; }
"$spsarl" train --config "$source/tests/python/configs/mc_greedy.toml" --out "$work/run.h5" --quiet
cd "$work"
env -i PATH=/usr/bin:/bin HOME="$work" PYTHONPATH="$site" /usr/bin/python3 - "$work/run.h5" "$site" <<'PY'
import os, sys
import spsarl
assert spsarl.__file__.startswith(sys.argv[2]), spsarl.__file__
run = spsarl.load_run(sys.argv[1])
assert run.n_iterations == 10 and run.config["run.iterations"] == 10
policy = spsarl.Policy.from_log(sys.argv[1], theta="best")
env = policy.make_env()
obs, _ = env.reset(seed=spsarl.evaluation_env_seed(0, 0))
policy.reset(0)
assert policy.act(obs) in (0, 1, 2)
print("installed spsarl", spsarl.__version__, "from", os.path.dirname(spsarl.__file__))
PY
env -i PATH=/usr/bin:/bin HOME="$work" PYTHONPATH="$site" /usr/bin/python3 -m spsarl.plot "$work/run.h5" --out "$work/fig" >/dev/null
ls "$work"/fig/learning_curves_*.png >/dev/null || { echo "FAIL: python3 -m spsarl.plot wrote no figure"; exit 1; }
echo "PASS: installed package imported and used from $site"
