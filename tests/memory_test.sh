#!/usr/bin/env bash
# Decoder memory does not grow with the number of frames: the example player's peak memory on a
# sequence and on the same sequence four times over (four times the frames, same GOPs) must stay
# within 10 % plus 2 MiB. And it grows with the vertex count alone: above the peak on a tiny file
# (a conformance vector of 6 frames: the libraries' code and the player), at most 1 KiB per
# vertex (issue 24; measured here: the sample 0.56, crane 0.58, elephant-gallop 0.71 KiB per
# vertex, against 1.09, 0.86 and 1.06 before the decoder's state shrank). Usage: memory_test.sh
# TOOLS_DIR SAMPLE_DIR
set -euo pipefail
tools=$1
sample=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/once" "$work/four"
n=0
for r in 1 2 3 4; do
  for i in $(seq 1 20); do
    [ "$r" -eq 1 ] && ln -s "$sample/$i.obj" "$work/once/$i.obj"
    n=$((n + 1))
    ln -s "$sample/$i.obj" "$work/four/$n.obj"
  done
done
"$tools/ltmc-enc" "$work/once" -o "$work/once.ltmc" --gop 10 --clusters 16 > /dev/null
"$tools/ltmc-enc" "$work/four" -o "$work/four.ltmc" --gop 10 --clusters 16 > /dev/null
peak() { "$tools/ltmc-play" "$1" 2>&1 >/dev/null | sed -n 's/.*peak memory \([0-9.]*\) MiB.*/\1/p'; }
a=$(peak "$work/once.ltmc")
b=$(peak "$work/four.ltmc")
floor=$(peak "$(dirname "$0")/vectors/awkward-6frames-gop3-k4.ltmc")
vertices=$(grep -c '^v ' "$sample/1.obj")
echo "peak memory: 20 frames $a MiB, 80 frames $b MiB; a 6-frame vector $floor MiB; $vertices vertices"
awk -v a="$a" -v b="$b" 'BEGIN { exit !(b <= 1.1 * a + 2) }' || { echo "the peak grows with the frames" >&2; exit 1; }
awk -v b="$b" -v f="$floor" -v v="$vertices" 'BEGIN { exit !(b <= f + 1.0 * v / 1024) }' ||
  { echo "more than 1 KiB per vertex above the tiny file's peak" >&2; exit 1; }
