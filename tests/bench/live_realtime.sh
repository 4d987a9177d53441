#!/usr/bin/env bash
# Live encoding that keeps up (issue 24), on crane: a producer paced at FPS | ltmc-enc -
# --target kg=0.5 --max-delay 60 --threads 2 [--realtime FPS] | tee live.ltmc | ltmc-dec --stream -,
# RUNS times with --realtime and RUNS times without, one after the other, then the whole-file
# `ltmc-enc crane --target kg=0.5` to compare with. For each run: the input and output rates, the
# largest delay from a frame going in (when the capture made it) to its decoded frame coming out,
# the delay at a few frames (the input rate is the rate the encoder read them at, at most FPS), bpvf and KG (ltmc-eval), and ltmc-enc's realtime line.
# Not run by ctest (it needs crane); tests/live_realtime.sh is the CI test on the sample.
#
# Usage: tests/bench/live_realtime.sh [OUT_DIR]
# Environment (defaults in brackets):
#   BUILD      the build folder holding apps/ltmc-enc, ltmc-dec and ltmc-eval [build]
#   SEQUENCE   a name for ../shared/data/unpack [crane]
#   FPS        the capture's rate [30]
#   MAX_DELAY  ltmc-enc --max-delay [60]
#   PASSES     the sequence forwards, backwards, ... (live_producer.py convert --passes) [1]
#   RUNS       runs of each kind [3]
#   LTMC_UNPACK  the script that extracts the shared sequences [../shared/data/unpack]
# Timing runs take /tmp/ltmc-bench.lock (flock), so that benchmarks on a shared machine do not overlap.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${BUILD:-$root/build}
out=${1:-$build/bench-live-realtime}
sequence=${SEQUENCE:-crane} fps=${FPS:-30} max_delay=${MAX_DELAY:-60} passes=${PASSES:-1} runs=${RUNS:-3}
unpack=${LTMC_UNPACK:-$root/../shared/data/unpack}
tools=$build/apps
mkdir -p "$out"
folder=$("$unpack" "$sequence")/$sequence
rest=$(find "$folder" -maxdepth 1 -name '*.obj' | sort -V | head -1)
vertices=$(grep -c '^v ' "$rest")
raw=$out/$sequence-x$passes.raw pc2=$out/$sequence-x$passes.pc2
[ -s "$pc2" ] || python3 "$root/tests/live_producer.py" convert "$folder" "$raw" --pc2 "$pc2" --passes "$passes"
frames=$(($(stat -c %s "$raw") / (vertices * 12)))

measure() {  # NAME [ltmc-enc options]: one paced run into OUT/NAME.*
  local name=$1
  shift
  rm -f "$out/$name.out.raw"
  flock /tmp/ltmc-bench.lock bash -c '
    python3 "$1" feed "$2" --vertices "$3" --watch "$4.out.raw" --fps "$5" --timeout 600 --report "$4.delay.txt" |
      "$6/ltmc-enc" - --rest "$7" --target kg=0.5 --max-delay "$8" --threads 2 "${@:9}" -o - 2> "$4.enc.log" |
      tee "$4.ltmc" | "$6/ltmc-dec" --stream - > "$4.out.raw"' _ \
    "$root/tests/live_producer.py" "$raw" "$vertices" "$out/$name" "$fps" "$tools" "$rest" "$max_delay" "$@"
  local kg bpvf
  kg=$("$tools/ltmc-eval" "$pc2" "$out/$name.ltmc" --rest "$rest" | awk '/^KG error/ { print $3 }')
  bpvf=$(awk -v b="$(stat -c %s "$out/$name.ltmc")" -v v="$vertices" -v f="$frames" 'BEGIN { printf "%.3f", 8 * b / (v * f) }')
  awk -v name="$name" -v kg="$kg" -v bpvf="$bpvf" -v n="$frames" '
    /^frame / { k = $2; d = $4 - $3; delay[k] = d; if (d > worst) worst = d; if ($5 > last_in) last_in = $5
                if ($4 > last_out) last_out = $4; if (k == 0) first_out = $4; seen++ }
    END {
      samples = ""
      for (k = 0; k < n; k += int(n / 8)) samples = samples sprintf(" %d:%.2f", k, delay[k])
      samples = samples sprintf(" %d:%.2f", n - 1, delay[n - 1])
      printf "%-14s frames %d/%d  in %.2f fps  out %.2f fps  largest delay %.2f s  bpvf %s  KG %s %%\n",
             name, seen, n, (n - 1) / last_in, (seen - 1) / (last_out - first_out), worst, bpvf, kg
      printf "%-14s delay at frame (s):%s\n", name, samples
    }' "$out/$name.delay.txt" | tee -a "$out/summary.txt"
  grep -h 'realtime' "$out/$name.enc.log" | sed "s/^/$name  /" | tee -a "$out/summary.txt" || true
}

: > "$out/summary.txt"
echo "$sequence x$passes: $frames frames of $vertices vertices at $fps fps, --max-delay $max_delay, 2 threads" |
  tee -a "$out/summary.txt"
for i in $(seq 1 "$runs"); do
  measure "realtime-$i" --realtime "$fps"
  measure "whole-search-$i"
done
start=$(date +%s.%N)
flock /tmp/ltmc-bench.lock "$tools/ltmc-enc" "$pc2" --rest "$rest" --target kg=0.5 --threads 2 -o "$out/whole-file.ltmc" \
  -y > /dev/null
seconds=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.1f", e - s }')
kg=$("$tools/ltmc-eval" "$pc2" "$out/whole-file.ltmc" --rest "$rest" | awk '/^KG error/ { print $3 }')
awk -v b="$(stat -c %s "$out/whole-file.ltmc")" -v v="$vertices" -v f="$frames" -v kg="$kg" -v s="$seconds" \
  'BEGIN { printf "whole-file     ltmc-enc %s.pc2 --target kg=0.5: bpvf %.3f  KG %s %%  (%s s)\n", "'"$sequence"'", 8 * b / (v * f), kg, s }' |
  tee -a "$out/summary.txt"
