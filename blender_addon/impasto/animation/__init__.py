"""Animating paintings (thesis ch. 4): stroke skinning to the proxy's deformation
(skinning.py), configuration keys and the configuration space (configuration.py), temporal
keys (temporal.py), pose-space drivers (pose_space.py), shaping tools (shaping.py), and a
frame's posed strokes (frame.py). The maths is in the core module (_impasto, core/animation);
this package reads the depsgraph into arrays, stores keys and bindings in the .blend, and
adds the keys to the stroke layers' settings."""
import bpy

from ..strokes import properties as stroke_properties
from . import operators, pose_space, properties, ui

classes = properties.classes + operators.classes + ui.classes

register_classes, unregister_classes = bpy.utils.register_classes_factory(classes)


def register():
    register_classes()
    for name, prop in properties.layer_properties().items():
        setattr(stroke_properties.IMPASTO_PG_layer, name, prop)
    bpy.types.Scene.impasto_configuration = bpy.props.PointerProperty(
        type=properties.IMPASTO_PG_configuration_space, name="impasto Configuration Space")
    pose_space.register()


def unregister():
    pose_space.unregister()
    del bpy.types.Scene.impasto_configuration
    for name in properties.layer_properties():
        delattr(stroke_properties.IMPASTO_PG_layer, name)
    unregister_classes()
