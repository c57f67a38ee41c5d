"""Stroke layers drawn in the 3D viewport (drawing.py: GLSL splats, nothing in background
mode, which has no GPU drawing) and the viewport's sidebar panel (ui.py)."""
import bpy

from . import drawing, ui

classes = (
    ui.IMPASTO_PT_viewport,
)

register_classes, unregister_classes = bpy.utils.register_classes_factory(classes)


def register():
    register_classes()
    drawing.register()


def unregister():
    drawing.unregister()
    unregister_classes()
