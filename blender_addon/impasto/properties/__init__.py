"""Data the add-on stores in the .blend: render settings on Scene, stroke layer settings on
Object. Registered in order, unregistered in reverse."""
import bpy

from . import layer, scene
from ..animation import properties as animation

classes = animation.classes + (
    layer.IMPASTO_PG_brush,
    layer.IMPASTO_PG_stroke_settings,
    layer.IMPASTO_PG_layer,
    scene.IMPASTO_PG_render_settings,
)


register_classes, unregister_classes = bpy.utils.register_classes_factory(classes)


def register():
    register_classes()
    bpy.types.Object.impasto = bpy.props.PointerProperty(type=layer.IMPASTO_PG_layer)
    bpy.types.Scene.impasto = bpy.props.PointerProperty(type=scene.IMPASTO_PG_render_settings)
    bpy.types.Scene.impasto_configuration = bpy.props.PointerProperty(
        type=animation.IMPASTO_PG_configuration_space, name="impasto Configuration Space")


def unregister():
    del bpy.types.Scene.impasto_configuration
    del bpy.types.Scene.impasto
    del bpy.types.Object.impasto
    unregister_classes()
