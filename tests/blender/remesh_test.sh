#!/usr/bin/env bash
# A new topology every frame, as a remeshed simulation has it: 6 frames of the sample, each remeshed
# on its own by Blender's voxel Remesh (remesh_sequence.py), encoded as 6 one-frame segments, in the
# input's vertex order and in the key frames' (--vertex-order key-frame, which saves the vertex
# map). Each decoded frame has its input frame's vertex and face counts and every coordinate within
# one quantisation step (remesh_check.py; Draco's rounding leaves half a step), and the key frames'
# order takes fewer bytes. Their ratio to Draco coding each frame alone at the same qp
# (draco_encoder -cl 10, the setting LTMC's key frames use) is printed, not bound here: on these
# small frames one of the six has vertices that Draco's quantisation makes coincide where the faces
# cannot tell them apart, and so sends its face list (CONN) instead of taking Draco's faces; the
# figure on crane is tests/bench/segments.sh's.
# usage: remesh_test.sh SOURCE_DIR TOOLS_DIR SAMPLE_DIR PYTHON3
set -euo pipefail
source_dir=$1 tools=$2 sample=$3 python=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
blender -b --factory-startup --python-exit-code 1 -P "$source_dir/tests/blender/remesh_sequence.py" -- \
  "$sample" "$work/remeshed" --frames 6 > "$work/blender.log" 2>&1 || { tail -5 "$work/blender.log"; exit 1; }
qp=11
draco_bytes=0
for obj in "$work/remeshed"/*.obj; do
  draco_encoder -i "$obj" -o "$work/frame.drc" -qp $qp -cl 10 > /dev/null
  draco_bytes=$((draco_bytes + $(stat -c %s "$work/frame.drc")))
done
for order in input key-frame; do
  "$tools/ltmc-enc" "$work/remeshed" -o "$work/$order.ltmc" --vertex-order $order --key-qp $qp > /dev/null
  "$tools/ltmc-info" "$work/$order.ltmc" | grep -q '6 segments' || { echo "FAIL: $order: not 6 segments"; exit 1; }
  "$tools/ltmc-dec" "$work/$order.ltmc" -o "$work/$order-decoded"
  "$python" "$source_dir/tests/blender/remesh_check.py" "$work/remeshed" "$work/$order-decoded" $qp $order --max-steps 1
  echo "$order: $(stat -c %s "$work/$order.ltmc") bytes; Draco, each frame alone: $draco_bytes bytes"
done
key_frame_bytes=$(stat -c %s "$work/key-frame.ltmc")
echo "key-frame order against Draco: $(awk -v a="$key_frame_bytes" -v b="$draco_bytes" 'BEGIN { printf "%.3f", a / b }')x"
[ "$key_frame_bytes" -lt "$(stat -c %s "$work/input.ltmc")" ] || { echo "FAIL: the key frames' order saves nothing"; exit 1; }
echo "all remesh checks passed"
