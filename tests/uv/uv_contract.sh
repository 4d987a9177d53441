#!/usr/bin/env bash
# Texture coordinates (issue 25) end to end through the tools: a textured sample with a seam in
# and out of ltmc-enc, ltmc-dec (OBJ, PLY), ltmc-info and ltmc-cat; bad texture coordinates
# refused with one line and nothing written; a file without them unchanged.
# Usage: uv_contract.sh TOOLS_DIR SAMPLE_DIR PYTHON
set -u
tools=$1 sample=$2 python=$3
here=$(cd "$(dirname "$0")" && pwd)
source "$here/../contract_checks.sh"
fast=(--gop 4 --clusters 8)

"$python" "$here/make_textured.py" "$sample" "$work/tex" --frames 8 >/dev/null
"$python" "$here/make_textured.py" "$sample" "$work/flat" --frames 8 --no-seam >/dev/null
check "encode the textured sample" "$tools/ltmc-enc" "$work/tex" -o "$work/tex.ltmc" "${fast[@]}"
check "  ... a 1.8 file whose ltmc-info counts the texture coordinates" \
  bash -c "'$tools/ltmc-info' '$work/tex.ltmc' | grep -q 'version 1.8' && '$tools/ltmc-info' '$work/tex.ltmc' | grep -q 'texture coordinates: [0-9]* pairs at 12 bits'"
check "  ... and --json too" bash -c "'$tools/ltmc-info' '$work/tex.ltmc' --json | grep -q '\"uv_count\": [1-9]'"
check "decode to OBJ with vt and f v/vt" "$tools/ltmc-dec" "$work/tex.ltmc" -o "$work/obj"
check "  ... within half a step: 0.5 texels of a 4096² texture" \
  "$python" "$here/uv_error.py" "$work/tex/8.obj" "$work/obj/frame_0007.obj" --max-texels 0.5
check "--uv-bits 16: within 1/32 texel" bash -c \
  "'$tools/ltmc-enc' '$work/tex' -o '$work/fine.ltmc' ${fast[*]} --uv-bits 16 >/dev/null && '$tools/ltmc-dec' '$work/fine.ltmc' -o '$work/fine' >/dev/null && '$python' '$here/uv_error.py' '$work/tex/1.obj' '$work/fine/frame_0000.obj' --max-texels 0.032 >/dev/null"
check "PLY of a file with a seam: a warning, frames without s t" bash -c \
  "'$tools/ltmc-dec' '$work/tex.ltmc' -o '$work/ply' --format ply 2>'$work/warn' && grep -q 'seams' '$work/warn' && ! grep -q 'property float s' '$work/ply/frame_0000.ply'"
check "PLY of a file without a seam: per-vertex s t" bash -c \
  "'$tools/ltmc-enc' '$work/flat' -o '$work/flat.ltmc' ${fast[*]} >/dev/null && '$tools/ltmc-dec' '$work/flat.ltmc' -o '$work/flatply' --format ply 2>'$work/warn2' && [ ! -s '$work/warn2' ] && grep -aq 'property float s' '$work/flatply/frame_0000.ply'"
check "the same bytes for any --threads" bash -c \
  "'$tools/ltmc-enc' '$work/tex' -o '$work/t1.ltmc' ${fast[*]} --threads 1 >/dev/null && '$tools/ltmc-enc' '$work/tex' -o '$work/t2.ltmc' ${fast[*]} --threads 2 >/dev/null && cmp -s '$work/t1.ltmc' '$work/t2.ltmc'"

# A file without texture coordinates is what it was: --uv none on the textured input gives the
# bytes of the untextured one.
mkdir "$work/plain"
for i in $(seq 1 8); do cp "$sample/$i.obj" "$work/plain/"; done
check "--uv none gives the bytes of the input without texture coordinates, with no TEXC chunk" bash -c \
  "'$tools/ltmc-enc' '$work/plain' -o '$work/plain.ltmc' ${fast[*]} >/dev/null && '$tools/ltmc-enc' '$work/tex' -o '$work/none.ltmc' ${fast[*]} --uv none >/dev/null && cmp -s '$work/plain.ltmc' '$work/none.ltmc' && ! '$tools/ltmc-info' '$work/plain.ltmc' | grep -q 'TEXC'"

# Joins: the same coordinates go on in one segment; other ones, or none, start a segment (1.8).
check "join two textured pieces" bash -c \
  "'$tools/ltmc-enc' '$work/tex' -o '$work/a.ltmc' --frames 0:3 ${fast[*]} >/dev/null && '$tools/ltmc-enc' '$work/tex' -o '$work/b.ltmc' --frames 4:7 ${fast[*]} >/dev/null && '$tools/ltmc-cat' '$work/a.ltmc' '$work/b.ltmc' -o '$work/ab.ltmc' >/dev/null"
check "  ... whose frames keep the texture coordinates" bash -c \
  "'$tools/ltmc-dec' '$work/ab.ltmc' -o '$work/abobj' >/dev/null && '$python' '$here/uv_error.py' '$work/tex/1.obj' '$work/abobj/frame_0000.obj' --max-texels 0.5 >/dev/null"
"$tools/ltmc-enc" "$work/plain" -o "$work/c.ltmc" --frames 4:7 "${fast[@]}" >/dev/null
check "joining a piece without texture coordinates starts a segment" bash -c \
  "'$tools/ltmc-cat' '$work/a.ltmc' '$work/c.ltmc' -o '$work/ac.ltmc' >/dev/null && '$tools/ltmc-info' '$work/ac.ltmc' | grep -q '2 segments'"
check "  ... whose frames have none, after the first piece's with theirs" bash -c \
  "'$tools/ltmc-dec' '$work/ac.ltmc' -o '$work/acobj' >/dev/null && grep -q '^vt ' '$work/acobj/frame_0003.obj' && ! grep -q '^vt ' '$work/acobj/frame_0004.obj'"
"$tools/ltmc-enc" "$work/tex" -o "$work/d.ltmc" --frames 4:7 "${fast[@]}" --uv-bits 10 >/dev/null
check "joining a piece with other texture coordinates starts a segment" bash -c \
  "'$tools/ltmc-cat' '$work/a.ltmc' '$work/d.ltmc' -o '$work/ad.ltmc' >/dev/null && '$tools/ltmc-info' '$work/ad.ltmc' | grep -q '2 segments'"
check "  ... whose frames keep the piece's own" bash -c \
  "'$tools/ltmc-dec' '$work/ad.ltmc' -o '$work/adobj' >/dev/null && '$python' '$here/uv_error.py' '$work/tex/5.obj' '$work/adobj/frame_0004.obj' --max-texels 2 >/dev/null"

# Bad texture coordinates: one line, a non-zero exit, no file.
refused() {  # refused FOLDER WORDS...: ltmc-enc fails with one line holding WORDS, and writes nothing
  local folder=$1
  shift
  ! "$tools/ltmc-enc" "$folder" -o "$work/bad.ltmc" "${fast[@]}" 2>"$work/err" >/dev/null && one_line "$work/err" &&
    grep -q "$*" "$work/err" && [ ! -e "$work/bad.ltmc" ]
}
cp -r "$work/tex" "$work/nan" && sed -i '0,/^vt /s/^vt [^ ]*/vt nan/' "$work/nan/3.obj"
check "a NaN texture coordinate is refused, naming the file" refused "$work/nan" "3.obj: line .*not finite"
cp -r "$work/tex" "$work/past" && echo "f 1/99999 2/1 3/1" >> "$work/past/1.obj"
check "a vt index past the vt lines is refused" refused "$work/past" "past the .* texture coordinates"
cp -r "$work/tex" "$work/differ" && sed -i 's/^vt [^ ]* /vt 0.123 /' "$work/differ/5.obj"
# 5.obj alone has other coordinates: frames 0-3, 4, and 5-7 (those of 1.obj again) are segments.
check "a frame whose texture coordinates differ starts a segment there" bash -c \
  "'$tools/ltmc-enc' '$work/differ' -o '$work/differ.ltmc' ${fast[*]} >/dev/null && '$tools/ltmc-info' '$work/differ.ltmc' --json | grep -q '\"segments\": \[{\"first_frame\": 0, \"frames\": 4, .*{\"first_frame\": 4, \"frames\": 1, .*{\"first_frame\": 5, \"frames\": 3,'"
check "  ... whose frames have their own coordinates" bash -c \
  "'$tools/ltmc-dec' '$work/differ.ltmc' -o '$work/differobj' >/dev/null && '$python' '$here/uv_error.py' '$work/differ/5.obj' '$work/differobj/frame_0004.obj' --max-texels 0.5 >/dev/null && '$python' '$here/uv_error.py' '$work/differ/4.obj' '$work/differobj/frame_0003.obj' --max-texels 0.5 >/dev/null"
check "  ... unless --uv first" "$tools/ltmc-enc" "$work/differ" -o "$work/first.ltmc" "${fast[@]}" --uv first
check "  ... which keeps the first frame's" bash -c "'$tools/ltmc-dec' --stream '$work/first.ltmc' >/dev/null && '$tools/ltmc-info' '$work/first.ltmc' --json | cmp -s <('$tools/ltmc-info' '$work/tex.ltmc' --json | sed 's/tex.ltmc/first.ltmc/') -"
check "live input (-) takes the rest mesh's texture coordinates" bash -c \
  "'$tools/ltmc-dec' --stream '$work/tex.ltmc' | '$tools/ltmc-enc' - --rest '$work/tex/1.obj' -o '$work/live.ltmc' --gop 4 >/dev/null && '$tools/ltmc-dec' '$work/live.ltmc' -o '$work/liveobj' >/dev/null && '$python' '$here/uv_error.py' '$work/tex/1.obj' '$work/liveobj/frame_0000.obj' --max-texels 0.5 >/dev/null"
finish "texture coordinate"
