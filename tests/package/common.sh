# Shared by tests/package/*.sh: arguments, a scratch directory, and the install into a prefix.
# usage (sourced): BUILD_DIR SOURCE_DIR WORK_DIR; environment from tests/package/tests.cmake.
set -euo pipefail
build=$1 src=$2 work=$3
cmake=${SPSARL_CMAKE:-cmake}
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
# The consumer's compiler (and ccache, if this build uses it) are the build tree's.
consumer_flags=(-DCMAKE_CXX_COMPILER="${SPSARL_CXX:-c++}")
[ -n "${SPSARL_LAUNCHER:-}" ] && consumer_flags+=(-DCMAKE_CXX_COMPILER_LAUNCHER="$SPSARL_LAUNCHER")
install_prefix() {  # install_prefix DIR: cmake --install of the build tree into DIR
  "$cmake" --install "$build" --prefix "$1" >"$work/install.txt" || { cat "$work/install.txt"; fail "install"; }
  for f in bin/spsarl include/spsarl/env/registry.hpp include/spsarl/policy.hpp include/spsarl/version.hpp lib/libspsarl_policy.a \
           lib/cmake/spsarl/spsarlConfig.cmake lib/cmake/spsarl/spsarlConfigVersion.cmake \
           lib/cmake/spsarl/spsarl-core-targets.cmake lib/cmake/spsarl/FindRandom123.cmake; do
    [ -e "$1/$f" ] || fail "installed tree lacks $f"
  done
  # Only the public headers: a layer's private ones (src/<layer>/*.hpp) stay out of the package.
  for f in include/spsarl/app include/spsarl/dist/counters.hpp include/spsarl/train/fault_plan.hpp; do
    [ ! -e "$1/$f" ] || fail "installed tree has the private $f"
  done
  echo "installed into $1: $(find "$1" -type f | wc -l) files"
}
