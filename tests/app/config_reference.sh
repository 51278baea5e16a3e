#!/usr/bin/env bash
# README.md's config reference is the key table's own output (`spsarl config-keys`), verbatim
# between its markers, so the documentation cannot drift from the parser.
# usage: config_reference.sh SPSARL README
set -euo pipefail
spsarl=$1 readme=$2
want=$("$spsarl" config-keys)
have=$(sed -n '/<!-- config-keys:begin -->/,/<!-- config-keys:end -->/p' "$readme" | sed '1d;$d')
if [ "$want" != "$have" ]; then
  echo "README.md's config reference differs from 'spsarl config-keys'; regenerate it:"
  diff <(echo "$have") <(echo "$want") || true
  exit 1
fi
echo "config reference: $(echo "$want" | tail -n +3 | wc -l) keys, README up to date"
