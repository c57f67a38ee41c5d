"""The IMPASTO render engine. Registered in order, unregistered in reverse."""
import bpy

from . import engine

classes = (
    engine.IMPASTO_RenderEngine,
)

# Blender's helper: registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(classes)
