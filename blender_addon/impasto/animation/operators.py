"""Operators of the animation tools. Registered through operators/__init__.py's `classes`."""
import bpy

from ..export.strokes import is_stroke_layer
from . import skinning


class IMPASTO_OT_rebind_to_proxy(bpy.types.Operator):
    """Bind every stroke point of the active layer anew to the closest triangle of its proxy's rest mesh (after the proxy's mesh was edited)"""
    bl_idname = "impasto.rebind_to_proxy"
    bl_label = "Rebind to Proxy"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        layer = context.active_object
        return is_stroke_layer(layer) and skinning.layer_proxy(layer) is not None

    def execute(self, context):
        layer = context.active_object
        try:
            skinning.clear_binding(layer)
            count = skinning.store_binding(layer, context.evaluated_depsgraph_get())
        except (ValueError, RuntimeError) as error:
            self.report({'ERROR'}, str(error))
            return {'CANCELLED'}
        self.report({'INFO'}, f"bound {count} point(s) to '{layer.parent.name}'")
        return {'FINISHED'}
