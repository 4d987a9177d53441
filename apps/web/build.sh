#!/usr/bin/env bash
# Builds the web player into OUTDIR: index.html, player.js, the decoder module (ltmc.js, ltmc.d.ts,
# ltmc_wasm.js, ltmc_wasm.wasm), the three.js loader (ltmc_three.js, ltmc_three.d.ts, ltmc_worker.js,
# ltmc_range.js, ltmc_warmup.js) and three.js, so that any static HTTP server can serve OUTDIR; and the npm package `ltmc` of
# package.json as OUTDIR/ltmc-VERSION.tgz (npm pack), VERSION being the library's.
# Usage: bash apps/web/build.sh OUTDIR
#   LTMC_WEB_DEPS_DIR  where build-deps.sh keeps Draco and zstd for WebAssembly (~/.cache/ltmc-web-deps)
#   LTMC_WASM_BUILD    the CMake build folder of the WebAssembly decoder (build-wasm in the repository)
#   LTMC_ALLOW_OLDER_SOURCE=1  passed to build-deps.sh: accept another Debian revision of Draco's or
#                      zstd's source when the mirror lacks the one apt wants (see build-deps.sh)
set -euo pipefail
die() { echo "build.sh: $*" >&2; exit 1; }
[ $# -eq 1 ] && [ -n "$1" ] || die "usage: build.sh OUTDIR"
web=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$web/../.." && pwd)
out=$1
deps=${LTMC_WEB_DEPS_DIR:-$HOME/.cache/ltmc-web-deps}
build=${LTMC_WASM_BUILD:-$repo/build-wasm}

bash "$web/build-deps.sh" "$deps"

# three.js (and, for the tests, puppeteer-core and draco3d) from npm, as the lockfile pins them.
# npm ci starts from an empty node_modules, so it runs only when the lockfile differs from the one
# it last installed (kept beside the modules as a stamp).
if ! cmp -s "$web/package-lock.json" "$web/node_modules/.ltmc-installed-lock.json" 2>/dev/null; then
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error) ||
    die "npm ci failed (behind a TLS-intercepting proxy npm needs its CA: npm config get cafile)"
  cp "$web/package-lock.json" "$web/node_modules/.ltmc-installed-lock.json"
fi

# The decoder library alone (no encoder), on Eigen's solver, as WebAssembly. Emscripten's JS tools
# need Debian's acorn, which lives in /usr/share/nodejs. -msimd128 lets clang vectorise loops
# of the frame decode and of the key frame's factorisation: about 7 % more frames per second in
# Chromium for 2.8 KB more gzipped (apps/web/bench). Browsers need WebAssembly SIMD for it
# (Chrome 91, Firefox 89, Safari 16.4).
export NODE_PATH=/usr/share/nodejs${NODE_PATH:+:$NODE_PATH} EMSCRIPTEN=/usr/share/emscripten
mkdir -p "$build"
log=$build/build-web.log
emcmake cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DLTMC_DECODER_ONLY=ON -DLTMC_SOLVER=eigen \
  -DCMAKE_CXX_FLAGS=-msimd128 -DCMAKE_C_FLAGS=-msimd128 \
  -DLTMC_WEB_DEPS="$deps/prefix" -DEigen3_DIR=/usr/share/eigen3/cmake >"$log" 2>&1 ||
  die "configuring the WebAssembly build failed (see $log)"
emmake cmake --build "$build" -j"$(nproc)" --target ltmc_wasm >>"$log" 2>&1 ||
  die "building the WebAssembly decoder failed (see $log)"

# Assembled in a temporary folder and moved into place, so that a failed build leaves no half OUTDIR.
mkdir -p "$(dirname "$out")"
staging=$(mktemp -d "$(cd "$(dirname "$out")" && pwd)/.web-build.XXXXXX")
trap 'rm -rf "$staging"' EXIT
cp "$build/apps/web/ltmc_wasm.js" "$build/apps/web/ltmc_wasm.wasm" "$staging/"
package_files=(ltmc.js ltmc.d.ts ltmc_three.js ltmc_three.d.ts ltmc_preload.js ltmc_preload.d.ts ltmc_worker.js ltmc_range.js ltmc_warmup.js)
cp "$web/src/index.html" "$web/src/player.js" "${package_files[@]/#/$web/src/}" "$staging/"
cp "$web/node_modules/three/build/three.module.js" "$web/node_modules/three/examples/jsm/controls/OrbitControls.js" \
  "$staging/"
cp "$web/node_modules/three/LICENSE" "$staging/three.LICENSE"
# What the module was built from, so that a deployment can tell whether it has Debian's fixes.
{
  echo "ltmc $(git -C "$repo" describe --always --dirty 2>/dev/null || echo unknown)"
  sed -n 's/^built /sources: /p' "$deps/prefix/build-deps.stamp"
  sed -n 's/^key [0-9a-f]* /wanted:  /p' "$deps/prefix/build-deps.stamp"
  echo "emscripten $(emcc --version 2>/dev/null | head -1 | awk '{print $(NF-1)}')"
} >"$staging/BUILD-INFO.txt"

# The npm package: its version must be the library's (CMake's, from ltmc.h's version macros).
version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$build/CMakeCache.txt")
package_version=$(node -p "require('$web/package.json').version")
[ -n "$version" ] && [ "$package_version" = "$version" ] ||
  die "apps/web/package.json has version $package_version, the library ${version:-?}: make them equal"
package=$staging/.package && mkdir "$package"
cp "$web/package.json" "$web/README.md" "$repo/LICENSE" "$package/"
(cd "$staging" && cp "${package_files[@]}" ltmc_wasm.js ltmc_wasm.wasm BUILD-INFO.txt "$package/")
(cd "$package" && npm pack --pack-destination "$staging" --loglevel=error >/dev/null) || die "npm pack failed"
rm -rf "$package"
[ -f "$staging/ltmc-$version.tgz" ] || die "npm pack wrote no ltmc-$version.tgz"

rm -rf "$out"
chmod 755 "$staging"  # mktemp makes it private; a web server may run as another user
mv "$staging" "$out"
trap - EXIT
# A server that answers range requests: a seek past what has downloaded fetches that frame's GOP.
# Python's http.server answers none (the seek then waits for the whole file).
echo "build.sh: the player is in $out ($(du -sh "$out" | cut -f1)); serve it with range requests, e.g. npx http-server $out"
echo "build.sh: the npm package is $out/ltmc-$version.tgz ($(du -k "$out/ltmc-$version.tgz" | cut -f1) KB)"
