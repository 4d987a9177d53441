"""Import: a mesh object with the file's faces whose vertices follow the file frame by frame.

The frames are not expanded into shape keys: a frame-change handler writes the frame due at the
scene's current frame into the mesh, from the frame cache (frame_cache.py, bounded by the add-on's
Frame Cache preference) or decoded from the file (the next one in order, or from the start of its
group when the timeline jumps, caching the frames on the way). The object keeps the file's path and
its mapping to the scene in custom properties, so a saved .blend plays again when reopened.
A file with texture coordinates (format 1.5) gives the mesh a UV map, UV_MAP_NAME, which does not
change from frame to frame.

The file's axes (axis_forward, axis_up; -Z and Y by default, as Blender's OBJ importer takes them)
become the object's rotation, not the vertices': Blender 3.4's OBJ importers (the C++ one and the
legacy Python one) do the same, the mesh keeps the file's coordinates bit for bit (as ltmc-dec
writes them), and a frame costs no more than before: the cache holds the decoder's frames and each
goes into the mesh as it is, with no per-vertex transform on every frame.
"""
import os

import bpy
import numpy as np
from bpy.app.handlers import persistent
from bpy.props import BoolProperty, StringProperty
from bpy_extras.io_utils import ImportHelper, orientation_helper

from . import axes, ltmc
from .frame_cache import MIB, FrameCache, group_start_hint

PATH_KEY = "ltmc_filepath"
START_KEY = "ltmc_frame_start"  # the scene frame of the file's frame 0
MATCH_KEY = "ltmc_match_scene"  # 1: file frame i is scene frame start + i; 0: mapped by time
UV_MAP_NAME = "UVMap"  # the UV map of a file with texture coordinates (Blender's default name)

DEFAULT_CACHE_MB = 256  # the Frame Cache preference's default: crane's 175 frames take 20 MB

# Open readers by object name: (path, reader, buffer). Reopened when the path changes.
_readers = {}
# Decoded frames of every imported object, by file path; its budget follows the preference.
frame_cache = FrameCache(DEFAULT_CACHE_MB * MIB)


def set_cache_budget(megabytes):
    """Bounds the frame cache to `megabytes` MB (1 MB = 2^20 bytes), evicting at once if over."""
    frame_cache.set_budget(megabytes * MIB)


def forget_file(path):
    """Drops what is cached or open of the file at `path` (written again by the exporter): the
    objects that play it read the new file from their next frame change."""
    path = os.path.abspath(bpy.path.abspath(path))
    frame_cache.forget(path)
    for name, (open_path, reader, _) in list(_readers.items()):
        if open_path == path:
            reader.close()
            del _readers[name]


def import_ltmc(context, filepath, match_scene=True, axis_forward=axes.DEFAULT_FORWARD, axis_up=axes.DEFAULT_UP):
    """Creates the object for `filepath` in the active collection, showing the frame due now, its
    rotation taking the file's axis_forward and axis_up to Blender's Y and Z. Returns the object.
    Raises ValueError for bad axes, ltmc.Error for a file that cannot be read, OSError if the
    codec's library cannot be loaded."""
    filepath = os.path.abspath(bpy.path.abspath(filepath))
    file_to_blender = axes.file_to_blender(axis_forward, axis_up)
    scene = context.scene
    forget_file(filepath)  # imported again: the file may have changed since
    # One mesh data block plays the file: a file whose topology changes is refused here, naming
    # the frame, rather than failing at that frame on the timeline.
    reader = ltmc.open(filepath, accept_topology_changes=False)
    try:
        faces = reader.faces
        first = reader.read(0)
    except BaseException:
        reader.close()
        raise
    fps, frame_count = reader.fps, reader.frame_count
    name = os.path.splitext(os.path.basename(filepath))[0] or "ltmc"
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(len(first))
    mesh.vertices.foreach_set("co", first.ravel())
    mesh.loops.add(faces.size)
    mesh.loops.foreach_set("vertex_index", faces.ravel().astype(np.int32))
    mesh.polygons.add(len(faces))
    mesh.polygons.foreach_set("loop_start", np.arange(0, faces.size, 3, dtype=np.int32))
    mesh.polygons.foreach_set("loop_total", np.full(len(faces), 3, dtype=np.int32))
    mesh.update(calc_edges=True)
    if reader.uvs is not None:
        # Loop 3j + k is corner k of face j in the reader's order, as uv_indices is.
        uv_map = mesh.uv_layers.new(name=UV_MAP_NAME)
        uv_map.data.foreach_set("uv", reader.uvs[reader.uv_indices.ravel()].ravel())
    obj = bpy.data.objects.new(name, mesh)
    obj.matrix_world = file_to_blender
    context.collection.objects.link(obj)
    obj[PATH_KEY] = filepath
    obj[START_KEY] = scene.frame_start
    obj[MATCH_KEY] = 1 if match_scene else 0
    if match_scene:
        whole = max(1, round(fps))
        scene.render.fps = whole
        scene.render.fps_base = whole / fps
        scene.frame_end = scene.frame_start + frame_count - 1
    for other in context.view_layer.objects:
        other.select_set(False)
    obj.select_set(True)
    context.view_layer.objects.active = obj
    # The reader goes on to play the object (it has decoded frame 0, which the mesh holds).
    cached = _readers.pop(obj.name, None)
    if cached:
        cached[1].close()
    _readers[obj.name] = (filepath, reader, np.empty((reader.vertex_count, 3), dtype=np.float32))
    frame_cache.put(filepath, 0, first)
    if file_frame(scene, obj, frame_count, fps) != 0:
        show_frame(scene, obj)
    return obj


def file_frame(scene, obj, frame_count, file_fps):
    """The file's frame that `obj` shows at the scene's current frame, held at the first and last."""
    offset = scene.frame_current - obj.get(START_KEY, scene.frame_start)
    if not obj.get(MATCH_KEY, 1):
        scene_fps = scene.render.fps / scene.render.fps_base
        offset = round(offset * file_fps / scene_fps)
    return min(max(int(offset), 0), frame_count - 1)


def _reader_for(obj):
    path = obj[PATH_KEY]
    cached = _readers.get(obj.name)
    if cached and cached[0] == path and not cached[1].closed:
        return cached
    if cached:
        cached[1].close()
    reader = ltmc.open(path, accept_topology_changes=False)
    cached = (path, reader, np.empty((reader.vertex_count, 3), dtype=np.float32))
    _readers[obj.name] = cached
    return cached


def decoded_frame(path, reader, index, buffer):
    """File frame `index` of `reader` (open on `path`): the cached one, else decoded and cached.
    Decoding goes on from where the reader is if that is in the frame's group, before it; else from
    the group's start (or as far back as the cache holds, if less), caching each frame on the way,
    which costs what seeking to the frame costs (the decoder goes through those frames anyway) and
    makes the steps back that follow cache hits. Without a cache the frame is decoded into `buffer`.
    Raises ltmc.Error if the file is damaged."""
    frame = frame_cache.get(path, index)
    if frame is not None:
        return frame
    fit = frame_cache.frames_that_fit(buffer.nbytes)
    if fit == 0:
        return reader.next_frame(buffer) if reader.tell() == index else reader.read(index, buffer)
    start = max(group_start_hint(reader.frame_count, reader.info["gop_length"], index), index - fit + 1)
    if not start <= reader.tell() <= index:
        reader.seek(start)
    while True:
        at = reader.tell()
        frame = reader.next_frame()
        if frame is None:  # frame_count said there was one
            raise ltmc.Error(ltmc.ERROR_MALFORMED, "the file ends before frame %d" % index)
        frame_cache.put(path, at, frame)
        if at == index:
            return frame


def show_frame(scene, obj):
    """Writes the file's frame due now into obj's mesh. A file that went missing or is damaged
    leaves the mesh as it was and says so once in the console."""
    try:
        path, reader, buffer = _reader_for(obj)
        if reader.vertex_count != len(obj.data.vertices):
            return
        i = file_frame(scene, obj, reader.frame_count, reader.fps)
        frame = decoded_frame(path, reader, i, buffer)
    except (ltmc.Error, OSError, IndexError) as e:
        _readers.pop(obj.name, None)
        print("LTMC: %s: %s" % (obj.name, e))
        return
    obj.data.vertices.foreach_set("co", frame.ravel())
    obj.data.update()


@persistent
def _on_frame_change(scene, depsgraph=None):
    for obj in scene.objects:
        if obj.type == "MESH" and PATH_KEY in obj:
            show_frame(scene, obj)


@persistent
def _on_load(*args):
    for _, reader, _ in _readers.values():
        reader.close()
    _readers.clear()
    frame_cache.clear()


def register_handlers():
    bpy.app.handlers.frame_change_pre.append(_on_frame_change)
    bpy.app.handlers.load_post.append(_on_load)


def unregister_handlers():
    for handlers, handler in ((bpy.app.handlers.frame_change_pre, _on_frame_change),
                              (bpy.app.handlers.load_post, _on_load)):
        if handler in handlers:
            handlers.remove(handler)
    _on_load()


@orientation_helper(axis_forward=axes.DEFAULT_FORWARD, axis_up=axes.DEFAULT_UP)
class ImportLTMC(bpy.types.Operator, ImportHelper):
    """Import an LTMC file: a mesh that plays the file's frames on the timeline"""

    bl_idname = "import_scene.ltmc"
    bl_label = "Import LTMC"
    bl_options = {"REGISTER", "UNDO"}
    filename_ext = ".ltmc"
    filter_glob: StringProperty(default="*.ltmc", options={"HIDDEN"})
    match_scene: BoolProperty(
        name="Match Scene",
        description="Set the scene's frame rate and frame range to the file's (file frame i at scene frame "
                    "start + i); otherwise map the scene's time onto the file's",
        default=True)

    def execute(self, context):
        try:
            import_ltmc(context, self.filepath, self.match_scene, self.axis_forward, self.axis_up)
        except (ltmc.Error, OSError, ValueError) as e:
            self.report({"ERROR"}, "LTMC import: %s" % e)
            return {"CANCELLED"}
        return {"FINISHED"}
