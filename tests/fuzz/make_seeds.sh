#!/usr/bin/env bash
# Regenerates the real-run seeds of the checkpoint and run-log fuzz targets: a 3-iteration run of
# tests/app/configs/small.toml shrunk to 3 reservoir units, its checkpoint, the checkpoint's
# payload alone (the fuzz target wraps header-less input in a valid header), and its HDF5 log.
#   tests/fuzz/make_seeds.sh build/release/spsarl
set -euo pipefail
spsarl=$1
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$spsarl" train --config "$here/../app/configs/small.toml" --quiet --out "$tmp/run.h5" \
  --set run.iterations=3 --set run.checkpoint_every=1 --set policy.reservoir_size=3 \
  --set env.max_episode_steps=20
cp "$tmp/run.h5.ckpt" "$here/corpus/fuzz_checkpoint/small_run.ckpt"
# The payload: everything after the header's empty line.
sed '1,/^$/d' "$tmp/run.h5.ckpt" > "$here/corpus/fuzz_checkpoint/small_run.payload"
cp "$tmp/run.h5" "$here/corpus/fuzz_run_log/small_run.h5"
ls -l "$here/corpus/fuzz_checkpoint" "$here/corpus/fuzz_run_log"
