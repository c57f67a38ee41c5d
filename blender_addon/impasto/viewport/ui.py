"""3D View sidebar panel: viewport drawing toggle and new stroke layers."""
import bpy

from ..panels import draw_core_status


class IMPASTO_PT_viewport(bpy.types.Panel):
    bl_label = "impasto"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "impasto"

    def draw(self, context):
        layout = self.layout
        draw_core_status(layout)
        layout.prop(context.scene.impasto, "show_in_viewport")
        layout.operator("impasto.new_stroke_layer", icon='BRUSH_DATA')
