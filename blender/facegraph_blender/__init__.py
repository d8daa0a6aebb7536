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

from . import ui


def register():
    ui.register()


def unregister():
    ui.unregister()
