#!/usr/bin/env bash
# Issue 33's table for production-size meshes: elephant-gallop as published (42 321 vertices) and
# midpoint-subdivided once (169 278) and twice (677 106), 48 frames each, LTMC at the defaults with
# --gop 48 (one GOP) and one encoder thread, against Draco's library on the same frames in the
# same run. Per size it
#   - makes the sequence (tests/bench/large_sequences.sh, kept in ~/.cache/ltmc-large),
#   - encodes it once under /usr/bin/time: encoder peak RSS (bytes per vertex and frame) and
#     encode time (ns per vertex and frame); the file's bytes and bpvf, KG by ltmc-eval;
#   - runs ltmc-play once: the decoder's peak RSS (bytes per vertex) in a process of its own;
#   - then ROUNDS rounds of: `frame_time_bench timeline FILE --runs RUNS` (per frame after the GOP's
#     first intermediate frame, and open to that frame, medians of RUNS decodes from open) and
#     `ltmc-bench INPUT --no-ltmc --draco-qp QPS` (Draco's library coding every frame on its own at
#     -cl 7, as tests/bench/speed.sh runs it, decode a median of 5 runs in the process).
# Speeds are medians over the rounds, with their range; ratios are taken within a round (both
# sides ran in the same minute) before the median. Both timed decoders run with glibc's heap
# trimming held off (MALLOC_TRIM_THRESHOLD_=1073741824 MALLOC_MMAP_THRESHOLD_=268435456, NOTES.md
# §4: both at their best): without it Draco's library, which frees its large buffers after every
# frame and faults them in again, decoded a 677 k frame 3× slower here (2.3 against 7.1 frames/s).
# HEAP=default times both with glibc's defaults instead. The peak RSS figures never use it. The load average (1, 5, 15 min) is printed
# before and after each timed step. Every timed step takes /tmp/ltmc-bench.lock (flock), as
# speed.sh does, so that benchmarks on a shared machine do not overlap.
#
# Usage: tests/bench/scale.sh BUILD_DIR [OUT_DIR]
#   BUILD_DIR  a Release build with ltmc-enc, ltmc-play, ltmc-bench, ltmc-eval and frame_time_bench
#              (cmake --build BUILD_DIR --target ltmc-enc ltmc-play ltmc-bench ltmc-eval frame_time_bench)
#   OUT_DIR    the .ltmc files and each step's output [BUILD_DIR/bench-scale]
# Environment: SIZES (of x0 x1 x2) [x0 x1 x2], ROUNDS [3], RUNS [3], QPS [7,10], HEAP [best],
# LTMC_LARGE (large_sequences.sh's folder), LTMC_UNPACK [../shared/data/unpack], REPORT_ONLY=1
# (only print the table again from the steps kept in OUT_DIR).
# Time on 2 shared cores: x0 about 2 minutes, x1 about 8, x2 about 30 (its encode alone takes
# minutes and ~5 GB of memory; Draco's rounds most of the rest). Needs bash, flock, /usr/bin/time
# and python3.
set -euo pipefail

main() {
[ $# -ge 1 ] || { echo "usage: scale.sh BUILD_DIR [OUT_DIR]" >&2; exit 2; }
repo=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "$1" && pwd)
out=${2:-$build/bench-scale}
sizes=${SIZES:-x0 x1 x2}
rounds=${ROUNDS:-3}
runs=${RUNS:-3}
qps=${QPS:-7,10}
unpack=${LTMC_UNPACK:-$repo/../shared/data/unpack}
tools=$build/apps
for tool in ltmc-enc ltmc-play ltmc-bench ltmc-eval frame_time_bench; do
  [ -x "$tools/$tool" ] ||
    { echo "scale.sh: $tools/$tool is missing (cmake --build $build --target $tool)" >&2; exit 1; }
done
[ -x /usr/bin/time ] || { echo "scale.sh: /usr/bin/time is missing (apt-get install time)" >&2; exit 1; }
command -v flock > /dev/null || { echo "scale.sh: flock is missing (util-linux)" >&2; exit 1; }
mkdir -p "$out"
load() { cut -d' ' -f1-3 /proc/loadavg | tr ' ' '/'; }
locked() { flock /tmp/ltmc-bench.lock "$@"; }
heap=()
case ${HEAP:-best} in
  best) heap=(MALLOC_TRIM_THRESHOLD_=1073741824 MALLOC_MMAP_THRESHOLD_=268435456) ;;
  default) ;;
  *) echo "scale.sh: HEAP is best or default, not $HEAP" >&2; exit 2 ;;
esac

echo "# tests/bench/scale.sh, $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git -C "$repo" describe --always --dirty 2>/dev/null || echo unknown)"
echo "# $(nproc) cores, $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1), $(uname -sr); $rounds rounds of $runs decodes; heap ${HEAP:-best}"
large=""
for size in $sizes; do
  [ "${REPORT_ONLY:-0}" = 1 ] && continue
  case $size in
    x0) dir=$("$unpack" elephant-gallop)/elephant-gallop; input=("$dir") ;;
    x1 | x2)
      if [ -z "$large" ]; then
        bash "$repo/tests/bench/large_sequences.sh" > /dev/null
        large=${LTMC_LARGE:-$HOME/.cache/ltmc-large}
      fi
      input=("$large/elephant-gallop-$size/frames.pc2" --rest "$large/elephant-gallop-$size/rest.obj") ;;
    *) echo "scale.sh: unknown size $size (x0, x1 or x2)" >&2; exit 2 ;;
  esac
  file=$out/elephant-gallop-$size.ltmc
  steps=$out/elephant-gallop-$size.steps
  : > "$steps"
  # One line per step: kind, load before, load after, then the step's figures.
  before=$(load)
  locked /usr/bin/time -f '%e %M' -o "$out/$size.time" "$tools/ltmc-enc" "${input[@]}" -o "$file" -y --gop 48 \
    --threads 1 > "$out/$size.enc.txt"
  echo "encode $before $(load) $(cat "$out/$size.time") $(stat -c %s "$file")" >> "$steps"
  "$tools/ltmc-eval" "${input[@]:0:1}" "$file" "${input[@]:1}" --json > "$out/$size.eval.json"
  before=$(load)
  peak=$(locked "$tools/ltmc-play" "$file" 2>&1 > /dev/null |
         sed -n 's/.*frames of \([0-9]*\) vertices.*peak memory \([0-9.]*\) MiB.*/\1 \2/p')
  [ -n "$peak" ] || { echo "scale.sh: ltmc-play printed no peak memory for $file" >&2; exit 1; }
  echo "play $before $(load) $peak" >> "$steps"
  echo "  $size: encoded, $(tail -2 "$steps" | tr '\n' ';')" >&2
  for round in $(seq 1 "$rounds"); do
    before=$(load)
    line=$(locked env "${heap[@]}" "$tools/frame_time_bench" timeline "$file" --runs "$runs")
    echo "timeline $before $(load) $(echo "$line" |
      sed -n 's/.*open to frame 1 \([0-9.]*\) ms, frames 2.. \([0-9.]*\) ms each.*/\1 \2/p')" >> "$steps"
    before=$(load)
    locked env "${heap[@]}" "$tools/ltmc-bench" "${input[@]}" --no-ltmc --draco-qp "$qps" --json "$out/$size.draco.$round.json" \
      > "$out/$size.draco.$round.txt"
    echo "draco $before $(load) $out/$size.draco.$round.json" >> "$steps"
    echo "  $size round $round: $(tail -2 "$steps" | tr '\n' ';')" >&2
  done
done
python3 - "$out" $sizes <<'PY'
import json, statistics, sys
out, sizes = sys.argv[1], sys.argv[2:]

def med(values, f, unit=""):
    m = statistics.median(values)
    text = (f % m) if len(values) == 1 else (f + " (" + f + "–" + f + ")") % (m, min(values), max(values))
    return text + unit

rows, loads = [], []
for size in sizes:
    steps = [line.split() for line in open("%s/elephant-gallop-%s.steps" % (out, size)) if line.strip()]
    enc = next(s for s in steps if s[0] == "encode")
    play = next(s for s in steps if s[0] == "play")
    evaluation = json.load(open("%s/%s.eval.json" % (out, size)))
    vertices, frames = int(play[3]), evaluation["frames"]
    seconds, enc_kib, size_bytes = float(enc[3]), float(enc[4]), int(enc[5])
    timelines = [s for s in steps if s[0] == "timeline"]
    dracos = [s for s in steps if s[0] == "draco"]
    ltmc_ms = [float(s[4]) for s in timelines]
    first_s = [float(s[3]) / 1e3 for s in timelines]
    draco_ms = {}
    for s in dracos:
        methods = json.load(open(s[3]))["methods"].values()
        for m in methods:
            if m.get("qp") is not None:
                draco_ms.setdefault(int(m["qp"]), []).append(1e3 / m["decode_fps"])
    qps = sorted(draco_ms)
    ref = 10 if 10 in draco_ms else qps[-1]
    rows.append([
        "%d k" % round(vertices / 1000),
        med(ltmc_ms, "%.1f", " ms"),
        " / ".join(med(draco_ms[q], "%.1f") for q in qps) + " ms",
        med([d / l for d, l in zip(draco_ms[ref], ltmc_ms)], "%.2f×"),
        med(first_s, "%.2f", " s"),
        med([1e3 * f / d for f, d in zip(first_s, draco_ms[ref])], "%.0f"),
        "%.0f (%.0f MiB)" % (float(play[4]) * 1048576 / vertices, float(play[4])),
        "%.1f (%.2f GB)" % (enc_kib * 1024 / (vertices * frames), enc_kib * 1024 / 1e9),
        "%.0f ns (%.0f s)" % (1e9 * seconds / (vertices * frames), seconds),
        "%d" % size_bytes,
        "%.3f" % (8.0 * size_bytes / (vertices * frames)),
        "%.3f" % evaluation["kg_percent"],
    ])
    loads.append("%s: encode %s→%s; play %s→%s; rounds %s" % (
        rows[-1][0], enc[1], enc[2], play[1], play[2],
        ", ".join("%s→%s / Draco %s→%s" % (t[1], t[2], d[1], d[2]) for t, d in zip(timelines, dracos))))
    qp_names = " / ".join("qp %d" % q for q in qps)
print()
print("| vertices | LTMC per frame after the first intermediate | Draco's library per frame (%s, -cl 7) | Draco qp %d ÷ LTMC | open to the first intermediate frame | ÷ Draco's qp %d frame | decoder peak, bytes per vertex | encoder peak, bytes per vertex·frame | encode per vertex·frame | file bytes | bpvf | KG %% |" % (qp_names, ref, ref))
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    print("| " + " | ".join(r) + " |")
print()
print("Load average (1/5/15 min) before→after each step:")
for l in loads:
    print("- " + l)
PY
}

main "$@"
