#!/usr/bin/env bash
# Speed and memory against a peer measured in the same run, for docs/speed.md: for each sequence,
# ROUNDS rounds of `ltmc-bench SEQ --clusters 32 --labels gop --draco-qp QPS --runs 5` (LTMC at the
# defaults, one encoder thread, beside Draco's library coding every frame on its own at -cl 7, each
# decode a median of 5 runs inside the process), of `ltmc-play FILE --loops 5` on the defaults'
# file, and of iterating an ltmc.Reader (Python) over it 5 times. Per round it takes the ratios
# LTMC / Draco and Python / ltmc-play; the table gives the medians over the rounds of the rates and
# of the ratios, with their range, and the load average before and after each round.
# On a shared machine compare the ratios, not the rates: both sides of a ratio ran in the same
# minute, under the same load.
#
# Usage: tests/bench/speed.sh [OUT_DIR]
# Environment (defaults in brackets):
#   BUILD      the build folder holding apps/ltmc-bench, ltmc-enc and ltmc-play [build]
#   SEQUENCES  names for ../shared/data/unpack [crane elephant-gallop]
#   ROUNDS     rounds per sequence [3]
#   QPS        Draco quantisations [7,10]
#   LTMC_UNPACK  the script that extracts the shared sequences [../shared/data/unpack]
#   PYTHON     a Python with NumPy [/usr/bin/python3]
#   REPORT_ONLY=1  only print the tables again from the rounds kept in OUT_DIR
# Timing runs take /tmp/ltmc-bench.lock (flock), so that benchmarks on a shared machine do not overlap.
set -euo pipefail

main() {
repo=$(cd "$(dirname "$0")/../.." && pwd)
build=${BUILD:-$repo/build}
out=${1:-$build/bench-speed}
sequences=${SEQUENCES:-crane elephant-gallop}
rounds=${ROUNDS:-3}
qps=${QPS:-7,10}
unpack=${LTMC_UNPACK:-$repo/../shared/data/unpack}
tools=$build/apps
for tool in ltmc-bench ltmc-enc ltmc-play; do
  [ -x "$tools/$tool" ] || { echo "speed.sh: $tools/$tool is missing (build first)" >&2; exit 1; }
done
command -v jq > /dev/null || { echo "speed.sh: jq is missing (bash .ci/install-deps)" >&2; exit 1; }
mkdir -p "$out"
load() { cut -d' ' -f1-3 /proc/loadavg; }

echo "# tests/bench/speed.sh, $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git -C "$repo" describe --always --dirty 2>/dev/null || echo unknown)"
echo "# $(nproc) cores, $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1), $(uname -sr); $rounds rounds per sequence"
for name in $sequences; do
  dir=$("$unpack" "$name")/$name
  [ "${REPORT_ONLY:-0}" = 1 ] || { "$tools/ltmc-enc" "$dir" -o "$out/$name.ltmc" -y > /dev/null; : > "$out/$name.rounds.tsv"; }
  for round in $(seq 1 "$rounds"); do
    [ "${REPORT_ONLY:-0}" = 1 ] && break
    before=$(load)
    flock /tmp/ltmc-bench.lock "$tools/ltmc-bench" "$dir" --clusters 32 --labels gop --draco-qp "$qps" --runs 5 \
      --json "$out/$name.$round.json" > "$out/$name.$round.txt"
    play=$(flock /tmp/ltmc-bench.lock "$tools/ltmc-play" "$out/$name.ltmc" --loops 5 2>&1 >/dev/null |
           sed -n 's/.* \([0-9.]*\) frames per second.*peak memory \([0-9.]*\) MiB.*/\1\t\2/p')
    python_rate=$(PYTHONPATH=$build/python flock /tmp/ltmc-bench.lock "${PYTHON:-/usr/bin/python3}" -c '
import sys, time, ltmc
with ltmc.open(sys.argv[1]) as reader:
    start, frames = time.perf_counter(), 0
    for loop in range(5):
        reader.seek(0)
        for frame in reader:
            frames += 1
    print("%.1f" % (frames / (time.perf_counter() - start)))' "$out/$name.ltmc")
    play="$play"$'\t'"$python_rate"
    after=$(load)
    # One line per round: LTMC decode, encode, peak MiB, bpvf; per qp: qp, Draco decode, encode, peak MiB, bpvf;
    # ltmc-play rate and MiB, Python's rate; the loads.
    jq -r --arg play "$play" --arg before "$before" --arg after "$after" '
      (.methods[] | select(.qp == null and .rate == "file")) as $l |
      [$l.decode_fps, $l.encode_fps, $l.decoder_peak_mib, $l.bpvf] +
      ([.methods[] | select(.qp != null)] | sort_by(.qp) | map(.qp, .decode_fps, .encode_fps, .decoder_peak_mib, .bpvf) ) +
      ($play | split("\t") | map(tonumber)) + [$before, $after] | @tsv' "$out/$name.$round.json" >> "$out/$name.rounds.tsv"
    echo "  $name round $round: $(tail -1 "$out/$name.rounds.tsv")" >&2
  done
  python3 - "$out/$name.rounds.tsv" "$name" <<'PY'
import statistics, sys
path, name = sys.argv[1:]
rows = [line.rstrip("\n").split("\t") for line in open(path) if line.strip()]
def med(values):
    return statistics.median(values), min(values), max(values)
def fmt(values, f="%.0f"):
    m, lo, hi = med(values)
    return (f + " (" + f + "–" + f + ")") % (m, lo, hi)
draco = (len(rows[0]) - 4 - 5) // 5
ltmc_dec = [float(r[0]) for r in rows]
ltmc_enc = [float(r[1]) for r in rows]
print("\n### %s\n" % name)
print("%d rounds; the load average (1, 5 and 15 minutes) before and after each: %s."
      % (len(rows), "; ".join("%s, then %s" % (r[-2].replace(" ", " / "), r[-1].replace(" ", " / ")) for r in rows)))
print()
print("| | LTMC (defaults) | " + " | ".join("Draco qp %s" % rows[0][4 + 5 * i] for i in range(draco)) + " |")
print("|---|---|" + "---|" * draco)
print("| bpvf | %.3f | " % float(rows[0][3]) + " | ".join("%.3f" % float(rows[0][4 + 5 * i + 4]) for i in range(draco)) + " |")
print("| decode, frames/s | %s | " % fmt(ltmc_dec) + " | ".join(fmt([float(r[4 + 5 * i + 1]) for r in rows]) for i in range(draco)) + " |")
print("| LTMC decode ÷ Draco decode | | " + " | ".join(fmt([float(r[0]) / float(r[4 + 5 * i + 1]) for r in rows], "%.2f×") for i in range(draco)) + " |")
print("| encode, frames/s (one thread) | %s | " % fmt(ltmc_enc, "%.1f") + " | ".join(fmt([float(r[4 + 5 * i + 2]) for r in rows]) for i in range(draco)) + " |")
print("| decoder peak memory, MiB | %s | " % fmt([float(r[2]) for r in rows], "%.1f") + " | ".join(fmt([float(r[4 + 5 * i + 3]) for r in rows], "%.1f") for i in range(draco)) + " |")
play = [float(r[4 + 5 * draco]) for r in rows]
mib = [float(r[4 + 5 * draco + 1]) for r in rows]
python = [float(r[4 + 5 * draco + 2]) for r in rows]
print()
print("ltmc-play --loops 5 (the C API in a process of its own): %s frames/s, peak memory %s MiB. Python, iterating "
      "an ltmc.Reader 5 times: %s frames/s, %s of ltmc-play's rate in the same round."
      % (fmt(play), fmt(mib, "%.1f"), fmt(python), fmt([p / q for p, q in zip(python, play)], "%.2f×")))
PY
done
}

main "$@"
