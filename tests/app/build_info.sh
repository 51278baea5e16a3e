#!/usr/bin/env bash
# The build's identity: `spsarl --version` (version, commit, build type, compiler; exit 0; exit 1
# when stdout cannot take it), and
# cmake/SpsarlBuildInfoScript.cmake's commit lookup: the commit of a git checkout, "-dirty"
# after an edit, "unknown" without .git (a source tarball) or for a directory that is only
# inside some other checkout, SPSARL_GIT_COMMIT when given, and no rewrite when nothing changed.
# usage: build_info.sh SPSARL SOURCE_DIR BUILD_TYPE WORKDIR
set -euo pipefail
spsarl=$1 src=$2 build_type=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

out=$("$spsarl" --version) || fail "--version exited $?"
echo "$out"
version=$(sed -n 's/^project(spsarl VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")
[ "$(echo "$out" | sed -n 1p)" = "spsarl $version" ] || fail "first line is not 'spsarl $version'"
echo "$out" | sed -n 2p | grep -Eq '^commit ([0-9a-f]{7,}(-dirty)?|unknown) \(([0-9a-f]{40}|unknown)\)$' || fail "bad commit line"
[ "$(echo "$out" | sed -n 3p)" = "build type $build_type" ] || fail "build type is not $build_type"
echo "$out" | sed -n 4p | grep -Eq '^compiler [A-Za-z]+ [0-9]' || fail "bad compiler line"
[ "$(echo "$out" | wc -l)" = 4 ] || fail "expected 4 lines"
# The version and help texts are the command's result: a stdout that cannot take them (full,
# closed) fails the command with a message instead of exiting 0 with nothing printed.
for flag in --version --help; do
  if [ -w /dev/full ]; then
    set +e; msg=$("$spsarl" "$flag" 2>&1 >/dev/full); rc=$?; set -e
    [ "$rc" = 1 ] || fail "$flag >/dev/full exited $rc, want 1"
    echo "$msg" | grep -q "could not write the ${flag#--} text to stdout" || fail "$flag >/dev/full: message '$msg'"
  fi
  set +e; msg=$("$spsarl" "$flag" 2>&1 >&-); rc=$?; set -e
  [ "$rc" = 1 ] || fail "$flag with stdout closed exited $rc, want 1"
  echo "$msg" | grep -q "could not write the ${flag#--} text to stdout" || fail "$flag >&-: message '$msg'"
done

script=$src/cmake/SpsarlBuildInfoScript.cmake
template=$src/cmake/build_info.cpp.in
info() {  # info DIR OUT [EXTRA -D...]: the generated file's commit and describe fields
  cmake -DSOURCE_DIR="$1" -DTEMPLATE="$template" -DOUTPUT="$2" -DSPSARL_VERSION=9.9.9 -DBUILD_TYPE=Debug \
    "-DCOMPILER=GNU 1.2" "${@:3}" -P "$script"
  sed -n 's/.*{"9.9.9", "\([^"]*\)", "\([^"]*\)", "Debug",.*/\1 \2/p' "$2"
}
git_() { git -C "$1" -c user.email=t@example.org -c user.name=t -c commit.gpgsign=false "${@:2}"; }

# A source tarball: no .git.
mkdir -p "$work/tarball" && cp "$src/CMakeLists.txt" "$work/tarball/"
[ "$(info "$work/tarball" "$work/t.cpp")" = "unknown unknown" ] || fail "tarball: $(info "$work/tarball" "$work/t.cpp")"
grep -q '"GNU 1.2"' "$work/t.cpp" || fail "compiler not written"

if command -v git >/dev/null; then
  # A checkout: the commit, then -dirty after an edit of a tracked file.
  mkdir -p "$work/repo" && cp "$src/CMakeLists.txt" "$work/repo/" && git_ "$work/repo" init -q
  git_ "$work/repo" add CMakeLists.txt && git_ "$work/repo" commit -q -m one
  head=$(git_ "$work/repo" rev-parse HEAD)
  [ "$(info "$work/repo" "$work/r.cpp")" = "$head ${head:0:12}" ] || fail "checkout: $(info "$work/repo" "$work/r.cpp"), want $head"
  echo "# edit" >>"$work/repo/CMakeLists.txt"
  [ "$(info "$work/repo" "$work/r.cpp")" = "$head ${head:0:12}-dirty" ] || fail "dirty: $(info "$work/repo" "$work/r.cpp")"
  # A tarball unpacked inside another checkout must not report that checkout's commit.
  mkdir -p "$work/repo/unpacked" && cp "$src/CMakeLists.txt" "$work/repo/unpacked/"
  [ "$(info "$work/repo/unpacked" "$work/u.cpp")" = "unknown unknown" ] || fail "nested: $(info "$work/repo/unpacked" "$work/u.cpp")"
  # A git that fails is "unknown" too, not a failed build.
  [ "$(info "$work/repo" "$work/f.cpp" -DGIT_EXECUTABLE=/bin/false)" = "unknown unknown" ] || fail "failing git"
else
  echo "git not installed: checkout cases skipped"
fi
# A packager who knows the commit.
[ "$(info "$work/tarball" "$work/p.cpp" -DSPSARL_GIT_COMMIT=abc123)" = "abc123 abc123" ] || fail "SPSARL_GIT_COMMIT"
# Unchanged identity: the file is not rewritten (nothing recompiles).
touch -d '2000-01-01' "$work/t.cpp"
info "$work/tarball" "$work/t.cpp" >/dev/null
[ "$(stat -c %Y "$work/t.cpp")" = "$(date -d 2000-01-01 +%s)" ] || fail "an unchanged build info was rewritten"
echo "ok"
