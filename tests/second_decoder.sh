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

"$python" "$spec/reference/compare.py" "$tools/ltmc-dec" --vectors "$spec/../tests/vectors" $not_reference "${files[@]}"
