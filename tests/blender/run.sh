#!/usr/bin/env bash
# The Blender add-on's test (ctest blender_addon): builds its zip with apps/blender/build.sh, then
# runs test_addon.py in Blender, headless, with a user folder of its own (nothing is installed into
# the machine's Blender). It also makes the sample textured (tests/uv/make_textured.py: a projection
# and a seam) and encodes it, and unpacks the 1.5 conformance vector's reference UVs, for the
# import of texture coordinates.
# usage: run.sh SOURCE_DIR TOOLS_DIR SAMPLE_DIR WORK_BUILD_DIR [PYTHON3]
set -euo pipefail
source=$1 tools=$2 sample=$3 build=$4 python=${5:-python3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
bash "$source/apps/blender/build.sh" "$work/io_scene_ltmc.zip" "$build"
"$tools/ltmc-enc" "$sample" -o "$work/sample.ltmc" --gop 12 > /dev/null
"$python" "$source/tests/uv/make_textured.py" "$sample" "$work/textured" --frames 8 > /dev/null
"$tools/ltmc-enc" "$work/textured" -o "$work/textured.ltmc" --gop 4 > /dev/null
"$tools/ltmc-cat" "$work/sample.ltmc" "$work/textured.ltmc" -o "$work/segmented.ltmc" > /dev/null  # 2 segments
vector=$source/tests/vectors/pcow-5frames-gop3-k8-uv-seam-v1.5.ltmc
zstd -q -d -c "$source/tests/vectors/reference/pcow-5frames-gop3-k8-uv-seam-v1.5.uv.raw.zst" > "$work/vector.uv.raw"
export HOME=$work/home BLENDER_USER_CONFIG=$work/home/config BLENDER_USER_SCRIPTS=$work/home/scripts
mkdir -p "$HOME"
blender -b --factory-startup --python-exit-code 1 -P "$source/tests/blender/test_addon.py" -- \
  "$work/io_scene_ltmc.zip" "$tools/ltmc-dec" "$work/sample.ltmc" "$work" \
  "$work/textured/1.obj" "$work/textured.ltmc" "$vector" "$work/vector.uv.raw" "$work/segmented.ltmc" 2>&1 |
  grep -v '^Read prefs\|^Blender quit$\|^$'
