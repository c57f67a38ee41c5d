"""Operators of the animation tools: rebinding strokes to the proxy, the configuration space's
dimensions, a layer's configuration and temporal keys, pose-space drivers."""
import bpy

from ..list_operators import LayerListOperator, ListOperator
from ..strokes.layer_mesh import is_stroke_layer
from . import configuration, pose_space, skinning, temporal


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


class _DimensionOperator(ListOperator):
    collection, active_index = "dimensions", "active_dimension_index"

    @classmethod
    def list_owner(cls, context):
        return context.scene.impasto_configuration


class IMPASTO_OT_add_dimension(_DimensionOperator, bpy.types.Operator):
    """Add a dimension to the scene's configuration space: a float property reached by a data path from the active object (or from the scene)"""
    bl_idname = "impasto.add_configuration_dimension"
    bl_label = "Add Configuration Dimension"

    data_path: bpy.props.StringProperty(
        name="Data Path", description="e.g. pose.bones[\"forearm\"].rotation_quaternion[1], "
                                      "data.shape_keys.key_blocks[\"Smile\"].value, location[2]")
    from_scene: bpy.props.BoolProperty(name="From the Scene", default=False,
                                       description="The path starts at the scene, not the "
                                                   "active object")
    scale: bpy.props.FloatProperty(name="Scale", default=1.0, min=1e-6)

    def invoke(self, context, event):
        return context.window_manager.invoke_props_dialog(self, width=400)

    def apply(self, context):
        target = None if self.from_scene else context.active_object
        configuration.add_dimension(context.scene, target, self.data_path, self.scale)
        self.set_active_index(context, len(self.items(context)) - 1)


class IMPASTO_OT_remove_dimension(_DimensionOperator, bpy.types.Operator):
    """Remove the active dimension of the configuration space (and its coordinate from every key)"""
    bl_idname = "impasto.remove_configuration_dimension"
    bl_label = "Remove Configuration Dimension"
    minimum_items = 0

    def apply(self, context):
        configuration.remove_dimension(context.scene, self.active_item_index(context))


class _LayerKeyOperator(LayerListOperator):
    """An operator on the active stroke layer's configuration keys."""
    collection, active_index = "configuration_keys", "active_configuration_key_index"


class IMPASTO_OT_key_configuration(_LayerKeyOperator, bpy.types.Operator):
    """Key the active layer's opacity and/or stroke positions at the current configuration"""
    bl_idname = "impasto.key_configuration"
    bl_label = "Key Current Configuration"

    use_opacity: bpy.props.BoolProperty(name="Opacity", default=True,
                                        description="Key the layer's Opacity setting")
    use_position: bpy.props.BoolProperty(name="Positions", default=True,
                                         description="Key the stroke positions as shown now")

    def apply(self, context):
        layer, scene = context.active_object, context.scene
        configuration.key_configuration(
            layer, scene, opacity=layer.impasto.opacity if self.use_opacity else None,
            positions=configuration.current_rest_positions(layer, scene)
            if self.use_position else None)


class IMPASTO_OT_update_configuration_key(_LayerKeyOperator, bpy.types.Operator):
    """Move the active key to the current configuration, with the layer's Opacity setting (opacity keys) and the positions shown now (position keys)"""
    bl_idname = "impasto.update_configuration_key"
    bl_label = "Update Key"

    def apply(self, context):
        layer, scene = context.active_object, context.scene
        index = self.active_item_index(context)
        key = layer.impasto.configuration_keys[index]
        positions = configuration.current_rest_positions(layer, scene) \
            if key.use_position else None
        configuration.update_key(layer, index, scene,
                                 layer.impasto.opacity if key.use_opacity else None, positions)


class IMPASTO_OT_remove_configuration_key(_LayerKeyOperator, bpy.types.Operator):
    """Delete the active configuration key of the layer"""
    bl_idname = "impasto.remove_configuration_key"
    bl_label = "Delete Key"

    def apply(self, context):
        configuration.remove_key(context.active_object, self.active_item_index(context))


class IMPASTO_OT_jump_to_configuration_key(_LayerKeyOperator, bpy.types.Operator):
    """Set the rig's properties (every configuration dimension) back to the active key's configuration"""
    bl_idname = "impasto.jump_to_configuration_key"
    bl_label = "Jump to Key"

    def apply(self, context):
        key = self.items(context)[self.active_item_index(context)]
        configuration.jump_to_key(context.scene, key)


classes = (
    IMPASTO_OT_rebind_to_proxy,
    IMPASTO_OT_add_dimension,
    IMPASTO_OT_remove_dimension,
    IMPASTO_OT_key_configuration,
    IMPASTO_OT_update_configuration_key,
    IMPASTO_OT_remove_configuration_key,
    IMPASTO_OT_jump_to_configuration_key,
)


class _TemporalKeyOperator(_LayerKeyOperator):
    """An operator on the active stroke layer's temporal keys."""
    collection, active_index = "temporal_keys", "active_temporal_key_index"


class IMPASTO_OT_add_temporal_key(_TemporalKeyOperator, bpy.types.Operator):
    """Key the active layer on the timeline at the current frame: its Opacity setting and/or the positions shown now, or a sentinel bounding the temporal keys"""
    bl_idname = "impasto.add_temporal_key"
    bl_label = "Add Temporal Key"

    sentinel: bpy.props.BoolProperty(name="Sentinel", default=False)
    use_opacity: bpy.props.BoolProperty(name="Opacity", default=True)
    use_position: bpy.props.BoolProperty(name="Positions", default=False)

    def apply(self, context):
        layer, scene = context.active_object, context.scene
        temporal.add_temporal_key(
            layer, float(scene.frame_current), sentinel=self.sentinel,
            opacity=layer.impasto.opacity if self.use_opacity else None,
            positions=configuration.current_rest_positions(layer, scene)
            if self.use_position else None)


class IMPASTO_OT_remove_temporal_key(_TemporalKeyOperator, bpy.types.Operator):
    """Delete the active temporal key of the layer"""
    bl_idname = "impasto.remove_temporal_key"
    bl_label = "Delete Temporal Key"

    def apply(self, context):
        temporal.remove_temporal_key(context.active_object,
                                     context.active_object.impasto.active_temporal_key_index)


classes += (IMPASTO_OT_add_temporal_key, IMPASTO_OT_remove_temporal_key)


_ID_TYPES = [('OBJECT', "Object", ""), ('KEY', "Shape Keys", ""), ('MESH', "Mesh", ""),
             ('MATERIAL', "Material", ""), ('ARMATURE', "Armature", ""), ('SCENE', "Scene", "")]
_ID_COLLECTIONS = {'OBJECT': "objects", 'KEY': "shape_keys", 'MESH': "meshes",
                   'MATERIAL': "materials", 'ARMATURE': "armatures", 'SCENE': "scenes"}


class _PoseSpaceOperator:
    id_type: bpy.props.EnumProperty(name="ID Type", items=_ID_TYPES, default='KEY')
    id_name: bpy.props.StringProperty(name="ID", description="Name of the driven data-block")
    data_path: bpy.props.StringProperty(
        name="Data Path", description="Path of the driven float, e.g. "
                                      "key_blocks[\"Corrective\"].value")
    index: bpy.props.IntProperty(name="Index", default=-1, min=-1,
                                 description="Array element, -1 for a single value")

    def driven_id(self):
        collection = getattr(bpy.data, _ID_COLLECTIONS[self.id_type])
        if self.id_name not in collection:
            raise ValueError(f"there is no {self.id_type.lower()} '{self.id_name}'")
        return collection[self.id_name]

    def invoke(self, context, event):
        return context.window_manager.invoke_props_dialog(self, width=400)


class IMPASTO_OT_add_pose_space_driver(_PoseSpaceOperator, bpy.types.Operator):
    """Drive a float property from the scene's configuration space by impasto's pose-space interpolation (keys added with Key Pose-Space Value)"""
    bl_idname = "impasto.add_pose_space_driver"
    bl_label = "Add Pose-Space Driver"
    bl_options = {'REGISTER', 'UNDO'}

    def execute(self, context):
        try:
            pose_space.add_driver(self.driven_id(), self.data_path, context.scene, self.index)
        except ValueError as error:
            self.report({'ERROR'}, str(error))
            return {'CANCELLED'}
        return {'FINISHED'}


class IMPASTO_OT_key_pose_space_value(_PoseSpaceOperator, bpy.types.Operator):
    """Key a value of a pose-space driven property at the current configuration"""
    bl_idname = "impasto.key_pose_space_value"
    bl_label = "Key Pose-Space Value"
    bl_options = {'REGISTER', 'UNDO'}

    value: bpy.props.FloatProperty(name="Value", default=1.0)

    def execute(self, context):
        try:
            count = pose_space.add_key(self.driven_id(), self.data_path, self.value, self.index)
        except ValueError as error:
            self.report({'ERROR'}, str(error))
            return {'CANCELLED'}
        self.report({'INFO'}, f"{count} pose-space key(s)")
        return {'FINISHED'}


classes += (IMPASTO_OT_add_pose_space_driver, IMPASTO_OT_key_pose_space_value)
