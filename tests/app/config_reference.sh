#!/usr/bin/env bash
# docs/configuration.md's key table is the key table's own output (`spsarl config-keys`), verbatim
# between its markers, so the documentation cannot drift from the parser.
# usage: config_reference.sh SPSARL DOC
set -euo pipefail
spsarl=$1 doc=$2
want=$("$spsarl" config-keys)
have=$(sed -n '/<!-- config-keys:begin -->/,/<!-- config-keys:end -->/p' "$doc" | sed '1d;$d')
if [ -z "$have" ]; then
  echo "$doc has no <!-- config-keys:begin --> ... <!-- config-keys:end --> block"
  exit 1
fi
if [ "$want" != "$have" ]; then
  echo "$doc's config reference differs from 'spsarl config-keys'; regenerate it:"
  diff <(echo "$have") <(echo "$want") || true
  exit 1
fi
echo "config reference: $(echo "$want" | tail -n +3 | wc -l) keys, $doc up to date"
