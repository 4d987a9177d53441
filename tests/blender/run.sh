#!/usr/bin/env bash
# The Blender add-on's test (ctest blender_addon): builds its zip with apps/blender/build.sh, then
# runs test_addon.py in Blender, headless, with a user folder of its own (nothing is installed into
# the machine's Blender).
# usage: run.sh SOURCE_DIR TOOLS_DIR SAMPLE_DIR WORK_BUILD_DIR
set -euo pipefail
source=$1 tools=$2 sample=$3 build=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
bash "$source/apps/blender/build.sh" "$work/io_scene_ltmc.zip" "$build"
"$tools/ltmc-enc" "$sample" -o "$work/sample.ltmc" --gop 12 > /dev/null
export HOME=$work/home BLENDER_USER_CONFIG=$work/home/config BLENDER_USER_SCRIPTS=$work/home/scripts
mkdir -p "$HOME"
blender -b --factory-startup --python-exit-code 1 -P "$source/tests/blender/test_addon.py" -- \
  "$work/io_scene_ltmc.zip" "$tools/ltmc-dec" "$work/sample.ltmc" "$work" 2>&1 |
  grep -v '^Read prefs\|^Blender quit$\|^$'
