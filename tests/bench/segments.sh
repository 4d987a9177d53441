#!/usr/bin/env bash
# The figures of a topology that changes at key frames (format 1.8 segments), on crane:
#  1. Its first 60 frames in three segments of 20 (tests/tools/segment_sequence: the full mesh,
#     half its faces, a quarter): the bytes of one file against the three segments encoded apart,
#     and each segment's KG both ways (ltmc-eval, on the frames of its segment).
#  2. 20 frames, each remeshed on its own by Blender's voxel Remesh (tests/blender/remesh_sequence.py):
#     the bytes at the key frames' qp against draco_encoder -cl 10 (LTMC's key frame setting)
#     coding each frame alone, in the input's vertex order and in the key frames'
#     (--vertex-order key-frame), with the largest coordinate error in quantisation steps.
#  3. Seeks into the three-segment file (ltmc-play --seek, to every frame; the slowest and the
#     median), and its decoding rate (ltmc-play, median of 5) against the three files apart, and
#     against crane's first 60 frames as one topology, in ns per vertex and frame.
# Usage: tests/bench/segments.sh BUILD_DIR [WORK_DIR]   (needs blender, draco_encoder, /usr/bin/python3)
set -euo pipefail
build=$(cd "$1" && pwd)
work=${2:-$(mktemp -d)}
here=$(cd "$(dirname "$0")/../.." && pwd)
tools=$build/apps
mkdir -p "$work"
crane=$("$here/../shared/data/unpack" crane | tail -1)/crane
kg() { "$tools/ltmc-eval" "$1" "$2" --json | /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["kg_percent"])'; }
size() { stat -c %s "$1"; }

echo "== 1. three segments of crane (frames 0-59: full, half, a quarter of the faces)"
rm -rf "$work/seg3" "$work/part"*
"$build/tests/segment_sequence" "$crane" "$work/seg3" --segments 0:1,20:0.5,40:0.25 --frames 60 > /dev/null
"$tools/ltmc-enc" "$work/seg3" -o "$work/seg3.ltmc" -y > /dev/null
"$tools/ltmc-info" "$work/seg3.ltmc" | sed -n '2,6p'
rm -rf "$work/seg3-decoded"
"$tools/ltmc-dec" "$work/seg3.ltmc" -o "$work/seg3-decoded"
apart=0
for s in 0 1 2; do
  mkdir -p "$work/part$s" "$work/part$s-decoded"
  for ((f = 20 * s; f < 20 * s + 20; f++)); do
    cp "$(printf '%s/seg3/frame_%04d.obj' "$work" $f)" "$work/part$s/"
    mv "$(printf '%s/seg3-decoded/frame_%04d.obj' "$work" $f)" "$work/part$s-decoded/"
  done
  "$tools/ltmc-enc" "$work/part$s" -o "$work/part$s.ltmc" -y > /dev/null
  apart=$((apart + $(size "$work/part$s.ltmc")))
  echo "segment $s: KG $(kg "$work/part$s" "$work/part$s-decoded") % in the one file, $(kg "$work/part$s" "$work/part$s.ltmc") % apart ($(size "$work/part$s.ltmc") bytes)"
done
echo "one file $(size "$work/seg3.ltmc") bytes, apart $apart: $(awk -v a="$(size "$work/seg3.ltmc")" -v b=$apart 'BEGIN { printf "%.4f", a / b }')x"

echo "== 2. 20 frames of crane, each remeshed by Blender"
rm -rf "$work/remesh"
blender -b --factory-startup --python-exit-code 1 -P "$here/tests/blender/remesh_sequence.py" -- \
  "$crane" "$work/remesh" --frames 20 > "$work/blender.log" 2>&1
for qp in 11 14; do
  draco=0
  for obj in "$work/remesh"/*.obj; do
    draco_encoder -i "$obj" -o "$work/frame.drc" -qp $qp -cl 10 > /dev/null
    draco=$((draco + $(size "$work/frame.drc")))
  done
  for order in input key-frame; do
    "$tools/ltmc-enc" "$work/remesh" -o "$work/remesh-$order.ltmc" --vertex-order $order --key-qp $qp -y > /dev/null
    rm -rf "$work/remesh-decoded"
    "$tools/ltmc-dec" "$work/remesh-$order.ltmc" -o "$work/remesh-decoded"
    error=$(/usr/bin/python3 "$here/tests/blender/remesh_check.py" "$work/remesh" "$work/remesh-decoded" $qp $order)
    echo "qp $qp, $order order: $(size "$work/remesh-$order.ltmc") bytes, Draco $draco: $(awk -v a="$(size "$work/remesh-$order.ltmc")" -v b=$draco 'BEGIN { printf "%.3f", a / b }')x; $error"
  done
done

echo "== 3. seeks and decoding rate (load $(cut -d' ' -f1-3 /proc/loadavg))"
seeks=()
for ((f = 0; f < 60; f++)); do
  seeks+=("$("$tools/ltmc-play" "$work/seg3.ltmc" --seek $f 2>&1 >/dev/null | sed -n 's/^seek to frame [0-9]*: \([0-9.]*\) ms$/\1/p')")
done
printf '%s\n' "${seeks[@]}" | sort -g | awk '{ v[NR] = $1 } END { printf "seek to each of the 60 frames: median %.1f ms, slowest %.1f ms\n", v[int((NR + 1) / 2)], v[NR] }'
rm -rf "$work/one"; mkdir "$work/one"
for ((f = 0; f < 60; f++)); do cp "$(printf '%s/mesh_%04d.obj' "$crane" $f)" "$work/one/"; done
"$tools/ltmc-enc" "$work/one" -o "$work/one.ltmc" -y > /dev/null
rate() {  # median frames per second of 5 plays
  for run in 1 2 3 4 5; do "$tools/ltmc-play" "$1" 2>&1 | sed -n 's/.* \([0-9.]*\) frames per second.*/\1/p'; done | sort -g | sed -n 3p
}
vertex_frames() { "$tools/ltmc-info" "$1" --json | /usr/bin/python3 -c 'import json, sys; j = json.load(sys.stdin); print(sum(s["vertices"] * s["frames"] for s in j["segments"]))'; }
report() {  # name, then files played one after another
  local name=$1 seconds=0 vf=0
  shift
  for file in "$@"; do
    local fps frames
    fps=$(rate "$file")
    frames=$("$tools/ltmc-info" "$file" --json | /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["frames"])')
    seconds=$(awk -v s="$seconds" -v n="$frames" -v r="$fps" 'BEGIN { print s + n / r }')
    vf=$((vf + $(vertex_frames "$file")))
  done
  awk -v s="$seconds" -v v=$vf -v name="$name" 'BEGIN { printf "%s: %.1f ms in all, %.1f ns per vertex and frame\n", name, 1e3 * s, 1e9 * s / v }'
}
report "three segments, one file" "$work/seg3.ltmc"
report "three segments, three files" "$work/part0.ltmc" "$work/part1.ltmc" "$work/part2.ltmc"
report "one topology (crane 0-59)" "$work/one.ltmc"
