"""The Blender add-on as a user runs it, in Blender itself (run by tests/blender/run.sh):
  blender -b --factory-startup --python-exit-code 1 -P test_addon.py -- ADDON.zip LTMC_DEC SAMPLE.ltmc WORK \
      TEXTURED.obj TEXTURED.ltmc VECTOR.ltmc VECTOR.uv.raw SEGMENTED.ltmc
It installs the add-on from its zip, exports objects animated here (a keyframed Wave modifier, an
armature) and checks the file's frames, decoded by ltmc-dec, against Blender's evaluated vertices in
world coordinates turned to the file's axes (forward -Z, up Y by default: file x y z = world x z -y);
then imports a .ltmc and checks Blender's evaluated vertices, at frames in and out of order,
forwards, backwards and at random, with the frame cache's budget at its default, at 1 MB (smaller
than the file's frames) and at 0, against ltmc-dec --stream, bit for bit, and the cache within its
budget; the object's world coordinates are the file's turned to Blender's axes (world x y z = file
x -z y by default), and exporting the imported object gives the file's coordinates back.
A sequence whose last group holds one frame exports (3 frames at gop 2, at the default target).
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
 vector_uv_raw, segmented_ltmc) = sys.argv[sys.argv.index("--") + 1:]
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


def world_positions(obj):
    """obj's evaluated vertices in world coordinates, (V, 3) float64."""
    matrix = np.array(obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).matrix_world, dtype=np.float64)
    return evaluated_positions(obj).astype(np.float64) @ matrix[:3, :3].T + matrix[:3, 3]


def world_to_default_file_axes(world):
    """Blender's world coordinates (Z up, Y forward) as a file's at the default axes (forward -Z,
    up Y, as Blender's OBJ exporter writes): x z -y."""
    return np.stack([world[..., 0], world[..., 2], -world[..., 1]], axis=-1)


def default_file_axes_to_world(file):
    """The inverse: a file's x y z at the default axes are Blender's x -z y."""
    return np.stack([file[..., 0], -file[..., 2], file[..., 1]], axis=-1)


def close_to(a, b, relative=1e-6):
    """a and b agree within `relative` of b's largest coordinate (the float32 rounding of a rotation
    by pi/2 that is not exactly one)."""
    return a.shape == b.shape and np.abs(a - b).max() <= relative * np.abs(b).max()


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
    """Exports obj over `frames` at the default axes, then compares the file with Blender's
    evaluated vertices in world coordinates turned to the file's axes."""
    scene = bpy.context.scene
    expected = []
    for f in range(frames[0], frames[1] + 1):
        scene.frame_set(f)
        expected.append(world_to_default_file_axes(world_positions(obj)))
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
grid.location = (3, 0, 0)  # world coordinates are what is exported, as Blender's OBJ exporter writes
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
check(info.get("uv_count", 0) > 0 and info["version"] == "1.8",  # every file written is 1.8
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
check(info.get("uv_count", 0) == 0 and info["version"] == "1.8",
      "uvs=False: a 1.8 file without UVs (%s)" % info["version"])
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

# A sequence whose last group holds one frame (3 frames at gop 2) exports at the default target
# (its encoder divided by the group's zero intermediate frames, and SIGFPE ended Blender).
scene = fresh_scene()
bpy.ops.mesh.primitive_grid_add(x_subdivisions=8, y_subdivisions=8, size=2)
short = bpy.context.active_object
short_wave = short.modifiers.new("Wave", "WAVE")
short_wave.height = 0.2
short_path = os.path.join(work, "one-frame-group.ltmc")
exporter_module = sys.modules["io_scene_ltmc.exporter"]
exporter_module.export_ltmc(bpy.context, short_path, short, 1, 3, target="kg=0.5", gop=2)
info = file_info(short_path)
check(info["frames"] == 3 and [g["frames"] for g in info["gops"]] == [2, 1],
      "3 frames at gop 2, kg=0.5: the export finishes, its last group one frame (%s)"
      % [g["frames"] for g in info["gops"]])
check(decoded(short_path).shape == (3, len(short.data.vertices), 3), "and the file decodes to its 3 frames")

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
check(tuple(obj.location) == (0, 0, 0) and tuple(obj.scale) == (1, 1, 1), "at the origin, with no scale")
# The default axes (forward -Z, up Y) stand a Y-up file up in Blender's Z-up world.
check(close_to(world_positions(obj), default_file_axes_to_world(expected[0].astype(np.float64))),
      "at the default axes the world coordinates are the file's x -z y (its up, y, is Blender's z)")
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

# Scrubbing backwards and at random shows what playing forwards does, frame for frame, whatever the
# frame cache holds: everything (the default budget), part (1 MB: fewer frames than the file's, so
# frames are evicted and decoded again) or nothing (0).
addon_preferences = bpy.context.preferences.addons["io_scene_ltmc"].preferences
frame_cache = sys.modules["io_scene_ltmc.importer"].frame_cache
frame_bytes = expected[0].nbytes
check(addon_preferences.cache_mb == 256, "the Frame Cache preference is 256 MB by default")
random_order = np.random.default_rng(7).permutation(expected.shape[0]).tolist()


def scrub_matches(order, what):
    started = time.perf_counter()
    wrong = []
    for f in order:
        scene.frame_set(scene.frame_start + f)
        if not np.array_equal(evaluated_positions(obj), expected[f]):
            wrong.append(f)
    check(not wrong, "%s: every frame is ltmc-dec's, bit for bit (%d frames in %.2f s%s)"
          % (what, len(order), time.perf_counter() - started, "; wrong: %s" % wrong[:8] if wrong else ""))


scrub_matches(range(expected.shape[0] - 1, -1, -1), "scrub backwards, default budget")
scrub_matches(random_order, "scrub at random, default budget")
cached = [frame_cache.get(obj["ltmc_filepath"], f) for f in range(expected.shape[0])]
check(all(c is not None and np.array_equal(c, e) for c, e in zip(cached, expected)),
      "the default budget keeps every frame of the file, as decoded (%d frames, %d bytes in all)"
      % (len(frame_cache), frame_cache.bytes))
addon_preferences.cache_mb = 1
fit = (1 << 20) // frame_bytes
check(fit < expected.shape[0], "1 MB holds fewer frames than the file (%d of %d)" % (fit, expected.shape[0]))
check(frame_cache.bytes <= 1 << 20 and len(frame_cache) <= fit,
      "lowering the budget to 1 MB evicts at once (%d bytes)" % frame_cache.bytes)
scrub_matches(range(expected.shape[0] - 1, -1, -1), "scrub backwards, 1 MB")
scrub_matches(random_order, "scrub at random, 1 MB")
scrub_matches(range(expected.shape[0]), "play forwards, 1 MB")
check(frame_cache.bytes <= 1 << 20 and len(frame_cache) == fit,
      "the cache fills up to its 1 MB budget and no further (%d frames, %d bytes)" % (len(frame_cache), frame_cache.bytes))
addon_preferences.cache_mb = 0
check(len(frame_cache) == 0 and frame_cache.bytes == 0, "a budget of 0 empties the cache")
scrub_matches(range(expected.shape[0] - 1, -1, -1), "scrub backwards, no cache")
check(len(frame_cache) == 0, "and keeps nothing")
addon_preferences.cache_mb = 256

# Export of the imported object at the default axes gives the file's coordinates back: what goes
# into the encoder is the file's frames to within float32 rounding, and the file decodes within its
# target of them. At other axes (forward X, up -Y) too.
exporter, addon_axes = sys.modules["io_scene_ltmc.exporter"], sys.modules["io_scene_ltmc.axes"]
round_trip = [positions for _, positions in exporter.evaluated_frames(bpy.context, obj, scene.frame_start,
                                                                        scene.frame_end,
                                                                        to_file=addon_axes.blender_to_file())]
check(close_to(np.stack(round_trip).astype(np.float64), expected.astype(np.float64)),
      "round trip at the default axes: the exporter's frames are the file's (within 1e-6 of its extent)")
round_trip_path = os.path.join(work, "round-trip.ltmc")
bpy.context.view_layer.objects.active = obj
started = time.perf_counter()
check(bpy.ops.export_scene.ltmc(filepath=round_trip_path, frame_start=scene.frame_start,
                                frame_end=scene.frame_start + 11) == {"FINISHED"}, "round trip: the export finishes")
again = decoded(round_trip_path)
kg = kg_percent(expected[:12].astype(np.float64), again) if again.shape == expected[:12].shape else float("inf")
check(kg <= 0.5 * 1.05, "round trip: the exported file decodes to the imported file's frames within kg=0.5 (KG %.3f %%, "
      "%.2f s)" % (kg, time.perf_counter() - started))
scene = fresh_scene()
bpy.ops.import_scene.ltmc(filepath=sample_ltmc, axis_forward="X", axis_up="-Y")
obj = bpy.context.active_object
scene.frame_set(scene.frame_start + 3)
file_x, file_y, file_z = expected[3].astype(np.float64).T
# A file whose forward is X and up -Y: its x is Blender's forward (y), its -y Blender's up (z), and
# right-handed, its -z Blender's x.
check(close_to(world_positions(obj), np.stack([-file_z, file_x, -file_y], axis=1)),
      "forward X, up -Y: the world coordinates are the file's -z x -y")
frames = [p for _, p in exporter.evaluated_frames(bpy.context, obj, scene.frame_start, scene.frame_start + 3,
                                                   to_file=addon_axes.blender_to_file("X", "-Y"))]
check(close_to(np.stack(frames).astype(np.float64), expected[:4].astype(np.float64)),
      "round trip at forward X, up -Y: the exporter's frames are the file's")
scene = fresh_scene()
bpy.ops.import_scene.ltmc(filepath=sample_ltmc, axis_forward="Y", axis_up="Z")
check(np.array_equal(world_positions(bpy.context.active_object), expected[0].astype(np.float64)),
      "forward Y, up Z (Blender's own axes): the world coordinates are the file's, exactly")
try:
    sys.modules["io_scene_ltmc.importer"].import_ltmc(bpy.context, sample_ltmc, axis_forward="Z", axis_up="-Z")
    message = None
except ValueError as e:
    message = str(e)
check(message is not None and "same axis" in message,
      "import_ltmc refuses forward and up on the same axis with a message (%s)" % message)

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

# A file whose topology changes (format 1.8: the sample, then the textured sample) is refused at
# import, naming the frame, since one mesh data block plays it.
message = refusal(bpy.ops.import_scene.ltmc, filepath=segmented_ltmc)
check(message is not None and "topology changes at frame 40" in message,
      "a file whose topology changes is refused, naming the frame (%s)" % (message or "").strip())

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
