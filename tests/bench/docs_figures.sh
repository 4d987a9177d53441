#!/usr/bin/env bash
# The figures of README.md and docs/ that no other script makes: each SECTION prints its figures
# with the commands that made them, for pasting into the pages. Bytes, md5 sums and errors are
# deterministic; memory figures are peak resident sets (they vary by a few hundred KiB).
#
# Usage: tests/bench/docs_figures.sh BUILD [SECTION ...]
#   BUILD     a Release build folder (cmake -S . -B BUILD -DCMAKE_BUILD_TYPE=Release)
#   SECTION   crane     ltmc-enc crane at the defaults: bytes, md5, bpvf, errors, bits by part
#             sample    the README's demo (tests/demo.sh) on the bundled sample
#             libraries the sizes of libltmc.so and libltmc_enc.so, and of the example player
#             memory    ltmc-play's peak memory on crane and elephant-gallop at the defaults
#             parts     the bits by part (ltmc-enc's own summary) of each shared sequence at the defaults
#             python    ltmc.encode on crane's frames against ltmc-enc - and a whole-file ltmc-enc
#             web DIR   the npm package's size in DIR, a folder made by bash apps/web/build.sh DIR
#   (default: crane sample libraries memory python)
# Environment: OUT (scratch folder, default BUILD/docs-figures), LTMC_UNPACK (the script that
# extracts the shared sequences, default ../shared/data/unpack), PYTHON (with NumPy,
# default /usr/bin/python3).
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
[ $# -ge 1 ] || { sed -n '2,18p' "$0" >&2; exit 2; }
build=$(cd "$1" && pwd)
shift
[ $# -gt 0 ] || set -- crane sample libraries memory python
out=${OUT:-$build/docs-figures}
unpack=${LTMC_UNPACK:-$repo/../shared/data/unpack}
python=${PYTHON:-/usr/bin/python3}
tools=$build/apps
mkdir -p "$out"
echo "# tests/bench/docs_figures.sh, $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git -C "$repo" describe --always --dirty 2>/dev/null || echo unknown)"

bpvf() {  # bpvf FILE: from ltmc-info's header fields
  "$tools/ltmc-info" --json "$1" | jq -r '"\(8 * .bytes / (.vertices * .frames) * 1000 | round / 1000)"'
}

errors() {  # errors ORIG FILE: KG % / normal ° / Eq. 12 mean, by ltmc-eval
  "$tools/ltmc-eval" "$1" "$2" --json | jq -r '"KG \(.kg_percent * 1000 | round / 1000) %, normal error \(.normal_error_deg * 100 | round / 100)°, Eq. 12 mean \(.eq12_mean * 10000 | round / 10000)"'
}

crane_file() {  # the defaults' file of a shared sequence, encoded once into OUT
  local name=$1 dir
  dir=$("$unpack" "$name")/$name
  [ -s "$out/$name.ltmc" ] && [ -s "$out/$name.enc.txt" ] || "$tools/ltmc-enc" "$dir" -o "$out/$name.ltmc" -y > "$out/$name.enc.txt"
  echo "$dir"
}

for section in "$@"; do
  case $section in
    crane)
      dir=$(crane_file crane)
      echo "## crane at the defaults: ltmc-enc CRANE -o crane.ltmc -y"
      echo "- $(stat -c %s "$out/crane.ltmc") bytes, md5 $(md5sum < "$out/crane.ltmc" | cut -c1-32), $(bpvf "$out/crane.ltmc") bpvf"
      echo "- ltmc-eval CRANE crane.ltmc: $(errors "$dir" "$out/crane.ltmc")"
      echo "- ltmc-info --json crane.ltmc, bpvf by chunk type:"
      "$tools/ltmc-info" --json "$out/crane.ltmc" |
        jq -r '.chunks | to_entries[] | "  - \(.key): \(.value.bytes) bytes, \(.value.bpvf * 1000 | round / 1000) bpvf"'
      ;;
    sample)
      echo "## the sample: bash tests/demo.sh BUILD"
      bash "$repo/tests/demo.sh" "$build" | sed 's/^/- /'
      ;;
    libraries)
      echo "## libraries (ls -l)"
      for lib in "$build"/codec/decoder/libltmc.so "$build"/codec/encoder/libltmc_enc.so \
                 "$build"/codec/decoder/libltmc.a "$build"/codec/encoder/libltmc_enc.a; do
        [ -e "$lib" ] && echo "- $(basename "$lib"): $(stat -L -c %s "$lib") bytes"
      done
      echo "- apps/ltmc_play.c: $(wc -l < "$repo/apps/ltmc_play.c") lines"
      ;;
    memory)
      echo "## decoder peak memory: ltmc-play FILE (a process that only decodes; medians of 3)"
      for name in crane elephant-gallop; do
        crane_file "$name" > /dev/null
        for i in 1 2 3; do
          "$tools/ltmc-play" "$out/$name.ltmc" 2>&1 >/dev/null | sed -n 's/.*peak memory \([0-9.]*\) MiB.*/\1/p'
        done | sort -g | sed -n 2p | sed "s/^/- $name, $(stat -c %s "$out/$name.ltmc") bytes: /; s/$/ MiB/"
      done
      ;;
    parts)
      names="crane chickenCrossing horse-gallop pcow elephant-gallop"
      echo "## bpvf by part at the defaults: ltmc-enc SEQ -o SEQ.ltmc -y (its summary)"
      for name in $names; do crane_file "$name" > /dev/null; done
      printf '| part |'; for name in $names; do printf ' %s |' "$name"; done; printf '\n|---|'
      for name in $names; do printf -- '---|'; done; printf '\n'
      for part in "key frames" connectivity labels matrices anchors modes "texture coordinates" container total; do
        grep -q "^  $part " "$out/crane.enc.txt" || continue
        printf '| %s |' "$part"
        for name in $names; do
          printf ' %s |' "$(awk -v p="$part" 'index($0, "  " p " ") == 1 { print $NF == "bpvf" ? $(NF-1) : $NF; exit }' "$out/$name.enc.txt")"
        done
        printf '\n'
      done
      ;;
    python)
      dir=$(crane_file crane)
      echo "## Python: ltmc.encode on crane's frames as float32 (PYTHONPATH=BUILD/python)"
      PYTHONPATH=$build/python "$python" - "$dir" "$out" "$tools" <<'PY'
import glob, hashlib, os, re, subprocess, sys
import numpy as np
import ltmc
folder, out, tools = sys.argv[1:]
paths = sorted(glob.glob(os.path.join(folder, "*.obj")), key=lambda p: [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", p)])
def read(path, want_faces=False):
    v, f = [], []
    for line in open(path):
        if line.startswith("v "):
            v.append([float(x) for x in line.split()[1:4]])
        elif want_faces and line.startswith("f "):
            f.append([int(x.split("/")[0]) - 1 for x in line.split()[1:4]])
    return np.array(v, dtype=np.float32), np.array(f, dtype=np.uint32)
first, faces = read(paths[0], True)
frames = np.stack([first] + [read(p)[0] for p in paths[1:]])
def md5(path):
    return hashlib.md5(open(path, "rb").read()).hexdigest()
def encode(name, **options):
    path = os.path.join(out, name)
    stats = ltmc.encode(path, frames, faces, **options)
    return path, stats
raw = os.path.join(out, "crane.f32")
frames.tofile(raw)
live = os.path.join(out, "crane-live.ltmc")
with open(raw, "rb") as stdin:
    subprocess.run([os.path.join(tools, "ltmc-enc"), "-", "--rest", paths[0], "-o", live, "-y"], stdin=stdin,
                   stdout=subprocess.DEVNULL, check=True)
path, stats = encode("crane-python.ltmc")
print("- ltmc.encode(path, frames, faces): %d bytes, md5 %s, %.3f bpvf, %d GOPs; ltmc-enc - --rest mesh_0000.obj on the same float32 frames: %d bytes, md5 %s"
      % (stats.bytes, md5(path), stats.bpvf, len(stats.gops), os.path.getsize(live), md5(live)))
path, stats = encode("crane-python-whole.ltmc", max_delay=225)
whole = os.path.join(out, "crane.ltmc")
print("- ltmc.encode(..., max_delay=225): %d bytes, md5 %s, %.3f bpvf, %d GOPs; ltmc-enc CRANE (OBJ frames): %d bytes, md5 %s"
      % (stats.bytes, md5(path), stats.bpvf, len(stats.gops), os.path.getsize(whole), md5(whole)))
for target in ("kg=0.5",):
    path, stats = encode("crane-python-target.ltmc", target=target, max_delay=225)
    print("- ltmc.encode(..., target=%r, max_delay=225): %d bytes, md5 %s, %.3f bpvf" % (target, stats.bytes, md5(path), stats.bpvf))
os.remove(raw)
PY
      ;;
    web)
      [ $# -ge 2 ] || { echo "docs_figures.sh: web needs the folder of bash apps/web/build.sh DIR" >&2; exit 2; }
      ;;
    *)
      if [ -d "$section" ] && compgen -G "$section/ltmc-*.tgz" > /dev/null; then
        echo "## the npm package (bash apps/web/build.sh $section)"
        for tgz in "$section"/ltmc-*.tgz; do
          echo "- $(basename "$tgz"): $(stat -c %s "$tgz") bytes packed, $(tar -xzOf "$tgz" | wc -c) bytes unpacked, $(tar -tzf "$tgz" | wc -l) files"
        done
        for f in ltmc_wasm.wasm ltmc_wasm.js ltmc.js; do
          [ -e "$section/$f" ] && echo "- $f: $(stat -c %s "$section/$f") bytes, gzip -9 $(gzip -9c "$section/$f" | wc -c)"
        done
      else
        echo "docs_figures.sh: unknown section $section" >&2
        exit 2
      fi
      ;;
  esac
done
