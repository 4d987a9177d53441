"""Renders a .ltmc file imported with the add-on's defaults (forward -Z, up Y) in Blender, headless,
with Workbench, to a PNG: docs/blender-crane.png is crane at its frame 90, made with
  build=build-blender; work=$(mktemp -d)
  bash apps/blender/build.sh $work/io_scene_ltmc.zip $build
  /work/shared/data/unpack crane && $build/apps/ltmc-enc ~/.cache/ltmc-data/crane -o $work/crane.ltmc
  HOME=$work BLENDER_USER_CONFIG=$work/config BLENDER_USER_SCRIPTS=$work/scripts \\
    blender -b --factory-startup --python-exit-code 1 -P tests/blender/render_crane.py -- \\
    $work/io_scene_ltmc.zip $work/crane.ltmc docs/blender-crane.png 90
(the add-on goes into the throwaway user folder $work, not the machine's Blender).
The camera looks along Blender's +Y (its front view) at the object's world bounding box, slightly
from above, and a floor lies under the object's lowest point: a file that is not turned upright
lies on the floor or stands on its side."""
import math
import sys

import bpy
from mathutils import Vector

arguments = sys.argv[sys.argv.index("--") + 1:]
if len(arguments) not in (3, 4):
    sys.exit("usage: render_crane.py -- ADDON.zip FILE.ltmc OUT.png [FRAME]")
zip_path, ltmc_path, png_path = arguments[:3]
frame = int(arguments[3]) if len(arguments) == 4 else 1

bpy.ops.preferences.addon_install(filepath=zip_path)
bpy.ops.preferences.addon_enable(module="io_scene_ltmc")
for obj in list(bpy.data.objects):
    bpy.data.objects.remove(obj)
scene = bpy.context.scene
bpy.ops.import_scene.ltmc(filepath=ltmc_path)  # the defaults: forward -Z, up Y
subject = bpy.context.active_object
scene.frame_set(min(max(scene.frame_start + frame, scene.frame_start), scene.frame_end))
bpy.context.view_layer.update()

corners = [subject.matrix_world @ Vector(c) for c in subject.bound_box]
low = Vector([min(c[i] for c in corners) for i in range(3)])
high = Vector([max(c[i] for c in corners) for i in range(3)])
centre, size = (low + high) / 2, (high - low).length

bpy.ops.mesh.primitive_plane_add(size=4 * size, location=(centre.x, centre.y, low.z))
camera_data = bpy.data.cameras.new("camera")
camera_data.lens = 50
camera = bpy.data.objects.new("camera", camera_data)
scene.collection.objects.link(camera)
pitch = math.radians(10)  # a little from above, so that the floor shows
distance = 1.25 * size / (2 * math.tan(camera_data.angle / 2))
camera.location = centre + Vector((0, -distance * math.cos(pitch), distance * math.sin(pitch)))
camera.rotation_euler = (math.pi / 2 - pitch, 0, 0)  # looking along +Y, tilted down by the pitch
scene.camera = camera

scene.render.engine = "BLENDER_WORKBENCH"
scene.display.shading.light = "STUDIO"
scene.display.shading.color_type = "SINGLE"
scene.display.shading.show_shadows = True
scene.display.shading.show_cavity = True
scene.render.resolution_x, scene.render.resolution_y = 480, 600
scene.render.resolution_percentage = 100
scene.render.image_settings.file_format = "PNG"
scene.render.image_settings.color_mode = "RGB"  # no alpha, and the most compression: a smaller file in git
scene.render.image_settings.compression = 100
scene.render.filepath = png_path
bpy.ops.render.render(write_still=True)
print("render_crane: %s, %s at file frame %d, world box %s to %s"
      % (png_path, subject.name, scene.frame_current - scene.frame_start, tuple(round(v, 3) for v in low),
         tuple(round(v, 3) for v in high)))
