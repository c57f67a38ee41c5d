"""Python API for scripts, samples and tools: stroke layers and strokes.

    layer = api.new_stroke_layer(proxy=suzanne)
    numbers = api.add_strokes(layer, [points_a, points_b], width_px=12, camera=scene.camera,
                              color=[(1, 0, 0), (0, 0, 1)])

World points are stored in the layer's local space (in the proxy's rest pose when the layer
follows its proxy's deformation, animation/skinning.py); stroke numbers are global across the
stroke layers of the scene (a new stroke gets the largest number so far + 1).
"""
import bpy
import numpy as np

from . import core_module
from .animation import skinning
from .render import camera as camera_export
from .strokes import layer_mesh
from .strokes.layer_mesh import is_stroke_layer
from .strokes.properties import IMPASTO_PG_stroke_settings

# The per-stroke settings, as the layers' stroke settings name them.
STROKE_SETTING_NAMES = IMPASTO_PG_stroke_settings.stroke_attribute_names


def new_stroke_layer(name="Strokes", proxy=None, collection=None):
    """Creates an empty stroke layer (mesh object marked by impasto) with one soft round
    brush. With a `proxy`, the layer is parented to it with an identity parent inverse, so
    the layer's local space is the proxy's rest space. Linked into `collection`, else the
    proxy's first collection, else the scene's active collection."""
    mesh = bpy.data.meshes.new(name)
    layer_mesh.ensure_attributes(mesh)
    layer = bpy.data.objects.new(name, mesh)
    if collection is None:
        collection = proxy.users_collection[0] if proxy is not None and proxy.users_collection \
            else bpy.context.collection
    collection.objects.link(layer)
    if proxy is not None:
        layer.parent = proxy
        layer.matrix_parent_inverse.identity()
    layer.impasto.is_layer = True
    add_soft_round_brush(layer)
    return layer


def add_soft_round_brush(layer, name="Soft Round"):
    """Appends the built-in soft round brush to the layer's brushes; returns its index."""
    brush = layer.impasto.brushes.add()
    brush.name = name
    brush.kind = 'SOFT_ROUND'
    return len(layer.impasto.brushes) - 1


def add_image_brush(layer, image, name=None):
    """Appends an image brush (bpy.types.Image) to the layer's brushes; returns its index."""
    brush = layer.impasto.brushes.add()
    brush.name = name or image.name
    brush.kind = 'IMAGE'
    brush.image = image
    return len(layer.impasto.brushes) - 1


def stroke_layers(scene):
    """The stroke layer objects of a scene."""
    return [obj for obj in scene.objects if is_stroke_layer(obj)]


def next_stroke_number(scene):
    """The stroke number a new stroke gets: 1 + the largest of all layers of the scene."""
    largest = -1
    for layer in stroke_layers(scene):
        if len(layer.data.vertices):
            numbers = layer_mesh.read_strokes(layer.data)["stroke_number"]
            if len(numbers):
                largest = max(largest, int(numbers.max()))
    return largest + 1


def read_strokes(layer):
    """The layer's strokes as numpy arrays in its local space (see layer_mesh.read_strokes)."""
    _require_layer(layer)
    return layer_mesh.read_strokes(layer.data)


def _require_layer(layer):
    if not is_stroke_layer(layer):
        raise ValueError(f"'{getattr(layer, 'name', layer)}' is not an impasto stroke layer")


def _per_stroke(name, value, stroke_count, dtype, shape=()):
    array = np.asarray(value, dtype=np.float64 if dtype != np.int64 else np.int64)
    if array.shape == shape:
        array = np.broadcast_to(array, (stroke_count,) + shape)
    if array.shape != (stroke_count,) + shape:
        raise ValueError(f"{name} must be one value or one per stroke, shape "
                         f"{(stroke_count,) + shape}; got shape {np.shape(value)}")
    if not np.all(np.isfinite(array)):
        stroke = int(np.flatnonzero(~np.isfinite(array.reshape(stroke_count, -1)).any(1))[0])
        raise ValueError(f"{name} of stroke {stroke} is not finite")
    return np.array(array, dtype=dtype)


def _per_point(name, value, lengths):
    """One scalar per stroke, or one (N_i,) array per stroke -> (P,) float64."""
    if isinstance(value, (int, float, np.number)) or \
            (isinstance(value, np.ndarray) and value.ndim == 0):
        return np.full(int(np.sum(lengths)), float(value))
    if len(value) != len(lengths):
        raise ValueError(f"{name} needs one value or array per stroke ({len(lengths)} strokes), "
                         f"got {len(value)}")
    parts = []
    for stroke, (item, length) in enumerate(zip(value, lengths)):
        item = np.asarray(item, np.float64)
        if item.ndim == 0:
            item = np.full(length, float(item))
        if item.shape != (length,):
            raise ValueError(f"{name} of stroke {stroke} must have shape ({length},), got "
                             f"{item.shape}")
        parts.append(item)
    return np.concatenate(parts)


def _camera(camera, scene, depsgraph):
    """A `_impasto.Camera` from a camera object (as evaluated now) or an `_impasto.Camera`."""
    impasto = core_module.require()
    if isinstance(camera, impasto.Camera):
        return camera
    return camera_export.camera_from_object(camera.evaluated_get(depsgraph), scene.render)


def _stroke_points(points):
    """The strokes' points, checked, as one (P, 3) float64 array and the (S,) point counts."""
    point_arrays = []
    for stroke, stroke_points in enumerate(points):
        stroke_points = np.asarray(stroke_points, np.float64)
        if stroke_points.ndim != 2 or stroke_points.shape[1] != 3:
            raise ValueError(f"points of stroke {stroke} must have shape (N, 3), got "
                             f"{stroke_points.shape}")
        if len(stroke_points) == 0:
            raise ValueError(f"stroke {stroke} has no points")
        bad = np.flatnonzero(~np.isfinite(stroke_points).all(axis=1))
        if len(bad):
            raise ValueError(f"point {int(bad[0])} of stroke {stroke} is not finite: "
                             f"{tuple(stroke_points[bad[0]])}")
        point_arrays.append(stroke_points)
    return np.concatenate(point_arrays), np.array([len(p) for p in point_arrays], np.int64)


def _per_stroke_settings(layer, stroke_count, given):
    """STROKE_SETTING_NAMES -> (S,) or (S, 3) arrays: the `given` values (None where unset),
    else the layer's stroke settings."""
    defaults = layer.impasto.stroke_settings
    settings = {}
    for name in STROKE_SETTING_NAMES:
        value = given[name]
        if value is None:
            value = tuple(defaults.color) if name == "color" else getattr(defaults, name)
        settings[name] = _per_stroke(name, value, stroke_count,
                                     np.int32 if name == "brush" else np.float32,
                                     (3,) if name == "color" else ())
    if np.any(settings["spacing"] < 0.01):
        raise ValueError(f"spacing of stroke {int(np.argmax(settings['spacing'] < 0.01))} is "
                         "below 0.01")
    return settings


def _paint_camera(camera, scene, depsgraph):
    """The view the strokes were painted in: `camera`, else the scene's camera where the core
    can project through it, else None."""
    if camera is not None:
        return _camera(camera, scene, depsgraph)
    if scene.camera is not None and scene.camera.type == 'CAMERA' \
            and scene.camera.data.type in {'PERSP', 'ORTHO'} and core_module._impasto is not None:
        return _camera(scene.camera, scene, depsgraph)
    return None


def _world_radii(radius, width_px, paint_camera, widths, world_points, lengths):
    """(P,) world radii: `radius` per stroke or point, else from the strokes' screen `widths`
    (S,) in the paint camera (`width_px` given): r_i = world_radius_for_width(camera, p_i, w)."""
    if radius is None:
        if width_px is None or paint_camera is None:
            raise ValueError("give world radii (radius=...) or screen widths with the camera "
                             "they were painted in (width_px=..., camera=...)")
        impasto = core_module.require()
        # world_radius_for_width takes one width: call it once per distinct width.
        width_per_point = np.repeat(widths, lengths)
        world_radius = np.empty(len(world_points))
        for width in np.unique(width_per_point):
            points_with_width = width_per_point == width
            world_radius[points_with_width] = impasto.world_radius_for_width(
                paint_camera, world_points[points_with_width], float(width))
    else:
        world_radius = _per_point("radius", radius, lengths)
    bad = np.flatnonzero(~np.isfinite(world_radius) | (world_radius < 0))
    if len(bad):
        stroke = int(np.searchsorted(np.cumsum(lengths), bad[0], side="right"))
        raise ValueError(f"radius of stroke {stroke} is negative or not finite "
                         f"({world_radius[bad[0]]})")
    return world_radius


def _layer_space(layer, depsgraph, world_points, world_radius):
    """World points and radii to the layer's stored space: (local points, local radii, skin
    binding or None). Points go through the inverse of the layer's matrix, radii by its mean
    scale; a layer that follows its proxy stores rest positions, bound in the proxy's current
    pose, so the strokes show where they were painted (thesis §4.3)."""
    matrix_world = np.array(layer.evaluated_get(depsgraph).matrix_world, dtype=np.float64)
    layer_from_world = np.linalg.inv(matrix_world)
    local_points = world_points @ layer_from_world[:3, :3].T + layer_from_world[:3, 3]
    local_radius = world_radius / abs(np.linalg.det(matrix_world[:3, :3])) ** (1.0 / 3.0)
    proxy = skinning.layer_proxy(layer)
    if proxy is None:
        return local_points, local_radius, None
    local_points, skin_vertex, skin_weight, _ = skinning.rest_from_posed(
        layer, proxy, depsgraph, local_points)
    return local_points, local_radius, (skin_vertex, skin_weight)


def add_strokes(layer, points, *, radius=None, width_px=None, camera=None, scene=None,
                pressure=1.0, color=None, spacing=None, flow=None, brush=None, seed=None,
                pressure_width=None, pressure_flow=None, jitter_rotation=None,
                jitter_flow=None, jitter_width=None):
    """Adds strokes to a stroke layer; returns their stroke numbers (S,) int32.

    points: list of S arrays (N_i, 3), world space, N_i >= 1.
    radius: world radii r_i — one per stroke or one (N_i,) array per stroke; or None and
        `width_px` with a `camera`: r_i = world_radius_for_width(camera, p_i, width_px).
    width_px: screen width rho per stroke (default: the layer's stroke settings).
    camera: camera object (with `scene`'s render settings) or `_impasto.Camera`; the paint
        view, also giving the reference screen positions (else the scene camera, else 0).
    pressure: per stroke or per point, in [0, 1].
    color (S,3) or (3,), spacing, flow, brush, seed (uint32; default the stroke number),
    pressure_width, pressure_flow, jitter_rotation (radians), jitter_flow, jitter_width:
        one value or one per stroke; unset ones come from layer.impasto.stroke_settings.
    Raises ValueError naming the stroke on empty strokes, non-finite values, bad shapes.
    """
    _require_layer(layer)
    scene = scene or bpy.context.scene
    stroke_count = len(points)
    if stroke_count == 0:
        return np.zeros(0, np.int32)
    world_points, lengths = _stroke_points(points)
    settings = _per_stroke_settings(layer, stroke_count, {
        "color": color, "width_px": width_px, "spacing": spacing, "flow": flow, "brush": brush,
        "pressure_width": pressure_width, "pressure_flow": pressure_flow,
        "jitter_rotation": jitter_rotation, "jitter_flow": jitter_flow,
        "jitter_width": jitter_width})
    # Evaluating the depsgraph brings matrix_world of new or moved objects up to date.
    depsgraph = bpy.context.evaluated_depsgraph_get()
    paint_camera = _paint_camera(camera, scene, depsgraph)
    world_radius = _world_radii(radius, width_px, paint_camera if camera is not None else None,
                                settings["width_px"], world_points, lengths)
    point_pressure = _per_point("pressure", pressure, lengths)
    if np.any(~np.isfinite(point_pressure) | (point_pressure < 0) | (point_pressure > 1)):
        raise ValueError("pressure must be in [0, 1]")
    if paint_camera is not None:
        reference_screen = np.asarray(paint_camera.project(world_points), np.float64)[:, :2]
    else:
        reference_screen = np.zeros((len(world_points), 2))
    local_points, local_radius, skin_binding = _layer_space(layer, depsgraph, world_points,
                                                            world_radius)

    first_number = next_stroke_number(scene)
    stroke_numbers = np.arange(first_number, first_number + stroke_count, dtype=np.int32)
    settings["stroke_number"] = stroke_numbers
    settings["seed"] = stroke_numbers.astype(np.uint32) if seed is None else \
        _per_stroke("seed", seed, stroke_count, np.int64).astype(np.uint32)
    layer_mesh.append_strokes(
        layer.data, local_points.astype(np.float32), lengths,
        {"world_radius": local_radius.astype(np.float32),
         "pressure": point_pressure.astype(np.float32),
         "reference_screen": reference_screen.astype(np.float32)},
        settings)
    if skin_binding is not None:
        skinning.store_binding(layer, depsgraph, *skin_binding)
    return stroke_numbers


def set_stroke_settings(layer, strokes=None, **settings):
    """Sets per-stroke settings (STROKE_SETTING_NAMES) of some strokes of a layer.

    strokes: None for all strokes, a (S,) bool mask or indices into the layer's strokes.
    Changing `width_px` scales the strokes' world radii by new width / old width, so the
    painted width follows. Returns the number of strokes changed.
    """
    _require_layer(layer)
    unknown = set(settings) - set(STROKE_SETTING_NAMES)
    if unknown:
        raise ValueError(f"unknown stroke settings: {', '.join(sorted(unknown))}")
    current = layer_mesh.read_strokes(layer.data)
    count = len(current["stroke_start"]) - 1
    if strokes is None:
        mask = np.ones(count, bool)
    else:
        strokes = np.asarray(strokes)
        mask = strokes if strokes.dtype == bool else np.isin(np.arange(count), strokes)
        if mask.shape != (count,):
            raise ValueError(f"stroke mask must have shape ({count},), got {mask.shape}")
    values = {}
    for name, value in settings.items():
        shape = (3,) if name == "color" else ()
        values[name] = _per_stroke(name, value, 1, np.int32 if name == "brush" else np.float32,
                                   shape)[0]
    if "spacing" in values and values["spacing"] < 0.01:
        raise ValueError("spacing must be at least 0.01")
    radius_scale = None
    if "width_px" in values:
        if values["width_px"] <= 0:
            raise ValueError("width_px must be positive")
        old_width = np.where(current["width_px"] > 0, current["width_px"], values["width_px"])
        radius_scale = np.where(mask, values["width_px"] / old_width, 1.0)
    layer_mesh.write_stroke_values(layer.data, mask, values, radius_scale)
    return int(mask.sum())
