"""The surface shader of a motion object: its Principled base colour (constant or image
texture), the scene's lights and the world's colour as ambient."""
import math

import numpy as np

from .. import compat, core_module
from ..render import world as world_export


def srgb_to_linear(values):
    values = np.asarray(values, np.float32)
    return np.where(values <= 0.04045, values / 12.92, ((values + 0.055) / 1.055) ** 2.4)


def image_texture(image):
    """(h, w, 4) float32 linear RGBA of a Blender image, row 0 at v = 0, or None."""
    width, height = image.size
    if width == 0 or height == 0:
        return None
    pixels = np.empty(width * height * 4, np.float32)
    image.pixels.foreach_get(pixels)
    pixels = pixels.reshape(height, width, 4)
    if not image.is_float and image.colorspace_settings.name == 'sRGB':
        pixels[..., :3] = srgb_to_linear(pixels[..., :3])
    return np.ascontiguousarray(pixels)


def base_color(obj):
    """(rgb, texture or None): the base colour of the first Principled (or Diffuse) BSDF of the
    object's first material (its value, or an Image Texture linked to it), else the material's
    viewport colour, else 0.8 grey."""
    material = obj.active_material if obj.active_material is not None else (
        obj.material_slots[0].material if obj.material_slots else None)
    if material is None:
        return (0.8, 0.8, 0.8), None
    if compat.uses_nodes(material):
        for node in material.node_tree.nodes:
            if node.type not in {'BSDF_PRINCIPLED', 'BSDF_DIFFUSE'}:
                continue
            socket = node.inputs["Base Color" if node.type == 'BSDF_PRINCIPLED' else "Color"]
            if socket.is_linked:
                source = socket.links[0].from_node
                if source.type == 'TEX_IMAGE' and source.image is not None:
                    texture = image_texture(source.image)
                    if texture is not None:
                        return tuple(socket.default_value[:3]), texture
            return tuple(socket.default_value[:3]), None
    return tuple(material.diffuse_color[:3]), None


def scene_lights(depsgraph, target):
    """Core light tuples (directional, vector, rgb) of the visible lights, scaled as Cycles
    lights a diffuse surface (measured: a white plane facing a sun of strength 1 renders 1 / pi,
    one 2 units from a 100 W point light 100 / (16 pi^2)): a sun is directional (towards the
    light, colour x strength / pi); other lights are point lights at their position with
    colour x power / (4 pi^2 d^2), d their distance to `target` (the core has no falloff). The
    world colour as ambient matches Cycles' unoccluded uniform world light likewise."""
    lights = []
    for instance in depsgraph.object_instances:
        obj = instance.object
        if obj.type != 'LIGHT':
            continue
        light = obj.data
        matrix = np.array(instance.matrix_world, dtype=np.float64)
        color = np.array(light.color[:3], np.float64)
        if light.type == 'SUN':
            direction = matrix[:3, :3] @ np.array((0.0, 0.0, 1.0))
            direction /= np.linalg.norm(direction)
            lights.append((True, tuple(direction), tuple(color * light.energy / math.pi)))
        else:
            position = matrix[:3, 3]
            distance_sq = max(float(np.sum((position - target) ** 2)), 1e-8)
            lights.append((False, tuple(position),
                           tuple(color * light.energy / (4.0 * math.pi ** 2 * distance_sq))))
    return lights


def shader_arrays(obj, depsgraph, scene):
    """(base colour, texture or None, ambient, lights) of SHADE: the base colour (or texture)
    lit by the lights, the world colour as ambient."""
    color, texture = base_color(obj)
    ambient = world_export.world_color(scene.world)
    target = np.array(obj.evaluated_get(depsgraph).matrix_world.translation, np.float64)
    return color, texture, ambient, scene_lights(depsgraph, target)


def surface_shader(arrays):
    """The core SurfaceShader of shader_arrays(...)."""
    impasto = core_module.require()
    color, texture, ambient, lights = arrays
    return impasto.SurfaceShader(base_color=color, ambient=ambient, lights=lights,
                                 texture=texture)
