#!/usr/bin/env bash
# The encoder's threads (issue 24): ltmc-enc on 1 and on 3 threads gives the same bytes, whole-file
# and live. Small enough to run under ThreadSanitizer (.ci/tsan), which fails it on a race.
# Usage: encoder_threads.sh TOOLS_DIR SAMPLE_DIR
set -u
tools=$1
sample=$2
source "$(dirname "$0")/contract_checks.sh"
fast=(--frames 0:11 --gop 4 --clusters 8 --modes 4)
for threads in 1 3; do
  "$tools/ltmc-enc" "$sample" -o "$work/t$threads.ltmc" "${fast[@]}" --threads "$threads" >/dev/null 2>"$work/err$threads" ||
    { echo "FAIL ltmc-enc --threads $threads: $(head -3 "$work/err$threads")"; exit 1; }
done
check "--threads 1 and --threads 3 give the same bytes (three GOPs)" cmp -s "$work/t1.ltmc" "$work/t3.ltmc"
check "  ... and nothing on stderr (no race report)" bash -c "[ ! -s '$work/err1' ] && [ ! -s '$work/err3' ]"
finish encoder_threads
