#!/usr/bin/env bash
# A production-size decode stays within 1 KiB per vertex (issue 33): elephant-gallop from the
# shared data, midpoint-subdivided once (169 278 vertices; tests/bench/subdivide_cache.py), its
# first FRAMES frames (default 12) encoded at the defaults into a temporary folder, and the example
# player's peak memory on that file must stay within the peak on a tiny file (a conformance vector
# of 6 frames: the libraries' code and the player) plus 1 KiB per vertex, as memory_test.sh checks
# for small meshes. The peak comes with the key frame's factorisation, not with the frames: 5, 12
# and 24 frames measured 868, 923 and 920 bytes per vertex above the tiny file's peak (12 frames
# take about 10 s in a Release build, 24 about 16 s).
# Exits 77 (ctest's skip) when the shared data or a Python with NumPy is missing.
#
# Usage: memory_large_test.sh TOOLS_DIR SHARED_DATA_DIR PYTHON [FRAMES]
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: memory_large_test.sh TOOLS_DIR SHARED_DATA_DIR PYTHON [FRAMES]" >&2; exit 2; }
tools=$1
shared=$2
python=$3
frames=${4:-12}
here=$(cd "$(dirname "$0")" && pwd)
if [ ! -x "$shared/unpack" ] || [ ! -f "$shared/elephant-gallop.tar.xz" ]; then
  echo "skipped: no shared data at $shared (elephant-gallop.tar.xz and unpack)"
  exit 77
fi
"$python" -c 'import numpy' 2>/dev/null || { echo "skipped: $python has no NumPy"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

source_dir=$("$shared/unpack" elephant-gallop)/elephant-gallop
"$python" "$here/bench/subdivide_cache.py" "$source_dir" "$work/elephant-gallop" --levels 1 --frames "$frames" > /dev/null
sequence=$work/elephant-gallop-x1
"$tools/ltmc-enc" "$sequence/frames.pc2" --rest "$sequence/rest.obj" -o "$work/x1.ltmc" > /dev/null
peak() {
  local value
  value=$("$tools/ltmc-play" "$1" 2>&1 >/dev/null | sed -n 's/.*peak memory \([0-9.]*\) MiB.*/\1/p')
  [ -n "$value" ] || { echo "ltmc-play printed no peak memory for $1" >&2; exit 1; }
  echo "$value"
}
b=$(peak "$work/x1.ltmc")
floor=$(peak "$here/vectors/awkward-6frames-gop3-k4.ltmc")
vertices=$(grep -c '^v ' "$sequence/rest.obj")
per_vertex=$(awk -v b="$b" -v f="$floor" -v v="$vertices" 'BEGIN { printf "%.0f", (b - f) * 1048576 / v }')
echo "peak memory: $frames frames of $vertices vertices $b MiB; a 6-frame vector $floor MiB: $per_vertex bytes per vertex above it"
awk -v b="$b" -v f="$floor" -v v="$vertices" 'BEGIN { exit !(b <= f + 1.0 * v / 1024) }' ||
  { echo "more than 1 KiB per vertex above the tiny file's peak ($per_vertex bytes)" >&2; exit 1; }
