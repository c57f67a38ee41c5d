"""Operators on stroke layers. Registered in order, unregistered in reverse."""
import bpy

from . import layer

classes = (
    layer.IMPASTO_OT_new_stroke_layer,
    layer.IMPASTO_OT_add_brush,
    layer.IMPASTO_OT_remove_brush,
    layer.IMPASTO_OT_apply_stroke_settings,
)


def register():
    for cls in classes:
        bpy.utils.register_class(cls)


def unregister():
    for cls in reversed(classes):
        bpy.utils.unregister_class(cls)
