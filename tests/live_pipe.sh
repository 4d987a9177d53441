#!/usr/bin/env bash
# Live encoding end to end (issue 13): a producer | ltmc-enc - | ltmc-dec --stream - pipe plays
# with a bounded delay, and its file is the whole-file encode's but for the frame count.
# Usage: live_pipe.sh TOOLS_DIR SAMPLE_DIR PYTHON
set -euo pipefail
tools=$1 sample=$2 python=$3
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "live_pipe: $*" >&2; exit 1; }

"$python" "$here/live_producer.py" convert "$sample" "$work/frames.raw" --pc2 "$work/frames.pc2"
vertices=$(grep -c '^v ' "$sample/1.obj")
frame_bytes=$((vertices * 12))
frames=$(($(stat -c %s "$work/frames.raw") / frame_bytes))
n=8  # --max-delay: the producer holds frame 2n back until a decoded frame has come out

# 1. The pipe. If ltmc-enc needed more than n frames of look-ahead, nothing would come out while
# the producer waits before frame 2n, and the producer fails after its timeout.
"$python" "$here/live_producer.py" feed "$work/frames.raw" --vertices "$vertices" --watch "$work/out.raw" \
    --hold-at $((2 * n)) --timeout 120 --report "$work/delay.txt" |
  "$tools/ltmc-enc" - --rest "$sample/1.obj" --max-delay $n --threads 2 -o - 2> "$work/enc.log" |
  tee "$work/live.ltmc" | "$tools/ltmc-dec" --stream - > "$work/out.raw" ||
  fail "the pipe failed: $(cat "$work/enc.log")"
cat "$work/delay.txt"
[ "$(stat -c %s "$work/out.raw")" -eq $((frames * frame_bytes)) ] || fail "not every frame came out of the pipe"
written=$(sed -n 's/^frames_written_at_first_output //p' "$work/delay.txt")
[ "$written" != none ] && [ "$written" -le $((2 * n)) ] ||
  fail "the first frame came out after $written frames were written, not before frame $((2 * n))"

# 2. The stream kept by tee is an open-ended file that decodes to what the pipe played, and it
# holds what the whole-file encoder writes from the same floats with GOPs of n frames.
"$tools/ltmc-info" "$work/live.ltmc" | grep -q "open-ended" || fail "ltmc-info does not call the stream open-ended"
"$tools/ltmc-dec" --stream "$work/live.ltmc" | cmp -s - "$work/out.raw" || fail "the kept stream decodes differently"
"$tools/ltmc-enc" "$work/frames.pc2" --rest "$sample/1.obj" --gop $n -o "$work/whole.ltmc" > /dev/null
"$tools/ltmc-dec" --stream "$work/whole.ltmc" | cmp -s - "$work/out.raw" ||
  fail "the live file decodes differently from the whole-file encode"
[ "$(stat -c %s "$work/whole.ltmc")" -eq "$(stat -c %s "$work/live.ltmc")" ] || fail "the live file's size differs"

# 3. A producer that stops inside a frame: the file ends properly after the last whole frame, and
# ltmc-enc fails with one line that says so.
status=0
head -c $((5 * frame_bytes + 100)) "$work/frames.raw" |
  "$tools/ltmc-enc" - --rest "$sample/1.obj" -o "$work/cut.ltmc" 2> "$work/cut.log" > /dev/null || status=$?
[ "$status" -ne 0 ] || fail "a cut-short input did not fail"
[ "$(wc -l < "$work/cut.log")" -eq 1 ] && grep -q "into frame 5" "$work/cut.log" || fail "cut input: $(cat "$work/cut.log")"
[ "$("$tools/ltmc-dec" --stream "$work/cut.ltmc" | wc -c)" -eq $((5 * frame_bytes)) ] ||
  fail "the cut-short file does not hold its 5 whole frames"

# 4. Bad uses: one line, non-zero, no file.
for args in "-o $work/x.ltmc" "--rest $sample/1.obj -o $work/x.ltmc --frames 0:3" \
            "--rest $work/missing.obj -o $work/x.ltmc"; do
  status=0
  # shellcheck disable=SC2086  # a list of arguments
  "$tools/ltmc-enc" - $args < "$work/frames.raw" > /dev/null 2> "$work/bad.log" || status=$?
  [ "$status" -ne 0 ] && [ "$(wc -l < "$work/bad.log")" -eq 1 ] && [ ! -e "$work/x.ltmc" ] ||
    fail "ltmc-enc - $args: status $status, $(cat "$work/bad.log")"
done
status=0
"$tools/ltmc-enc" - --rest "$sample/1.obj" -o "$work/x.ltmc" < /dev/null 2> "$work/bad.log" || status=$?
[ "$status" -ne 0 ] && [ ! -e "$work/x.ltmc" ] || fail "an empty input made a file"
echo "live_pipe: ok"
