#!/usr/bin/env bash
# Encoder memory grows by at most 64 bytes per vertex and frame of a GOP (issue 33): what a GOP
# holds for each of its frames (the frames as read, 24 bytes per vertex in double, 12 in float as
# a point cache's are; the residuals the modes are fitted to, 24 more) and nothing per face and
# frame (the transforms, 9 floats per face, are formed where they are read). The sample tiled 16
# times over (46464 vertices, a point cache) is encoded as one GOP of 40 frames and of 20 (both
# with 40 residual modes and 32 trajectory components, whose per-vertex costs do not grow with
# the frames); the difference of the two peaks, over the vertices and the 20 frames between them,
# must stay within 64 bytes (measured: 27 to 33, 45 with the frames in double; 130 before issue 33).
# The peak above a tiny encode (the sample's first 3 frames), per vertex and frame of the 40, is
# printed beside it. Usage: encoder_memory_test.sh TOOLS_DIR SAMPLE_DIR PYTHON
set -euo pipefail
tools=$1
sample=$(cd "$2" && pwd)
python=${3:-python3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/tiny"
copies=16
vertices=$(grep -c '^v ' "$sample/1.obj")
# The sample's 40 frames, each the mesh `copies` times side by side, as a point cache and its
# rest mesh (large enough that the trajectories' principal components, found on at most 4096
# faces whatever the mesh, cost little per vertex).
"$python" - "$sample" "$work" $copies <<'PY'
import struct, sys
sample, work, copies = sys.argv[1], sys.argv[2], int(sys.argv[3])
def read(path):
    v, f = [], []
    for line in open(path):
        p = line.split()
        if p and p[0] == "v": v.append(tuple(float(x) for x in p[1:4]))
        elif p and p[0] == "f": f.append(tuple(int(x.split("/")[0]) for x in p[1:4]))
    return v, f
frames = [read(f"{sample}/{i}.obj") for i in range(1, 41)]
n = len(frames[0][0])
with open(f"{work}/rest.obj", "w") as out:
    for k in range(copies):
        for x, y, z in frames[0][0]: out.write(f"v {x + 3 * k} {y} {z}\n")
    for k in range(copies):
        for a, b, c in frames[0][1]: out.write(f"f {a + k * n} {b + k * n} {c + k * n}\n")
with open(f"{work}/frames.pc2", "wb") as out:
    out.write(struct.pack("<12siiffi", b"POINTCACHE2\0", 1, n * copies, 0.0, 1.0, len(frames)))
    for v, _ in frames:
        out.write(b"".join(struct.pack("<3f", x + 3 * k, y, z) for k in range(copies) for x, y, z in v))
PY
for i in 1 2 3; do ln -s "$sample/$i.obj" "$work/tiny/$i.obj"; done
# The encoder's peak resident set in KiB (the child's, from getrusage).
peak() {
  "$python" -c 'import resource, subprocess, sys
subprocess.run(sys.argv[1:], check=True, stdout=subprocess.DEVNULL)
print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)' "$tools/ltmc-enc" "$@" -y --threads 1 --memory-limit 0
}
tiny=$(peak "$work/tiny" -o "$work/tiny.ltmc")
twenty=$(peak "$work/frames.pc2" --rest "$work/rest.obj" -o "$work/twenty.ltmc" --frames 0:19)
forty=$(peak "$work/frames.pc2" --rest "$work/rest.obj" -o "$work/forty.ltmc")
n=$((vertices * copies))
echo "peak: $tiny KiB (3 frames of $vertices vertices), $twenty KiB (20 frames of $n), $forty KiB (40 frames of $n)"
awk -v a="$twenty" -v b="$forty" -v t="$tiny" -v n="$n" 'BEGIN {
  printf "per vertex and frame: %.1f bytes between 20 and 40 frames, %.1f above the tiny encode\n",
         (b - a) * 1024 / (n * 20), (b - t) * 1024 / (n * 40) }'
awk -v a="$twenty" -v b="$forty" -v n="$n" 'BEGIN { exit !((b - a) * 1024 <= 64 * n * 20) }' ||
  { echo "more than 64 bytes per vertex and frame of the GOP" >&2; exit 1; }
