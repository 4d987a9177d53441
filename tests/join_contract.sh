#!/usr/bin/env bash
# Pieces and joins (issue 5): ltmc-enc --frames A:B, ltmc-cat, and ltmc-eval --heatmap, end to end.
# The joined file must decode to exactly the bytes of its pieces decoded one after another.
# Usage: join_contract.sh TOOLS_DIR SAMPLE_DIR
set -u
tools=$1
sample=$2
source "$(dirname "$0")/contract_checks.sh"
fast=(--gop 8 --clusters 8)

# The bundled sample's 40 frames as two pieces, 0-24 and 25-39 (frame t is the file t+1.obj). The
# first piece's last GOP (frame 24 alone) joins the one before: key frames 0 8 16 | 25 33.
check "encode frames 0-24 as a piece" "$tools/ltmc-enc" "$sample" -o "$work/a.ltmc" --frames 0:24 "${fast[@]}"
check "encode frames 25-39 as a piece" "$tools/ltmc-enc" "$sample" -o "$work/b.ltmc" --frames 25:39 "${fast[@]}"
check "  ... of 15 frames" bash -c "'$tools/ltmc-info' '$work/b.ltmc' | grep -q 'key frames at: 0 8$'"
check "join them" "$tools/ltmc-cat" "$work/a.ltmc" "$work/b.ltmc" -o "$work/all.ltmc"
check "  ... into 40 frames, a key frame where the second piece starts" \
  bash -c "'$tools/ltmc-info' '$work/all.ltmc' | grep -q 'key frames at: 0 8 16 25 33$'"
"$tools/ltmc-dec" --stream "$work/a.ltmc" > "$work/pieces.raw"
"$tools/ltmc-dec" --stream "$work/b.ltmc" >> "$work/pieces.raw"
check "the joined file decodes to the pieces' bytes, one after another" \
  bash -c "'$tools/ltmc-dec' --stream '$work/all.ltmc' | cmp -s - '$work/pieces.raw'"
check "  ... also when fed through stdin" bash -c "'$tools/ltmc-dec' --stream - < '$work/all.ltmc' | cmp -s - '$work/pieces.raw'"
check "joining the joined file with nothing else changes nothing" \
  bash -c "'$tools/ltmc-cat' '$work/all.ltmc' -o '$work/again.ltmc' >/dev/null && cmp -s '$work/all.ltmc' '$work/again.ltmc'"
check "--count-frames prints the input's frame count, what --frames counts in" \
  bash -c "[ \"\$('$tools/ltmc-enc' '$sample' --count-frames)\" = 40 ]"
check "  ... and writes nothing, so it takes no -o" \
  bash -c "! '$tools/ltmc-enc' '$sample' --count-frames -o '$work/c.ltmc' 2>/dev/null >/dev/null && [ ! -e '$work/c.ltmc' ]"
check "without -o (or --count-frames) ltmc-enc refuses in one line" \
  bash -c "! '$tools/ltmc-enc' '$sample' 2>'$work/err' >/dev/null && [ \$(wc -l < '$work/err') -eq 1 ] && grep -q 'give -o' '$work/err'"

mkdir "$work/ten"
for i in $(seq 1 10); do cp "$sample/$i.obj" "$work/ten/"; done
check "--frames over the whole input gives the file without it" \
  bash -c "'$tools/ltmc-enc' '$work/ten' -o '$work/w1.ltmc' ${fast[*]} >/dev/null && '$tools/ltmc-enc' '$work/ten' -o '$work/w2.ltmc' --frames 0:9 ${fast[*]} >/dev/null && cmp -s '$work/w1.ltmc' '$work/w2.ltmc'"
for range in 5:3 0:10 7 a:b -1:2 "" 1:99999999999; do
  check "--frames '$range' is refused in one line, writing nothing" \
    bash -c "! '$tools/ltmc-enc' '$work/ten' -o '$work/r.ltmc' --frames '$range' 2>'$work/err' >/dev/null && [ \$(wc -l < '$work/err') -eq 1 ] && [ ! -e '$work/r.ltmc' ]"
done

# Bad input for ltmc-cat: each refusal is one line naming the file, and leaves no output.
refused() {  # refused PATTERN FILES...: ltmc-cat must fail with PATTERN in its one-line message
  local pattern=$1
  shift
  ! "$tools/ltmc-cat" "$@" -o "$work/x.ltmc" 2>"$work/err" >/dev/null && one_line "$work/err" &&
    grep -q -- "$pattern" "$work/err" && [ ! -e "$work/x.ltmc" ]
}
mkdir "$work/own"
for i in 26 27 28; do cp "$sample/$i.obj" "$work/own/"; done
"$tools/ltmc-enc" "$work/own" -o "$work/own.ltmc" "${fast[@]}" >/dev/null
# A piece of its own anchor step, or of another mesh, starts a segment (format 1.8).
joined_as_pieces() {  # joined_as_pieces A B: ltmc-cat A B decodes to A's frames then B's, in 2 segments
  "$tools/ltmc-cat" "$1" "$2" -o "$work/seg.ltmc" >/dev/null && "$tools/ltmc-info" "$work/seg.ltmc" | grep -q '2 segments' &&
    cmp -s <("$tools/ltmc-dec" --stream --segments "$work/seg.ltmc") \
      <("$tools/ltmc-dec" --stream "$1"; "$tools/ltmc-dec" --stream "$2") && rm "$work/seg.ltmc"
}
check "a piece encoded without --frames starts a segment (its own anchor step)" joined_as_pieces "$work/a.ltmc" "$work/own.ltmc"
mkdir "$work/other"
for i in 26 27 28; do
  awk '/^f/ && !done {print "f " $2 " " $4 " " $3; done=1; next} {print}' "$sample/$i.obj" > "$work/other/$i.obj"
done
"$tools/ltmc-enc" "$work/other" -o "$work/other.ltmc" "${fast[@]}" >/dev/null
check "a file of another mesh starts a segment" joined_as_pieces "$work/a.ltmc" "$work/other.ltmc"
head -c $(($(stat -c %s "$work/b.ltmc") / 2)) "$work/b.ltmc" > "$work/cut.ltmc"
check "a cut file is refused" refused "cut.ltmc: " "$work/a.ltmc" "$work/cut.ltmc"
printf 'not an ltmc file' > "$work/junk.ltmc"
check "a file that is not .ltmc is refused" refused "junk.ltmc: .*magic" "$work/a.ltmc" "$work/junk.ltmc"
check "a missing file is refused" refused "nowhere.ltmc" "$work/a.ltmc" "$work/nowhere.ltmc"
cp "$work/all.ltmc" "$work/all.copy"
check "an existing output is kept without -y" \
  bash -c "! '$tools/ltmc-cat' '$work/b.ltmc' -o '$work/all.ltmc' 2>'$work/err' >/dev/null && cmp -s '$work/all.ltmc' '$work/all.copy' && grep -q -- '-y' '$work/err'"
check "  ... with a one-line message" one_line "$work/err"
check "-y replaces it" bash -c "'$tools/ltmc-cat' '$work/b.ltmc' -o '$work/all.ltmc' -y >/dev/null && cmp -s '$work/all.ltmc' '$work/b.ltmc'"

# ltmc-eval --heatmap: one frame as a coloured PLY.
check "--heatmap writes a coloured PLY of the worst frame" \
  bash -c "'$tools/ltmc-eval' '$work/ten' '$work/w1.ltmc' --heatmap '$work/h.ply' > '$work/out' && grep -q '^heatmap .*: frame [0-9]' '$work/out' && head -c 300 '$work/h.ply' | grep -q 'property uchar red'"
check "--heatmap-frame picks the frame" \
  bash -c "'$tools/ltmc-eval' '$work/ten' '$work/w1.ltmc' --heatmap '$work/h3.ply' --heatmap-frame 3 | grep -q 'frame 3,'"
check "  ... and --json stays one JSON object" \
  bash -c "'$tools/ltmc-eval' '$work/ten' '$work/w1.ltmc' --heatmap '$work/h.ply' --json | python3 -c 'import json,sys; json.load(sys.stdin)'"
check "--heatmap-frame past the end is refused in one line" \
  bash -c "! '$tools/ltmc-eval' '$work/ten' '$work/w1.ltmc' --heatmap '$work/h9.ply' --heatmap-frame 10 2>'$work/err' >/dev/null && [ \$(wc -l < '$work/err') -eq 1 ] && [ ! -e '$work/h9.ply' ]"

finish join
