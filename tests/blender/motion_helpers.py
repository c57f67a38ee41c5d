"""Scene building for the motion-effect tests: animated squares and their effect stacks."""
import bpy
import numpy as np

from impasto import compat
from impasto.motion import operators as motion_operators

# 160 px across 3.6 units at depth 5 (50 mm lens, 36 mm sensor): px per unit at y = 0.
PX_PER_UNIT = 160 / 3.6


def add_square(scene, name="Square", size=1.0, y=0.0, color=(0.2, 0.6, 0.9), subdivisions=1):
    """A square of side `size` in the plane y = `y` facing the default test camera (-y)."""
    n = subdivisions + 1
    xs = np.linspace(-size / 2, size / 2, n)
    vertices = [(x, y, z) for z in xs for x in xs]
    faces = [(j * n + i, j * n + i + 1, (j + 1) * n + i + 1, (j + 1) * n + i)
             for j in range(n - 1) for i in range(n - 1)]
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(vertices, [], faces)
    mesh.uv_layers.new(name="UVMap")
    obj = bpy.data.objects.new(name, mesh)
    scene.collection.objects.link(obj)
    material = bpy.data.materials.new(name)
    principled = compat.material_node_tree(material).nodes["Principled BSDF"]
    principled.inputs["Base Color"].default_value = (*color, 1.0)
    mesh.materials.append(material)
    return obj


def animate_location(obj, keys):
    """Linear keyframes {frame: (x, y, z)} of the object's location."""
    for frame, location in keys.items():
        obj.location = location
        obj.keyframe_insert("location", frame=frame)
    for fcurve in compat.action_fcurves(obj):
        for point in fcurve.keyframe_points:
            point.interpolation = 'LINEAR'


def add_effect(obj, kind, **settings):
    return motion_operators.add_effect(obj, kind, **settings)


def plain_world(scene, ambient=1.0):
    """A world whose colour is the ambient light (and background when not transparent)."""
    world = compat.new_plain_world("World", (ambient, ambient, ambient))
    scene.world = world
    return world


def column_of(x):
    """Pixel column of world x at depth 5 from the default test camera."""
    return int(80 + x * PX_PER_UNIT)
