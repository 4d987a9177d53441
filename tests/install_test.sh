#!/usr/bin/env bash
# Installs LTMC into a temporary prefix, builds the example player (apps/ltmc_play.c, plain C)
# against the installed package three ways (CMake shared, CMake static, pkg-config), and checks
# that each one's frames are byte-identical to `ltmc-dec --stream`.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" > /dev/null
test -f "$prefix/include/ltmc/ltmc.h"
vector=$source/tests/vectors/pcow-5frames-gop2-k8.ltmc
"$build/apps/ltmc-dec" --stream "$vector" > "$work/expected.raw"

cmake -S "$source/tests/install_consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  -DPLAYER_SOURCE="$source/apps/ltmc_play.c" -DCMAKE_BUILD_TYPE=Release > /dev/null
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
echo "all install checks passed"
