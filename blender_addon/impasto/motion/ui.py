"""Panels: an object's motion-effect stack (Object properties) and the motion settings of the
render (Render properties), shown when the render engine is IMPASTO."""
import bpy

from ..panels import Button, draw_list
from ..render.ui import ImpastoRenderPanel
from . import weights


class IMPASTO_UL_motion_effects(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        row = layout.row(align=True)
        row.prop(item, "name", text="", emboss=False, icon='MOD_TIME')
        row.label(text=item.kind.replace('_', ' ').title())
        row.prop(item, "enabled", text="")


class IMPASTO_PT_motion_effects(bpy.types.Panel):
    bl_label = "impasto Motion Effects"
    bl_space_type = 'PROPERTIES'
    bl_region_type = 'WINDOW'
    bl_context = "object"
    COMPAT_ENGINES = {'IMPASTO'}

    @classmethod
    def poll(cls, context):
        obj = context.object
        return (context.engine in cls.COMPAT_ENGINES and obj is not None and obj.type == 'MESH'
                and not obj.impasto.is_layer)

    def draw(self, context):
        layout = self.layout
        obj = context.object
        stack = obj.impasto_motion
        draw_list(layout, "IMPASTO_UL_motion_effects", stack, "effects", "active_effect_index", (
            Button("impasto.motion_effect_add", 'ADD', menu="kind"),
            Button("impasto.motion_effect_remove", 'REMOVE'),
            None,
            Button("impasto.motion_effect_move", 'TRIA_UP', {"direction": 'UP'}),
            Button("impasto.motion_effect_move", 'TRIA_DOWN', {"direction": 'DOWN'})))
        if not stack.effects:
            layout.label(text="No effects: the object is not rendered (a proxy)", icon='INFO')
            return
        if 0 <= stack.active_effect_index < len(stack.effects):
            draw_effect(layout, obj, stack.effects[stack.active_effect_index])

        layout.separator()
        layout.use_property_split = True
        layout.use_property_decorate = False
        layout.label(text="Time Samples")
        layout.prop(stack, "sampling")
        if stack.sampling == 'UNIFORM':
            layout.prop(stack, "sample_count")
        else:
            for name in ("initial_count", "max_samples", "coarsen_threshold", "refine_threshold",
                         "adaptive_vertices"):
                layout.prop(stack, name)


def draw_effect(layout, obj, effect):
    column = layout.column()
    column.use_property_split = True
    column.use_property_decorate = False
    column.prop(effect, "kind")
    row = column.row(align=True)
    row.prop(effect, "frame_begin")
    row.prop(effect, "frame_end")
    column.prop(effect, "opacity", slider=True)
    column.prop(effect, "include_occluded")
    if effect.kind in {'INSTANT_RENDER', 'MOTION_BLUR', 'STROBOSCOPIC'}:
        column.prop(effect, "time_shift")
    if effect.kind == 'INSTANT_RENDER':
        column.prop(effect, "time_offset")
    elif effect.kind == 'MOTION_BLUR':
        column.prop(effect, "weight_scale")
        column.prop(effect, "weight_samples")
        node = weights.weight_curve_node(obj, effect, create=False)
        if node is None:
            column.label(text="Flat weight curve (no curve node)", icon='INFO')
        else:
            column.label(text="Weight w(t) over the range")
            layout.template_curve_mapping(node, "mapping")
    elif effect.kind == 'SPEED_LINES':
        column.prop_search(effect, "seed_group", obj, "vertex_groups")
        column.prop(effect, "line_width")
        column.prop(effect, "line_length")
    elif effect.kind == 'STROBOSCOPIC':
        for name in ("strobe_spacing", "strobe_length", "strobe_fade_time", "angle_falloff"):
            column.prop(effect, name)
    elif effect.kind == 'PYTHON':
        column.prop(effect, "python_function")


class IMPASTO_PT_motion_render(ImpastoRenderPanel, bpy.types.Panel):
    bl_label = "Motion Effects"
    bl_parent_id = "IMPASTO_PT_render_settings"

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        settings = context.scene.impasto_motion
        layout.prop(settings, "rays_per_pixel")
        layout.prop(settings, "trace_time_step")
        layout.prop(settings, "skip_hidden_back_faces")
