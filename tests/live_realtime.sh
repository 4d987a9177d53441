#!/usr/bin/env bash
# Live encoding that keeps up (issue 24): a producer paced at FPS | ltmc-enc - --target kg=0.5
# --realtime FPS | ltmc-dec --stream - plays every frame, with a delay that does not grow over the
# run, and the result meets the target within 10 %.
# Usage: live_realtime.sh TOOLS_DIR FRAMES_DIR PYTHON [FPS]
# FPS defaults to twice the rate at which this build codes the first pass with the whole search,
# so that the whole search could not keep up on this machine (however fast it and the build are)
# and the encoder has to search less. CI has only the sample; tests/bench/live_realtime.sh runs
# crane at 30 fps.
set -euo pipefail
tools=$1 folder=$2 python=$3 fps=${4:-}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "live_realtime: $*" >&2; exit 1; }

rest=$(find "$folder" -maxdepth 1 -name '*.obj' | sort -V | head -1)
passes=6      # the sample's 40 frames forwards, backwards, ...: 240 frames, no cut between passes
max_delay=8   # a GOP every 8 frames: 30 GOPs, for the effort to move
target=0.5
"$python" "$here/live_producer.py" convert "$folder" "$work/one.raw"
"$python" "$here/live_producer.py" convert "$folder" "$work/frames.raw" --pc2 "$work/frames.pc2" --passes $passes
vertices=$(grep -c '^v ' "$rest")
frame_bytes=$((vertices * 12))
frames=$(($(stat -c %s "$work/frames.raw") / frame_bytes))

if [ -z "$fps" ]; then
  start=$(date +%s.%N)
  "$tools/ltmc-enc" - --rest "$rest" --target kg=$target --max-delay $max_delay --threads 2 -o "$work/calibration.ltmc" \
    < "$work/one.raw" > /dev/null
  fps=$(awk -v s="$start" -v e="$(date +%s.%N)" -v n=$(($(stat -c %s "$work/one.raw") / frame_bytes)) \
        'BEGIN { printf "%.2f", 2 * n / (e - s) }')
fi
echo "live_realtime: $frames frames at $fps fps, --max-delay $max_delay"

"$python" "$here/live_producer.py" feed "$work/frames.raw" --vertices "$vertices" --watch "$work/out.raw" \
    --fps "$fps" --timeout 300 --report "$work/delay.txt" |
  "$tools/ltmc-enc" - --rest "$rest" --target kg=$target --realtime "$fps" --max-delay $max_delay --threads 2 \
    -o - 2> "$work/enc.log" |
  tee "$work/live.ltmc" | "$tools/ltmc-dec" --stream - > "$work/out.raw" ||
  fail "the pipe failed: $(cat "$work/enc.log")"
grep -v '^frame ' "$work/delay.txt"
grep 'realtime' "$work/enc.log" || fail "ltmc-enc's summary has no realtime line: $(cat "$work/enc.log")"

# 1. Every frame came out.
[ "$(stat -c %s "$work/out.raw")" -eq $((frames * frame_bytes)) ] || fail "not every frame came out of the pipe"

# 2. The delay does not grow: the largest in the last third of the run is at most the first
# third's (which holds the start, before any effort was measured) plus one GOP's frames' time and
# half a second. An encoder that fell behind adds a growing backlog instead: at half the rate it
# needs, (1/2)(2/3) of the run's time, 2.6 s here, between the thirds.
awk -v n="$frames" -v fps="$fps" -v d=$max_delay '
  /^frame / { delay = $4 - $3; third = int(3 * $2 / n); if (delay > worst[third]) worst[third] = delay }
  END {
    allowed = worst[0] + d / fps + 0.5
    printf "live_realtime: largest delay by third of the run %.3f %.3f %.3f s (last allowed %.3f)\n",
           worst[0], worst[1], worst[2], allowed
    exit !(worst[2] <= allowed)
  }' "$work/delay.txt" || fail "the delay grew over the run: the encoder did not keep up"

# 3. The file meets the target within 10 %, measured on what the decoder gives.
kg=$("$tools/ltmc-eval" "$work/frames.pc2" "$work/live.ltmc" --rest "$rest" | awk '/^KG error/ { print $3 }')
echo "live_realtime: KG $kg % for a target of $target %"
awk -v kg="$kg" -v t=$target 'BEGIN { exit !(kg != "" && kg <= 1.1 * t) }' || fail "KG $kg % is over the target's 10 %"

# 4. Bad uses: one line, non-zero, no file.
for args in "$work/frames.pc2 --rest $rest --realtime 30 -o $work/x.ltmc" \
            "- --rest $rest --realtime 0 -o $work/x.ltmc" "- --rest $rest --realtime -5 -o $work/x.ltmc"; do
  status=0
  # shellcheck disable=SC2086  # a list of arguments
  "$tools/ltmc-enc" $args < "$work/one.raw" > /dev/null 2> "$work/bad.log" || status=$?
  [ "$status" -ne 0 ] && [ "$(wc -l < "$work/bad.log")" -eq 1 ] && [ ! -e "$work/x.ltmc" ] ||
    fail "ltmc-enc $args: status $status, $(cat "$work/bad.log")"
done
echo "live_realtime: ok"
