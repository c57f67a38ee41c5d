"""Pose-space drivers: the configuration-space interpolation of §4.4.3
driving any animatable float through Blender's own driver system, where rigging TDs would
use RBF drivers (no radius to tune).

    driver = pose_space.add_driver(key_id, 'key_blocks["Corrective"].value', scene)
    pose_space.add_key(key_id, 'key_blocks["Corrective"].value', value=1.0)  # at this pose

The driver is a scripted expression ``impasto_pose_space(self, "<name>", v0, v1, ...)``: one
driver variable per dimension of the scene's configuration space (a single property, the
dimension's target and data path), ``self`` the driven struct. The keys (configuration points
and values) are stored on the driven ID as the custom property ``impasto_pose_space_<name>``
(a group: dimension count, scales, key points, values), so they are saved, undone and linked
with it. ``impasto_pose_space`` is registered in bpy.app.driver_namespace by the add-on (and
again after loading a file); like every Python driver it runs when Blender may run the
file's scripts (Preferences > Save & Load > Auto Run Python Scripts, for files opened from
disk).
"""
import bpy
import numpy as np

from . import configuration

DRIVER_FUNCTION = "impasto_pose_space"
PROPERTY_PREFIX = "impasto_pose_space_"


def key_set_name(data_path):
    """A short name for the keys of one driven path (custom property names are limited)."""
    digest = 0
    for character in data_path:
        digest = (digest * 131 + ord(character)) % (1 << 40)
    return f"{digest:010x}"


def _keys_group(driven_id, name):
    return driven_id.get(PROPERTY_PREFIX + name)


def evaluate(keys, coordinates):
    """The interpolated value at `coordinates` of a stored key group (a dict-like with
    dimension, scale, points, values). A key group with no keys gives 0."""
    values = np.asarray(keys["values"], np.float64)
    if len(values) == 0:
        return 0.0
    dimension = int(keys["dimension"])
    points = np.asarray(keys["points"], np.float64).reshape(len(values), dimension)
    scale = np.asarray(keys["scale"], np.float64)
    weights = configuration.interpolator(points, scale).weights(
        np.asarray(coordinates, np.float64))
    return float(np.dot(weights, values))


def driver_function(driven, name, *coordinates):
    """bpy.app.driver_namespace["impasto_pose_space"]: the value of the driven property from
    the keys stored on its ID."""
    keys = _keys_group(driven.id_data, name)
    if keys is None:
        raise ValueError(f"impasto: no pose-space keys '{name}' on '{driven.id_data.name}'")
    return evaluate(keys, coordinates)


def add_driver(driven_id, data_path, scene, index=-1):
    """Drives driven_id.<data_path> (array element `index`, -1 for a scalar) from the scene's
    configuration space; returns the FCurve of the driver. The keys start empty (value 0)."""
    dimensions = configuration.dimensions(scene)
    if len(dimensions) == 0:
        raise ValueError("the scene's configuration space has no dimensions: add one first")
    for number, dimension in enumerate(dimensions):
        configuration.dimension_value(dimension, number, scene)  # clear error when unresolved
    name = key_set_name(f"{data_path}[{index}]")
    fcurve = driven_id.driver_add(data_path, index) if index >= 0 else \
        driven_id.driver_add(data_path)
    # The driver's value is the property's value: no keyframes (Blender 5 gives a new driver
    # F-curve the keys (0, 0) and (1, 1), whose evaluation snaps values within 1e-4 of a key
    # onto it) and no modifiers.
    while fcurve.keyframe_points:
        fcurve.keyframe_points.remove(fcurve.keyframe_points[0])
    while fcurve.modifiers:
        fcurve.modifiers.remove(fcurve.modifiers[0])
    driver = fcurve.driver
    driver.type = 'SCRIPTED'
    driver.use_self = True
    while driver.variables:
        driver.variables.remove(driver.variables[0])
    names = []
    for number, dimension in enumerate(dimensions):
        variable = driver.variables.new()
        variable.name = f"x{number}"
        variable.type = 'SINGLE_PROP'
        target = variable.targets[0]
        if dimension.target is not None:
            target.id_type = 'OBJECT'
            target.id = dimension.target
        else:
            target.id_type = 'SCENE'
            target.id = scene
        target.data_path = dimension.data_path
        names.append(variable.name)
    driver.expression = f'{DRIVER_FUNCTION}(self, "{name}", {", ".join(names)})'
    driven_id[PROPERTY_PREFIX + name] = {
        "path": data_path, "index": index, "dimension": len(dimensions),
        "scale": [float(d.scale) for d in dimensions], "points": [], "values": []}
    return fcurve


def _driver_coordinates(driven_id, data_path, index):
    fcurve = driven_id.animation_data.drivers.find(data_path, index=max(index, 0)) \
        if driven_id.animation_data else None
    if fcurve is None:
        raise ValueError(f"'{driven_id.name}' has no pose-space driver on {data_path}")
    coordinates = []
    for variable in fcurve.driver.variables:
        target = variable.targets[0]
        coordinates.append(float(target.id.path_resolve(target.data_path)))
    return coordinates


def add_key(driven_id, data_path, value, index=-1):
    """Keys `value` for driven_id.<data_path> at the current configuration (the values of
    the driver's variables now). Replaces a key at the same configuration. Returns the number
    of keys."""
    name = key_set_name(f"{data_path}[{index}]")
    keys = _keys_group(driven_id, name)
    if keys is None:
        raise ValueError(f"'{driven_id.name}' has no pose-space driver on {data_path}; add one "
                         "first")
    point = _driver_coordinates(driven_id, data_path, index)
    dimension = int(keys["dimension"])
    points = np.asarray(keys["points"], np.float64).reshape(-1, dimension)
    values = list(keys["values"])
    same = np.flatnonzero(np.all(points == np.asarray(point), axis=1)) if len(points) else []
    if len(same):
        values[int(same[0])] = float(value)
    else:
        points = np.vstack([points, point])
        values.append(float(value))
    keys["points"] = points.ravel().tolist()
    keys["values"] = values
    driven_id.update_tag()
    return len(values)


def register_driver_function():
    bpy.app.driver_namespace[DRIVER_FUNCTION] = driver_function


@bpy.app.handlers.persistent
def _on_load(*_):
    register_driver_function()


def register():
    register_driver_function()
    if _on_load not in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.append(_on_load)


def unregister():
    if _on_load in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.remove(_on_load)
    bpy.app.driver_namespace.pop(DRIVER_FUNCTION, None)
