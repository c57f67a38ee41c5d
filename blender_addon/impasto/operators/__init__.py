"""Operators on stroke layers. Registered in order, unregistered in reverse."""
import bpy

from . import layer
from ..animation import operators as animation

classes = (
    layer.IMPASTO_OT_new_stroke_layer,
    layer.IMPASTO_OT_add_brush,
    layer.IMPASTO_OT_remove_brush,
    layer.IMPASTO_OT_apply_stroke_settings,
) + animation.classes

# Blender's helper: registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(classes)
