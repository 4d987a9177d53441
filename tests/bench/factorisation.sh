#!/usr/bin/env bash
# The key frame's reconstruction system factored each way CHOLMOD (and Eigen) offers, at 42 k,
# 169 k and 677 k vertices (issue 33): elephant-gallop, and its midpoint subdivisions once and twice.
# One table per size, first on the reference BLAS, then on OpenBLAS with 1 and 2 threads if it is
# installed (libopenblas0-pthread). Only the supernodal factorisation calls the BLAS, so the
# OpenBLAS runs print its rows only.
#
# usage: tests/bench/factorisation.sh BUILD_DIR [SIZES...]
#   BUILD_DIR  a build with the target: cmake --build BUILD_DIR --target factorisation_bench
#   SIZES      any of 42k 169k 677k (default: all three)
# Environment: LTMC_DATA (the unpacked sequences, default ~/.cache/ltmc-data), LTMC_LARGE (the
# subdivided key frames, default ~/.cache/ltmc-large; never in the repository), REPEATS (3).
set -euo pipefail
build=${1:?usage: factorisation.sh BUILD_DIR [SIZES...]}
shift
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(42k 169k 677k)
here=$(cd "$(dirname "$0")" && pwd)
bench="$build/apps/factorisation_bench"
[ -x "$bench" ] || { echo "factorisation.sh: no $bench (cmake --build $build --target factorisation_bench)" >&2; exit 1; }
shared_data=${LTMC_SHARED_DATA:-$here/../../../shared/data}
data=$("$shared_data/unpack" elephant-gallop)
large=${LTMC_LARGE:-$HOME/.cache/ltmc-large}
repeats=${REPEATS:-3}
mkdir -p "$large"

# Only the key frame is factored, so only the first frame is subdivided: the full 48 frames at
# 677 k would be 2 GB of OBJ for nothing this measures.
subdivided() {
  local from=$1 to=$2
  [ -f "$to/frame_0000.obj" ] || { rm -rf "$to" && python3 "$here/subdivide.py" "$from" "$to" --frames 1 >&2; }
}
input_of() {
  case $1 in
    42k) echo "$data/elephant-gallop" ;;
    169k) subdivided "$data/elephant-gallop" "$large/elephant-gallop-x1" && echo "$large/elephant-gallop-x1" ;;
    677k) subdivided "$data/elephant-gallop" "$large/elephant-gallop-x1" &&
          subdivided "$large/elephant-gallop-x1" "$large/elephant-gallop-x2" && echo "$large/elephant-gallop-x2" ;;
    *) echo "factorisation.sh: unknown size $1 (42k, 169k or 677k)" >&2; exit 2 ;;
  esac
}

# The BLAS of each run is chosen by the loader's path, not by update-alternatives, so that the
# machine's choice (which other jobs see) stays as it is; the program prints the file it loaded.
reference_blas=/usr/lib/x86_64-linux-gnu/blas
openblas=""
for d in /usr/lib/x86_64-linux-gnu/openblas-pthread /usr/lib/x86_64-linux-gnu/openblas-openmp; do
  [ -f "$d/libblas.so.3" ] && { openblas=$d; break; }
done

run() {  # LABEL LIBRARY_DIR THREADS INPUT [ARGS...]
  local label=$1 dir=$2 threads=$3 input=$4
  shift 4
  echo "== $label: $(date -u +%H:%M:%S) UTC, load: $(uptime | sed 's/.*load average: //')"
  echo "   libblas.so.3 from $dir: $(LD_LIBRARY_PATH=$dir ldd "$bench" | awk '/libblas.so.3/ {print $3}' | xargs readlink -f)"
  LD_LIBRARY_PATH=$dir OPENBLAS_NUM_THREADS=$threads "$bench" "$input" --repeats "$repeats" "$@"
  echo "   load after: $(uptime | sed 's/.*load average: //')"
  echo
}

for size in "${sizes[@]}"; do
  input=$(input_of "$size")
  run "$size, reference BLAS" "$reference_blas" 1 "$input"
  if [ -n "$openblas" ]; then
    for threads in 1 2; do
      run "$size, OpenBLAS ($openblas), OPENBLAS_NUM_THREADS=$threads" "$openblas" "$threads" "$input" --supernodal-only
    done
  else
    echo "== $size: no OpenBLAS installed (apt-get install libopenblas0-pthread); reference BLAS only"
  fi
done
