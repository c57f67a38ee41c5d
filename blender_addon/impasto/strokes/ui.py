"""Stroke layer panels: Object properties and the 3D View sidebar show the same content."""
import bpy

from . import layer_mesh
from .layer_mesh import is_stroke_layer
from ..panels import Button, draw_core_status, draw_list


class IMPASTO_UL_brushes(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        row = layout.row(align=True)
        row.label(text=f"{index}", icon='BRUSH_DATA')
        row.prop(item, "name", text="", emboss=False)
        if item.kind == 'IMAGE':
            row.label(text=item.image.name if item.image else "no image",
                      icon='IMAGE_DATA' if item.image else 'ERROR')


def draw_layer(layout, layer):
    draw_core_status(layout)
    settings = layer.impasto
    layout.label(text=f"{layer_mesh.stroke_count(layer.data)} strokes, "
                      f"{len(layer.data.vertices)} points")
    layout.prop(settings, "opacity", slider=True)
    if layer.parent is not None and layer.parent.type == 'MESH':
        row = layout.row(align=True)
        row.prop(settings, "follow_proxy_deformation")
        row.operator("impasto.rebind_to_proxy", text="", icon='FILE_REFRESH')

    layout.label(text="Brushes")
    draw_list(layout, "IMPASTO_UL_brushes", settings, "brushes", "active_brush_index", (
        Button("impasto.add_brush", 'ADD', {"kind": 'SOFT_ROUND'}),
        Button("impasto.add_brush", 'IMAGE_DATA', {"kind": 'IMAGE'}),
        Button("impasto.remove_brush", 'REMOVE')))
    if 0 <= settings.active_brush_index < len(settings.brushes):
        brush = settings.brushes[settings.active_brush_index]
        layout.prop(brush, "kind")
        if brush.kind == 'IMAGE':
            layout.template_ID(brush, "image", open="image.open")

    layout.label(text="Stroke Settings")
    column = layout.column()
    column.use_property_split = True
    column.use_property_decorate = False
    strokes = settings.stroke_settings
    for name in strokes.stroke_attribute_names:
        column.prop(strokes, name)
    row = layout.row(align=True)
    row.operator("impasto.apply_stroke_settings", text="Apply to All").scope = 'ALL'
    row.operator("impasto.apply_stroke_settings", text="Apply to Selected").scope = 'SELECTED'


class LayerPanel:
    """Mixin of the panels of the active stroke layer, in Object properties."""
    bl_space_type = 'PROPERTIES'
    bl_region_type = 'WINDOW'
    bl_context = "object"

    @classmethod
    def poll(cls, context):
        return is_stroke_layer(context.object)


class IMPASTO_PT_layer(LayerPanel, bpy.types.Panel):
    bl_label = "impasto Stroke Layer"

    def draw(self, context):
        draw_layer(self.layout, context.object)


class IMPASTO_PT_layer_sidebar(LayerPanel, bpy.types.Panel):
    """The layer panel's content in the 3D View's sidebar."""
    bl_label = "Stroke Layer"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_context = ""
    bl_category = "impasto"
    draw = IMPASTO_PT_layer.draw
