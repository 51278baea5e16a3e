#!/usr/bin/env bash
# The README's main job. Until the trainer lands it runs the environment demo.
set -euo pipefail
cd "$(dirname "$0")/.."
./build/release/spsarl
