"""The Blender add-on as a user runs it, in Blender itself (run by tests/blender/run.sh):
  blender -b --factory-startup --python-exit-code 1 -P test_addon.py -- ADDON.zip LTMC_DEC SAMPLE.ltmc WORK \
      TEXTURED.obj TEXTURED.ltmc VECTOR.ltmc VECTOR.uv.raw
It installs the add-on from its zip, exports objects animated here (a keyframed Wave modifier, an
armature) and checks the file's frames, decoded by ltmc-dec, against Blender's evaluated vertices;
then imports a .ltmc and checks Blender's evaluated vertices, at frames in and out of order,
against ltmc-dec --stream, bit for bit.
Texture coordinates: the grid's UV map is exported and comes back on import within half a
quantisation step (12 bits over its range); a mesh without one, or exported with uvs=False, gives a
file without them; the sample made textured (TEXTURED.obj, its first frame, and TEXTURED.ltmc)
imports with a UV map within half a step of the OBJ's, and the 1.5 conformance vector with a seam
with the reference UVs (VECTOR.uv.raw: u v float32 per corner of the decoder's faces), bit for bit."""
import json
import math
import os
import subprocess
import sys
import time

import bpy
import numpy as np

(zip_path, ltmc_dec, sample_ltmc, work, textured_obj, textured_ltmc, vector_ltmc,
 vector_uv_raw) = sys.argv[sys.argv.index("--") + 1:]
failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what)
    if not condition:
        failures.append(what)


def decoded(path):
    """The file's frames by ltmc-dec --stream: (F, V, 3) float32."""
    raw = subprocess.run([ltmc_dec, "--stream", path], check=True, capture_output=True).stdout
    frames = np.frombuffer(raw, dtype="<f4")
    info = subprocess.run([os.path.join(os.path.dirname(ltmc_dec), "ltmc-info"), "--json", path], check=True,
                          capture_output=True, text=True).stdout
    vertices = json.loads(info)["vertices"]
    return frames.reshape(-1, vertices, 3)


def file_info(path):
    info = subprocess.run([os.path.join(os.path.dirname(ltmc_dec), "ltmc-info"), "--json", path], check=True,
                          capture_output=True, text=True).stdout
    return json.loads(info)


def loop_uvs(mesh, uv_map=None):
    """Per-loop u v of `uv_map` (the active one by default): (L, 2) float32."""
    uv_map = uv_map or mesh.uv_layers.active
    uv = np.empty(len(mesh.loops) * 2, dtype=np.float32)
    uv_map.data.foreach_get("uv", uv)
    return uv.reshape(-1, 2)


def loop_vertices(mesh):
    v = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", v)
    return v


def corner_uvs(triangles, uvs):
    """{(the triangle's vertices sorted, vertex): u v} for (M, 3) triangles and (M, 3, 2) UVs at
    their corners: a corner named so that it does not depend on the order of the faces or of their
    corners."""
    table = {}
    for triangle, uv in zip(triangles.tolist(), uvs.tolist()):
        key = tuple(sorted(triangle))
        for vertex, value in zip(triangle, uv):
            table[key, vertex] = value
    return table


def compare_uvs(triangles, expected_uvs, obj, what, bits=12):
    """Checks that obj's mesh (triangles, as imported) has a UV map whose u v at each loop is the
    expected one at the same corner (the same triangle's vertices and vertex) within half a step of
    `bits` bits over the expected UVs' range, axis by axis."""
    mesh = obj.data
    check(len(mesh.uv_layers) == 1 and mesh.uv_layers.active is not None and mesh.uv_layers.active.name == "UVMap",
          "%s: the imported mesh has a UV map, UVMap" % what)
    if not mesh.uv_layers:
        return
    expected = corner_uvs(triangles, expected_uvs)
    got_triangles = loop_vertices(mesh).reshape(-1, 3)
    got_uvs = loop_uvs(mesh).reshape(-1, 3, 2)
    got = corner_uvs(got_triangles, got_uvs)
    check(got.keys() == expected.keys() and len(got) == expected_uvs.size // 2,
          "%s: the imported triangles' corners are the original's" % what)
    if got.keys() != expected.keys():
        return
    keys = sorted(expected)
    a = np.array([expected[k] for k in keys], dtype=np.float64)
    b = np.array([got[k] for k in keys], dtype=np.float64)
    step = (a.max(axis=0) - a.min(axis=0)) / ((1 << bits) - 1)
    error = np.abs(a - b).max(axis=0)
    print("     %s: UV error %.3g, %.3g (u, v; half a step: %.3g, %.3g)" % (what, *error, *(step / 2)))
    check(np.all(error <= step / 2 + 1e-6 * np.abs(a).max()),
          "%s: the UV map at every loop is the original's within half a step of %d bits" % (what, bits))


def obj_triangles_and_uvs(path):
    """An OBJ's triangles ((M, 3), 0-based) and u v at their corners ((M, 3, 2)), from f v/vt."""
    table, triangles, corners = [], [], []
    for line in open(path):
        w = line.split()
        if w and w[0] == "vt":
            table.append((float(w[1]), float(w[2])))
        elif w and w[0] == "f":
            assert len(w) == 4, "a triangle"
            triangles.append([int(c.split("/")[0]) - 1 for c in w[1:]])
            corners.append([int(c.split("/")[1]) - 1 for c in w[1:]])
    return np.array(triangles), np.array(table, dtype=np.float32)[np.array(corners)]


def evaluated_positions(obj):
    evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = evaluated.to_mesh()
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    evaluated.to_mesh_clear()
    return co.reshape(-1, 3)


def refusal(operator, **arguments):
    """The message of an operator that reports an error (which raises it in a script), or None."""
    try:
        operator(**arguments)
    except RuntimeError as e:
        return str(e)
    return None


def kg_percent(original, decoded_frames):
    """KG error (NOTES.md): 100 * |A - Â| / |A - E(A)|, E(A) each frame's centroid."""
    a = original.astype(np.float64)
    centred = a - a.mean(axis=1, keepdims=True)
    return 100 * np.linalg.norm(a - decoded_frames) / np.linalg.norm(centred)


# --- Install from the zip, as Preferences > Add-ons > Install does. ---
bpy.ops.preferences.addon_install(filepath=zip_path)
bpy.ops.preferences.addon_enable(module="io_scene_ltmc")
check("io_scene_ltmc" in bpy.context.preferences.addons, "the add-on installs from its zip and enables")
scene = bpy.context.scene


def fresh_scene():
    """The scene emptied of objects, at frames 1..40 and 30 fps (reloading the factory settings
    would disable the add-on again)."""
    for collection in (bpy.data.objects, bpy.data.meshes, bpy.data.armatures, bpy.data.actions):
        for item in list(collection):
            collection.remove(item)
    s = bpy.context.scene
    s.frame_start, s.frame_end = 1, 40
    s.render.fps, s.render.fps_base = 30, 1
    s.frame_set(1)
    return s


def export_and_check(obj, name, frames=(1, 40), target="kg=0.5"):
    """Exports obj over `frames`, then compares the file with Blender's evaluated vertices."""
    scene = bpy.context.scene
    expected = []
    for f in range(frames[0], frames[1] + 1):
        scene.frame_set(f)
        expected.append(evaluated_positions(obj))
    expected = np.stack(expected)
    bpy.context.view_layer.objects.active = obj
    path = os.path.join(work, name + ".ltmc")
    started = time.perf_counter()
    result = bpy.ops.export_scene.ltmc(filepath=path, target=target, frame_start=frames[0], frame_end=frames[1])
    seconds = time.perf_counter() - started
    check(result == {"FINISHED"}, "%s: export finishes" % name)
    got = decoded(path)
    check(got.shape == expected.shape, "%s: the file holds %d frames of %d vertices" % (name, *expected.shape[:2]))
    if got.shape == expected.shape:
        kg = kg_percent(expected, got)
        bpvf = 8 * os.path.getsize(path) / (expected.shape[0] * expected.shape[1])
        print("     %s: %d frames x %d vertices in %.2f s, %.3f bpvf, KG %.3f %%" % (name, *expected.shape[:2], seconds,
                                                                                  bpvf, kg))
        check(kg <= 0.5 * 1.05, "%s: Blender's evaluated vertices come back within the target (KG %.3f %%)" % (name, kg))
    return path


# --- Export: a grid under a Wave modifier whose height is keyframed. ---
scene = fresh_scene()
bpy.ops.mesh.primitive_grid_add(x_subdivisions=48, y_subdivisions=48, size=2)
grid = bpy.context.active_object
wave = grid.modifiers.new("Wave", "WAVE")
wave.height = 0.05
wave.keyframe_insert("height", frame=1)
wave.height = 0.3
wave.keyframe_insert("height", frame=40)
grid.location = (3, 0, 0)  # object coordinates are what is exported, not the world's
check(grid.data.uv_layers.active is not None, "the grid primitive has a UV map")
scene.frame_set(1)
evaluated = grid.evaluated_get(bpy.context.evaluated_depsgraph_get())
grid_mesh = evaluated.to_mesh()
grid_mesh.calc_loop_triangles()
grid_loops = np.empty(len(grid_mesh.loop_triangles) * 3, dtype=np.int32)
grid_mesh.loop_triangles.foreach_get("loops", grid_loops)
grid_triangles = loop_vertices(grid_mesh)[grid_loops].reshape(-1, 3)
grid_uvs = loop_uvs(grid_mesh)[grid_loops].reshape(-1, 3, 2)
evaluated.to_mesh_clear()
wave_path = export_and_check(grid, "wave")
info = file_info(wave_path)
check(info.get("uv_count", 0) > 0 and info["version"] == "1.7",  # every file written is 1.7
      "wave: the file carries the grid's UVs (format %s, %d UVs)" % (info["version"], info.get("uv_count", 0)))
scene = fresh_scene()
check(bpy.ops.import_scene.ltmc(filepath=wave_path) == {"FINISHED"}, "wave: imports")
compare_uvs(grid_triangles, grid_uvs, bpy.context.active_object, "wave")

# Without UVs: exported with uvs=False, or a mesh without a UV map, the file has none, the same
# bytes either way.
scene = fresh_scene()
bpy.ops.mesh.primitive_grid_add(x_subdivisions=16, y_subdivisions=16, size=2)
small = bpy.context.active_object
small.modifiers.new("Wave", "WAVE")
no_uvs_path, no_map_path = os.path.join(work, "no-uvs.ltmc"), os.path.join(work, "no-map.ltmc")
bpy.ops.export_scene.ltmc(filepath=no_uvs_path, frame_start=1, frame_end=8, uvs=False)
small.data.uv_layers.remove(small.data.uv_layers[0])
check(small.data.uv_layers.active is None, "a grid whose UV map is removed has none")
bpy.ops.export_scene.ltmc(filepath=no_map_path, frame_start=1, frame_end=8)
info = file_info(no_uvs_path)
check(info.get("uv_count", 0) == 0 and info["version"] == "1.7",
      "uvs=False: a 1.7 file without UVs (%s)" % info["version"])
check(open(no_uvs_path, "rb").read() == open(no_map_path, "rb").read(),
      "a mesh without a UV map gives the same bytes as uvs=False")

# --- Export: a cylinder bent by an armature whose bone is keyframed. ---
scene = fresh_scene()
rings, around = 21, 32  # a tube of radius 0.2 from z = 0 to 2, in quads
vertices = [(0.2 * math.cos(2 * math.pi * k / around), 0.2 * math.sin(2 * math.pi * k / around), 2 * r / (rings - 1))
            for r in range(rings) for k in range(around)]
quads = [(r * around + k, r * around + (k + 1) % around, (r + 1) * around + (k + 1) % around, (r + 1) * around + k)
         for r in range(rings - 1) for k in range(around)]
tube_mesh = bpy.data.meshes.new("tube")
tube_mesh.from_pydata(vertices, [], quads)
tube = bpy.data.objects.new("tube", tube_mesh)
bpy.context.collection.objects.link(tube)
bpy.ops.object.armature_add(location=(0, 0, 0))
armature = bpy.context.active_object
bpy.ops.object.mode_set(mode="EDIT")
armature.data.edit_bones[0].tail = (0, 0, 1)
second = armature.data.edit_bones.new("Bone.001")
second.head, second.tail, second.parent = (0, 0, 1), (0, 0, 2), armature.data.edit_bones[0]
bpy.ops.object.mode_set(mode="OBJECT")
tube.select_set(True)
armature.select_set(True)
bpy.context.view_layer.objects.active = armature
bpy.ops.object.parent_set(type="ARMATURE_AUTO")
bone = armature.pose.bones["Bone.001"]
bone.rotation_mode = "XYZ"
bone.rotation_euler = (0, 0, 0)
bone.keyframe_insert("rotation_euler", frame=1)
bone.rotation_euler = (math.radians(80), 0, 0)
bone.keyframe_insert("rotation_euler", frame=40)
export_and_check(tube, "armature")

# A mesh whose topology changes is refused, naming the frame, and no file is left.
scene = fresh_scene()
bpy.ops.mesh.primitive_uv_sphere_add()
sphere = bpy.context.active_object
decimate = sphere.modifiers.new("Decimate", "DECIMATE")
decimate.ratio = 1.0
decimate.keyframe_insert("ratio", frame=1)
decimate.ratio = 0.3
decimate.keyframe_insert("ratio", frame=10)
bad = os.path.join(work, "changing.ltmc")
refused = refusal(bpy.ops.export_scene.ltmc, filepath=bad, frame_start=1, frame_end=10)
check(refused is not None and "topology" in refused and "at frame" in refused,
      "a mesh that changes its topology is refused, naming the frame (%s)" % (refused or "").strip())
check(not os.path.exists(bad), "and no file is left")

# --- Import: the sample's file, played on the timeline. ---
scene = fresh_scene()
expected = decoded(sample_ltmc)
started = time.perf_counter()
check(bpy.ops.import_scene.ltmc(filepath=sample_ltmc) == {"FINISHED"}, "import finishes")
print("     import: %.3f s to the first frame" % (time.perf_counter() - started))
obj = bpy.context.active_object
check(obj is not None and len(obj.data.vertices) == expected.shape[1], "the object has the file's vertices")
check(tuple(obj.location) == (0, 0, 0) and tuple(obj.rotation_euler) == (0, 0, 0) and tuple(obj.scale) == (1, 1, 1),
      "at the origin, with no rotation or scale")
check(scene.frame_end - scene.frame_start + 1 == expected.shape[0], "the scene's range is the file's frames")
check(obj.data.shape_keys is None, "the frames are not expanded into shape keys")
check(len(obj.data.uv_layers) == 0, "a file without UVs gives no UV map")
for f in [0, 1, 2, 17, 5, 39, 38, 0, 20, 21, 22]:
    scene.frame_set(scene.frame_start + f)
    got = evaluated_positions(obj)
    check(np.array_equal(got, expected[f]), "scene frame %d shows file frame %d, bit for bit" % (scene.frame_start + f, f))
started = time.perf_counter()
for f in range(scene.frame_start, scene.frame_end + 1):
    scene.frame_set(f)
print("     scrub: %.1f frames per second" % (expected.shape[0] / (time.perf_counter() - started)))

# Not matching the scene: the scene's time maps onto the file's (a 60 fps scene shows file frame
# round(offset * fps_file / 60)).
scene = fresh_scene()
scene.render.fps, scene.render.fps_base = 60, 1
bpy.ops.import_scene.ltmc(filepath=sample_ltmc, match_scene=False)
obj = bpy.context.active_object
check(scene.render.fps == 60 and scene.frame_end == 40, "match_scene=False leaves the scene's rate and range")
scene.frame_set(scene.frame_start + 20)
check(np.array_equal(evaluated_positions(obj), expected[10]), "scene frame 21 at 60 fps shows file frame 10 (30 fps)")

# A damaged file is refused with a message.
damaged = os.path.join(work, "damaged.ltmc")
data = bytearray(open(sample_ltmc, "rb").read())
data[8:12] = b"\xff\xff\xff\xff"
open(damaged, "wb").write(bytes(data))
message = refusal(bpy.ops.import_scene.ltmc, filepath=damaged)
check(message is not None and "LTMC import" in message, "a damaged file is refused with a message (%s)" % (message or "").strip())

# --- Import of texture coordinates: the sample made textured (a projection and a seam). ---
scene = fresh_scene()
check(bpy.ops.import_scene.ltmc(filepath=textured_ltmc) == {"FINISHED"}, "textured sample: imports")
textured = bpy.context.active_object
compare_uvs(*obj_triangles_and_uvs(textured_obj), textured, "textured sample")
scene.frame_set(scene.frame_start + 5)
check(textured.data.uv_layers.active is not None and len(textured.data.uv_layers) == 1,
      "textured sample: the UV map stays when the frames play")
if textured.data.uv_layers:
    pairs = set(zip(loop_vertices(textured.data).tolist(), map(tuple, loop_uvs(textured.data).tolist())))
    seams = len(pairs) - len({v for v, _ in pairs})
    check(seams > 0, "textured sample: the UV map keeps the seam (%d vertices with two UVs)" % seams)

# The imported textured sample exported again, at 16 bits: its seam and UVs come back within half a
# 16-bit step of the imported ones.
imported_triangles = loop_vertices(textured.data).reshape(-1, 3)
imported_uvs = loop_uvs(textured.data).reshape(-1, 3, 2)
again_path = os.path.join(work, "textured-again.ltmc")
bpy.context.view_layer.objects.active = textured
check(bpy.ops.export_scene.ltmc(filepath=again_path, frame_start=scene.frame_start, frame_end=scene.frame_end,
                                uv_bits=16) == {"FINISHED"}, "textured sample: exports again, at uv_bits=16")
info = file_info(again_path)
check(info.get("uv_bits") == 16 and info.get("uv_count", 0) > 0, "textured sample: the file has 16-bit UVs")
scene = fresh_scene()
bpy.ops.import_scene.ltmc(filepath=again_path)
compare_uvs(imported_triangles, imported_uvs, bpy.context.active_object, "textured sample again", bits=16)

# The 1.5 conformance vector with a seam: the reference UVs per corner, bit for bit.
scene = fresh_scene()
check(bpy.ops.import_scene.ltmc(filepath=vector_ltmc) == {"FINISHED"}, "1.5 vector: imports")
vector = bpy.context.active_object
reference = np.fromfile(vector_uv_raw, dtype="<f4").reshape(-1, 2)
if vector.data.uv_layers:
    got = loop_uvs(vector.data)
    check(got.shape == reference.shape and np.array_equal(got, reference),
          "1.5 vector: the UV map is the reference's at every loop (%d), bit for bit" % len(reference))
else:
    check(False, "1.5 vector: the imported mesh has a UV map")

print("%d failures" % len(failures))
sys.exit(1 if failures else 0)
