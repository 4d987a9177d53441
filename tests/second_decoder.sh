#!/usr/bin/env bash
# The second decoder, spec/reference/ltmc_decode.py (written from spec/ltmc-format.md alone),
# against `ltmc-dec --stream`: every conformance vector (and its MANIFEST hash), and the sample
# encoded at the defaults and at settings that reach the rest of the format (no modes, per-frame
# labels, CONN, one-frame GOPs, coarse and fine steps, a file joined by ltmc-cat). Each must agree
# to §4's tolerance, frame for frame.
# Usage: second_decoder.sh TOOLS_DIR SAMPLE_DIR PYTHON [--not-reference]
# (--not-reference: the tools are not the reference decoder, e.g. an Eigen build, whose output
# need not hash as MANIFEST says.)
set -euo pipefail
tools=$1 sample=$2 python=$3 not_reference=${4:-}
spec=$(cd "$(dirname "$0")/../spec" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

files=()
i=0
while read -r options; do
  i=$((i + 1))
  # shellcheck disable=SC2086  # the options are words
  "$tools/ltmc-enc" "$sample" -o "$work/sample-$i.ltmc" $options >/dev/null
  files+=("$work/sample-$i.ltmc")
done <<'SETTINGS'
--threads 1
--gop 13 --clusters 4 --modes 5 --mode-bits 14
--mode paper --keep-face-order
--labels frame --gop 7 --key-qp 8
--matrix-bits 0 --anchors 0 --anchor-bits 4 --gop 3
--gop 1 --frames 0:9
--modes 64 --mode-bits 4 --gop 20 --key-qp 20
SETTINGS
"$tools/ltmc-enc" "$sample" -o "$work/first.ltmc" --frames 0:16 >/dev/null
"$tools/ltmc-enc" "$sample" -o "$work/second.ltmc" --frames 17:39 >/dev/null
"$tools/ltmc-cat" "$work/first.ltmc" "$work/second.ltmc" -o "$work/joined.ltmc" >/dev/null
files+=("$work/joined.ltmc")

# Texture coordinates (1.5): the sample made textured with a seam, in both face orders, and joined.
"$python" "$spec/../tests/uv/make_textured.py" "$sample" "$work/textured" --frames 12 >/dev/null
"$tools/ltmc-enc" "$work/textured" -o "$work/textured.ltmc" --gop 5 >/dev/null
"$tools/ltmc-enc" "$work/textured" -o "$work/textured-kfo.ltmc" --gop 5 --keep-face-order --uv-bits 16 >/dev/null
"$tools/ltmc-enc" "$work/textured" -o "$work/textured-a.ltmc" --frames 0:5 >/dev/null
"$tools/ltmc-enc" "$work/textured" -o "$work/textured-b.ltmc" --frames 6:11 >/dev/null
"$tools/ltmc-cat" "$work/textured-a.ltmc" "$work/textured-b.ltmc" -o "$work/textured-joined.ltmc" >/dev/null
textured=("$work/textured.ltmc" "$work/textured-kfo.ltmc" "$work/textured-joined.ltmc")
files+=("${textured[@]}")

"$python" "$spec/reference/compare.py" "$tools/ltmc-dec" --vectors "$spec/../tests/vectors" $not_reference "${files[@]}"

# The texture coordinates are exact (§3.2a): the second decoder's per corner must be ltmc-dec's,
# as its OBJ frames give them, bit for bit.
for f in "${textured[@]}" "$spec/../tests/vectors/pcow-5frames-gop3-k8-uv-seam-v1.5.ltmc"; do
  rm -rf "$work/obj"
  "$tools/ltmc-dec" "$f" -o "$work/obj" --format obj >/dev/null
  "$python" "$spec/reference/ltmc_decode.py" --corner-uvs "$f" > "$work/python-uvs.txt"
  "$python" - "$work/obj/frame_0000.obj" "$work/python-uvs.txt" <<'PY'
import struct, sys
vt, corners = [], []
for line in open(sys.argv[1]):
    w = line.split()
    if w and w[0] == "vt":
        vt.append((float(w[1]), float(w[2])))
    elif w and w[0] == "f":
        corners += [vt[int(c.split("/")[1]) - 1] for c in w[1:]]
ours = struct.pack("<%df" % (2 * len(corners)), *[x for c in corners for x in c])
theirs = [float(x) for x in open(sys.argv[2]).read().split()]
if not corners or struct.pack("<%df" % len(theirs), *theirs) != ours:
    sys.exit("texture coordinates differ between ltmc_decode.py and ltmc-dec: " + sys.argv[1])
PY
  echo "uvs ok: $(basename "$f")"
done
