#!/usr/bin/env bash
# The README's demo: encode the bundled sample, decode it, and print size, bpvf and error.
# Usage: tests/demo.sh BUILD_DIR
set -euo pipefail
build=${1:-build}
sample=$build/sample/pcow-excerpt
out=$build/demo
mkdir -p "$out"
frames=$(ls "$sample"/*.obj | wc -l)
vertices=$(grep -c '^v ' "$sample/1.obj")
echo "sample: $frames frames of pcow, $vertices vertices"
"$build/apps/ltmc-enc" "$sample" -o "$out/pcow.ltmc" --gop 20 -y
"$build/apps/ltmc-dec" "$out/pcow.ltmc" -o "$out/decoded" -y
bytes=$(stat -c %s "$out/pcow.ltmc")
raw=$(du -cb "$sample"/*.obj | tail -1 | cut -f1)
echo "file: $out/pcow.ltmc, $bytes bytes ($(awk "BEGIN{printf \"%.3f\", 8*$bytes/($vertices*$frames)}") bpvf; the OBJ frames are $raw bytes)"
echo "decoded frames: $out/decoded/"
"$build/apps/ltmc-eval" "$sample" "$out/decoded"
