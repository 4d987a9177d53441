#!/usr/bin/env bash
# The encoder's time per vertex and frame on large meshes against crane's, with one and two
# threads: crane at its defaults and with --gop 48, and elephant-gallop midpoint-subdivided once
# (169 278 vertices) and twice (677 106), 48 frames, at the defaults with --gop 48 (one GOP, so a
# second thread can only work inside it). Each case runs --threads 1 then --threads 2, ROUNDS
# times, under /usr/bin/time (wall and CPU seconds, peak RSS), and the two files of each round
# must be the same bytes. Prints one row per case and thread count: medians over the rounds (the
# range in brackets), nanoseconds per vertex and frame, and that against crane's (defaults, the
# same thread count); then the load average (1, 5, 15 min) before each run. Every run takes
# /tmp/ltmc-bench.lock (flock), as the other benchmarks do.
#
# Usage: tests/bench/encode_time.sh BUILD_DIR [OUT_DIR]
#   BUILD_DIR  a Release build with ltmc-enc
#   OUT_DIR    the .ltmc files and /usr/bin/time's output [BUILD_DIR/bench-encode-time]
# Environment: CASES [crane crane-gop48 x1 x2], ROUNDS [3; 2 for x2], LTMC_LARGE
# (large_sequences.sh's folder), LTMC_UNPACK [../shared/data/unpack].
# Time on 2 shared cores: crane and x1 about 2 minutes, x2 about 4 (and 2 GB of memory).
set -euo pipefail

[ $# -ge 1 ] || { echo "usage: encode_time.sh BUILD_DIR [OUT_DIR]" >&2; exit 2; }
repo=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "$1" && pwd)
out=${2:-$build/bench-encode-time}
enc=$build/apps/ltmc-enc
unpack=${LTMC_UNPACK:-$repo/../shared/data/unpack}
[ -x "$enc" ] || { echo "encode_time.sh: $enc is missing (cmake --build $build --target ltmc-enc)" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "encode_time.sh: /usr/bin/time is missing (apt-get install time)" >&2; exit 1; }
mkdir -p "$out"
rows=$out/runs.txt
: > "$rows"
load() { cut -d' ' -f1-3 /proc/loadavg | tr ' ' '/'; }

echo "# tests/bench/encode_time.sh, $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git -C "$repo" describe --always --dirty 2>/dev/null || echo unknown)"
echo "# $(nproc) cores, $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)"
large=""
for case in ${CASES:-crane crane-gop48 x1 x2}; do
  rounds=${ROUNDS:-3}
  case $case in
    crane) input=("$("$unpack" crane)/crane"); options=() ;;
    crane-gop48) input=("$("$unpack" crane)/crane"); options=(--gop 48) ;;
    x1 | x2)
      if [ -z "$large" ]; then
        bash "$repo/tests/bench/large_sequences.sh" > /dev/null
        large=${LTMC_LARGE:-$HOME/.cache/ltmc-large}
      fi
      input=("$large/elephant-gallop-$case/frames.pc2" --rest "$large/elephant-gallop-$case/rest.obj")
      options=(--gop 48)
      [ "$case" = x2 ] && rounds=${ROUNDS:-2} ;;
    *) echo "encode_time.sh: unknown case $case (crane, crane-gop48, x1 or x2)" >&2; exit 2 ;;
  esac
  for round in $(seq 1 "$rounds"); do
    for threads in 1 2; do
      file=$out/$case-t$threads.ltmc
      before=$(load)
      flock /tmp/ltmc-bench.lock /usr/bin/time -f '%e %U %S %M' -o "$out/time.txt" \
        "$enc" "${input[@]}" -o "$file" -y "${options[@]}" --threads "$threads" > "$out/enc.txt"
      shape=$(sed -n 's/.*: \([0-9]*\) frames, \([0-9]*\) vertices.*/\1 \2/p' "$out/enc.txt" | head -1)
      echo "$case $threads $shape $(tail -1 "$out/time.txt") $before" >> "$rows"
    done
    cmp -s "$out/$case-t1.ltmc" "$out/$case-t2.ltmc" ||
      { echo "encode_time.sh: $case: --threads 1 and 2 gave different bytes" >&2; exit 1; }
    echo "  $case round $round: $(tail -2 "$rows" | tr '\n' ';')" >&2
  done
done
python3 - "$rows" <<'PY'
import statistics, sys

runs = {}
for line in open(sys.argv[1]):
    case, threads, frames, vertices, wall, user, system, kib, load = line.split()
    runs.setdefault((case, int(threads)), []).append(
        (int(frames) * int(vertices), float(wall), float(user) + float(system), int(kib), load))

def med(values, f):
    m = statistics.median(values)
    return f % m if len(values) == 1 else (f + " (" + f + "–" + f + ")") % (m, min(values), max(values))

def ns(case, threads, i):
    r = runs[(case, threads)]
    return 1e9 * statistics.median(x[i] for x in r) / r[0][0]

print("| case | threads | vertices × frames | wall s | CPU s | wall ns per vertex and frame | ÷ crane's | CPU ns | ÷ crane's | peak RSS, bytes per vertex and frame | same bytes for 1 and 2 threads |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for (case, threads), r in runs.items():
    ratio = lambda i: "%.2f" % (ns(case, threads, i) / ns("crane", threads, i)) if ("crane", threads) in runs else "–"
    print("| %s | %d | %d | %s | %s | %.0f | %s | %.0f | %s | %.1f | yes |" % (
        case, threads, r[0][0], med([x[1] for x in r], "%.2f"), med([x[2] for x in r], "%.2f"),
        ns(case, threads, 1), ratio(1), ns(case, threads, 2), ratio(2),
        max(x[3] for x in r) * 1024 / r[0][0]))
print()
for (case, threads), r in runs.items():
    print("load before each run, %s --threads %d: %s" % (case, threads, ", ".join(x[4] for x in r)))
PY
