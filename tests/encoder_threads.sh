#!/usr/bin/env bash
# The encoder's threads (issue 24): ltmc-enc gives the same bytes on any number of threads, whether
# they code several GOPs at once (three GOPs) or share out the work inside one GOP (20 frames as
# one GOP, at the defaults and with a target, whose search codes its candidates at once). Small
# enough to run under ThreadSanitizer (.ci/tsan), which fails it on a race.
# Usage: encoder_threads.sh TOOLS_DIR SAMPLE_DIR
set -u
tools=$1
sample=$2
source "$(dirname "$0")/contract_checks.sh"
encode() {  # NAME THREADS OPTIONS...
  local name=$1 threads=$2
  shift 2
  "$tools/ltmc-enc" "$sample" -o "$work/$name-t$threads.ltmc" "$@" --threads "$threads" >/dev/null \
    2>"$work/$name-err$threads" ||
    { echo "FAIL ltmc-enc $* --threads $threads: $(head -3 "$work/$name-err$threads")"; exit 1; }
}
same_bytes() {  # NAME THREADS...: each file as the first one's, and nothing on stderr
  local name=$1 first=$2
  shift 2
  for threads in "$@"; do cmp -s "$work/$name-t$first.ltmc" "$work/$name-t$threads.ltmc" || return 1; done
  for threads in "$first" "$@"; do [ ! -s "$work/$name-err$threads" ] || return 1; done
}
for threads in 1 3; do encode gops "$threads" --frames 0:11 --gop 4 --clusters 8 --modes 4; done
check "--threads 1 and --threads 3 give the same bytes (three GOPs), and nothing on stderr (no race report)" \
  same_bytes gops 1 3
for threads in 1 2 3; do
  encode one-gop "$threads" --frames 0:19
  report=()
  [ "$threads" = 1 ] && report=(--report "$work/one-gop-target.json")
  encode one-gop-target "$threads" --frames 0:19 --target kg=0.5 "${report[@]}"
done
check "--threads 1, 2 and 3 give the same bytes (one GOP, the defaults), and nothing on stderr" \
  same_bytes one-gop 1 2 3
check "--threads 1, 2 and 3 give the same bytes (one GOP, --target kg=0.5), and nothing on stderr" \
  same_bytes one-gop-target 1 2 3
check "  ... which is one GOP" bash -c "[ \$(grep -o '\"first_frame\"' '$work/one-gop-target.json' | wc -l) -eq 1 ]"
finish encoder_threads
