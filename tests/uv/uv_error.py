#!/usr/bin/env python3
"""The texture-coordinate error of a decoded frame against its input, per face corner: faces are
matched by their vertices in cyclic order (a decoder may give them in another order and start them
at another corner). Prints the largest and the mean error in texels of a SIZE² texture (the larger
of |Δu| and |Δv| per corner), and exits 1 if the largest is above --max-texels.

    uv_error.py INPUT.obj DECODED.obj [--size 4096] [--max-texels T]
"""
import argparse
import sys


def read(path):
    vt, corners = [], []
    with open(path) as f:
        for line in f:
            w = line.split()
            if not w:
                continue
            if w[0] == "vt":
                vt.append((float(w[1]), float(w[2]) if len(w) > 2 else 0.0))
            elif w[0] == "f":
                face = []
                for c in w[1:]:
                    parts = c.split("/")
                    t = int(parts[1])
                    face.append((int(parts[0]), t - 1 if t > 0 else len(vt) + t))
                for k in range(1, len(face) - 1):
                    corners.append((face[0], face[k], face[k + 1]))
    faces = {}
    for tri in corners:
        v = [c[0] for c in tri]
        r = v.index(min(v))
        key = tuple(v[(r + i) % 3] for i in range(3))
        faces.setdefault(key, []).append([vt[tri[(r + i) % 3][1]] for i in range(3)])
    return faces


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("input")
    ap.add_argument("decoded")
    ap.add_argument("--size", type=int, default=4096)
    ap.add_argument("--max-texels", type=float, default=None)
    a = ap.parse_args()
    want, got = read(a.input), read(a.decoded)
    if sorted(want) != sorted(got) or any(len(want[k]) != len(got[k]) for k in want):
        sys.exit("uv_error: the two files do not hold the same triangles")
    errors = []
    for key, uvs in want.items():
        # Faces with the same corners (rare) are taken in order.
        for a_uv, b_uv in zip(uvs, got[key]):
            for (u0, v0), (u1, v1) in zip(a_uv, b_uv):
                errors.append(max(abs(u0 - u1), abs(v0 - v1)) * a.size)
    largest, mean = max(errors), sum(errors) / len(errors)
    print("corners %d  largest %.4f texels  mean %.4f texels (%d² texture)" % (len(errors), largest, mean, a.size))
    if a.max_texels is not None and largest > a.max_texels:
        sys.exit("uv_error: largest error %.4f texels is above %.4f" % (largest, a.max_texels))


if __name__ == "__main__":
    main()
