"""Panels of the animation tools: the scene's configuration space, and the active layer's
configuration and temporal keys (children of the layer panel)."""
import bpy

from ..panels import Button, draw_list
from ..strokes.ui import LayerPanel
from . import configuration


class IMPASTO_UL_configuration_dimensions(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        row = layout.row(align=True)
        row.prop(item, "target", text="", icon='OBJECT_DATA')
        row.prop(item, "data_path", text="", emboss=False)
        row.prop(item, "scale", text="")
        try:
            value = configuration.dimension_value(item, index, context.scene)
            row.label(text=f"{value:.3f}")
        except ValueError:
            row.label(text="", icon='ERROR')


class IMPASTO_UL_configuration_keys(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        row = layout.row(align=True)
        row.prop(item, "name", text="", emboss=False, icon='KEYINGSET')
        row.label(text=", ".join(f"{c.value:.2f}" for c in item.configuration))
        if item.use_opacity:
            row.prop(item, "opacity", text="", slider=True)
        row.label(text="", icon='MOD_SIMPLEDEFORM' if item.use_position else 'BLANK1')


class IMPASTO_PT_configuration_space(bpy.types.Panel):
    bl_label = "impasto Configuration Space"
    bl_space_type = 'PROPERTIES'
    bl_region_type = 'WINDOW'
    bl_context = "scene"

    def draw(self, context):
        space = context.scene.impasto_configuration
        draw_list(self.layout, "IMPASTO_UL_configuration_dimensions", space, "dimensions",
                  "active_dimension_index", (
                      Button("impasto.add_configuration_dimension", 'ADD'),
                      Button("impasto.remove_configuration_dimension", 'REMOVE')))


def draw_configuration_keys(layout, layer):
    settings = layer.impasto
    draw_list(layout, "IMPASTO_UL_configuration_keys", settings, "configuration_keys",
              "active_configuration_key_index", (
                  Button("impasto.key_configuration", 'ADD'),
                  Button("impasto.remove_configuration_key", 'REMOVE')))
    row = layout.row(align=True)
    row.operator("impasto.key_configuration", text="Key Current Configuration")
    row = layout.row(align=True)
    row.operator("impasto.update_configuration_key", text="Update")
    row.operator("impasto.jump_to_configuration_key", text="Jump to Key")
    if 0 <= settings.active_configuration_key_index < len(settings.configuration_keys):
        key = settings.configuration_keys[settings.active_configuration_key_index]
        row = layout.row(align=True)
        row.prop(key, "use_opacity")
        row.prop(key, "opacity", slider=True)


class IMPASTO_PT_layer_configuration_keys(LayerPanel, bpy.types.Panel):
    bl_label = "Configuration Keys"
    bl_parent_id = "IMPASTO_PT_layer"

    def draw(self, context):
        draw_configuration_keys(self.layout, context.object)


classes = (
    IMPASTO_UL_configuration_dimensions,
    IMPASTO_UL_configuration_keys,
    IMPASTO_PT_configuration_space,
    IMPASTO_PT_layer_configuration_keys,
)


class IMPASTO_UL_temporal_keys(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        row = layout.row(align=True)
        row.prop(item, "frame", text="", emboss=False)
        row.label(text="sentinel" if item.is_sentinel else item.name,
                  icon='PMARKER' if item.is_sentinel else 'KEYFRAME')


class IMPASTO_PT_layer_temporal_keys(LayerPanel, bpy.types.Panel):
    bl_label = "Temporal Keys"
    bl_parent_id = "IMPASTO_PT_layer"

    def draw(self, context):
        settings = context.object.impasto
        draw_list(self.layout, "IMPASTO_UL_temporal_keys", settings, "temporal_keys",
                  "active_temporal_key_index", (
                      Button("impasto.add_temporal_key", 'ADD'),
                      Button("impasto.add_temporal_key", 'PMARKER', {"sentinel": True}),
                      Button("impasto.remove_temporal_key", 'REMOVE')))


classes += (IMPASTO_UL_temporal_keys, IMPASTO_PT_layer_temporal_keys)
