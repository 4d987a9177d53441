"""Export: the active object's evaluated mesh over a frame range (so modifiers, armatures, shape
keys, cloth and soft body all count), encoded in this process through the encoder library as the
frames are evaluated. The active UV map, if the mesh has one, goes into the file as its texture
coordinates (format 1.5), taken from the first frame: they are sent once.

The vertices go into the file in world coordinates turned to the file's axes (axis_forward,
axis_up; -Z and Y by default), as Blender's OBJ exporter writes them: the importer puts the file's
axes into the object's rotation, so exporting an imported object gives the file's own coordinates
back, and the object's own animation (its location, rotation, parents) is part of the frames."""
import bpy
import numpy as np
from bpy.props import BoolProperty, IntProperty, StringProperty
from bpy_extras.io_utils import ExportHelper, orientation_helper

from . import axes, importer, ltmc


class TopologyChanged(ValueError):
    pass


def _triangles(mesh):
    mesh.calc_loop_triangles()
    triangles = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", triangles)
    return triangles.reshape(-1, 3)


def _triangle_uvs(mesh):
    """The active UV map's u v at each corner of mesh.loop_triangles (as _triangles gives them),
    an (M, 3, 2) float32 array; None if the mesh has no UV map."""
    uv_map = mesh.uv_layers.active
    if uv_map is None:
        return None
    per_loop = np.empty(len(mesh.loops) * 2, dtype=np.float32)
    uv_map.data.foreach_get("uv", per_loop)
    loops = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("loops", loops)  # the loops of "vertices", corner by corner
    return per_loop.reshape(-1, 2)[loops].reshape(-1, 3, 2)


def evaluated_frames(context, obj, frame_start, frame_end, progress=None, uvs=None, to_file=None):
    """Yields (faces, positions) for each scene frame of the range: the evaluated mesh's triangles
    ((M, 3), the same every frame) and vertex positions ((V, 3) float32): `to_file` (a 4x4 matrix,
    as axes.blender_to_file gives) times the object's world matrix at that frame times the object
    coordinates; object coordinates if `to_file` is None. A matrix that mirrors (a negative scale)
    reverses the triangles' corners, so that their fronts stay outside.
    If `uvs` is a list, the first frame's active UV map per corner of the triangles ((M, 3, 2)
    float32, or None without a UV map) is appended to it before the first frame is yielded.
    Raises TopologyChanged naming the frame where the vertices or triangles differ from the first."""
    scene = context.scene
    first_triangles = faces = None
    for k, frame in enumerate(range(frame_start, frame_end + 1)):
        scene.frame_set(frame)
        evaluated = obj.evaluated_get(context.evaluated_depsgraph_get())
        mesh = evaluated.to_mesh()
        try:
            triangles = _triangles(mesh)
            frame_uvs = _triangle_uvs(mesh) if uvs is not None and first_triangles is None else None
            positions = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
            mesh.vertices.foreach_get("co", positions)
        finally:
            evaluated.to_mesh_clear()
        positions = positions.reshape(-1, 3)
        if to_file is not None:
            # In double precision, rounded once: an imported object's rotation (pi/2 in float32)
            # and the inverse conversion cancel to within 1e-7, below a float32 step near 1.
            matrix = np.array(to_file @ evaluated.matrix_world, dtype=np.float64)
            positions = (positions @ matrix[:3, :3].T + matrix[:3, 3]).astype(np.float32)
        if first_triangles is None:
            if len(triangles) == 0:
                raise TopologyChanged("%s has no faces at frame %d" % (obj.name, frame))
            first_triangles, vertex_count = triangles, len(positions)
            mirrored = to_file is not None and np.linalg.det(matrix[:3, :3]) < 0
            faces = triangles[:, ::-1].copy() if mirrored else triangles
            if uvs is not None:
                uvs.append(frame_uvs[:, ::-1].copy() if mirrored and frame_uvs is not None else frame_uvs)
        elif len(positions) != vertex_count or not np.array_equal(triangles, first_triangles):
            raise TopologyChanged("%s changes its topology at frame %d (%d vertices, %d triangles; at frame %d: "
                                  "%d, %d): LTMC needs the same mesh in every frame"
                                  % (obj.name, frame, len(positions), len(triangles), frame_start,
                                     vertex_count, len(first_triangles)))
        if progress:
            progress(k)
        yield faces, positions


def export_ltmc(context, filepath, obj, frame_start, frame_end, target=None, uvs=True,
                axis_forward=axes.DEFAULT_FORWARD, axis_up=axes.DEFAULT_UP, **options):
    """Encodes obj over the scene frames frame_start..frame_end into `filepath`, which takes the
    file only once it is whole, in world coordinates turned to the file's axis_forward and axis_up;
    with `uvs`, the active UV map of the first frame's evaluated mesh too, if it has one (a mesh
    without one gives the file it gave before UVs were carried). `options` are ltmc.Encoder's
    (uv_bits among them). Returns the encoder's stats. Raises TopologyChanged, ltmc.Error,
    ValueError for bad options or axes, OSError if the encoder library cannot be loaded."""
    scene = context.scene
    if frame_end < frame_start:
        raise ValueError("the frame range %d..%d is empty" % (frame_start, frame_end))
    to_file = axes.blender_to_file(axis_forward, axis_up)
    fps = scene.render.fps / scene.render.fps_base
    window_manager = context.window_manager
    window_manager.progress_begin(0, frame_end - frame_start + 1)
    current = scene.frame_current
    encoder = None
    first_uvs = [] if uvs else None
    try:
        for faces, positions in evaluated_frames(context, obj, frame_start, frame_end, window_manager.progress_update,
                                                 first_uvs, to_file):
            if encoder is None:
                encoder = ltmc.Encoder(filepath, faces, len(positions), fps=fps, target=target or None,
                                       uvs=first_uvs[0] if first_uvs else None, **options)
            encoder.push(positions)
        stats = encoder.close()
        importer.forget_file(filepath)  # an object importing this path plays the new file
        return stats
    except BaseException:
        if encoder is not None:
            encoder.abandon()  # filepath is left as it was
        raise
    finally:
        window_manager.progress_end()
        scene.frame_set(current)


@orientation_helper(axis_forward=axes.DEFAULT_FORWARD, axis_up=axes.DEFAULT_UP)
class ExportLTMC(bpy.types.Operator, ExportHelper):
    """Export the active object's animated mesh as an LTMC file"""

    bl_idname = "export_scene.ltmc"
    bl_label = "Export LTMC"
    filename_ext = ".ltmc"
    filter_glob: StringProperty(default="*.ltmc", options={"HIDDEN"})
    target: StringProperty(
        name="Target",
        description="The quality or size to meet: kg=P (KG error, percent), normal=D (degrees), vertex=E "
                    "(mean edges) or bpvf=B; empty for the fixed default settings",
        default="kg=0.5")
    frame_start: IntProperty(name="Start", description="First frame (default: the scene's)")
    frame_end: IntProperty(name="End", description="Last frame (default: the scene's)")
    uvs: BoolProperty(
        name="UVs",
        description="Carry the active UV map (of the first frame) as the file's texture coordinates",
        default=True)
    uv_bits: IntProperty(
        name="UV Bits",
        description="Bits per UV axis: each is quantised to 2^bits - 1 steps over its range",
        default=12, min=1, max=24)

    def invoke(self, context, event):
        self.frame_start, self.frame_end = context.scene.frame_start, context.scene.frame_end
        return ExportHelper.invoke(self, context, event)

    def execute(self, context):
        obj = context.active_object
        if obj is None or obj.type not in {"MESH", "CURVE", "SURFACE", "META", "FONT"}:
            self.report({"ERROR"}, "LTMC export: the active object is not a mesh")
            return {"CANCELLED"}
        scene = context.scene
        start = self.frame_start if self.properties.is_property_set("frame_start") else scene.frame_start
        end = self.frame_end if self.properties.is_property_set("frame_end") else scene.frame_end
        try:
            stats = export_ltmc(context, self.filepath, obj, start, end, self.target, uvs=self.uvs,
                                axis_forward=self.axis_forward, axis_up=self.axis_up, uv_bits=self.uv_bits)
        except (TopologyChanged, ltmc.Error, ValueError, TypeError, OSError) as e:
            self.report({"ERROR"}, "LTMC export: %s" % e)
            return {"CANCELLED"}
        uv_bytes = stats.parts["uv_bytes"]
        self.report({"INFO"}, "LTMC export: %d frames, %d bytes%s"
                    % (end - start + 1, stats.bytes, " (UVs: %d bytes)" % uv_bytes if uv_bytes else ""))
        return {"FINISHED"}
