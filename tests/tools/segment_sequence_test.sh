#!/usr/bin/env bash
# segment_sequence on the sample (ctest segment_sequence_keeps_one_connectivity_per_segment_and_the_same_bytes):
# three segments of 10 frames; within a segment every frame has the same vertex count and the same
# f lines, the segments keep about the fraction of faces asked for, a second run writes the same
# bytes, and bad input gets one line on stderr and a non-zero exit. On the sample made textured
# with a seam (tests/uv/make_textured.py), every corner of the output keeps a (position, texture
# coordinate) pair of the input frame's, and the seam survives simplification.
# usage: segment_sequence_test.sh SEGMENT_SEQUENCE SAMPLE_DIR [PYTHON3]
set -euo pipefail
tool=$1 sample=$2 python=${3:-python3}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$tool" "$sample" "$work/a" --segments 0:1,10:0.5,20:0.25 --frames 30 > "$work/summary.txt"
"$tool" "$sample" "$work/b" --segments 0:1,10:0.5,20:0.25 --frames 30 > /dev/null
diff -r "$work/a" "$work/b" > /dev/null || { echo "FAIL: two runs wrote different bytes"; exit 1; }
[ "$(ls "$work/a" | wc -l)" -eq 30 ] || { echo "FAIL: not 30 frames written"; exit 1; }

faces_of() { grep -c '^f ' "$1"; }
vertices_of() { grep -c '^v ' "$1"; }
input_faces=$(faces_of "$sample/1.obj")
for segment in "0 9 1" "10 19 0.5" "20 29 0.25"; do
  read -r begin end fraction <<< "$segment"
  first=$(printf '%s/frame_%04d.obj' "$work/a" "$begin")
  for ((f = begin + 1; f <= end; f++)); do
    frame=$(printf '%s/frame_%04d.obj' "$work/a" "$f")
    [ "$(vertices_of "$frame")" -eq "$(vertices_of "$first")" ] || { echo "FAIL: frame $f's vertex count"; exit 1; }
    cmp -s <(grep '^f ' "$frame") <(grep '^f ' "$first") || { echo "FAIL: frame $f's faces differ from frame $begin's"; exit 1; }
  done
  # meshopt_simplify stops at or a little under the target; allow it 10 % less, never more.
  target=$(awk -v f="$input_faces" -v r="$fraction" 'BEGIN { printf "%d", f * r }')
  faces=$(faces_of "$first")
  awk -v n="$faces" -v t="$target" 'BEGIN { exit !(n <= t && n >= 0.9 * t) }' ||
    { echo "FAIL: segment at frame $begin has $faces faces for a target of $target"; exit 1; }
done
# The full segment is the input's mesh: the same vertices and faces.
cmp -s <(grep '^f ' "$work/a/frame_0000.obj") <(grep '^f ' "$sample/1.obj") || { echo "FAIL: segment 0 changed the faces"; exit 1; }

for bad in "--segments 5:1" "--segments 0:1,0:0.5" "--segments 0:2" "--segments 0:1,x" "--segments 0:1,100:0.5"; do
  # shellcheck disable=SC2086
  if "$tool" "$sample" "$work/c" $bad --frames 30 2> "$work/err.txt" > /dev/null; then
    echo "FAIL: $bad was accepted"; exit 1
  fi
  [ "$(wc -l < "$work/err.txt")" -eq 1 ] || { echo "FAIL: $bad: not one line of error"; cat "$work/err.txt"; exit 1; }
done
if "$tool" "$work/missing" "$work/c" 2> "$work/err.txt"; then echo "FAIL: a missing input was accepted"; exit 1; fi
"$python" "$here/../uv/make_textured.py" "$sample" "$work/textured" --frames 6 > /dev/null
"$tool" "$work/textured" "$work/t" --segments 0:1,2:0.5,4:0.2 > /dev/null
"$python" - "$work/textured" "$work/t" <<'PY'
import sys
def corners(path):
    v, t, pairs = [], [], set()
    for line in open(path):
        w = line.split()
        if w and w[0] == "v": v.append(tuple(w[1:4]))
        elif w and w[0] == "vt": t.append(tuple(float(x) for x in w[1:3]))
        elif w and w[0] == "f":
            for c in w[1:]:
                a, b = c.split("/")[:2]
                pairs.add((tuple(float(x) for x in v[int(a) - 1]), t[int(b) - 1]))
    return pairs, len(v), len(t)
for number in range(6):
    pairs_in = corners("%s/%d.obj" % (sys.argv[1], number + 1))[0]
    pairs_out, vertices, entries = corners("%s/frame_%04d.obj" % (sys.argv[2], number))
    if not pairs_out <= pairs_in: sys.exit("FAIL: frame %d has corners the input has not" % number)
    if number == 0 and pairs_out != pairs_in: sys.exit("FAIL: the full segment lost corners")
    if entries <= vertices: sys.exit("FAIL: frame %d lost its seam (%d entries, %d vertices)" % (number, entries, vertices))
PY
cat "$work/summary.txt"
echo "segment_sequence: all checks passed"
