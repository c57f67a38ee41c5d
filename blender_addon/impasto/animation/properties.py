"""Data of the animation tools stored in the .blend: the configuration space of a scene
(Scene.impasto_configuration), and the configuration and temporal keys of a stroke layer, which
this package adds to the layer's settings (Object.impasto.configuration_keys, .temporal_keys)."""
import bpy


class IMPASTO_PG_dimension(bpy.types.PropertyGroup):
    """One dimension of the configuration space: an animatable float reached by an RNA path."""
    target: bpy.props.PointerProperty(
        name="Target", type=bpy.types.Object,
        description="Object the data path starts from (the scene when empty)",
    )
    data_path: bpy.props.StringProperty(
        name="Data Path",
        description="Path of a float from the target, e.g. "
                    "pose.bones[\"forearm\"].rotation_quaternion[1], "
                    "data.shape_keys.key_blocks[\"Smile\"].value, location[2] or [\"prop\"]",
    )
    scale: bpy.props.FloatProperty(
        name="Scale", default=1.0, min=1e-6, soft_max=100.0,
        description="Factor applied to this coordinate before interpolating: how much a unit of "
                    "it counts against the other dimensions",
    )


class IMPASTO_PG_coordinate(bpy.types.PropertyGroup):
    value: bpy.props.FloatProperty(name="Value")


class IMPASTO_PG_configuration_key(bpy.types.PropertyGroup):
    """A key of a layer at one point of the configuration space (thesis §4.4): the layer's
    opacity and/or the positions of all its points there."""
    configuration: bpy.props.CollectionProperty(
        type=IMPASTO_PG_coordinate, name="Configuration",
        description="The key's point in configuration space, one value per dimension",
    )
    in_configuration_space: bpy.props.BoolProperty(
        name="In Configuration Space", default=True,
        description="The key has a configuration point; off for values that only temporal "
                    "keys use",
    )
    use_opacity: bpy.props.BoolProperty(name="Opacity Key", default=True)
    opacity: bpy.props.FloatProperty(
        name="Opacity", default=1.0, min=0.0, max=1.0, subtype='FACTOR',
        description="The layer's opacity at this key",
    )
    use_position: bpy.props.BoolProperty(name="Position Key", default=False)
    position_attribute: bpy.props.StringProperty(
        name="Position Attribute",
        description="FLOAT_VECTOR point attribute of the layer mesh holding each point's offset "
                    "from its stored (rest) position at this key",
    )


class IMPASTO_PG_temporal_key(bpy.types.PropertyGroup):
    """A key of a layer on the timeline (thesis §4.5): the values of one of the layer's keys
    (its value slot) at a frame, or a sentinel that bounds where temporal keys apply."""
    frame: bpy.props.FloatProperty(name="Frame", default=1.0)
    is_sentinel: bpy.props.BoolProperty(
        name="Sentinel", default=False,
        description="Carries no value: the configuration keys alone apply beyond it",
    )
    slot: bpy.props.IntProperty(
        name="Value", default=0, min=0,
        description="Index of the layer key whose opacity and positions this key shows",
    )


class IMPASTO_PG_configuration_space(bpy.types.PropertyGroup):
    dimensions: bpy.props.CollectionProperty(type=IMPASTO_PG_dimension, name="Dimensions")
    active_dimension_index: bpy.props.IntProperty(name="Active Dimension", default=0, min=0)


classes = (
    IMPASTO_PG_dimension,
    IMPASTO_PG_coordinate,
    IMPASTO_PG_configuration_key,
    IMPASTO_PG_temporal_key,
    IMPASTO_PG_configuration_space,
)


def layer_properties():
    """The properties this package adds to a stroke layer's settings (strokes/properties.py
    IMPASTO_PG_layer) when it registers: name -> property."""
    return {
        "configuration_keys": bpy.props.CollectionProperty(
            type=IMPASTO_PG_configuration_key, name="Configuration Keys",
            description="Opacity and position keys of this layer in the scene's configuration "
                        "space"),
        "active_configuration_key_index": bpy.props.IntProperty(name="Active Key", default=0,
                                                                min=0),
        "temporal_keys": bpy.props.CollectionProperty(
            type=IMPASTO_PG_temporal_key, name="Temporal Keys",
            description="Keys of this layer on the timeline, with sentinels (override the "
                        "configuration keys where they apply)"),
        "active_temporal_key_index": bpy.props.IntProperty(name="Active Temporal Key",
                                                           default=0, min=0),
    }
