"""Stroke layers (thesis ch. 2): mesh objects whose vertices are stroke points (layer_mesh.py),
their settings and brushes (properties.py), the operators on them, their panels, and the
export of a depsgraph's layers and brushes to the core (export.py, brushes.py)."""
import bpy

from . import operators, properties, ui

classes = (
    properties.IMPASTO_PG_brush,
    properties.IMPASTO_PG_stroke_settings,
    properties.IMPASTO_PG_layer,
    operators.IMPASTO_OT_new_stroke_layer,
    operators.IMPASTO_OT_add_brush,
    operators.IMPASTO_OT_remove_brush,
    operators.IMPASTO_OT_apply_stroke_settings,
    ui.IMPASTO_UL_brushes,
    ui.IMPASTO_PT_layer,
    ui.IMPASTO_PT_layer_sidebar,
)

register_classes, unregister_classes = bpy.utils.register_classes_factory(classes)


def draw_add_menu(self, context):
    """Add > impasto Stroke Layer in the 3D view, next to Blender's own object types."""
    self.layout.separator()
    self.layout.operator("impasto.new_stroke_layer", text="impasto Stroke Layer",
                         icon='BRUSH_DATA')


def register():
    register_classes()
    bpy.types.Object.impasto = bpy.props.PointerProperty(type=properties.IMPASTO_PG_layer)
    bpy.types.VIEW3D_MT_add.append(draw_add_menu)


def unregister():
    bpy.types.VIEW3D_MT_add.remove(draw_add_menu)
    del bpy.types.Object.impasto
    unregister_classes()
