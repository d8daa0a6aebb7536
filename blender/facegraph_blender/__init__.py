"""facegraph for Blender: retarget a source facial animation onto a target shape-key rig with
supplemental shapes (Kim et al., EG 2011), from the 3D view's sidebar (N > Facegraph)."""

bl_info = {
    "name": "facegraph retargeting",
    "author": "facegraph",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > Facegraph",
    "description": "Retarget facial animation onto a shape-key rig, adding supplemental shapes",
    "category": "Animation",
}

if "bpy" in locals():  # script reload: pick up edited submodules
    import importlib

    importlib.reload(engine)  # noqa: F821
    importlib.reload(scene_io)  # noqa: F821
    importlib.reload(ui)  # noqa: F821

import bpy

from . import engine, scene_io, ui  # noqa: E402,F401


def register():
    ui.register()


def unregister():
    ui.unregister()
