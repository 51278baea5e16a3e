#!/usr/bin/env bash
# Rank counts far above the core count: 16 ranks oversubscribed on this machine give logs
# bit-identical to the serial run of a small config; and large-reservoir configs (1000 units,
# dense and sparse, a few iterations) are bit-identical to serial under 2 and 3 ranks.
# usage: many_ranks.sh SPSARL MPIEXEC WORKDIR SMALL_CONFIG LARGE_CONFIG...
set -euo pipefail
spsarl=$1 mpiexec=$2 work=$3 small=$4
shift 4
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work"
"$spsarl" train --config "$small" --out "$work/small-serial.h5" --quiet
"$mpiexec" --oversubscribe -np 16 "$spsarl" train --config "$small" --out "$work/small-np16.h5" --quiet
/usr/bin/python3 "$here/compare_logs.py" "$work/small-serial.h5" "$work/small-np16.h5"
for cfg in "$@"; do
  name=$(basename "$cfg" .toml)
  "$spsarl" train --config "$cfg" --out "$work/$name-serial.h5" --quiet
  for p in 2 3; do
    "$mpiexec" --oversubscribe -np $p "$spsarl" train --config "$cfg" --out "$work/$name-np$p.h5" --quiet
    /usr/bin/python3 "$here/compare_logs.py" "$work/$name-serial.h5" "$work/$name-np$p.h5"
  done
done
