"""Stylized motion (thesis chapter 5) in Blender: per-object motion-effect stacks
(Object.impasto_motion), the scene's motion render settings (Scene.impasto_motion), their
operators and panels, and the export of time aggregate objects and shaders to the core
(export.py), rendered by the IMPASTO engine together with the strokes. Registered in order,
unregistered in reverse."""
import bpy

from . import operators, properties, ui

classes = (
    properties.IMPASTO_PG_motion_effect,
    properties.IMPASTO_PG_motion_object,
    properties.IMPASTO_PG_motion_render,
    operators.IMPASTO_OT_motion_effect_add,
    operators.IMPASTO_OT_motion_effect_remove,
    operators.IMPASTO_OT_motion_effect_move,
    ui.IMPASTO_UL_motion_effects,
    ui.IMPASTO_PT_motion_effects,
    ui.IMPASTO_PT_motion_render,
)

register_classes, unregister_classes = bpy.utils.register_classes_factory(classes)


def register():
    register_classes()
    bpy.types.Object.impasto_motion = bpy.props.PointerProperty(
        type=properties.IMPASTO_PG_motion_object)
    bpy.types.Scene.impasto_motion = bpy.props.PointerProperty(
        type=properties.IMPASTO_PG_motion_render)


def unregister():
    del bpy.types.Scene.impasto_motion
    del bpy.types.Object.impasto_motion
    unregister_classes()
