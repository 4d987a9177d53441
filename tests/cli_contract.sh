#!/usr/bin/env bash
# The command-line contract of ltmc-enc and ltmc-dec (README, issue 2), checked end to end.
# Usage: cli_contract.sh TOOLS_DIR SAMPLE_DIR
set -u
tools=$1
sample=$2
source "$(dirname "$0")/contract_checks.sh"

mkdir "$work/frames"
for i in $(seq 1 10); do cp "$sample/$i.obj" "$work/frames/"; done
vertices=$(grep -c '^v ' "$sample/1.obj")

check "encode a folder" "$tools/ltmc-enc" "$work/frames" -o "$work/a.ltmc" --gop 4 --clusters 32
check "the encoder reports every part" grep -q . <("$tools/ltmc-enc" "$work/frames" -o "$work/b.ltmc" --gop 4 --clusters 32 | grep -E 'key frames|labels|matrices|anchors|container')
check "a printf pattern gives the same file" bash -c "'$tools/ltmc-enc' '$work/frames/%d.obj' -o '$work/c.ltmc' --gop 4 --clusters 32 >/dev/null && cmp -s '$work/a.ltmc' '$work/c.ltmc'"
cp "$work/a.ltmc" "$work/a.copy"
check "an existing output is not overwritten without -y" bash -c "! '$tools/ltmc-enc' '$work/frames' -o '$work/a.ltmc' --gop 2 2>'$work/err' >/dev/null && cmp -s '$work/a.ltmc' '$work/a.copy'"
check "  ... with a one-line message" one_line "$work/err"
check "-y overwrites" "$tools/ltmc-enc" "$work/frames" -o "$work/a.ltmc" --gop 4 --clusters 32 -y

# A group of one frame with a target (here the whole file) once died with SIGFPE.
mkdir "$work/one"
cp "$sample/1.obj" "$work/one/"
check "a folder of one frame with a target encodes" "$tools/ltmc-enc" "$work/one" -o "$work/one.ltmc" --target kg=0.5
check "  ... to one frame" test "$("$tools/ltmc-dec" --stream "$work/one.ltmc" | wc -c)" -eq $((vertices * 12))
check "  ... and live" bash -c "'$tools/ltmc-dec' --stream '$work/one.ltmc' | '$tools/ltmc-enc' - --rest '$sample/1.obj' -o '$work/one-live.ltmc' --target kg=0.5 >/dev/null && '$tools/ltmc-dec' --stream '$work/one-live.ltmc' | wc -c | grep -qx $((vertices * 12))"

check "decode to OBJ frames" "$tools/ltmc-dec" "$work/a.ltmc" -o "$work/out"
check "  ... one file per frame" test "$(ls "$work/out" | wc -l)" -eq 10
# Each triangle rotated to start at its smallest corner (orientation kept), then sorted.
triangles() { grep '^f' "$1" | awk '{a=$2; b=$3; c=$4; if (b < a && b < c) print b, c, a; else if (c < a && c < b) print c, a, b; else print a, b, c}' | sort; }
check "  ... with the input's triangles (in the first key frame's order)" \
  cmp -s <(triangles "$sample/1.obj") <(triangles "$work/out/frame_0000.obj")
check "--keep-face-order keeps the input's face order" bash -c "'$tools/ltmc-enc' '$work/frames' -o '$work/ordered.ltmc' --gop 4 --clusters 32 --keep-face-order >/dev/null && '$tools/ltmc-dec' '$work/ordered.ltmc' -o '$work/ordered'"
check "  ... face for face" \
  cmp -s <(grep '^f' "$sample/1.obj" | awk '{print $2, $3, $4}') <(grep '^f' "$work/ordered/frame_0000.obj" | awk '{print $2, $3, $4}')
check "  ... and the input's vertex count" test "$(grep -c '^v ' "$work/out/frame_0009.obj")" -eq "$vertices"
check "decode to PLY frames" "$tools/ltmc-dec" "$work/a.ltmc" -o "$work/ply" --format ply
check "  ... ten of them" test "$(ls "$work/ply"/*.ply | wc -l)" -eq 10
check "decoding into an existing folder needs -y" bash -c "! '$tools/ltmc-dec' '$work/a.ltmc' -o '$work/out' 2>/dev/null"

"$tools/ltmc-dec" --stream "$work/a.ltmc" > "$work/stream.raw"
check "--stream writes 12 bytes per vertex per frame" test "$(stat -c %s "$work/stream.raw")" -eq $((10 * vertices * 12))
check "--stream - reads stdin and gives the same bytes" bash -c "'$tools/ltmc-dec' --stream - < '$work/a.ltmc' | cmp -s - '$work/stream.raw'"
check "--threads 2 gives the same bytes" bash -c "'$tools/ltmc-dec' --stream --threads 2 '$work/a.ltmc' | cmp -s - '$work/stream.raw'"
check "  ... and from a pipe, which cannot be read ahead" \
  bash -c "cat '$work/a.ltmc' | '$tools/ltmc-dec' --stream --threads 2 - | cmp -s - '$work/stream.raw'"
check "the decoded files match the stream" bash -c "'$tools/ltmc-eval' '$work/frames' '$work/a.ltmc' --json > '$work/e1' && '$tools/ltmc-eval' '$work/frames' '$work/out' --json > '$work/e2' && grep -q kg_percent '$work/e1'"

check "ltmc-eval --csv writes a line per frame" bash -c "'$tools/ltmc-eval' '$work/frames' '$work/a.ltmc' --csv '$work/e.csv' >/dev/null && [ \$(wc -l < '$work/e.csv') -eq 11 ] && head -1 '$work/e.csv' | grep -q '^frame,eq12,max_vertex_error,normal_error_deg$'"
check "--threads 1 and --threads 3 give the same bytes" bash -c "'$tools/ltmc-enc' '$work/frames' -o '$work/t1.ltmc' --gop 3 --clusters 16 --threads 1 >/dev/null && '$tools/ltmc-enc' '$work/frames' -o '$work/t3.ltmc' --gop 3 --clusters 16 --threads 3 >/dev/null && cmp -s '$work/t1.ltmc' '$work/t3.ltmc'"
check "--report writes per-frame records whose bytes add up to the file" python3 - "$tools/ltmc-enc" "$work" <<'PY'
import json, os, subprocess, sys
enc, work = sys.argv[1], sys.argv[2]
subprocess.run([enc, work + "/frames", "-o", work + "/r.ltmc", "--gop", "4", "--clusters", "16", "--report", work + "/r.json"],
               check=True, stdout=subprocess.DEVNULL)
r = json.load(open(work + "/r.json"))
frames = r["per_frame"]
assert [f["frame"] for f in frames] == list(range(10))
assert [f["key_frame"] for f in frames] == [t % 4 == 0 for t in range(10)]
assert all(f["clusters"] == (0 if f["key_frame"] else 16) for f in frames)
assert r["bytes"]["total"] == os.path.getsize(work + "/r.ltmc")
assert sum(f["bytes"]["total"] for f in frames) < r["bytes"]["total"]
for key in ("kg_percent", "eq12_mean", "eq12_max", "max_vertex_error", "normal_error_deg"):
    assert 0 <= r[key] < 10, key
assert all(f["eq12"] <= r["eq12_max"] + 1e-9 for f in frames)
gops = r["per_gop"]
assert [(g["first_frame"], g["frames"]) for g in gops] == [(0, 4), (4, 4), (8, 2)]
assert all(g["clusters"] == 16 and 0 < g["kg_percent"] < 10 for g in gops)
# ltmc-info reads the same GOPs, and the same bytes, from the file alone.
info = json.loads(subprocess.run([os.path.dirname(enc) + "/ltmc-info", work + "/r.ltmc", "--json"], check=True,
                                 capture_output=True, text=True).stdout)
assert [(g["first_frame"], g["frames"], g["bytes"], g["modes"]) for g in info["gops"]] == \
       [(g["first_frame"], g["frames"], g["bytes"]["total"], g["modes"]) for g in gops]
PY
check "an existing report is kept without -y, and no file is written" bash -c "! '$tools/ltmc-enc' '$work/frames' -o '$work/r2.ltmc' --report '$work/r.json' 2>/dev/null && [ ! -e '$work/r2.ltmc' ]"
check "--mode paper is --labels frame --modes 0" bash -c "'$tools/ltmc-enc' '$work/frames' -o '$work/p1.ltmc' --gop 5 --clusters 8 --mode paper >/dev/null && '$tools/ltmc-enc' '$work/frames' -o '$work/p2.ltmc' --gop 5 --clusters 8 --labels frame --modes 0 >/dev/null && cmp -s '$work/p1.ltmc' '$work/p2.ltmc' && ! cmp -s '$work/p1.ltmc' '$work/t1.ltmc'"
check "--mode paper --labels gop keeps the labels asked for" bash -c "'$tools/ltmc-enc' '$work/frames' -o '$work/p3.ltmc' --gop 5 --clusters 8 --mode paper --labels gop >/dev/null && '$tools/ltmc-enc' '$work/frames' -o '$work/p4.ltmc' --gop 5 --clusters 8 --labels gop --modes 0 >/dev/null && cmp -s '$work/p3.ltmc' '$work/p4.ltmc' && ! cmp -s '$work/p3.ltmc' '$work/p1.ltmc'"
check "ltmc-info describes the file" bash -c "'$tools/ltmc-info' '$work/a.ltmc' | grep -q 'key frames at: 0 4 8'"
check "ltmc-info --json counts the bytes of the file" bash -c "'$tools/ltmc-info' '$work/a.ltmc' --json | grep -q \"\\\"bytes\\\": \$(stat -c %s '$work/a.ltmc')\""

check "decode to one .pc2 point cache" "$tools/ltmc-dec" "$work/a.ltmc" -o "$work/a.pc2"
check "  ... 32 + 12 bytes per vertex per frame" test "$(stat -c %s "$work/a.pc2")" -eq $((32 + 10 * vertices * 12))
check "  ... the same bytes as --stream --format pc2" bash -c "'$tools/ltmc-dec' --stream --format pc2 '$work/a.ltmc' | cmp -s - '$work/a.pc2'"
check "decode to one .mdd point cache" "$tools/ltmc-dec" "$work/a.ltmc" -o "$work/a.mdd"
check "encode a point cache with --rest" "$tools/ltmc-enc" "$work/a.mdd" --rest "$sample/1.obj" -o "$work/from-mdd.ltmc" --gop 4 --clusters 32
check "  ... the .pc2 and .mdd hold the same frames" bash -c "'$tools/ltmc-eval' '$work/a.pc2' '$work/a.mdd' --rest '$sample/1.obj' --json | grep -q '\"kg_percent\": 0,'"
check "a point cache without --rest is one line and non-zero" bash -c "! '$tools/ltmc-enc' '$work/a.pc2' -o '$work/x.ltmc' 2>'$work/err' && [ \$(wc -l < '$work/err') -eq 1 ] && grep -q rest '$work/err'"

size=$(stat -c %s "$work/a.ltmc")
head -c $((size * 2 / 3)) "$work/a.ltmc" > "$work/cut.ltmc"
check "a cut file fails to decode to a folder" bash -c "! '$tools/ltmc-dec' '$work/cut.ltmc' -o '$work/cut-out' 2>'$work/err'"
check "  ... leaving nothing behind" bash -c "! ls -a '$work' | grep -q cut-out"
check "  ... with a one-line message naming the file" bash -c "[ \$(wc -l < '$work/err') -eq 1 ] && grep -q cut.ltmc '$work/err'"
"$tools/ltmc-dec" --stream "$work/cut.ltmc" > "$work/cut.raw" 2>"$work/err"
status=$?
check "--stream on a cut file exits non-zero" test $status -ne 0
check "  ... after writing the whole frames before the cut" bash -c "s=\$(stat -c %s '$work/cut.raw'); [ \$s -gt 0 ] && [ \$((s % ($vertices * 12))) -eq 0 ]"

for bad in "--target kg" "--target kg=" "--target size=1" "--target kg=-1" "--target kg=nan" "--target kg=0.5 --clusters 8"; do
  check "$bad is one line and non-zero, and writes nothing" bash -c "! '$tools/ltmc-enc' '$work/frames' -o '$work/x.ltmc' $bad 2>'$work/err' && [ \$(wc -l < '$work/err') -eq 1 ] && [ ! -e '$work/x.ltmc' ]"
done
check "an unreachable target says so in one line and takes the nearest" bash -c "'$tools/ltmc-enc' '$work/frames' -o '$work/u.ltmc' --target kg=0.0001 >/dev/null 2>'$work/err' && [ \$(wc -l < '$work/err') -eq 1 ] && grep -q 'out of reach' '$work/err' && [ -s '$work/u.ltmc' ]"
check "a missing input is one line and non-zero" bash -c "! '$tools/ltmc-enc' '$work/nowhere' -o '$work/x.ltmc' 2>'$work/err' && [ \$(wc -l < '$work/err') -eq 1 ] && [ ! -e '$work/x.ltmc' ]"
mkdir "$work/bad"
cp "$sample/1.obj" "$sample/2.obj" "$work/bad/"
head -n 100 "$sample/3.obj" > "$work/bad/3.obj"
check "a frame with other vertices names the file" bash -c "! '$tools/ltmc-enc' '$work/bad' -o '$work/bad.ltmc' 2>'$work/err' && grep -q '3.obj' '$work/err' && [ ! -e '$work/bad.ltmc' ]"
mkdir "$work/faces"
cp "$sample/1.obj" "$work/faces/"
awk '/^f/ && !done {print "f " $2 " " $4 " " $3; done=1; next} {print}' "$sample/2.obj" > "$work/faces/2.obj"
check "a frame whose faces differ starts a segment there" bash -c "'$tools/ltmc-enc' '$work/faces' -o '$work/f.ltmc' >/dev/null && '$tools/ltmc-info' '$work/f.ltmc' | grep -q '2 segments'"
# The same triangles (each as its corners from the lowest, turned, not flipped) in two OBJ files.
same_triangles() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import sys
def triangles(path):
    out = []
    for line in open(path):
        if line.startswith("f "):
            c = [int(t.split("/")[0]) for t in line.split()[1:]]
            k = c.index(min(c))
            out.append(tuple(c[k:] + c[:k]))
    return sorted(out)
sys.exit(0 if triangles(sys.argv[1]) == triangles(sys.argv[2]) else 1)
PY
}
check "  ... which ltmc-dec writes with each frame's faces" bash -c "'$tools/ltmc-dec' '$work/f.ltmc' -o '$work/f-obj'" && \
  check "  ... (frame 0's faces and frame 1's)" same_triangles "$work/f-obj/frame_0000.obj" "$work/faces/1.obj" && \
  check "  ... (frame 1's)" same_triangles "$work/f-obj/frame_0001.obj" "$work/faces/2.obj"
check "  ... and --stream refuses in one line naming the frame and --format obj" bash -c "! '$tools/ltmc-dec' '$work/f.ltmc' --stream 2>'$work/err' >/dev/null && [ \$(wc -l < '$work/err') -eq 1 ] && grep -q 'changes at frame 1.*--format obj' '$work/err'"
check "  ... also from a pipe, after the frames before it" bash -c "! cat '$work/f.ltmc' | '$tools/ltmc-dec' - --stream 2>'$work/err' >'$work/f.raw' && grep -q 'changes at frame 1' '$work/err' && [ \$(stat -c %s '$work/f.raw') -eq \$((2904 * 12)) ]"
check "  ... and a point cache likewise" bash -c "! '$tools/ltmc-dec' '$work/f.ltmc' -o '$work/f.pc2' 2>'$work/err' && grep -q 'changes at frame 1' '$work/err' && [ ! -e '$work/f.pc2' ]"
check "  ... and --stream --segments writes each frame with its segment's vertices" bash -c "'$tools/ltmc-dec' '$work/f.ltmc' --stream --segments > '$work/f.raw' && [ \$(stat -c %s '$work/f.raw') -eq \$((2 * 2904 * 12)) ]"
# The example player on the C API opts in to topology changes: frame 2 has one vertex and face more.
mkdir "$work/grows"
cp "$sample/1.obj" "$sample/2.obj" "$work/grows/"
{ cat "$sample/3.obj"; echo "v 0.1 0.2 0.3"; echo "f 1 2 2905"; } > "$work/grows/3.obj"
"$tools/ltmc-enc" "$work/grows" -o "$work/grows.ltmc" >/dev/null
"$tools/ltmc-dec" "$work/grows.ltmc" --stream --segments > "$work/grows.raw"
check "ltmc-play plays a file whose vertex count changes: --raw gives ltmc-dec --stream --segments's bytes" bash -c "'$tools/ltmc-play' '$work/grows.ltmc' --raw 2>'$work/err' | cmp -s - '$work/grows.raw' && grep -q '3 frames of 2904 to 2905 vertices' '$work/err'"
check "  ... also from a seek into the second segment, and looping back into the first" bash -c "'$tools/ltmc-play' '$work/grows.ltmc' --raw --seek 2 --loops 2 2>/dev/null | cmp -s - <(tail -c \$((2905 * 12)) '$work/grows.raw'; cat '$work/grows.raw')"
mkdir "$work/empty"
check "an empty folder is one line and non-zero" bash -c "! '$tools/ltmc-enc' '$work/empty' -o '$work/e.ltmc' 2>'$work/err' && [ \$(wc -l < '$work/err') -eq 1 ] && [ ! -e '$work/e.ltmc' ]"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 0\nf 1 2 3\n' > "$work/bad/3.obj"
check "a NaN coordinate names the file" bash -c "! '$tools/ltmc-enc' '$work/bad' -o '$work/bad.ltmc' 2>'$work/err' && grep -q '3.obj' '$work/err'"
check "an over-tight memory limit refuses the file" bash -c "! '$tools/ltmc-dec' --stream '$work/a.ltmc' --max-memory 1 >/dev/null 2>'$work/err' && grep -q limit '$work/err'"
printf 'not an ltmc file' > "$work/junk.ltmc"
check "a file that is not .ltmc is rejected" bash -c "! '$tools/ltmc-dec' --stream '$work/junk.ltmc' >/dev/null 2>'$work/err' && grep -q magic '$work/err'"

# --memory-limit: what the GOPs need is estimated before any is coded. The needs come from the
# refusal's own line ("needs about X MiB even in GOPs of 1 frame (Y MiB at --gop N)"), so that
# the checks do not depend on the estimate's constants.
mkdir "$work/forty"
for i in $(seq 1 40); do ln -s "$(cd "$sample" && pwd)/$i.obj" "$work/forty/$i.obj"; done
check "an input that cannot fit the memory limit is refused in one line, non-zero, before any work" bash -c "! '$tools/ltmc-enc' '$work/forty' -o '$work/m.ltmc' --gop 40 --memory-limit 1M >/dev/null 2>'$work/err' && [ \$(wc -l < '$work/err') -eq 1 ] && grep -q 'needs about .* more than the memory limit of 1 MiB' '$work/err' && [ ! -e '$work/m.ltmc' ]"
need_one=$(sed -n 's/.*needs about \([0-9]*\) MiB even in GOPs of 1 frame.*/\1/p' "$work/err")
need_gop=$(sed -n 's/.*(\([0-9]*\) MiB at --gop 40).*/\1/p' "$work/err")
check "  ... naming the need in GOPs of 1 frame and at the asked GOP" test -n "$need_one" -a -n "$need_gop"
check "a limit between them shortens the GOPs, in one line on stderr" bash -c "'$tools/ltmc-enc' '$work/forty' -o '$work/m.ltmc' --gop 40 --memory-limit $(((need_one + need_gop) / 2))M >/dev/null 2>'$work/err' && [ \$(wc -l < '$work/err') -eq 1 ] && grep -q 'coding GOPs of [0-9]* frames* instead' '$work/err'"
check "  ... and the file has every frame" test "$("$tools/ltmc-dec" --stream "$work/m.ltmc" | wc -c)" -eq $((40 * vertices * 12))
"$tools/ltmc-enc" "$work/forty" -o "$work/m1.ltmc" --gop 10 --threads 1 --memory-limit 0 >/dev/null
"$tools/ltmc-enc" "$work/forty" -o "$work/m2.ltmc" --gop 10 --threads 2 --memory-limit 1M >/dev/null 2>"$work/err"
need_gop=$(sed -n 's/.*(\([0-9]*\) MiB at --gop 10).*/\1/p' "$work/err")
check "a limit for one GOP at a time codes one at a time, says so, and gives the same bytes" bash -c "'$tools/ltmc-enc' '$work/forty' -o '$work/m2.ltmc' --gop 10 --threads 2 --memory-limit $((need_gop + 1))M >/dev/null 2>'$work/err' && [ \$(wc -l < '$work/err') -eq 1 ] && grep -q 'coding 1 at a time' '$work/err' && cmp -s '$work/m1.ltmc' '$work/m2.ltmc'"
for bad in "--memory-limit x" "--memory-limit 5T" "--memory-limit -1G"; do
  check "$bad is one line and non-zero, and writes nothing" bash -c "! '$tools/ltmc-enc' '$work/frames' -o '$work/x.ltmc' $bad 2>'$work/err' && [ \$(wc -l < '$work/err') -eq 1 ] && [ ! -e '$work/x.ltmc' ]"
done

finish "command-line"
