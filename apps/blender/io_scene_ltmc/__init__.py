"""LTMC for Blender: File > Import > LTMC plays a .ltmc file on the timeline, streamed from the file,
and File > Export > LTMC encodes the active object's evaluated mesh over a frame range. Both take
the file's axes as Blender's OBJ importer and exporter do (forward -Z, up Y by default). The add-on's
preference Frame Cache bounds the memory that keeps decoded frames for scrubbing.

The codec is the `ltmc` Python module (ctypes over libltmc and libltmc_enc), which the add-on's zip
(apps/blender/build.sh) carries in this folder with the native libraries for Linux x86-64.
"""
bl_info = {
    "name": "LTMC animated meshes",
    "author": "LTMC",
    "version": (0, 2, 0),
    "blender": (3, 4, 0),
    "location": "File > Import > LTMC (.ltmc), File > Export > LTMC (.ltmc)",
    "description": "Import and export LTMC files: animated triangle meshes, compressed",
    "category": "Import-Export",
}

import bpy
from bpy.props import IntProperty

from . import exporter, importer


def _cache_budget_changed(preferences, context):
    importer.set_cache_budget(preferences.cache_mb)


class LTMCPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    cache_mb: IntProperty(
        name="Frame Cache (MB)",
        description="Memory for decoded frames, shared by every imported LTMC object, so that the timeline "
                    "plays and scrubs backwards without decoding again; the least recently shown frames go "
                    "first when it is full. 0: no cache (each frame is decoded as it is shown)",
        default=importer.DEFAULT_CACHE_MB, min=0, soft_max=8192,
        update=_cache_budget_changed)

    def draw(self, context):
        self.layout.prop(self, "cache_mb")


def _import_menu(self, context):
    self.layout.operator(importer.ImportLTMC.bl_idname, text="LTMC (.ltmc)")


def _export_menu(self, context):
    self.layout.operator(exporter.ExportLTMC.bl_idname, text="LTMC (.ltmc)")


def register():
    bpy.utils.register_class(LTMCPreferences)
    addon = bpy.context.preferences.addons.get(__package__)
    if addon is not None and addon.preferences is not None:  # saved preferences from an earlier session
        importer.set_cache_budget(addon.preferences.cache_mb)
    bpy.utils.register_class(importer.ImportLTMC)
    bpy.utils.register_class(exporter.ExportLTMC)
    bpy.types.TOPBAR_MT_file_import.append(_import_menu)
    bpy.types.TOPBAR_MT_file_export.append(_export_menu)
    importer.register_handlers()


def unregister():
    importer.unregister_handlers()
    bpy.types.TOPBAR_MT_file_export.remove(_export_menu)
    bpy.types.TOPBAR_MT_file_import.remove(_import_menu)
    bpy.utils.unregister_class(exporter.ExportLTMC)
    bpy.utils.unregister_class(importer.ImportLTMC)
    bpy.utils.unregister_class(LTMCPreferences)
