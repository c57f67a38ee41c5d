"""Operators on the lists impasto keeps in the .blend (a layer's brushes and keys, an object's
motion effects, the scene's configuration dimensions): what their add, remove and move
operators share. Each is one undo step, and a ValueError becomes a message in the status bar,
the operator cancelled."""
import bpy

from .strokes.layer_mesh import is_stroke_layer


class ListOperator:
    """Mixin for an operator on a collection property. A subclass names the collection and its
    active index (`collection`, `active_index`), says where they live (`list_owner`), and does
    its work in `apply`, which returns a result set or None for {'FINISHED'}."""
    bl_options = {'REGISTER', 'UNDO'}
    collection = ""
    active_index = ""
    # The operator is available when the list has more items than this (-1: even when empty).
    minimum_items = -1

    @classmethod
    def list_owner(cls, context):
        """The data holding the collection, or None when the context has none."""
        raise NotImplementedError

    @classmethod
    def poll(cls, context):
        owner = cls.list_owner(context)
        return owner is not None and len(getattr(owner, cls.collection)) > cls.minimum_items

    def items(self, context):
        return getattr(self.list_owner(context), self.collection)

    def active_item_index(self, context):
        """The active item's index; a ValueError when there is none."""
        index = getattr(self.list_owner(context), self.active_index)
        if not 0 <= index < len(self.items(context)):
            raise ValueError(f"no active item in the list of {self.collection.replace('_', ' ')}")
        return index

    def set_active_index(self, context, index):
        """Makes `index` active, clamped to the list (0 when it is empty)."""
        setattr(self.list_owner(context), self.active_index,
                max(0, min(index, len(self.items(context)) - 1)))

    def apply(self, context):
        raise NotImplementedError

    def execute(self, context):
        try:
            return self.apply(context) or {'FINISHED'}
        except ValueError as error:
            self.report({'ERROR'}, str(error))
            return {'CANCELLED'}


class LayerListOperator(ListOperator):
    """An operator on a list of the active stroke layer's settings (Object.impasto)."""

    @classmethod
    def list_owner(cls, context):
        layer = context.active_object
        return layer.impasto if is_stroke_layer(layer) else None


class MoveItemOperator(ListOperator):
    """Moves the active item one place up or down its list, and keeps it active."""
    minimum_items = 1
    direction: bpy.props.EnumProperty(items=[('UP', "Up", ""), ('DOWN', "Down", "")],
                                      default='UP')

    def apply(self, context):
        index = self.active_item_index(context)
        target = index - 1 if self.direction == 'UP' else index + 1
        if not 0 <= target < len(self.items(context)):
            return {'CANCELLED'}
        self.items(context).move(index, target)
        self.set_active_index(context, target)
        return None
