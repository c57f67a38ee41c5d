"""Stroke layer panels: Object properties and the 3D View sidebar show the same content."""
import bpy

from .. import layer_mesh
from ..export.strokes import is_stroke_layer
from .render import draw_core_status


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
    row = layout.row()
    row.template_list("IMPASTO_UL_brushes", "", settings, "brushes", settings,
                      "active_brush_index", rows=3)
    column = row.column(align=True)
    column.operator("impasto.add_brush", icon='ADD', text="").kind = 'SOFT_ROUND'
    column.operator("impasto.add_brush", icon='IMAGE_DATA', text="").kind = 'IMAGE'
    column.operator("impasto.remove_brush", icon='REMOVE', text="")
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


class IMPASTO_PT_layer(bpy.types.Panel):
    bl_label = "impasto Stroke Layer"
    bl_space_type = 'PROPERTIES'
    bl_region_type = 'WINDOW'
    bl_context = "object"

    @classmethod
    def poll(cls, context):
        return is_stroke_layer(context.object)

    def draw(self, context):
        draw_layer(self.layout, context.object)


class IMPASTO_PT_layer_sidebar(bpy.types.Panel):
    bl_label = "Stroke Layer"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "impasto"

    @classmethod
    def poll(cls, context):
        return is_stroke_layer(context.active_object)

    def draw(self, context):
        draw_layer(self.layout, context.active_object)
