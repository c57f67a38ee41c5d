"""The IMPASTO render engine (engine.py): the scene's render settings (properties.py), the
render panels (ui.py) and Blender's own panels made available to the engine
(builtin_panels.py), and the export of the camera and world to the core."""
import bpy

from . import builtin_panels, engine, properties, ui

classes = (
    properties.IMPASTO_PG_render_settings,
    engine.IMPASTO_RenderEngine,
    ui.IMPASTO_PT_render_settings,
    ui.IMPASTO_PT_film,
    ui.IMPASTO_PT_passes,
)

register_classes, unregister_classes = bpy.utils.register_classes_factory(classes)


def register():
    register_classes()
    bpy.types.Scene.impasto = bpy.props.PointerProperty(
        type=properties.IMPASTO_PG_render_settings)
    builtin_panels.register()


def unregister():
    builtin_panels.unregister()
    del bpy.types.Scene.impasto
    unregister_classes()
