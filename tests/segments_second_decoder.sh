#!/usr/bin/env bash
# Segments (format 1.8) in the second decoder, written from the spec (spec/reference): its own
# test of joins and damaged files (test_segmented.py, which checks that each join decodes to its
# pieces' frames and each damaged file is rejected naming its rule, after the frames before it),
# then the same files through ltmc-dec: compare.py requires the same frame counts, the same
# rejections after the same frames, and every coordinate within §4's tolerance. All the joins, the
# files it takes as harmless, and the damaged files of one of its pieces (a 9×9 grid; the others
# repeat the same damage on other meshes).
# usage: segments_second_decoder.sh TOOLS_DIR PYTHON3 [--not-reference]  (ctest: the CHOLMOD build only)
set -euo pipefail
tools=$1 python=$2
shift 2
here=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$python" "$here/spec/reference/test_segmented.py" --ltmc-enc "$tools/ltmc-enc" --out "$work" > "$work/log" ||
  { grep -v '^ok' "$work/log"; exit 1; }
tail -1 "$work/log"
"$python" "$here/spec/reference/compare.py" "$tools/ltmc-dec" "$work"/join-*.ltmc "$work"/ok-*.ltmc \
  "$work"/bad-grid-*.ltmc "$@" > "$work/compare.log" || { grep -v ': ok$' "$work/compare.log"; exit 1; }
echo "ltmc-dec and the second decoder agree on $(grep -c ': ok$' "$work/compare.log") files"
