"""How close a decoded sequence whose topology changes every frame is to its input, in quantisation
steps: each input frame against the decoded frame of the same index (OBJ folders, v and f lines).
With `input`, the decoder keeps the input's vertex order, and vertex i is compared with vertex i;
with `key-frame` (ltmc-enc --vertex-order key-frame) the order is the key frame's, and each input
vertex is compared with its nearest decoded vertex. The vertex and face counts must match. One
step is Draco's, the box's largest side over 2^qp - 1. Prints the largest coordinate error; exits
1 if it is above `--max-steps`.

  remesh_check.py ORIGINAL_DIR DECODED_DIR QP input|key-frame [--max-steps S]
"""
import argparse
import os
import sys

import numpy as np
from scipy.spatial import cKDTree


def read(path):
    vertices, faces = [], 0
    for line in open(path):
        if line.startswith("v "):
            vertices.append([float(x) for x in line.split()[1:4]])
        elif line.startswith("f "):
            faces += 1
    return np.array(vertices), faces


def main():
    p = argparse.ArgumentParser()
    p.add_argument("original")
    p.add_argument("decoded")
    p.add_argument("qp", type=int)
    p.add_argument("order", choices=["input", "key-frame"])
    p.add_argument("--max-steps", type=float, default=1.0)
    a = p.parse_args()
    originals, decoded = sorted(os.listdir(a.original)), sorted(os.listdir(a.decoded))
    if len(originals) != len(decoded):
        sys.exit(f"{len(originals)} input frames, {len(decoded)} decoded")
    worst = 0.0
    for name, other in zip(originals, decoded):
        x, x_faces = read(os.path.join(a.original, name))
        y, y_faces = read(os.path.join(a.decoded, other))
        if len(x) != len(y) or x_faces != y_faces:
            sys.exit(f"{name}: {len(x)} vertices and {x_faces} faces, decoded {len(y)} and {y_faces}")
        step = (x.max(0) - x.min(0)).max() / (2 ** a.qp - 1)
        if a.order == "key-frame":
            y = y[cKDTree(y).query(x)[1]]
        worst = max(worst, float(np.abs(x - y).max()) / step)
    print(f"{a.order}: {len(originals)} frames, largest coordinate error {worst:.3f} quantisation steps (qp {a.qp})")
    sys.exit(0 if worst <= a.max_steps else 1)


main()
