"""Panels: render settings, stroke layers, viewport; and Blender's own panels made available
to the IMPASTO engine through COMPAT_ENGINES. Registered in order, unregistered in reverse."""
import bpy

from . import compat, layer, render, viewport

classes = (
    render.IMPASTO_PT_render_settings,
    render.IMPASTO_PT_film,
    render.IMPASTO_PT_passes,
    layer.IMPASTO_UL_brushes,
    layer.IMPASTO_PT_layer,
    layer.IMPASTO_PT_layer_sidebar,
    viewport.IMPASTO_PT_viewport,
)


def register():
    for cls in classes:
        bpy.utils.register_class(cls)
    compat.register()


def unregister():
    compat.unregister()
    for cls in reversed(classes):
        bpy.utils.unregister_class(cls)
