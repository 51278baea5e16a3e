#!/usr/bin/env bash
# `find_package(spsarl REQUIRED COMPONENTS policy)` (the numeric core) needs Eigen and Random123 only: the consumer
# (tests/package/core_consumer, COMPONENTS policy) is configured with every other dependency of spsarl made
# unfindable, built and run. Then: the version file accepts 0.1 and refuses 1.0 and 0.2, and a
# component whose dependency is missing (runlog without HDF5) fails with a message.
# usage: core_consumer.sh BUILD_DIR SOURCE_DIR WORK_DIR
here=$(cd "$(dirname "$0")" && pwd)
source "$here/common.sh"
install_prefix "$work/prefix"
no_optional=()
for p in MPI HDF5 Boost tomlplusplus CLI11 fmt; do no_optional+=(-DCMAKE_DISABLE_FIND_PACKAGE_$p=ON); done
configure() {  # configure DIR ARGS...: configure the consumer into DIR
  local dir=$1; shift
  "$cmake" -S "$here/core_consumer" -B "$dir" -DCMAKE_PREFIX_PATH="$work/prefix" "${consumer_flags[@]}" "$@"
}
configure "$work/b" "${no_optional[@]}" -DSPSARL_WANT_VERSION=0.1 >"$work/configure.txt" 2>&1 \
  || { cat "$work/configure.txt"; fail "configure with COMPONENTS policy"; }
for t in core rng env optim policy; do
  grep -q "consumer: spsarl::$t available" "$work/configure.txt" || fail "no spsarl::$t"
done
if grep -q "consumer: spsarl::runlog available" "$work/configure.txt"; then fail "COMPONENTS policy loaded runlog"; fi
"$cmake" --build "$work/b" -j 2 >"$work/build.txt" || { cat "$work/build.txt"; fail "build"; }
"$work/b/core_consumer" | tee "$work/out.txt"
grep -q "Walker15-v0: inputs 14" "$work/out.txt" || fail "the registered 15-value env did not run"
grep -qx "reproducible" "$work/out.txt" || fail "not reproducible"

for v in 1.0 0.2; do
  if configure "$work/v$v" -DSPSARL_WANT_VERSION=$v >"$work/v$v.txt" 2>&1; then fail "version $v accepted"; fi
  grep -q "requested version \"$v\"" "$work/v$v.txt" || { cat "$work/v$v.txt"; fail "no version message for $v"; }
done
mkdir -p "$work/runlog"
cat >"$work/runlog/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.22)
project(runlog_consumer LANGUAGES CXX)
find_package(spsarl REQUIRED COMPONENTS runlog)
CMAKE
if "$cmake" -S "$work/runlog" -B "$work/runlog/b" -DCMAKE_PREFIX_PATH="$work/prefix" "${consumer_flags[@]}" \
     -DCMAKE_DISABLE_FIND_PACKAGE_HDF5=ON >"$work/runlog.txt" 2>&1; then
  fail "COMPONENTS runlog found without HDF5"
fi
grep -q "HDF5" "$work/runlog.txt" || { cat "$work/runlog.txt"; fail "the missing HDF5 is not named"; }
echo "package.core_consumer ok"
