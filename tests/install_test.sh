#!/usr/bin/env bash
# Installs LTMC into a temporary prefix, builds the example player (apps/ltmc_play.c, plain C)
# against the installed package three ways (CMake shared, CMake static, pkg-config), and checks
# that each one's frames are byte-identical to `ltmc-dec --stream`; then the same for a small tool
# that embeds the encoder library (install_consumer/encode_raw.c), whose files must be the bytes
# `ltmc-enc -` writes for the same frames.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR SAMPLE_DIR PYTHON3
set -euo pipefail
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" > /dev/null
test -f "$prefix/include/ltmc/ltmc.h"
# the Slurm recipe beside the tools it finds there (tests/slurm_encode.sh runs it)
test -x "$prefix/bin/ltmc-slurm-encode" && test -x "$prefix/bin/ltmc-enc" && test -x "$prefix/bin/ltmc-cat"
vector=$source/tests/vectors/pcow-5frames-gop2-k8.ltmc
"$build/apps/ltmc-dec" --stream "$vector" > "$work/expected.raw"

cmake -S "$source/tests/install_consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  -DPLAYER_SOURCE="$source/apps/ltmc_play.c" -DENCODER_SOURCE="$source/tests/install_consumer/encode_raw.c" \
  -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$work/consumer" > /dev/null
LD_LIBRARY_PATH=$prefix/lib "$work/consumer/player_shared" "$vector" --raw 2>/dev/null | cmp - "$work/expected.raw"
echo "ok   find_package(ltmc), ltmc::ltmc: frames identical to ltmc-dec --stream"
"$work/consumer/player_static" "$vector" --raw 2>/dev/null | cmp - "$work/expected.raw"
echo "ok   find_package(ltmc), ltmc::ltmc_static: frames identical"
if ldd "$work/consumer/player_static" | grep -q libltmc; then echo "FAIL the static player loads libltmc.so"; exit 1; fi

export PKG_CONFIG_PATH=$prefix/lib/pkgconfig
cc -std=c99 -Wall -Wextra -o "$work/player_pc" "$source/apps/ltmc_play.c" $(pkg-config --cflags --libs ltmc)
LD_LIBRARY_PATH=$prefix/lib "$work/player_pc" "$vector" --raw 2>/dev/null | cmp - "$work/expected.raw"
echo "ok   pkg-config ltmc: frames identical"

# The encoder library: the sample's first 12 frames as raw float32 and its faces as uint32.
sample=$3
python=$4
test -f "$prefix/include/ltmc/ltmc_encoder.h"
"$python" - "$sample" "$work" <<'PY'
import struct, sys
sample, work = sys.argv[1], sys.argv[2]
with open(f"{work}/frames.raw", "wb") as out:
    for i in range(1, 13):
        lines = open(f"{sample}/{i}.obj").read().split("\n")
        out.write(b"".join(struct.pack("<3f", *map(float, l.split()[1:4])) for l in lines if l.startswith("v ")))
        if i == 1:
            faces = [int(c.split("/")[0]) - 1 for l in lines if l.startswith("f ") for c in l.split()[1:4]]
            open(f"{work}/faces.u32", "wb").write(struct.pack(f"<{len(faces)}I", *faces))
PY
vertices=$(grep -c '^v ' "$sample/1.obj")
"$build/apps/ltmc-enc" - --rest "$sample/1.obj" --gop 5 -o "$work/expected.ltmc" < "$work/frames.raw" > /dev/null
LD_LIBRARY_PATH=$prefix/lib "$work/consumer/encoder_shared" "$vertices" "$work/faces.u32" "$work/shared.ltmc" 5 \
  < "$work/frames.raw"
cmp "$work/shared.ltmc" "$work/expected.ltmc"
echo "ok   find_package(ltmc), ltmc::ltmc_enc: the bytes of ltmc-enc -"
"$work/consumer/encoder_static" "$vertices" "$work/faces.u32" "$work/static.ltmc" 5 < "$work/frames.raw"
cmp "$work/static.ltmc" "$work/expected.ltmc"
echo "ok   find_package(ltmc), ltmc::ltmc_enc_static: the same bytes"
if ldd "$work/consumer/encoder_static" | grep -q libltmc; then echo "FAIL the static encoder loads libltmc"; exit 1; fi
cc -std=c99 -Wall -Wextra -o "$work/encoder_pc" "$source/tests/install_consumer/encode_raw.c" \
  $(pkg-config --cflags --libs ltmc_enc)
LD_LIBRARY_PATH=$prefix/lib "$work/encoder_pc" "$vertices" "$work/faces.u32" "$work/pc.ltmc" 5 < "$work/frames.raw"
cmp "$work/pc.ltmc" "$work/expected.ltmc"
echo "ok   pkg-config ltmc_enc: the same bytes"
echo "all install checks passed"
