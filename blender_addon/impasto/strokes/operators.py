"""Stroke layer operators: new layer on the active proxy, brushes, applying settings."""
import bpy

from .. import api
from ..list_operators import LayerListOperator
from . import layer_mesh
from .layer_mesh import is_stroke_layer


class IMPASTO_OT_new_stroke_layer(bpy.types.Operator):
    """Add an empty stroke layer, parented to the active mesh (its proxy) if there is one"""
    bl_idname = "impasto.new_stroke_layer"
    bl_label = "New Stroke Layer"
    bl_options = {'REGISTER', 'UNDO'}

    name: bpy.props.StringProperty(name="Name", default="Strokes")

    @classmethod
    def poll(cls, context):
        return context.mode == 'OBJECT'

    def execute(self, context):
        active = context.active_object
        proxy = active if active is not None and active.type == 'MESH' \
            and not is_stroke_layer(active) else None
        layer = api.new_stroke_layer(self.name, proxy=proxy, collection=context.collection)
        for obj in context.selected_objects:
            obj.select_set(False)
        layer.select_set(True)
        context.view_layer.objects.active = layer
        return {'FINISHED'}


class _BrushOperator(LayerListOperator):
    collection, active_index = "brushes", "active_brush_index"


class IMPASTO_OT_add_brush(_BrushOperator, bpy.types.Operator):
    """Add a brush to the active stroke layer"""
    bl_idname = "impasto.add_brush"
    bl_label = "Add Brush"

    kind: bpy.props.EnumProperty(
        name="Kind",
        items=[('SOFT_ROUND', "Soft Round", "Built-in round brush with a soft edge"),
               ('IMAGE', "Image", "An image brush; choose its image in the brush list")],
        default='SOFT_ROUND')

    def apply(self, context):
        layer = context.active_object
        if self.kind == 'SOFT_ROUND':
            index = api.add_soft_round_brush(layer)
        else:
            brush = layer.impasto.brushes.add()
            brush.name = "Image Brush"
            brush.kind = 'IMAGE'
            index = len(layer.impasto.brushes) - 1
        self.set_active_index(context, index)


class IMPASTO_OT_remove_brush(_BrushOperator, bpy.types.Operator):
    """Remove the active brush of the stroke layer; strokes using later brushes keep theirs"""
    bl_idname = "impasto.remove_brush"
    bl_label = "Remove Brush"
    minimum_items = 0

    def apply(self, context):
        layer = context.active_object
        index = self.active_item_index(context)
        strokes = api.read_strokes(layer)
        users = int((strokes["brush"] == index).sum())
        if users:
            raise ValueError(f"brush '{layer.impasto.brushes[index].name}' is used by {users} "
                             "stroke(s); give them another brush first")
        later = strokes["brush"] > index
        if later.any():
            # Keep every stroke on the same brush after the list shifts down by one.
            for old_index in sorted(set(strokes["brush"][later].tolist())):
                api.set_stroke_settings(layer, strokes["brush"] == old_index, brush=old_index - 1)
        layer.impasto.brushes.remove(index)
        self.set_active_index(context, index)


class IMPASTO_OT_apply_stroke_settings(bpy.types.Operator):
    """Apply the layer's stroke settings to its strokes (all, or those with a selected point)"""
    bl_idname = "impasto.apply_stroke_settings"
    bl_label = "Apply Stroke Settings"
    bl_options = {'REGISTER', 'UNDO'}

    scope: bpy.props.EnumProperty(
        name="Strokes",
        items=[('ALL', "All Strokes", "Every stroke of the layer"),
               ('SELECTED', "Selected Strokes", "Strokes with at least one selected point")],
        default='ALL')
    apply_color: bpy.props.BoolProperty(name="Colour", default=True)
    apply_width: bpy.props.BoolProperty(name="Width", default=True)
    apply_spacing: bpy.props.BoolProperty(name="Spacing", default=True)
    apply_flow: bpy.props.BoolProperty(name="Flow", default=True)
    apply_brush: bpy.props.BoolProperty(name="Brush", default=True)
    apply_pressure: bpy.props.BoolProperty(name="Pressure Amounts", default=True)
    apply_jitter: bpy.props.BoolProperty(name="Jitter", default=True)

    @classmethod
    def poll(cls, context):
        return is_stroke_layer(context.active_object)

    def execute(self, context):
        layer = context.active_object
        settings = layer.impasto.stroke_settings
        if settings.brush >= len(layer.impasto.brushes) and self.apply_brush:
            self.report({'ERROR'}, f"brush {settings.brush} does not exist; the layer has "
                                   f"{len(layer.impasto.brushes)} brush(es)")
            return {'CANCELLED'}
        groups = {
            "apply_color": ("color",), "apply_width": ("width_px",),
            "apply_spacing": ("spacing",), "apply_flow": ("flow",), "apply_brush": ("brush",),
            "apply_pressure": ("pressure_width", "pressure_flow"),
            "apply_jitter": ("jitter_rotation", "jitter_flow", "jitter_width"),
        }
        values = {}
        for flag, names in groups.items():
            if getattr(self, flag):
                for name in names:
                    value = getattr(settings, name)
                    values[name] = tuple(value) if name == "color" else value
        in_edit_mode = layer.mode == 'EDIT'
        if in_edit_mode:
            bpy.ops.object.mode_set(mode='OBJECT')
        try:
            mask = None
            if self.scope == 'SELECTED':
                mask = layer_mesh.selected_stroke_mask(layer.data)
            changed = api.set_stroke_settings(layer, mask, **values)
        except ValueError as error:
            self.report({'ERROR'}, str(error))
            return {'CANCELLED'}
        finally:
            if in_edit_mode:
                bpy.ops.object.mode_set(mode='EDIT')
        self.report({'INFO'}, f"applied settings to {changed} stroke(s)")
        return {'FINISHED'}
