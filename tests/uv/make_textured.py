#!/usr/bin/env python3
"""Writes a textured copy of a folder of OBJ frames: texture coordinates from a planar projection
of the first frame onto its two widest bounding-box axes, scaled into the unit square, with a seam
cut into them. The faces whose centroid lies on the upper half of the first axis take their
coordinates from a second copy of the table, moved by 0.5 in u: every vertex on the line between
the halves then has two coordinates (a seam). Every frame gets the same vt lines and f v/vt faces.

    make_textured.py INPUT_DIR OUTPUT_DIR [--frames N] [--no-seam]

Prints the vertices, faces, table entries and seam vertices. Only v and f lines are read.
"""
import argparse
import os
import re


def natural_key(name):
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", name)]


def read_obj(path):
    positions, faces = [], []
    with open(path) as f:
        for line in f:
            w = line.split()
            if not w:
                continue
            if w[0] == "v":
                positions.append(tuple(float(x) for x in w[1:4]))
            elif w[0] == "f":
                idx = []
                for c in w[1:]:
                    i = int(c.split("/")[0])
                    idx.append(i - 1 if i > 0 else len(positions) + i)
                for k in range(1, len(idx) - 1):  # fanned as ltmc's reader fans them
                    faces.append((idx[0], idx[k], idx[k + 1]))
    return positions, faces


def textured(positions, faces, seam):
    lo = [min(p[a] for p in positions) for a in range(3)]
    hi = [max(p[a] for p in positions) for a in range(3)]
    axes = sorted(range(3), key=lambda a: hi[a] - lo[a], reverse=True)[:2]
    span = max(hi[a] - lo[a] for a in axes) or 1.0
    width = 0.5 if seam else 1.0  # each half of the seam gets half of the square in u
    uv = [((p[axes[0]] - lo[axes[0]]) / span * width * 0.999, (p[axes[1]] - lo[axes[1]]) / span * 0.999)
          for p in positions]
    table = list(uv)
    corners = []
    middle = (lo[axes[0]] + hi[axes[0]]) / 2
    sides = [set(), set()]
    for f in faces:
        upper = seam and sum(positions[v][axes[0]] for v in f) / 3 > middle
        for v in f:
            sides[upper].add(v)
        corners.append(tuple(v + (len(uv) if upper else 0) for v in f))
    if seam:
        table += [(u + 0.5, w) for (u, w) in uv]
    return table, corners, len(sides[0] & sides[1])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("input")
    ap.add_argument("output")
    ap.add_argument("--frames", type=int, default=0, help="only the first N frames (0: all)")
    ap.add_argument("--no-seam", action="store_true", help="one island, no seam")
    a = ap.parse_args()
    names = sorted((n for n in os.listdir(a.input) if n.lower().endswith(".obj")), key=natural_key)
    if a.frames:
        names = names[: a.frames]
    os.makedirs(a.output, exist_ok=True)
    positions, faces = read_obj(os.path.join(a.input, names[0]))
    table, corners, seam_vertices = textured(positions, faces, not a.no_seam)
    vt = "".join("vt %.9g %.9g\n" % t for t in table)
    f_lines = "".join("f %d/%d %d/%d %d/%d\n" % (f[0] + 1, c[0] + 1, f[1] + 1, c[1] + 1, f[2] + 1, c[2] + 1)
                      for f, c in zip(faces, corners))
    for n in names:
        with open(os.path.join(a.input, n)) as src:
            v_lines = "".join(line for line in src if line.startswith("v "))
        with open(os.path.join(a.output, n), "w") as out:
            out.write(v_lines + vt + f_lines)
    print("%d frames, %d vertices, %d faces, %d texture coordinates, %d seam vertices"
          % (len(names), len(positions), len(faces), len(table), seam_vertices))


if __name__ == "__main__":
    main()
