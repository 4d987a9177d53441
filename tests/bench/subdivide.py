#!/usr/bin/env python3
"""One step of midpoint subdivision, applied identically to every frame of a mesh sequence.

Each triangle (a, b, c) becomes four, through the midpoints of its edges; every frame gets the
same new vertices in the same order (numbered by first use of their edge in the first frame's face
order), so the result is again a sequence with fixed connectivity: V + E vertices and 4F faces.
Crane (10002 vertices, 20000 faces) becomes 40002 vertices and 80000 faces, the size of the
largest meshes LTMC is meant for. Python 3 standard library only.

Usage: subdivide.py IN_FOLDER OUT_FOLDER [--frames N]
  IN_FOLDER   OBJ frames (v and f lines), taken in natural order (2.obj before 10.obj)
  OUT_FOLDER  created; gets frame_0000.obj, frame_0001.obj, ... (keep it outside the repository)
  --frames N  only the first N frames
"""
import argparse
import os
import re
import sys


def natural_key(name):
    return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", name)]


def read_obj(path):
    positions, faces = [], []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            words = line.split()
            if not words:
                continue
            if words[0] == "v":
                positions.append(tuple(float(w) for w in words[1:4]))
            elif words[0] == "f":
                corners = []
                for w in words[1:]:
                    index = int(w.split("/")[0])
                    corners.append(index - 1 if index > 0 else len(positions) + index)
                if len(corners) < 3:
                    raise ValueError(f"{path}: line {number}: a face needs 3 corners")
                # Polygons as fans, as ltmc-enc reads them.
                faces.extend((corners[0], corners[i], corners[i + 1]) for i in range(1, len(corners) - 1))
    return positions, faces


def midpoint_topology(vertex_count, faces):
    """The new faces, and for each new vertex the edge (a, b) whose midpoint it is."""
    edge_vertex, edges = {}, []

    def midpoint(a, b):
        key = (a, b) if a < b else (b, a)
        if key not in edge_vertex:
            edge_vertex[key] = vertex_count + len(edges)
            edges.append(key)
        return edge_vertex[key]

    new_faces = []
    for a, b, c in faces:
        ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
        new_faces += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
    return new_faces, edges


def write_obj(path, positions, edges, faces):
    lines = ["v %.9g %.9g %.9g\n" % p for p in positions]
    for a, b in edges:
        pa, pb = positions[a], positions[b]
        lines.append("v %.9g %.9g %.9g\n" % tuple((pa[k] + pb[k]) / 2 for k in range(3)))
    lines += ["f %d %d %d\n" % (a + 1, b + 1, c + 1) for a, b, c in faces]
    temporary = path + ".partial"
    with open(temporary, "w") as f:
        f.writelines(lines)
    os.replace(temporary, path)


def frame_names(folder, frames=0):
    """The .obj frames of a folder in natural order, only the first `frames` of them if above 0."""
    names = sorted((n for n in os.listdir(folder) if n.lower().endswith(".obj")), key=natural_key)
    if frames > 0:
        names = names[:frames]
    if not names:
        raise ValueError(f"{folder}: no .obj frames")
    return names


def argument_parser(doc, output):
    """The arguments both subdivision scripts take: the input folder, where to write, --frames N."""
    parser = argparse.ArgumentParser(description=doc.split("\n")[0])
    parser.add_argument("input")
    parser.add_argument(output)
    parser.add_argument("--frames", type=int, default=0)
    return parser


def main():
    args = argument_parser(__doc__, "output").parse_args()
    try:
        names = frame_names(args.input, args.frames)
        os.makedirs(args.output, exist_ok=False)
        first_faces = None
        for t, name in enumerate(names):
            positions, faces = read_obj(os.path.join(args.input, name))
            if first_faces is None:
                first_faces, vertex_count = faces, len(positions)
                new_faces, edges = midpoint_topology(vertex_count, faces)
            elif faces != first_faces or len(positions) != vertex_count:
                raise ValueError(f"{name}: its faces or vertex count differ from the first frame's")
            write_obj(os.path.join(args.output, "frame_%04d.obj" % t), positions, edges, new_faces)
        print(f"{args.output}: {len(names)} frames, {vertex_count + len(edges)} vertices, {len(new_faces)} faces")
    except (OSError, ValueError) as e:
        print(f"subdivide.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
