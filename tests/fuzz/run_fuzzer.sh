#!/usr/bin/env bash
# Runs one libFuzzer target for CTest (tests/fuzz/CMakeLists.txt). Exits non-zero if the target
# crashes, leaks, times out on an input, runs out of memory or reports a sanitizer error.
#   run_fuzzer.sh regressions TARGET CORPUS WORK 0  every corpus file once (seeds + fixed crashes)
#   run_fuzzer.sh fuzz TARGET CORPUS WORK SECONDS   fuzz a copy of CORPUS in WORK for SECONDS
set -euo pipefail
mode=$1 target=$2 corpus=$3 work=$4 seconds=$5
[ -d "$corpus" ] || { echo "run_fuzzer.sh: no corpus $corpus" >&2; exit 1; }
mkdir -p "$work"
# Limits shared by both modes: one input may take 10 s and allocate 512 MB, the process 2 GB.
limits=(-timeout=10 -malloc_limit_mb=512 -rss_limit_mb=2048)
# A dictionary beside the target's source (tests/fuzz/<target>.dict) feeds it the format's tokens.
dict="$(cd "$(dirname "$0")" && pwd)/$(basename "$target").dict"
[ -f "$dict" ] && limits+=(-dict="$dict")
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
case $mode in
  regressions)
    mapfile -t files < <(find "$corpus" -type f | sort)
    [ ${#files[@]} -gt 0 ] || { echo "run_fuzzer.sh: empty corpus $corpus" >&2; exit 1; }
    echo "running $(basename "$target") once on ${#files[@]} corpus files"
    cd "$work"  # crash artifacts of a failing input land here, not in the source tree
    exec "$target" "${limits[@]}" "${files[@]}"
    ;;
  fuzz)
    rm -rf "$work/corpus" "$work/artifacts"
    mkdir -p "$work/corpus" "$work/artifacts"
    find "$corpus" -type f -exec cp {} "$work/corpus/" \;
    exec "$target" "${limits[@]}" -max_total_time="$seconds" -print_final_stats=1 \
      -artifact_prefix="$work/artifacts/" "$work/corpus"
    ;;
  *) echo "run_fuzzer.sh: unknown mode $mode" >&2; exit 2 ;;
esac
