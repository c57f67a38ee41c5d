"""Panels of the animation tools (registered through ui/__init__.py): the scene's
configuration space and the active layer's configuration keys."""
import bpy

from ..export.strokes import is_stroke_layer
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
        row = self.layout.row()
        row.template_list("IMPASTO_UL_configuration_dimensions", "", space, "dimensions", space,
                          "active_dimension_index", rows=3)
        column = row.column(align=True)
        column.operator("impasto.add_configuration_dimension", icon='ADD', text="")
        column.operator("impasto.remove_configuration_dimension", icon='REMOVE', text="")


def draw_configuration_keys(layout, layer):
    settings = layer.impasto
    row = layout.row()
    row.template_list("IMPASTO_UL_configuration_keys", "", settings, "configuration_keys",
                      settings, "active_configuration_key_index", rows=3)
    column = row.column(align=True)
    column.operator("impasto.key_configuration", icon='ADD', text="")
    column.operator("impasto.remove_configuration_key", icon='REMOVE', text="")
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


class IMPASTO_PT_layer_configuration_keys(bpy.types.Panel):
    bl_label = "Configuration Keys"
    bl_space_type = 'PROPERTIES'
    bl_region_type = 'WINDOW'
    bl_context = "object"
    bl_parent_id = "IMPASTO_PT_layer"

    @classmethod
    def poll(cls, context):
        return is_stroke_layer(context.object)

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


class IMPASTO_PT_layer_temporal_keys(bpy.types.Panel):
    bl_label = "Temporal Keys"
    bl_space_type = 'PROPERTIES'
    bl_region_type = 'WINDOW'
    bl_context = "object"
    bl_parent_id = "IMPASTO_PT_layer"

    @classmethod
    def poll(cls, context):
        return is_stroke_layer(context.object)

    def draw(self, context):
        settings = context.object.impasto
        row = self.layout.row()
        row.template_list("IMPASTO_UL_temporal_keys", "", settings, "temporal_keys", settings,
                          "active_temporal_key_index", rows=3)
        column = row.column(align=True)
        column.operator("impasto.add_temporal_key", icon='ADD', text="")
        column.operator("impasto.add_temporal_key", icon='PMARKER', text="").sentinel = True
        column.operator("impasto.remove_temporal_key", icon='REMOVE', text="")


classes += (IMPASTO_UL_temporal_keys, IMPASTO_PT_layer_temporal_keys)
