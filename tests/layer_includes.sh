#!/usr/bin/env bash
# The layers' include rule (STYLE.md): bitstream <- format <- codec, and inside the codec
# common <- decoder and common <- encoder, never decoder <-> encoder and never upwards. A player's
# binary is then decoder/ and common/ (with the layers below), as the folders say. Fails naming
# each include that crosses the line.
# usage: layer_includes.sh SOURCE_DIR
set -euo pipefail
cd "$1"
# folder: the prefixes its quoted includes may start with (a folder's own files included).
declare -A allowed=(
  [bitstream]="bitstream/"
  [format]="bitstream/ format/"
  [codec/common]="bitstream/ format/ codec/common/"
  [codec/decoder]="bitstream/ format/ codec/common/ codec/decoder/ ltmc/"
  [codec/encoder]="bitstream/ format/ codec/common/ codec/encoder/ ltmc/"
  [codec/include]="ltmc/"
)
bad=0
for folder in "${!allowed[@]}"; do
  [ -d "$folder" ] || { echo "layer_includes: no folder $folder" >&2; bad=1; continue; }
  # Each quoted include as FILE:TARGET; those that start with no allowed prefix cross the line.
  crossing=$(grep -rHoE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"[^"]+"' "$folder" \
               --include='*.h' --include='*.cpp' --include='*.c' |
             sed -E 's/:[^"]*"([^"]+)"$/:\1/' |
             awk -F: -v allowed="${allowed[$folder]}" '
               BEGIN { n = split(allowed, prefixes, " ") }
               { ok = 0; for (i = 1; i <= n; i++) if (index($2, prefixes[i]) == 1) ok = 1; if (!ok) print }' || true)
  if [ -n "$crossing" ]; then
    while IFS=: read -r file target; do
      echo "layer_includes: $file includes \"$target\", which $folder may not" >&2
    done <<<"$crossing"
    bad=1
  fi
done
# Every codec source is in one of the three folders (or the public headers).
stray=$(find codec -maxdepth 1 -type f \( -name '*.cpp' -o -name '*.h' -o -name '*.c' \) -print)
if [ -n "$stray" ]; then
  echo "layer_includes: codec sources outside common/, decoder/ and encoder/: $stray" >&2
  bad=1
fi
[ $bad -eq 0 ] && echo "layer_includes: every include goes down or within its layer"
exit $bad
