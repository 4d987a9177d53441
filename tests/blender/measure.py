"""Figures for the add-on, by hand (not in ctest; run with the add-on installed, as run.sh does):
  blender -b --factory-startup -P measure.py -- ADDON.zip LTMC_DEC CRANE.ltmc WORK
Import of a file (time to the first frame shown, the process's resident memory before and after,
and after a scrub), a scrub through all its frames (frames per second, median of 5), and the
export of a 10 000-vertex grid under a Wave modifier over 200 frames at kg=0.5 (seconds, bpvf, KG
against Blender's evaluated vertices)."""
import os
import statistics
import subprocess
import sys
import time

import bpy
import numpy as np

zip_path, ltmc_dec, crane, work = sys.argv[sys.argv.index("--") + 1:]


def rss_mib():
    for line in open("/proc/self/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


bpy.ops.preferences.addon_install(filepath=zip_path)
bpy.ops.preferences.addon_enable(module="io_scene_ltmc")
scene = bpy.context.scene
for obj in list(bpy.data.objects):
    bpy.data.objects.remove(obj)

before = rss_mib()
started = time.perf_counter()
bpy.ops.import_scene.ltmc(filepath=crane)
first = time.perf_counter() - started
after = rss_mib()
obj = bpy.context.active_object
frames = scene.frame_end - scene.frame_start + 1
rates = []
for _ in range(5):
    started = time.perf_counter()
    for f in range(scene.frame_start, scene.frame_end + 1):
        scene.frame_set(f)
    rates.append(frames / (time.perf_counter() - started))
print("import %s: %d vertices, %d frames: first frame after %.3f s; RSS %.1f MiB before, %.1f after import, "
      "%.1f after 5 scrubs" % (os.path.basename(crane), len(obj.data.vertices), frames, first, before, after, rss_mib()))
print("scrub: %.1f frames per second (median of 5: %s)" % (statistics.median(rates), ", ".join("%.1f" % r for r in rates)))

for o in list(bpy.data.objects):
    bpy.data.objects.remove(o)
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
bpy.ops.export_scene.ltmc(filepath=path, target="kg=0.5", frame_start=1, frame_end=200)
seconds = time.perf_counter() - started
got = np.frombuffer(subprocess.run([ltmc_dec, "--stream", path], check=True, capture_output=True).stdout,
                    dtype="<f4").reshape(expected.shape)
kg = 100 * np.linalg.norm(expected - got) / np.linalg.norm(expected - expected.mean(axis=1, keepdims=True))
print("export: %d vertices x 200 frames in %.1f s, %.3f bpvf, KG %.3f %%"
      % (expected.shape[1], seconds, 8 * os.path.getsize(path) / (200 * expected.shape[1]), kg))
