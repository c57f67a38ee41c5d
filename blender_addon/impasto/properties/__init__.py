"""Data the add-on stores in the .blend: render settings on Scene, stroke layer settings on
Object. Registered in order, unregistered in reverse."""
import bpy

from . import layer, scene

classes = (
    layer.IMPASTO_PG_brush,
    layer.IMPASTO_PG_stroke_settings,
    layer.IMPASTO_PG_layer,
    scene.IMPASTO_PG_render_settings,
)


def register():
    for cls in classes:
        bpy.utils.register_class(cls)
    bpy.types.Object.impasto = bpy.props.PointerProperty(type=layer.IMPASTO_PG_layer)
    bpy.types.Scene.impasto = bpy.props.PointerProperty(type=scene.IMPASTO_PG_render_settings)


def unregister():
    del bpy.types.Scene.impasto
    del bpy.types.Object.impasto
    for cls in reversed(classes):
        bpy.utils.unregister_class(cls)
