"""Panels: render settings, stroke layers, viewport; the Add menu entry; and Blender's own
panels made available to the IMPASTO engine through COMPAT_ENGINES. Registered in order,
unregistered in reverse."""
import bpy

from . import builtin_panels, layer, render, viewport
from ..animation import ui as animation

classes = (
    render.IMPASTO_PT_render_settings,
    render.IMPASTO_PT_film,
    render.IMPASTO_PT_passes,
    layer.IMPASTO_UL_brushes,
    layer.IMPASTO_PT_layer,
    layer.IMPASTO_PT_layer_sidebar,
    viewport.IMPASTO_PT_viewport,
) + animation.classes


def draw_add_menu(self, context):
    """Add > impasto Stroke Layer in the 3D view, next to Blender's own object types."""
    self.layout.separator()
    self.layout.operator("impasto.new_stroke_layer", text="impasto Stroke Layer",
                         icon='BRUSH_DATA')


register_classes, unregister_classes = bpy.utils.register_classes_factory(classes)


def register():
    register_classes()
    builtin_panels.register()
    bpy.types.VIEW3D_MT_add.append(draw_add_menu)


def unregister():
    bpy.types.VIEW3D_MT_add.remove(draw_add_menu)
    builtin_panels.unregister()
    unregister_classes()
