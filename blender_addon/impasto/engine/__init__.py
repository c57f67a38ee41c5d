"""The IMPASTO render engine. Registered in order, unregistered in reverse."""
import bpy

from . import engine

classes = (
    engine.IMPASTO_RenderEngine,
)


def register():
    for cls in classes:
        bpy.utils.register_class(cls)


def unregister():
    for cls in reversed(classes):
        bpy.utils.unregister_class(cls)
