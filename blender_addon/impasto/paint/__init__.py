"""Painting in the viewport (thesis ch. 3): the tools in the toolbar, their settings, the
painting operator and the canvas it embeds strokes into. Registered in order, unregistered in
reverse."""
import bpy

from . import operators, settings, tools

classes = (
    settings.IMPASTO_PG_paint_settings,
    operators.IMPASTO_OT_paint_stroke,
    operators.IMPASTO_OT_reproject_layer,
    tools.IMPASTO_PT_paint_tool,
)

register_classes, unregister_classes = bpy.utils.register_classes_factory(classes)


def register():
    register_classes()
    bpy.types.Scene.impasto_paint = bpy.props.PointerProperty(type=settings.IMPASTO_PG_paint_settings)
    tools.register()


def unregister():
    tools.unregister()
    del bpy.types.Scene.impasto_paint
    unregister_classes()
