"""Operators on an object's motion-effect stack: add, remove, move. Each is one undo step."""
import bpy

from ..list_operators import ListOperator, MoveItemOperator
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


class _EffectOperator(ListOperator):
    collection, active_index = "effects", "active_effect_index"

    @classmethod
    def list_owner(cls, context):
        obj = context.object
        is_motion_object = obj is not None and obj.type == 'MESH' and not obj.impasto.is_layer
        return obj.impasto_motion if is_motion_object else None


class IMPASTO_OT_motion_effect_add(_EffectOperator, bpy.types.Operator):
    """Add a motion effect to the object's stack"""
    bl_idname = "impasto.motion_effect_add"
    bl_label = "Add Motion Effect"

    kind: bpy.props.EnumProperty(name="Kind", items=properties.EFFECT_KINDS,
                                 default='INSTANT_RENDER')

    def apply(self, context):
        add_effect(context.object, self.kind)


class IMPASTO_OT_motion_effect_remove(_EffectOperator, bpy.types.Operator):
    """Remove the active motion effect"""
    bl_idname = "impasto.motion_effect_remove"
    bl_label = "Remove Motion Effect"
    minimum_items = 0

    def apply(self, context):
        remove_effect(context.object, self.active_item_index(context))


class IMPASTO_OT_motion_effect_move(_EffectOperator, MoveItemOperator, bpy.types.Operator):
    """Move the active motion effect up or down the stack"""
    bl_idname = "impasto.motion_effect_move"
    bl_label = "Move Motion Effect"
