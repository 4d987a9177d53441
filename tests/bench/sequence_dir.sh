# Sourced by the benchmark scripts (targets.sh, target_table.sh).
# sequence_dir REPO OUT UNPACK NAME: the folder of OBJ frames for a sequence name. The sample is
# the excerpt the repository carries (so a script runs on a fresh clone without ../shared),
# extracted once into OUT/data; the others come from UNPACK (../shared/data/unpack).
sequence_dir() {
  local repo=$1 out=$2 unpack=$3 name=$4
  if [ "$name" = sample ]; then
    [ -f "$out/data/.pcow-excerpt.complete" ] ||
      { rm -rf "$out/data/pcow-excerpt" && mkdir -p "$out/data" &&
        tar -xJf "$repo/tests/data/pcow-excerpt.tar.xz" -C "$out/data" && touch "$out/data/.pcow-excerpt.complete"; }
    echo "$out/data/pcow-excerpt"
  else
    echo "$("$unpack" "$name")/$name"
  fi
}
