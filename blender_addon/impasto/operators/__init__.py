"""Operators on stroke layers. Registered in order, unregistered in reverse."""
import bpy

from . import layer
from ..animation import operators as animation, pose_space

classes = (
    layer.IMPASTO_OT_new_stroke_layer,
    layer.IMPASTO_OT_add_brush,
    layer.IMPASTO_OT_remove_brush,
    layer.IMPASTO_OT_apply_stroke_settings,
) + animation.classes

# Blender's helper: registers in order, unregisters in reverse.
register_classes, unregister_classes = bpy.utils.register_classes_factory(classes)


def register():
    register_classes()
    # The pose-space drivers' function in bpy.app.driver_namespace (animation/pose_space.py).
    pose_space.register()


def unregister():
    pose_space.unregister()
    unregister_classes()
