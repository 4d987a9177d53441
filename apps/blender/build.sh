#!/usr/bin/env bash
# Builds the Blender add-on io_scene_ltmc as a zip that installs through Preferences > Add-ons >
# Install: the add-on, the ltmc Python module (apps/python/ltmc) and the native libraries it loads
# for Linux x86-64 (libltmc, libltmc_enc and Draco's, which Blender does not carry), built from this
# tree on Eigen's solver (so no SuiteSparse is needed); they find Draco's beside them ($ORIGIN).
# usage: bash apps/blender/build.sh OUT.zip [BUILD_DIR]
#   BUILD_DIR: a build on Eigen's solver to take the libraries from (configured here if it is not
#   one yet); build-blender by default.
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: build.sh OUT.zip [BUILD_DIR]" >&2; exit 2; }
source=$(cd "$(dirname "$0")/../.." && pwd)
out=$(realpath -m "$1")
build=$(realpath -m "${2:-$source/build-blender}")
if ! grep -qx 'LTMC_SOLVER:STRING=eigen' "$build/CMakeCache.txt" 2>/dev/null; then
  [ ! -e "$build/CMakeCache.txt" ] || { echo "build.sh: $build is not a build on Eigen's solver" >&2; exit 1; }
  cmake -S "$source" -B "$build" -DCMAKE_BUILD_TYPE=Release -DLTMC_SOLVER=eigen -DLTMC_BUILD_TESTS=OFF > /dev/null
fi
cmake --build "$build" -j2 --target ltmc ltmc_enc > /dev/null
stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
addon=$stage/io_scene_ltmc
mkdir -p "$addon/ltmc"
cp "$source"/apps/blender/io_scene_ltmc/*.py "$addon/"
cp "$source"/apps/python/ltmc/*.py "$addon/ltmc/"
rm -f "$addon/ltmc/_library_paths.py"  # the libraries are beside the module here
cp -L "$build/codec/decoder/libltmc.so.0" "$build/codec/encoder/libltmc_enc.so.0" "$addon/ltmc/"
# Draco's shared library as the two link against (Blender's glTF add-on has its own, by another name).
draco=$(ldd "$addon/ltmc/libltmc.so.0" | awk '/libdraco/ { print $3 }')
[ -f "$draco" ] || { echo "build.sh: libltmc does not link Draco's shared library" >&2; exit 1; }
cp -L "$draco" "$addon/ltmc/"
python3 - "$out" "$stage" <<'PY'
import os, sys, zipfile
out, stage = sys.argv[1], sys.argv[2]
with zipfile.ZipFile(out + ".partial", "w", zipfile.ZIP_DEFLATED) as z:
    for folder, _, files in sorted(os.walk(stage)):
        for name in sorted(files):
            path = os.path.join(folder, name)
            z.write(path, os.path.relpath(path, stage))
os.replace(out + ".partial", out)
PY
echo "$out: $(du -k "$out" | cut -f1) KB"
