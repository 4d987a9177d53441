#!/usr/bin/env python3
"""Midpoint subdivision of an OBJ-folder sequence, written as PC2 point caches with rest OBJs.

The same scheme and vertex numbering as subdivide.py: each triangle (a, b, c) becomes
(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca); the new vertices follow the old ones,
numbered by the first use of their edge in the face order (edges ab, bc, ca of each face in
turn), so one level here gives the vertices and faces subdivide.py gives, and two levels the
same as subdivide.py run twice. The arguments, the frame list and the first frame's OBJ are read
by subdivide.py's own functions (imported from beside this script); the later frames' positions
and the subdivision are vectorised with NumPy: elephant-gallop (42 k vertices, 48 frames) to
169 k and 677 k takes well under a minute.

Usage: subdivide_cache.py IN_FOLDER OUT_PREFIX [--levels N] [--frames N] [--only K]
  IN_FOLDER   OBJ frames (v and f lines), taken in natural order (2.obj before 10.obj)
  --levels N  subdivide 1..N times (default 2); level k goes to OUT_PREFIX-xK/ (keep it outside the repository)
  --frames N  only the first N frames (0: all)
  --only K    write only level K (the lower levels are still computed, in memory)
Each output folder gets rest.obj (frame 0's positions, float32 exactly, and the faces) and
frames.pc2 (32-byte header, then frames x vertices x 3 float32, little-endian). Both are written
under a .partial name and renamed, so a folder holding both files is complete.
"""
import os
import struct
import sys

import numpy as np

from subdivide import argument_parser, frame_names, read_obj


def read_positions(path, vertex_count):
    """Only the positions of a frame (the faces were checked on the first frame)."""
    with open(path, "rb") as f:
        data = f.read()
    lines = [line[2:] for line in data.split(b"\n") if line.startswith(b"v ")]
    positions = np.array(b" ".join(lines).split(), dtype=np.float64)
    if positions.size != 3 * vertex_count:
        raise ValueError(f"{path}: {positions.size // 3} vertices, the first frame has {vertex_count}")
    return positions.reshape(-1, 3)


def midpoint_topology(vertex_count, faces):
    """The new faces, and for each new vertex (in order) the edge (a, b) whose midpoint it is."""
    a, b, c = faces[:, 0], faces[:, 1], faces[:, 2]
    ends = np.stack([np.stack([a, b], 1), np.stack([b, c], 1), np.stack([c, a], 1)], 1).reshape(-1, 2)
    low, high = ends.min(1), ends.max(1)
    keys = low * vertex_count + high
    unique, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    # Number the edges by first use, as subdivide.py's dictionary does.
    order = np.argsort(first, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    new_vertex = (vertex_count + rank[inverse]).reshape(-1, 3)
    ab, bc, ca = new_vertex[:, 0], new_vertex[:, 1], new_vertex[:, 2]
    new_faces = np.stack([np.stack([a, ab, ca], 1), np.stack([ab, b, bc], 1),
                          np.stack([ca, bc, c], 1), np.stack([ab, bc, ca], 1)], 1).reshape(-1, 3)
    edges = np.stack([unique[order] // vertex_count, unique[order] % vertex_count], 1)
    return new_faces, edges


def write_rest_obj(path, positions32, faces):
    temporary = path + ".partial"
    with open(temporary, "w") as f:
        np.savetxt(f, positions32.astype(np.float64), fmt="v %.9g %.9g %.9g")
        np.savetxt(f, faces + 1, fmt="f %d %d %d")
    os.replace(temporary, path)


def pc2_header(vertex_count, frame_count):
    return b"POINTCACHE2\0" + struct.pack("<iiffi", 1, vertex_count, 0.0, 1.0, frame_count)


def main():
    parser = argument_parser(__doc__, "prefix")
    parser.add_argument("--levels", type=int, default=2)
    parser.add_argument("--only", type=int, default=0)
    args = parser.parse_args()
    try:
        names = frame_names(args.input, args.frames)
        if args.levels < 1:
            raise ValueError("--levels must be at least 1")
        positions, faces = read_obj(os.path.join(args.input, names[0]))
        positions = np.array(positions, dtype=np.float64).reshape(-1, 3)
        faces = np.array(faces, dtype=np.int64).reshape(-1, 3)
        levels = []  # per level: (vertex_count, faces, edges)
        vertex_count = positions.shape[0]
        for _ in range(args.levels):
            new_faces, edges = midpoint_topology(vertex_count, faces)
            levels.append((vertex_count, new_faces, edges))
            vertex_count, faces = vertex_count + edges.shape[0], new_faces
        written = [k for k in range(1, args.levels + 1) if args.only in (0, k)]
        folders = {k: f"{args.prefix}-x{k}" for k in written}
        caches = {}
        for k in written:
            os.makedirs(folders[k], exist_ok=True)
            count = levels[k - 1][0] + levels[k - 1][2].shape[0]
            caches[k] = open(os.path.join(folders[k], "frames.pc2.partial"), "wb")
            caches[k].write(pc2_header(count, len(names)))
        for t, name in enumerate(names):
            if t > 0:
                positions = read_positions(os.path.join(args.input, name), levels[0][0])
            level_positions = positions
            for k in range(1, args.levels + 1):
                edges = levels[k - 1][2]
                middle = (level_positions[edges[:, 0]] + level_positions[edges[:, 1]]) * 0.5
                level_positions = np.concatenate([level_positions, middle])
                if k in caches:
                    single = level_positions.astype("<f4")
                    caches[k].write(single.tobytes())
                    if t == 0:
                        write_rest_obj(os.path.join(folders[k], "rest.obj"), single, levels[k - 1][1])
        for k, cache in caches.items():
            cache.close()
            os.replace(os.path.join(folders[k], "frames.pc2.partial"), os.path.join(folders[k], "frames.pc2"))
            count = levels[k - 1][0] + levels[k - 1][2].shape[0]
            print(f"{folders[k]}: {len(names)} frames, {count} vertices, {levels[k - 1][1].shape[0]} faces")
    except (OSError, ValueError) as e:
        print(f"subdivide_cache.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
