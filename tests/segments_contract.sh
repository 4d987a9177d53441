#!/usr/bin/env bash
# Topology that changes at key frames (format 1.8), end to end through the tools: the sample in
# three segments simplified by meshoptimizer (tests/tools/segment_sequence: the full mesh, half its
# faces, a quarter) is encoded as one file, which decodes to exactly the frames of the three
# segments encoded apart, in at most their bytes; ltmc-info lists the segments; pieces of it join
# back into the same frames; and bad frames are refused naming them.
# usage: segments_contract.sh TOOLS_DIR SEGMENT_SEQUENCE SAMPLE_DIR
set -u
tools=$1
segment_sequence=$2
sample=$3
source "$(dirname "$0")/contract_checks.sh"
fast=(--gop 8 --clusters 8)

"$segment_sequence" "$sample" "$work/in" --segments 0:1,10:0.5,20:0.25 --frames 30 >/dev/null
for part in "a 0 9" "b 10 19" "c 20 29"; do
  read -r name begin end <<< "$part"
  mkdir "$work/$name"
  for ((f = begin; f <= end; f++)); do cp "$(printf '%s/in/frame_%04d.obj' "$work" "$f")" "$work/$name/"; done
done
check "three segments encode as one file" "$tools/ltmc-enc" "$work/in" -o "$work/all.ltmc" "${fast[@]}"
for name in a b c; do "$tools/ltmc-enc" "$work/$name" -o "$work/$name.ltmc" "${fast[@]}" >/dev/null; done
vertices() { grep -c '^v ' "$work/in/frame_$1.obj"; }
faces() { grep -c '^f ' "$work/in/frame_$1.obj"; }
check "  ... which ltmc-info lists: first frame, frames, vertices, faces" bash -c \
  "'$tools/ltmc-info' '$work/all.ltmc' --json | grep -q '\"segments\": \[{\"first_frame\": 0, \"frames\": 10, \"vertices\": $(vertices 0000), \"faces\": $(faces 0000), .*{\"first_frame\": 10, \"frames\": 10, \"vertices\": $(vertices 0010), \"faces\": $(faces 0010), .*{\"first_frame\": 20, \"frames\": 10, \"vertices\": $(vertices 0020), \"faces\": $(faces 0020),'"
check "  ... decodes to the three files' frames, bit for bit" bash -c \
  "cmp -s <('$tools/ltmc-dec' --stream --segments '$work/all.ltmc') <(for n in a b c; do '$tools/ltmc-dec' --stream '$work/'\$n.ltmc; done)"
check "  ... in no more bytes than the three" bash -c \
  "[ \$(stat -c %s '$work/all.ltmc') -le \$((\$(stat -c %s '$work/a.ltmc') + \$(stat -c %s '$work/b.ltmc') + \$(stat -c %s '$work/c.ltmc'))) ]"
# The pieces meet inside the second segment: they share its anchor step, so the join makes no
# segment of its own there (3, not 4).
check "pieces across a segment's change join back into the same frames, in 3 segments" bash -c \
  "'$tools/ltmc-enc' '$work/in' -o '$work/p1.ltmc' --frames 0:14 ${fast[*]} >/dev/null && '$tools/ltmc-enc' '$work/in' -o '$work/p2.ltmc' --frames 15:29 ${fast[*]} >/dev/null && '$tools/ltmc-cat' '$work/p1.ltmc' '$work/p2.ltmc' -o '$work/joined.ltmc' >/dev/null && '$tools/ltmc-info' '$work/joined.ltmc' | grep -q '3 segments' && cmp -s <('$tools/ltmc-dec' --stream --segments '$work/joined.ltmc') <('$tools/ltmc-dec' --stream --segments '$work/p1.ltmc'; '$tools/ltmc-dec' --stream --segments '$work/p2.ltmc')"

# Bad frames inside a later segment: one line naming the file and the frame, nothing written.
cp -r "$work/in" "$work/bad"
sed -i '0,/^f /s/^f [0-9]* /f 999999 /' "$work/bad/frame_0013.obj"
check "a segment's frame with a face past its vertices is refused, naming the frame" bash -c \
  "! '$tools/ltmc-enc' '$work/bad' -o '$work/bad.ltmc' ${fast[*]} 2>'$work/err' >/dev/null && [ \$(wc -l < '$work/err') -eq 1 ] && grep -q 'frame_0013.obj.*frame 13' '$work/err' && [ ! -e '$work/bad.ltmc' ]"
cp -r "$work/in" "$work/nouv"
sed -i 's|^f \([0-9]*\) \([0-9]*\) \([0-9]*\)$|f \1/1 \2/1 \3/1|' "$work/nouv/frame_0021.obj"
echo 'vt nan 0' >> "$work/nouv/frame_0021.obj"
check "a segment's frame with a texture coordinate that is not a number is refused, naming the frame" bash -c \
  "! '$tools/ltmc-enc' '$work/nouv' -o '$work/nouv.ltmc' ${fast[*]} 2>'$work/err' >/dev/null && [ \$(wc -l < '$work/err') -eq 1 ] && grep -q 'frame_0021.obj.*frame 21' '$work/err' && [ ! -e '$work/nouv.ltmc' ]"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\n' > "$work/bad/frame_0013.obj"
check "a frame without faces is refused, naming it" bash -c \
  "! '$tools/ltmc-enc' '$work/bad' -o '$work/bad.ltmc' ${fast[*]} 2>'$work/err' >/dev/null && grep -q 'frame_0013.obj (frame 13): the mesh has no faces' '$work/err'"
finish "segment"
