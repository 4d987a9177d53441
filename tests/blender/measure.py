"""Figures for the add-on, by hand (not in ctest; run with the add-on installed, as run.sh does):
  blender -b --factory-startup -P measure.py -- ADDON.zip LTMC_DEC CRANE.ltmc WORK [--scrub-only] [--runs N]
Import of a file (time to the first frame shown, the process's resident memory before and after,
and after the scrubs); scrubs through all its frames forward, backward and in a random order (a
fixed seed), each in frames per second, median of N runs (5 by default). Each run imports the file
again and times two passes: "cold", the first pass after the import (what an add-on with a frame
cache decodes as it goes), and "warm", the same order again at once. Then, unless --scrub-only, the
export of a 10 000-vertex grid under a Wave modifier over 200 frames at kg=0.5 (seconds, bpvf, KG
against Blender's evaluated vertices)."""
import os
import random
import statistics
import subprocess
import sys
import time

import bpy
import numpy as np

arguments = sys.argv[sys.argv.index("--") + 1:]
zip_path, ltmc_dec, crane, work = arguments[:4]
scrub_only = "--scrub-only" in arguments
runs = int(arguments[arguments.index("--runs") + 1]) if "--runs" in arguments else 5


def rss_mib():
    for line in open("/proc/self/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def remove_objects():
    for o in list(bpy.data.objects):
        bpy.data.objects.remove(o)
    for m in list(bpy.data.meshes):
        bpy.data.meshes.remove(m)


def timed_pass(scene, order):
    started = time.perf_counter()
    for f in order:
        scene.frame_set(f)
    return len(order) / (time.perf_counter() - started)


bpy.ops.preferences.addon_install(filepath=zip_path)
bpy.ops.preferences.addon_enable(module="io_scene_ltmc")
scene = bpy.context.scene
remove_objects()

before = rss_mib()
started = time.perf_counter()
bpy.ops.import_scene.ltmc(filepath=crane)
first = time.perf_counter() - started
after = rss_mib()
obj = bpy.context.active_object
print("import %s: %d vertices, %d frames: first frame after %.3f s; RSS %.1f MiB before, %.1f after import"
      % (os.path.basename(crane), len(obj.data.vertices), scene.frame_end - scene.frame_start + 1, first, before,
         after))
forward = list(range(scene.frame_start, scene.frame_end + 1))
orders = {"forward": forward, "backward": forward[::-1], "random": random.Random(1).sample(forward, len(forward))}
for name, order in orders.items():
    cold, warm = [], []
    for _ in range(runs):
        remove_objects()
        bpy.ops.import_scene.ltmc(filepath=crane)
        cold.append(timed_pass(scene, order))
        warm.append(timed_pass(scene, order))
    print("scrub %-8s cold %6.1f fps, warm %6.1f fps (medians of %d: cold %s; warm %s)"
          % (name, statistics.median(cold), statistics.median(warm), runs, ", ".join("%.1f" % r for r in cold),
             ", ".join("%.1f" % r for r in warm)))
print("RSS %.1f MiB after the scrubs" % rss_mib())
if scrub_only:
    sys.exit(0)

remove_objects()
scene.frame_start, scene.frame_end = 1, 200
scene.render.fps, scene.render.fps_base = 30, 1
bpy.ops.mesh.primitive_grid_add(x_subdivisions=100, y_subdivisions=100, size=2)
grid = bpy.context.active_object
wave = grid.modifiers.new("Wave", "WAVE")
wave.height, wave.width, wave.speed = 0.2, 0.6, 0.05
expected = []
for f in range(1, 201):
    scene.frame_set(f)
    evaluated = grid.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = evaluated.to_mesh()
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    evaluated.to_mesh_clear()
    expected.append(co.reshape(-1, 3))
expected = np.stack(expected).astype(np.float64)
path = os.path.join(work, "grid-200.ltmc")
started = time.perf_counter()
# The file's axes as Blender's (the add-on's axis options, where it has them), so that the file
# compares with the evaluated vertices as they are.
axes = {"axis_forward": "Y", "axis_up": "Z"} if "axis_up" in bpy.ops.export_scene.ltmc.get_rna_type().properties else {}
bpy.ops.export_scene.ltmc(filepath=path, target="kg=0.5", frame_start=1, frame_end=200, **axes)
seconds = time.perf_counter() - started
got = np.frombuffer(subprocess.run([ltmc_dec, "--stream", path], check=True, capture_output=True).stdout,
                    dtype="<f4").reshape(expected.shape)
kg = 100 * np.linalg.norm(expected - got) / np.linalg.norm(expected - expected.mean(axis=1, keepdims=True))
print("export: %d vertices x 200 frames in %.1f s, %.3f bpvf, KG %.3f %%"
      % (expected.shape[1], seconds, 8 * os.path.getsize(path) / (200 * expected.shape[1]), kg))
