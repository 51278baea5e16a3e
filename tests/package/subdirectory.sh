#!/usr/bin/env bash
# add_subdirectory(spsarl) with MPI, HDF5, Boost, toml++, CLI11 and fmt made unfindable
# configures the core alone (the other layers are left out, with a note), and the consumer
# builds and runs against it. Debug (-O0) to keep the compile short; results are not compared.
# usage: subdirectory.sh BUILD_DIR SOURCE_DIR WORK_DIR
here=$(cd "$(dirname "$0")" && pwd)
source "$here/common.sh"
no_optional=()
for p in MPI HDF5 Boost tomlplusplus CLI11 fmt; do no_optional+=(-DCMAKE_DISABLE_FIND_PACKAGE_$p=ON); done
"$cmake" -S "$here/core_consumer" -B "$work/b" -DSPSARL_SOURCE_DIR="$src" -DCMAKE_BUILD_TYPE=Debug \
  "${consumer_flags[@]}" "${no_optional[@]}" >"$work/configure.txt" 2>&1 || { cat "$work/configure.txt"; fail "configure"; }
cat "$work/configure.txt" | grep -E "spsarl|consumer" || true
for t in core rng env optim policy; do
  grep -q "consumer: spsarl::$t available" "$work/configure.txt" || fail "no spsarl::$t"
done
for t in config runlog checkpoint dist cli; do
  if grep -q "consumer: spsarl::$t available" "$work/configure.txt"; then fail "spsarl::$t built without its dependencies"; fi
done
grep -q "HDF5 not found" "$work/configure.txt" || fail "the missing HDF5 is not reported"
"$cmake" --build "$work/b" -j 2 --target core_consumer >"$work/build.txt" || { cat "$work/build.txt"; fail "build"; }
"$work/b/core_consumer" | tee "$work/out.txt"
grep -qx "reproducible" "$work/out.txt" || fail "not reproducible"
echo "package.subdirectory ok"
