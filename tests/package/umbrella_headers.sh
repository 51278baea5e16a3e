#!/usr/bin/env bash
# The public header tree keeps its shape: every folder include/spsarl/<layer>/ is a library of
# src/CMakeLists.txt, has the umbrella include/spsarl/<layer>.hpp naming exactly its headers, and
# no public header includes a spsarl header that is not public (a private one, in src/<layer>/,
# is never installed). The umbrellas' compiling on their own is the build's job: the target
# spsarl_umbrella_check (tests/package/tests.cmake) compiles each with the public paths only.
# usage: umbrella_headers.sh SOURCE_DIR
set -euo pipefail
src=$1
inc=$src/include/spsarl
status=0
fail() { echo "FAIL: $*" >&2; status=1; }
layers=$(sed -n 's/^ *spsarl_add_library(\([a-z]*\) .*/\1/p' "$src/src/CMakeLists.txt"; echo rng)
for dir in "$inc"/*/; do
  layer=$(basename "$dir")
  grep -qx "$layer" <<<"$layers" || fail "include/spsarl/$layer/ is no library of src/CMakeLists.txt"
  umbrella=$inc/$layer.hpp
  [ -f "$umbrella" ] || { fail "include/spsarl/$layer.hpp is missing"; continue; }
  want=$(cd "$dir" && ls *.hpp | sed "s|^|spsarl/$layer/|" | sort)
  have=$(sed -n "s|^#include \"\(spsarl/$layer/[a-z0-9_]*\.hpp\)\"|\1|p" "$umbrella" | sort)
  [ "$want" = "$have" ] || fail "include/spsarl/$layer.hpp does not name exactly the headers of include/spsarl/$layer/:
$(diff <(echo "$want") <(echo "$have") || true)"
done
for top in "$inc"/*.hpp; do
  name=$(basename "$top" .hpp)
  [ -d "$inc/$name" ] || [ "$name" = build_info ] || fail "include/spsarl/$name.hpp is neither an umbrella nor build_info.hpp"
done
# Every quoted include of a public header names a public header (or the generated version.hpp).
while IFS= read -r line; do
  file=${line%%:*}; target=$(sed 's/.*#include "\([^"]*\)".*/\1/' <<<"${line#*:}")
  [ "$target" = spsarl/version.hpp ] || [ -f "$src/include/$target" ] || fail "${file#"$src"/} includes \"$target\", which is not a public header"
done < <(grep -rH '^#include "' "$inc")
[ "$status" = 0 ] && echo "umbrella headers ok: $(ls "$inc"/*.hpp | wc -l) top-level headers, $(find "$inc" -name '*.hpp' | wc -l) in all"
exit "$status"
