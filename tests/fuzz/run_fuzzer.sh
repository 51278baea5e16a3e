#!/usr/bin/env bash
# Runs one libFuzzer target for CTest (tests/fuzz/CMakeLists.txt). Exits non-zero if the target
# crashes, leaks, times out on an input, runs out of memory or reports a sanitizer error.
#   run_fuzzer.sh regressions TARGET CORPUS WORK 0 [LIB]  every corpus file once (seeds + fixed crashes)
#   run_fuzzer.sh fuzz TARGET CORPUS WORK SECONDS [LIB]   fuzz a copy of CORPUS in WORK for SECONDS
#   run_fuzzer.sh known TARGET DIR WORK 0 LIB             every file of DIR must crash inside LIB (or pass)
# LIB (e.g. libhdf5): a library whose own crashes on corrupt input we cannot fix. In fuzz mode the
# target then runs with -fork=1 and ignores crashes, and every crash, timeout or OOM it saved is
# replayed: the test fails unless its innermost frame outside the sanitizer runtime is in LIB.
set -euo pipefail
mode=$1 target=$2 corpus=$3 work=$4 seconds=$5 lib=${6:-}
[ -d "$corpus" ] || { echo "run_fuzzer.sh: no corpus $corpus" >&2; exit 1; }
mkdir -p "$work"
# Limits shared by all modes: one input may take 10 s and allocate 512 MB, the process 2 GB.
limits=(-timeout=10 -malloc_limit_mb=512 -rss_limit_mb=2048)
# A dictionary beside the target's source (tests/fuzz/<target>.dict) feeds it the format's tokens.
dict="$(cd "$(dirname "$0")" && pwd)/$(basename "$target").dict"
[ -f "$dict" ] && limits+=(-dict="$dict")
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# Where the bug of a failing input is: for a bad access to a heap block, the code that allocated
# the block; to a stack buffer, the function that owns it (so our buffer overflowed by a libhdf5
# call counts as ours); otherwise the innermost frame. Frames of the sanitizer runtime,
# libFuzzer, libc, libstdc++ and the allocator are skipped.
culprit() {
  local out
  out=$({ "$target" "${limits[@]}" "$1" 2>&1 || true; })
  if grep -q 'is located in stack of thread' <<<"$out"; then
    out=$(sed -n '/is located in stack of thread/,$p' <<<"$out")
  elif grep -q 'allocated by thread' <<<"$out"; then
    out=$(sed -n '/allocated by thread/,$p' <<<"$out")
  fi
  { grep -E '^ +#[0-9]+ ' <<<"$out" || true; } |
    { grep -vE '__interceptor_|__sanitizer|__asan|__ubsan|__lsan|fuzzer::|libc\.so|sysdeps/|libstdc\+\+|operator new|in (malloc|calloc|realloc|free) ' || true; } |
    head -1
}

# Replays saved failing inputs; fails on any whose culprit is not in $lib.
triage() {
  local bad=0 n=0 f where
  for f in "$@"; do
    [ -f "$f" ] || continue
    n=$((n + 1))
    where=$(culprit "$f")
    if [ -n "$lib" ] && [[ $where == *"$lib"* ]]; then
      echo "known $lib defect: $(basename "$f"): $where"
    elif [ -z "$where" ]; then
      echo "no failure on replay (passes now): $(basename "$f")"
    else
      echo "FAIL: $(basename "$f") fails in our code: $where" >&2
      bad=1
    fi
  done
  echo "triaged $n inputs"
  return $bad
}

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
    cd "$work"
    if [ -z "$lib" ]; then
      exec "$target" "${limits[@]}" -max_total_time="$seconds" -print_final_stats=1 \
        -artifact_prefix="$work/artifacts/" "$work/corpus"
    fi
    # In fork mode libFuzzer exits 70/77 when it saw (and ignored) timeouts or crashes: the triage
    # decides. Any other status, or no normal end, is a failure of the run itself.
    status=0
    "$target" "${limits[@]}" -max_total_time="$seconds" -print_final_stats=1 -fork=1 -ignore_crashes=1 \
      -ignore_timeouts=1 -ignore_ooms=1 -artifact_prefix="$work/artifacts/" "$work/corpus" 2>&1 |
      tee "$work/fuzz.log" || status=${PIPESTATUS[0]}
    # The fork driver ends with "INFO: exiting: N" and exits N, the status of its last job: a job
    # killed by a sanitizer report exits 1 (ASan's exitcode), a libFuzzer-detected crash 77 etc.
    # So any N is a normal end once that line is there; a status other than N is not.
    last=$(sed -n 's/^INFO: exiting: \([0-9]*\) .*/\1/p' "$work/fuzz.log" | tail -1)
    [ -n "$last" ] || { echo "run_fuzzer.sh: libFuzzer did not finish (exit $status)" >&2; exit 1; }
    [ "$status" = "$last" ] || [ "$status" = 0 ] ||
      { echo "run_fuzzer.sh: libFuzzer exited $status after reporting $last" >&2; exit 1; }
    triage "$work"/artifacts/*
    ;;
  known)
    [ -n "$lib" ] || { echo "run_fuzzer.sh: known needs LIB" >&2; exit 2; }
    cd "$work"
    triage "$corpus"/*
    ;;
  *) echo "run_fuzzer.sh: unknown mode $mode" >&2; exit 2 ;;
esac
