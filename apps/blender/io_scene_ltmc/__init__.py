"""LTMC for Blender: File > Import > LTMC plays a .ltmc file on the timeline, streamed from the file,
and File > Export > LTMC encodes the active object's evaluated mesh over a frame range.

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

from . import exporter, importer


def _import_menu(self, context):
    self.layout.operator(importer.ImportLTMC.bl_idname, text="LTMC (.ltmc)")


def _export_menu(self, context):
    self.layout.operator(exporter.ExportLTMC.bl_idname, text="LTMC (.ltmc)")


def register():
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
