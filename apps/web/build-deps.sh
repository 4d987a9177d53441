#!/usr/bin/env bash
# Builds Draco's decoder and zstd's decompressor as WebAssembly static libraries with Debian's
# Emscripten, from Debian's source packages: nothing prebuilt is downloaded, no third-party source
# lives in this repository. Result: DEPS_DIR/prefix/{lib/libdraco.a,lib/libzstd.a,include/...}.
# Usage: bash apps/web/build-deps.sh DEPS_DIR
# If the mirror lacks the source of the exact version apt wants, the script stops; with
# LTMC_ALLOW_OLDER_SOURCE=1 it takes another Debian revision of the same upstream version instead
# (and says so, as that revision may lack a security fix).
set -Eeuo pipefail

die() { echo "build-deps: $*" >&2; exit 1; }
[ $# -eq 1 ] && [ -n "$1" ] || die "usage: build-deps.sh DEPS_DIR"
mkdir -p "$1" && deps=$(cd "$1" && pwd) || die "cannot create $1"
exec 9>"$deps/.lock" && flock -n 9 || die "another build-deps.sh is running on $deps"  # they would share src/
log=$deps/build.log && : >"$log"
step='' t0=0
step() {  # prints how long the running step took, then starts the next one
  local now=${EPOCHREALTIME/[.,]/}
  [ -z "$step" ] || printf 'build-deps: %-16s %6.1f s\n' "$step" "$(( (now - t0) / 1000 ))e-3"
  step=$1 t0=$now
}
trap 'die "step \"$step\" failed at line $LINENO: $BASH_COMMAND (details in $log)"' ERR
as_root=() && [ "$(id -u)" -eq 0 ] || as_root=(sudo)
export DEBIAN_FRONTEND=noninteractive

step packages  # dpkg-dev gives dpkg-source, which apt-get source unpacks with; xz-utils the tarballs
missing=()
for p in emscripten nodejs dpkg-dev cmake make xz-utils; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "build-deps: installing ${missing[*]}" >&2
  "${as_root[@]}" apt-get update -qq >>"$log" 2>&1
  "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >>"$log" 2>&1
fi

step deb-src  # the versions apt would fetch: the .dsc names it prints (in an empty dir, or it skips files it sees)
tmp=$(mktemp -d "$deps/tmp.XXXXXX") && trap 'rm -rf "$tmp"' EXIT
dscs() { (cd "$tmp" && apt-get source --print-uris -qq draco zstd 2>>"$log") | awk '$2 ~ /\.dsc$/ { print $2; n++ } END { exit !n }'; }
if ! list=$(dscs); then
  # No deb-src entry: mirror the deb ones of debian.sources (same URIs, suites, keys), comments dropped.
  [ -f /etc/apt/sources.list.d/debian.sources ] || die "no deb-src entry and no /etc/apt/sources.list.d/debian.sources to derive one from"
  awk 'BEGIN { RS = "" } {
    keep = 0; out = ""; n = split($0, line, "\n")
    for (i = 1; i <= n; i++) {
      if (line[i] ~ /^#/) continue
      if (line[i] ~ /^Types:/) { if (line[i] ~ /[: ]deb( |$)/) keep = 1; line[i] = "Types: deb-src" }
      out = out line[i] "\n"
    }
    if (keep) printf "%s\n", out }' /etc/apt/sources.list.d/debian.sources |
    "${as_root[@]}" tee /etc/apt/sources.list.d/ltmc-deb-src.sources >/dev/null
  "${as_root[@]}" apt-get update -qq >>"$log" 2>&1
  list=$(dscs) || die "apt-get source finds no draco or zstd even with a deb-src entry (details in $log)"
fi
want=$(echo "$list" | sed 's/\.dsc$//; s/_/=/' | sort | paste -sd' ')  # e.g. "draco=1.5.5+dfsg-2 libzstd=1.5.4+dfsg2-5+deb12u1"
key="key $(sha256sum "${BASH_SOURCE[0]}" | cut -d' ' -f1) $want"
stamp=$deps/prefix/build-deps.stamp
if [ -f "$deps/prefix/lib/libdraco.a" ] && [ -f "$deps/prefix/lib/libzstd.a" ] && grep -qxF "$key" "$stamp" 2>/dev/null; then
  have=$(sed -n 's/^built //p' "$stamp")
  [ "$have" = "$want" ] || echo "build-deps: warning: prefix is built from $have, not $want" >&2
  step '' && echo "build-deps: $deps/prefix is up to date ($have)" && exit 0
fi

step fetch  # the exact versions apt wants; another revision of the same upstream only if allowed
rm -rf "$deps/src" && mkdir -p "$deps/src" && cd "$deps/src"
built=''
for pv in $want; do
  pkg=${pv%%=*} ver=${pv#*=}
  if apt-get source -qq "$pkg=$ver" >>"$log" 2>&1; then built+="$pv " && continue; fi
  [ "${LTMC_ALLOW_OLDER_SOURCE:-}" = 1 ] ||
    die "cannot fetch source $pkg $ver (details in $log); LTMC_ALLOW_OLDER_SOURCE=1 accepts another revision of ${ver%-*}"
  for v in $(apt-cache showsrc --only-source "$pkg" | sed -n 's/^Version: //p' | sort -rVu); do
    [ "$v" != "$ver" ] && [ "${v%-*}" = "${ver%-*}" ] && apt-get source -qq "$pkg=$v" >>"$log" 2>&1 && built+="$pkg=$v " && break
  done
  [[ "$built" == *"$pkg="* ]] || die "cannot fetch any source of $pkg ${ver%-*} (details in $log)"
  echo "build-deps: warning: source $pkg $ver is not fetchable; using $pkg ${built##*"$pkg="}" >&2
done
built=${built% }
draco_src=$(echo "$deps"/src/draco-*/) zstd_src=$(echo "$deps"/src/libzstd-*/)
[ -f "$draco_src/CMakeLists.txt" ] && [ -f "$zstd_src/lib/zstd.h" ] || die "unexpected source layout in $deps/src"

# Emscripten's JS tools need Debian's acorn, which lives in /usr/share/nodejs.
export NODE_PATH=/usr/share/nodejs${NODE_PATH:+:$NODE_PATH} EMSCRIPTEN=/usr/share/emscripten
step draco-configure
# Decoding LTMC's key frames takes mesh compression with both edgebreaker traversals (Draco uses the
# standard one below 1000 faces, valence above); LTMC accepts bitstream 2.2 only, so the
# compatibility code for older bitstreams, the predictive traversal that only those use, and point
# clouds are left out. Animation, transcoder and tests are off by default; kept off explicitly.
emcmake cmake -S "$draco_src" -B "$tmp/draco" -DCMAKE_BUILD_TYPE=Release -DDRACO_JS_GLUE=OFF -DDRACO_WASM=ON \
  -DDRACO_MESH_COMPRESSION=ON -DDRACO_STANDARD_EDGEBREAKER=ON -DDRACO_POINT_CLOUD_COMPRESSION=OFF \
  -DDRACO_BACKWARDS_COMPATIBILITY=OFF -DDRACO_PREDICTIVE_EDGEBREAKER=OFF -DDRACO_ANIMATION_ENCODING=OFF \
  -DDRACO_TRANSCODER_SUPPORTED=OFF -DDRACO_TESTS=OFF >>"$log" 2>&1
step draco-build
emmake make -C "$tmp/draco" draco_static -j"$(nproc)" >>"$log" 2>&1
prefix=$tmp/prefix && mkdir -p "$prefix/lib" "$prefix/include"
cp "$tmp/draco/libdraco.a" "$prefix/lib/"
(cd "$draco_src/src" && find draco \( -path draco/javascript -o -path draco/maya -o -path draco/unity -o -path draco/tools \) \
  -prune -o -name '*.h' ! -name '*_test*' -exec cp --parents {} "$prefix/include/" \;)  # the headers of what is in the library
cp "$tmp/draco/draco/draco_features.h" "$prefix/include/draco/"  # generated: the options above

step zstd  # decompressor only: no compressor, dictBuilder or legacy formats; the x86-64 .S is not wasm
mkdir -p "$tmp/zstd" && cd "$tmp/zstd"
emcc -O3 -DZSTD_DISABLE_ASM -DZSTD_LEGACY_SUPPORT=0 -DXXH_NAMESPACE=ZSTD_ -DNDEBUG \
  -c "$zstd_src"/lib/common/*.c "$zstd_src"/lib/decompress/*.c >>"$log" 2>&1
emar rcs "$prefix/lib/libzstd.a" ./*.o
cp "$zstd_src/lib/zstd.h" "$zstd_src/lib/zstd_errors.h" "$prefix/include/"

step install  # all or nothing: the new prefix replaces the old one only once complete
printf '%s\nbuilt %s\n' "$key" "$built" >"$prefix/build-deps.stamp"
rm -rf "$deps/prefix.old"
[ ! -e "$deps/prefix" ] || mv "$deps/prefix" "$deps/prefix.old"
mv "$prefix" "$deps/prefix" && rm -rf "$deps/prefix.old"
step '' && echo "build-deps: built $deps/prefix ($built)"
