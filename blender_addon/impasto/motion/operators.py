"""Operators on an object's motion-effect stack: add, remove, move. Each is one undo step."""
import bpy

from . import properties, weights


def add_effect(obj, kind, **settings):
    """Appends an effect of `kind` to `obj`'s stack with the kind's default range, applies the
    keyword settings (property names of IMPASTO_PG_motion_effect) and makes it active; a blur
    gets its flat weight curve. Returns the effect."""
    stack = obj.impasto_motion
    effect = stack.effects.add()
    effect.kind = kind
    effect.name = dict((k, n) for k, n, _ in properties.EFFECT_KINDS)[kind]
    effect.frame_begin, effect.frame_end = properties.DEFAULT_RANGES[kind]
    for name, value in settings.items():
        setattr(effect, name, value)
    if kind == 'MOTION_BLUR':
        weights.weight_curve_node(obj, effect)
    stack.active_effect_index = len(stack.effects) - 1
    return effect


def remove_effect(obj, index):
    stack = obj.impasto_motion
    weights.remove_weight_curve(obj, stack.effects[index])
    stack.effects.remove(index)
    stack.active_effect_index = max(0, min(stack.active_effect_index, len(stack.effects) - 1))


def motion_object_poll(context):
    obj = context.object
    return obj is not None and obj.type == 'MESH' and not obj.impasto.is_layer


class IMPASTO_OT_motion_effect_add(bpy.types.Operator):
    """Add a motion effect to the object's stack"""
    bl_idname = "impasto.motion_effect_add"
    bl_label = "Add Motion Effect"
    bl_options = {'REGISTER', 'UNDO'}

    kind: bpy.props.EnumProperty(name="Kind", items=properties.EFFECT_KINDS,
                                 default='INSTANT_RENDER')

    @classmethod
    def poll(cls, context):
        return motion_object_poll(context)

    def execute(self, context):
        add_effect(context.object, self.kind)
        return {'FINISHED'}


class IMPASTO_OT_motion_effect_remove(bpy.types.Operator):
    """Remove the active motion effect"""
    bl_idname = "impasto.motion_effect_remove"
    bl_label = "Remove Motion Effect"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return motion_object_poll(context) and len(context.object.impasto_motion.effects) > 0

    def execute(self, context):
        obj = context.object
        index = obj.impasto_motion.active_effect_index
        if not 0 <= index < len(obj.impasto_motion.effects):
            return {'CANCELLED'}
        remove_effect(obj, index)
        return {'FINISHED'}


class IMPASTO_OT_motion_effect_move(bpy.types.Operator):
    """Move the active motion effect up or down the stack"""
    bl_idname = "impasto.motion_effect_move"
    bl_label = "Move Motion Effect"
    bl_options = {'REGISTER', 'UNDO'}

    direction: bpy.props.EnumProperty(items=[('UP', "Up", ""), ('DOWN', "Down", "")],
                                      default='UP')

    @classmethod
    def poll(cls, context):
        return motion_object_poll(context) and len(context.object.impasto_motion.effects) > 1

    def execute(self, context):
        stack = context.object.impasto_motion
        index = stack.active_effect_index
        target = index - 1 if self.direction == 'UP' else index + 1
        if not (0 <= index < len(stack.effects) and 0 <= target < len(stack.effects)):
            return {'CANCELLED'}
        stack.effects.move(index, target)
        stack.active_effect_index = target
        return {'FINISHED'}
