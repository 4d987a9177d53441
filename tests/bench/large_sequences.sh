#!/usr/bin/env bash
# Makes the production-size sequences of issue 33 from ../shared/data, none of them committed:
# elephant-gallop (42 321 vertices, 48 frames) midpoint-subdivided once (169 278 vertices) and
# twice (677 106), all 48 frames, each written as a PC2 point cache with a rest OBJ:
#   $LTMC_LARGE/elephant-gallop-x1/{rest.obj,frames.pc2}    ($LTMC_LARGE: ~/.cache/ltmc-large)
#   $LTMC_LARGE/elephant-gallop-x2/{rest.obj,frames.pc2}
# and then the marker $LTMC_LARGE/READY. Encode one with
#   ltmc-enc DIR/frames.pc2 --rest DIR/rest.obj -o out.ltmc
# Idempotent: a folder whose rest.obj exists and whose frames.pc2 has exactly 32 + 12·V·F bytes
# is kept. Takes about ten seconds (tests/bench/subdivide_cache.py, NumPy) and writes 0.56 GB.
#
# Usage: tests/bench/large_sequences.sh [--frames N]
#   --frames N  only the first N frames (into elephant-gallop-x1-fN/ and -x2-fN/)
# Prints the two folders. PYTHON names an interpreter with NumPy (default: python3 if it has
# NumPy, else /usr/bin/python3).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
frames=0
while [ $# -gt 0 ]; do
  case $1 in
    --frames) frames=${2:?large_sequences.sh: --frames needs a number}; shift 2 ;;
    *) echo "large_sequences.sh: unknown argument $1 (usage: large_sequences.sh [--frames N])" >&2; exit 2 ;;
  esac
done

shared=$(cd "$here/../../.." && pwd)/shared/data
[ -x "$shared/unpack" ] || { echo "large_sequences.sh: $shared/unpack not found (the shared test data)" >&2; exit 1; }
large=${LTMC_LARGE:-$HOME/.cache/ltmc-large}
mkdir -p "$large"

python=${PYTHON:-}
if [ -z "$python" ]; then
  for candidate in python3 /usr/bin/python3; do
    if "$candidate" -c 'import numpy' 2>/dev/null; then python=$candidate; break; fi
  done
fi
[ -n "$python" ] || { echo "large_sequences.sh: no Python with NumPy found (set PYTHON)" >&2; exit 1; }

suffix=""
[ "$frames" -gt 0 ] && suffix="-f$frames"
prefix=$large/elephant-gallop

# Complete: rest.obj present, and frames.pc2's size agrees with its own header and frame count.
complete() {
  local folder=$1 expect_frames=$2
  [ -s "$folder/rest.obj" ] && [ -f "$folder/frames.pc2" ] || return 1
  "$python" - "$folder/frames.pc2" "$expect_frames" <<'EOF'
import os, struct, sys
path, expect = sys.argv[1], int(sys.argv[2])
with open(path, "rb") as f:
    header = f.read(32)
if len(header) < 32 or header[:12] != b"POINTCACHE2\0":
    sys.exit(1)
vertices, count = struct.unpack("<i", header[16:20])[0], struct.unpack("<i", header[28:32])[0]
sys.exit(0 if count == expect and os.path.getsize(path) == 32 + 12 * vertices * count else 1)
EOF
}

source_dir=$("$shared/unpack" elephant-gallop)/elephant-gallop
available=$(find "$source_dir" -maxdepth 1 -name '*.obj' | wc -l)
want=$available
[ "$frames" -gt 0 ] && [ "$frames" -lt "$available" ] && want=$frames

missing=()
for level in 1 2; do
  complete "$prefix-x$level$suffix" "$want" || missing+=("$level")
done
if [ ${#missing[@]} -gt 0 ]; then
  work=$(mktemp -d "$large/.work.XXXXXX")
  trap 'rm -rf "$work"' EXIT
  only=0
  [ ${#missing[@]} -eq 1 ] && only=${missing[0]}
  "$python" "$here/subdivide_cache.py" "$source_dir" "$work/elephant-gallop" --levels 2 \
    --frames "$frames" --only "$only" >/dev/null
  for level in "${missing[@]}"; do
    rm -rf "$prefix-x$level$suffix"
    mv "$work/elephant-gallop-x$level" "$prefix-x$level$suffix"
  done
fi
for level in 1 2; do
  complete "$prefix-x$level$suffix" "$want" ||
    { echo "large_sequences.sh: $prefix-x$level$suffix is incomplete after writing it" >&2; exit 1; }
  echo "$prefix-x$level$suffix"
done
[ "$frames" -gt 0 ] || echo READY >"$large/READY"
