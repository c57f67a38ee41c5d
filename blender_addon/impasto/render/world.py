"""The world's colour: the impasto engine's background and the motion shader's ambient light."""
from .. import compat


def world_color(world):
    """(r, g, b) linear: the uniform colour the world renders as. A world shaded by nodes whose
    output is a Background node gives its colour times its strength (a linked colour input
    counts as its default value); any other world gives World.color (its viewport colour).
    No world is black."""
    if world is None:
        return (0.0, 0.0, 0.0)
    if compat.uses_nodes(world):
        outputs = [node for node in world.node_tree.nodes if node.type == 'OUTPUT_WORLD']
        output = next((node for node in outputs if node.is_active_output),
                      outputs[0] if outputs else None)
        surface = output.inputs["Surface"] if output is not None else None
        if surface is not None and surface.is_linked and \
                surface.links[0].from_node.type == 'BACKGROUND':
            background = surface.links[0].from_node
            strength = background.inputs["Strength"].default_value
            return tuple(channel * strength
                         for channel in background.inputs["Color"].default_value[:3])
    return tuple(world.color[:3])
