#!/usr/bin/env bash
# The README's "Targets" table: for each sequence, the defaults and `ltmc-enc --target T` for each
# target T, every file measured by ltmc-eval against the original frames. Each cell is
# bpvf / KG % / normal error °; "kg = the default's" asks for the KG the defaults reached. Prints
# the markdown table; the files and measurements stay in OUT_DIR. Not run by ctest: about 15
# minutes on 2 cores.
#
# Usage: tests/bench/target_table.sh [OUT_DIR]
# Environment (defaults in brackets):
#   BUILD      the build folder holding apps/ltmc-enc, ltmc-eval and ltmc-info [build]
#   SEQUENCES  names for ../shared/data/unpack, or "sample" (tests/data/pcow-excerpt, 40 frames)
#              [sample pcow horse-gallop elephant-gallop crane]
#   TARGETS    [kg=0.25 kg=0.5 kg=1.0 kg=0.8 normal=2 normal=4 bpvf=1 bpvf=2]
#   THREADS    ltmc-enc --threads [2]
#   LTMC_UNPACK  the script that extracts the shared sequences [../shared/data/unpack]
set -euo pipefail

main() {
repo=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:-$repo/build/bench-target-table}
build=${BUILD:-$repo/build}
sequences=${SEQUENCES:-sample pcow horse-gallop elephant-gallop crane}
targets=${TARGETS:-kg=0.25 kg=0.5 kg=1.0 kg=0.8 normal=2 normal=4 bpvf=1 bpvf=2}
threads=${THREADS:-2}
unpack=${LTMC_UNPACK:-$repo/../shared/data/unpack}
enc=$build/apps/ltmc-enc
evaluate=$build/apps/ltmc-eval
info=$build/apps/ltmc-info
for tool in "$enc" "$evaluate" "$info"; do
  [ -x "$tool" ] || { echo "target_table.sh: $tool is missing (build first)" >&2; exit 1; }
done
mkdir -p "$out"
out=$(cd "$out" && pwd)

source "$repo/tests/bench/sequence_dir.sh"

# encode_cell SEQ DIR NAME ENCODER_ARGUMENTS...: prints "bpvf / KG / normal" of the file, and
# leaves its KG in $out/SEQ/NAME.kg.
encode_cell() {
  local seq=$1 dir=$2 name=$3
  shift 3
  local file=$out/$seq/$name.ltmc
  "$enc" "$dir" -o "$file" --threads "$threads" -y "$@" > "$out/$seq/$name.log" 2>&1 ||
    { echo "target_table.sh: ltmc-enc $seq $* failed (see $out/$seq/$name.log)" >&2; exit 1; }
  "$evaluate" "$dir" "$file" --json > "$out/$seq/$name.eval.json"
  "$info" --json "$file" > "$out/$seq/$name.info.json"
  python3 - "$file" "$out/$seq/$name" "$out/$seq/$name.log" <<'PY'
import json, os, sys
file, base, log = sys.argv[1:]
e = json.load(open(base + ".eval.json"))
i = json.load(open(base + ".info.json"))
bpvf = 8.0 * os.path.getsize(file) / (i["vertices"] * i["frames"])
kg_file = base + ".kg"
open(kg_file, "w").write("%.3f" % e["kg_percent"])
cell = "%.3f / %.3f / %.2f" % (bpvf, e["kg_percent"], e["normal_error_deg"])
if "out of reach" in open(log).read():
    cell += " (out of reach)"
print(cell)
PY
}

declare -A cells
for seq in $sequences; do
  dir=$(sequence_dir "$repo" "$out" "$unpack" "$seq")
  mkdir -p "$out/$seq"
  echo "== $seq ($(date +%H:%M:%S))" >&2
  cells[$seq,default]=$(encode_cell "$seq" "$dir" default)
  cells[$seq,own]=$(encode_cell "$seq" "$dir" own --target "kg=$(cat "$out/$seq/default.kg")")
  for t in $targets; do cells[$seq,$t]=$(encode_cell "$seq" "$dir" "${t/=/-}" --target "$t"); done
done

printf '| target |'; for seq in $sequences; do printf ' %s |' "$seq"; done; printf '\n|---|'
for seq in $sequences; do printf -- '---|'; done; printf '\n'
for row in default own $targets; do
  case $row in default) label=default ;; own) label="kg = the default's" ;; *) label=$row ;; esac
  printf '| %s |' "$label"
  for seq in $sequences; do printf ' %s |' "${cells[$seq,$row]}"; done
  printf '\n'
done
}

main "$@"
