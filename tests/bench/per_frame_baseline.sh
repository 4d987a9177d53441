#!/usr/bin/env bash
# The baseline for sequences whose topology changes every frame (tests/blender/remesh_sequence.py):
# each frame coded alone, by ltmc-enc (a folder holding that one OBJ) and by draco_encoder at the
# same qp and compression level LTMC's key frames use (codec/encoder/key_frame_encoding.cpp:
# SetSpeedOptions(0, 0), which is -cl 10, edgebreaker). Prints each frame's bytes, the totals and
# the ratio LTMC / Draco, then, if BIN_DIR has key_frame_bytes (cmake --build B --target
# key_frame_bytes), where LTMC's bytes go, mean per frame.
# Usage: tests/bench/per_frame_baseline.sh FRAMES_DIR BIN_DIR OUT_DIR [QP=11]
#   BIN_DIR holds ltmc-enc (BUILD/apps); key_frame_bytes is looked for in BIN_DIR/../tests too.
set -euo pipefail
frames=$1 bin=$2 out=$3 qp=${4:-11}
rm -rf "$out/one" "$out/ltmc" "$out/drc"
mkdir -p "$out/one" "$out/ltmc" "$out/drc"
ltmc_total=0 draco_total=0 count=0
for obj in "$frames"/*.obj; do
  name=$(basename "$obj" .obj)
  rm -f "$out/one"/*
  cp "$obj" "$out/one/"
  "$bin/ltmc-enc" "$out/one" -o "$out/ltmc/$name.ltmc" --key-qp "$qp" -y > /dev/null
  draco_encoder -i "$obj" -o "$out/drc/$name.drc" -qp "$qp" -cl 10 > /dev/null
  l=$(stat -c %s "$out/ltmc/$name.ltmc") d=$(stat -c %s "$out/drc/$name.drc")
  ltmc_total=$((ltmc_total + l)) draco_total=$((draco_total + d)) count=$((count + 1))
  echo "$name: ltmc $l draco $d"
done
echo "$count frames at qp $qp: ltmc $ltmc_total bytes, draco $draco_total bytes, ratio $(awk -v a=$ltmc_total -v b=$draco_total 'BEGIN { printf "%.3f", a / b }')"
for tool in "$bin/key_frame_bytes" "$bin/../tests/key_frame_bytes"; do
  if [ -x "$tool" ]; then "$tool" "$out/ltmc"/*.ltmc | sed -n '/^mean/,$p'; break; fi
done
