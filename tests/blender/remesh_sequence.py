"""Test data whose topology changes every frame: each frame of an OBJ sequence remeshed on its own by
Blender's Remesh modifier (voxel mode, OpenVDB), triangulated, and written as its own OBJ. The
frames then have different vertex counts and faces, as a fluid simulation or a per-frame
photogrammetry scan would give. In Blender, headless:

  blender -b --factory-startup --python-exit-code 1 -P tests/blender/remesh_sequence.py -- \\
      INPUT_DIR OUTPUT_DIR [--frames N] [--vertices N | --voxel-size S]

INPUT_DIR    OBJ frames (v and f lines), in natural order (2.obj before 10.obj)
OUTPUT_DIR   created; gets frame_0000.obj, frame_0001.obj, ... with v and f lines only
--frames N   only the first N frames (all by default)
--vertices N aim at about N vertices a frame (default: the first input frame's count); one voxel
             size for every frame, from the first frame's area, corrected once after a trial remesh
--voxel-size S  the voxel size itself, in the input's units

The OBJ is read and written here, not by Blender's importer and exporter, so the axes stay as they
are (no Y-up conversion) and only positions and triangles are written. Positions are Blender's
float32 values, written with %.9g (they read back exactly). The vertex order is the one OpenVDB's
mesher gives: nothing reorders it. Prints one line per frame (vertices, faces) and the voxel size.
"""
import math
import os
import re
import sys
import time

import bmesh
import bpy


def natural_key(name):
    return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", name)]


def read_obj(path):
    """Positions and polygons of an OBJ's v and f lines (f corners may be a, a/t, a/t/n, a//n)."""
    positions, polygons = [], []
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
                    sys.exit(f"{path}: line {number}: a face needs 3 corners")
                polygons.append(corners)
    if not positions or not polygons:
        sys.exit(f"{path}: no vertices or no faces")
    return positions, polygons


def surface_area(positions, polygons):
    area = 0.0
    for p in polygons:
        a = positions[p[0]]
        for k in range(1, len(p) - 1):  # a polygon's fan
            b, c = positions[p[k]], positions[p[k + 1]]
            u = [b[i] - a[i] for i in range(3)]
            v = [c[i] - a[i] for i in range(3)]
            n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
            area += 0.5 * math.sqrt(sum(x * x for x in n))
    return area


def remeshed(positions, polygons, voxel_size):
    """The frame remeshed at voxel_size and triangulated: (positions, triangles) as Blender holds them."""
    mesh = bpy.data.meshes.new("frame")
    mesh.from_pydata(positions, [], polygons)
    obj = bpy.data.objects.new("frame", mesh)
    bpy.context.scene.collection.objects.link(obj)
    modifier = obj.modifiers.new("remesh", "REMESH")
    modifier.mode = "VOXEL"
    modifier.voxel_size = voxel_size
    modifier.adaptivity = 0.0  # a uniform grid: vertex counts then follow the area
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = obj.evaluated_get(depsgraph)
    bm = bmesh.new()
    bm.from_mesh(evaluated.to_mesh())
    evaluated.to_mesh_clear()
    bmesh.ops.triangulate(bm, faces=bm.faces[:], quad_method="FIXED", ngon_method="EAR_CLIP")  # no ties to break
    bm.verts.index_update()
    out_positions = [tuple(v.co) for v in bm.verts]
    triangles = [tuple(v.index for v in f.verts) for f in bm.faces]
    bm.free()
    bpy.data.objects.remove(obj)
    bpy.data.meshes.remove(mesh)
    return out_positions, triangles


def write_obj(path, positions, triangles):
    with open(path, "w") as f:
        f.writelines("v %.9g %.9g %.9g\n" % p for p in positions)
        f.writelines("f %d %d %d\n" % (a + 1, b + 1, c + 1) for a, b, c in triangles)


def main():
    arguments = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    options = {"--frames": None, "--vertices": None, "--voxel-size": None}
    paths = []
    i = 0
    while i < len(arguments):
        if arguments[i] in options and i + 1 < len(arguments):
            options[arguments[i]] = arguments[i + 1]
            i += 2
        else:
            paths.append(arguments[i])
            i += 1
    if len(paths) != 2 or (options["--vertices"] and options["--voxel-size"]):
        sys.exit("usage: remesh_sequence.py -- INPUT_DIR OUTPUT_DIR [--frames N] [--vertices N | --voxel-size S]")
    input_dir, output_dir = paths
    names = sorted((n for n in os.listdir(input_dir) if n.lower().endswith(".obj")), key=natural_key)
    if not names:
        sys.exit(f"{input_dir}: no .obj frames")
    if options["--frames"]:
        names = names[:int(options["--frames"])]
    os.makedirs(output_dir, exist_ok=True)
    for obj in list(bpy.data.objects):  # the factory scene's cube, camera and light
        bpy.data.objects.remove(obj)

    started = time.perf_counter()
    positions, polygons = read_obj(os.path.join(input_dir, names[0]))
    if options["--voxel-size"]:
        voxel_size = float(options["--voxel-size"])
    else:
        # A uniform voxel grid puts about one vertex on each voxel-sized square of the surface.
        target = int(options["--vertices"]) if options["--vertices"] else len(positions)
        voxel_size = math.sqrt(surface_area(positions, polygons) / target)
        trial = len(remeshed(positions, polygons, voxel_size)[0])
        voxel_size *= math.sqrt(trial / target)
    print("voxel size %.6g" % voxel_size)
    for number, name in enumerate(names):
        if number > 0:
            positions, polygons = read_obj(os.path.join(input_dir, name))
        out_positions, triangles = remeshed(positions, polygons, voxel_size)
        write_obj(os.path.join(output_dir, "frame_%04d.obj" % number), out_positions, triangles)
        print("frame_%04d.obj (%s): %d vertices, %d faces" % (number, name, len(out_positions), len(triangles)))
    print("%d frames in %.1f s" % (len(names), time.perf_counter() - started))


main()
