"""Configuration-space keys (thesis §4.4): a layer's opacity and point positions keyed to
points of the scene's configuration space, interpolated by §4.4.3 (`_impasto.
ConfigurationInterpolator`, Eqs. 4.3-4.7).

The configuration space of a scene is Scene.impasto_configuration.dimensions: each dimension
an RNA path from an object (or the scene) to an animatable float, with a scale. A layer's keys
(Object.impasto.configuration_keys) hold their configuration point (one value per dimension),
an opacity and/or a position key. A position key is a FLOAT_VECTOR point attribute of the
layer mesh holding each point's OFFSET from its stored (rest) position. Attributes, not shape
keys: they are saved and undone with the mesh like the strokes themselves, Blender does not
apply them itself (a shape key with a value would move the evaluated mesh a second time), and
points painted after the key get a zero offset, i.e. they simply stay where they are painted.

Per frame (gather_strokes): the dimensions are evaluated once in the depsgraph, each layer's
opacity keys and position keys give one weight per key (the interpolator cached per key set),
opacity = clamp(sum w_k opacity_k), rest positions = stored + sum w_k offset_k; then skinning.
"""
import ast
import re

import numpy as np

from .. import core_module
from ..strokes import layer_mesh

POSITION_ATTRIBUTE_PREFIX = "impasto_position_key_"
# (key configurations bytes, scales bytes) -> ConfigurationInterpolator
_interpolator_cache = {}
_CACHE_SIZE = 64


def tag_changed(data):
    """Tells the depsgraph that keys or dimensions of a layer or scene changed (collection
    edits from Python do not), so evaluated copies and the viewport see them."""
    data.update_tag()


def dimensions(scene):
    return scene.original.impasto_configuration.dimensions


def _describe(dimension, index):
    owner = dimension.target.name if dimension.target is not None else "the scene"
    return f"configuration dimension {index} ('{dimension.data_path}' of {owner})"


def dimension_value(dimension, index, scene, depsgraph=None):
    """The float a dimension's path gives now (on the evaluated target when a depsgraph is
    given). ValueError naming the dimension when it does not resolve to a number."""
    owner = dimension.target if dimension.target is not None else scene
    if depsgraph is not None and dimension.target is not None:
        target = dimension.target
        disabled = target.hide_render if depsgraph.mode == 'RENDER' else target.hide_viewport
        owner = target.evaluated_get(depsgraph)
        if disabled or not owner.is_evaluated:
            # The depsgraph then does not animate it: its value would stay stale.
            what = "rendering" if depsgraph.mode == 'RENDER' else "viewports"
            raise ValueError(f"{_describe(dimension, index)}: '{target.name}' is disabled in "
                             f"{what}, so Blender does not animate it there: enable it (the "
                             "impasto engine draws only stroke layers)")
    if not dimension.data_path:
        raise ValueError(f"{_describe(dimension, index)} has no data path")
    try:
        value = owner.path_resolve(dimension.data_path)
    except ValueError:
        raise ValueError(f"{_describe(dimension, index)} does not resolve (a renamed bone, "
                         "shape key or property?)") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{_describe(dimension, index)} is not a number but "
                         f"{type(value).__name__}: give one component, e.g. "
                         f"{dimension.data_path}[0]")
    return float(value)


def configuration_point(scene, depsgraph=None):
    """(x (D,) float64, scale (D,) float64): the scene's current configuration."""
    dims = dimensions(scene)
    values = np.array([dimension_value(d, i, scene, depsgraph) for i, d in enumerate(dims)],
                      np.float64)
    return values, np.array([d.scale for d in dims], np.float64)


def key_point(key):
    return np.array([c.value for c in key.configuration], np.float64)


def interpolator(points, scale):
    """The cached `_impasto.ConfigurationInterpolator` of key points (n, D) and scales (D,)."""
    impasto = core_module.require()
    cache_key = (points.tobytes(), points.shape, scale.tobytes())
    cached = _interpolator_cache.get(cache_key)
    if cached is None:
        cached = impasto.ConfigurationInterpolator(points, scale)
        if len(_interpolator_cache) >= _CACHE_SIZE:
            _interpolator_cache.clear()
        _interpolator_cache[cache_key] = cached
    return cached


def key_weights(layer, keys, x, scale):
    """One weight per key of `keys` (a list of the layer's keys) at configuration x.
    ValueError naming the layer on keys made with another number of dimensions or two keys at
    the same configuration."""
    points = np.array([key_point(key) for key in keys], np.float64).reshape(len(keys), -1)
    if points.shape[1] != len(x):
        bad = next(key for key in keys if len(key.configuration) != len(x))
        raise ValueError(f"key '{bad.name}' of stroke layer '{layer.name}' has "
                         f"{len(bad.configuration)} coordinates but the configuration space "
                         f"has {len(x)} dimensions: update or delete it")
    if len(x) == 0:
        raise ValueError(f"stroke layer '{layer.name}' has configuration keys but the scene's "
                         "configuration space has no dimensions")
    try:
        return np.asarray(interpolator(points, scale).weights(x), np.float64)
    except ValueError as error:
        raise ValueError(f"configuration keys of stroke layer '{layer.name}': {error}") from None


def _settings(layer):
    """The layer's key collections, from the original object: Python edits of add-on
    properties do not reach the depsgraph's copies until something tags the object, and keys
    are not animated. (Animated values, the Opacity setting and the dimensions' values, are
    read from the evaluated data.)"""
    return layer.original.impasto


def opacity_keys(layer):
    """The layer's value slots of opacity: its keys with an opacity (in configuration space
    or used by temporal keys only)."""
    return [key for key in _settings(layer).configuration_keys if key.use_opacity]


def position_keys(layer):
    return [key for key in _settings(layer).configuration_keys
            if key.use_position and key.position_attribute]


def _temporal_track(slot_count, frames, value_index, is_sentinel):
    impasto = core_module.require()
    cache_key = ("temporal", slot_count, frames.tobytes(), value_index.tobytes(),
                 is_sentinel.tobytes())
    cached = _interpolator_cache.get(cache_key)
    if cached is None:
        cached = impasto.TemporalTrack(frames, value_index, is_sentinel, slot_count)
        if len(_interpolator_cache) >= _CACHE_SIZE:
            _interpolator_cache.clear()
        _interpolator_cache[cache_key] = cached
    return cached


def slot_weights(layer, slots, frame_configuration):
    """Weights (len(slots) + 1,) of one keyed quantity of a layer this frame: one per value
    slot (`slots`, a list of the layer's keys holding that quantity) and last the unkeyed
    value (the layer's Opacity setting, or zero offsets). Configuration-space keys give the
    configuration weights (§4.4.3; the unkeyed value alone without any); the layer's temporal
    keys then override them between their sentinels (§4.5, `_impasto.TemporalTrack`)."""
    all_keys = list(_settings(layer).configuration_keys)
    slot_of_key = {all_keys.index(key): slot for slot, key in enumerate(slots)}
    weights = np.zeros(len(slots) + 1, np.float64)
    in_space = [slot for slot, key in enumerate(slots) if key.in_configuration_space]
    if in_space:
        x, scale = frame_configuration.point()
        weights[in_space] = key_weights(layer, [slots[slot] for slot in in_space], x, scale)
    else:
        weights[-1] = 1.0
    temporal = [key for key in _settings(layer).temporal_keys
                if key.is_sentinel or key.slot in slot_of_key]
    if any(not key.is_sentinel for key in temporal):
        track = _temporal_track(
            len(weights), np.array([key.frame for key in temporal], np.float64),
            np.array([-1 if key.is_sentinel else slot_of_key[key.slot] for key in temporal],
                     np.int32),
            np.array([key.is_sentinel for key in temporal], bool))
        try:
            weights = np.asarray(track.blend(frame_configuration.frame(), weights), np.float64)
        except ValueError as error:
            raise ValueError(f"temporal keys of stroke layer '{layer.name}': {error}") from None
    return weights


def read_offsets(mesh, key):
    """(P,3) float32 offsets of a position key, vertex order. ValueError when missing."""
    attribute = mesh.attributes.get(key.position_attribute)
    if attribute is None or attribute.data_type != 'FLOAT_VECTOR' or attribute.domain != 'POINT':
        raise ValueError(f"position key '{key.name}' lacks its point attribute "
                         f"'{key.position_attribute}' in mesh '{mesh.name}'")
    offsets = np.empty(len(mesh.vertices) * 3, np.float32)
    attribute.data.foreach_get("vector", offsets)
    return offsets.reshape(-1, 3)


class FrameConfiguration:
    """The configuration and frame of one evaluation, read from the depsgraph when first
    needed."""

    def __init__(self, scene, depsgraph):
        self.scene = scene
        self.depsgraph = depsgraph
        self._point = None

    def point(self):
        if self._point is None:
            self._point = configuration_point(self.scene, self.depsgraph)
        return self._point

    def frame(self):
        return float(self.scene.frame_current_final)


def keyed_opacity(layer, frame_configuration):
    """The layer's opacity this frame: its keyed opacity when it has opacity keys (in
    configuration space or on the timeline), else its Opacity setting."""
    keys = opacity_keys(layer)
    if not keys:
        return layer.impasto.opacity
    weights = slot_weights(layer, keys, frame_configuration)
    values = [key.opacity for key in keys] + [layer.impasto.opacity]
    return float(core_module.require().keyed_opacity(weights, values))


def keyed_rest_positions(layer, mesh, positions, vertex_order, frame_configuration):
    """Rest-pose local positions (P,3), read_strokes order, with the layer's position keys
    applied: stored + sum_k w_k offset_k. Unchanged without position keys."""
    keys = position_keys(layer)
    if not keys:
        return positions
    weights = slot_weights(layer, keys, frame_configuration)
    # sum_k w_k offset_k over the keys that count at this configuration (most weights are
    # zero away from a key; the last slot, the unkeyed value, has zero offsets).
    used = [slot for slot in np.flatnonzero(weights[:-1])]
    if not used:
        return positions
    slots = np.stack([read_offsets(mesh, keys[slot]) for slot in used])
    offsets = core_module.require().blend_keyed_points(weights[used], slots)
    if not np.array_equal(vertex_order, np.arange(len(vertex_order))):
        offsets = offsets[vertex_order]
    return (positions + offsets).astype(np.float32)


# --- editing, for the API and the operators -------------------------------------------------

def add_dimension(scene, target, data_path, scale=1.0):
    """Appends a dimension; every existing key of every layer gets the dimension's current
    value (so the keys stay where they were, and independent of it: requirement 3).
    ValueError when the path does not resolve to a number. Returns the dimension."""
    dimension = dimensions(scene).add()
    dimension.target = target
    dimension.data_path = data_path
    dimension.scale = scale
    index = len(dimensions(scene)) - 1
    try:
        value = dimension_value(dimension, index, scene)
    except ValueError:
        dimensions(scene).remove(index)
        raise
    dimension.name = data_path
    for layer in _layers(scene):
        for key in layer.impasto.configuration_keys:
            key.configuration.add().value = value
        tag_changed(layer)
    tag_changed(scene)
    return dimensions(scene)[index]


def remove_dimension(scene, index):
    """Removes dimension `index` and that coordinate of every key."""
    dims = dimensions(scene)
    if not 0 <= index < len(dims):
        raise ValueError(f"there is no configuration dimension {index}")
    dims.remove(index)
    for layer in _layers(scene):
        for key in layer.impasto.configuration_keys:
            if index < len(key.configuration):
                key.configuration.remove(index)
        tag_changed(layer)
    tag_changed(scene)
    scene.impasto_configuration.active_dimension_index = max(0, min(index, len(dims) - 1))


def _layers(scene):
    return [obj for obj in scene.objects if obj.type == 'MESH' and obj.impasto.is_layer]


def _vertex_order(mesh):
    return layer_mesh.read_strokes(mesh)["point_order"]


def current_rest_positions(layer, scene, depsgraph=None):
    """The layer's rest-pose local positions as keyed at the current configuration (what the
    frame shows before skinning), read_strokes order."""
    arrays = layer_mesh.read_strokes(layer.data)
    return keyed_rest_positions(layer, layer.data, arrays["position"], arrays["point_order"],
                                FrameConfiguration(scene, depsgraph))


def _unique_attribute_name(mesh):
    number = 0
    while mesh.attributes.get(f"{POSITION_ATTRIBUTE_PREFIX}{number}") is not None:
        number += 1
    return f"{POSITION_ATTRIBUTE_PREFIX}{number}"


def write_key_values(layer, key, opacity=None, positions=None):
    """Sets a key's opacity and/or position values. positions: (P,3) rest-pose local
    positions in read_strokes order."""
    if opacity is not None:
        key.use_opacity = True
        key.opacity = float(opacity)
    if positions is not None:
        mesh = layer.data
        positions = np.asarray(positions, np.float64)
        if positions.shape != (len(mesh.vertices), 3) or not np.all(np.isfinite(positions)):
            raise ValueError(f"key positions of layer '{layer.name}' must be finite, shape "
                             f"({len(mesh.vertices)}, 3); got {positions.shape}")
        offsets = np.zeros((len(mesh.vertices), 3), np.float32)
        order = _vertex_order(mesh)
        offsets[order] = positions - layer_mesh.read_positions(mesh)[order]
        if not key.position_attribute or mesh.attributes.get(key.position_attribute) is None:
            key.position_attribute = _unique_attribute_name(mesh)
            mesh.attributes.new(key.position_attribute, 'FLOAT_VECTOR', 'POINT')
        mesh.attributes[key.position_attribute].data.foreach_set("vector", offsets.ravel())
        key.use_position = True
        mesh.update()
    tag_changed(layer)


def key_configuration(layer, scene, opacity=None, positions=None, name=None):
    """Adds a key of `layer` at the scene's current configuration (original data, as shown
    in the UI). opacity: the layer's opacity there (None: no opacity key); positions: (P,3)
    rest-pose local positions there (read_strokes order; None: no position key). Returns the
    key. ValueError when the configuration space is empty or another key of the layer is at
    the same configuration."""
    x, _ = configuration_point(scene)
    if len(x) == 0:
        raise ValueError("the scene's configuration space has no dimensions: add one first")
    for other in layer.impasto.configuration_keys:
        if other.in_configuration_space and len(other.configuration) == len(x) and \
                np.array_equal(key_point(other), x):
            raise ValueError(f"layer '{layer.name}' already has key '{other.name}' at this "
                             "configuration: update it instead")
    keys = layer.impasto.configuration_keys
    key = keys.add()
    key.name = name or f"Key {len(keys)}"
    key.use_opacity = opacity is not None
    for value in x:
        key.configuration.add().value = value
    try:
        write_key_values(layer, key, opacity, positions)
    except ValueError:
        keys.remove(len(keys) - 1)
        raise
    layer.impasto.active_configuration_key_index = len(keys) - 1
    tag_changed(layer)
    return key


def update_key(layer, index, scene, opacity=None, positions=None):
    """Moves key `index` to the current configuration and sets the given values."""
    key = layer.impasto.configuration_keys[index]
    x, _ = configuration_point(scene)
    key.configuration.clear()
    for value in x:
        key.configuration.add().value = value
    write_key_values(layer, key, opacity, positions)
    tag_changed(layer)
    return key


def remove_key(layer, index):
    keys = layer.impasto.configuration_keys
    if not 0 <= index < len(keys):
        raise ValueError(f"layer '{layer.name}' has no configuration key {index}")
    attribute = layer.data.attributes.get(keys[index].position_attribute) \
        if keys[index].position_attribute else None
    if attribute is not None:
        layer.data.attributes.remove(attribute)
    keys.remove(index)
    # Temporal keys showing this key's values go with it; later slots shift down by one.
    temporal = layer.impasto.temporal_keys
    for position in reversed(range(len(temporal))):
        if not temporal[position].is_sentinel and temporal[position].slot == index:
            temporal.remove(position)
        elif temporal[position].slot > index:
            temporal[position].slot -= 1
    tag_changed(layer)
    layer.impasto.active_configuration_key_index = max(0, min(index, len(keys) - 1))


_LAST_INDEX = re.compile(r"^(.*)\[([^\[\]]+)\]$")


def set_path_value(owner, data_path, value):
    """owner.<data_path> = value for an RNA path ending in an attribute, an array index or a
    custom property key."""
    match = _LAST_INDEX.match(data_path)
    if match:
        head, index = match.groups()
        container = owner.path_resolve(head) if head else owner
        index = int(index) if index.strip().lstrip("-").isdigit() else ast.literal_eval(index)
        container[index] = value
        return
    head, _, attribute = data_path.rpartition(".")
    container = owner.path_resolve(head) if head else owner
    setattr(container, attribute, value)


def jump_to_key(scene, key):
    """Sets every dimension's property back to the key's configuration."""
    dims = dimensions(scene)
    if len(key.configuration) != len(dims):
        raise ValueError(f"key '{key.name}' has {len(key.configuration)} coordinates but the "
                         f"configuration space has {len(dims)} dimensions")
    for index, (dimension, coordinate) in enumerate(zip(dims, key.configuration)):
        owner = dimension.target if dimension.target is not None else scene
        dimension_value(dimension, index, scene)  # a clear error when it does not resolve
        set_path_value(owner, dimension.data_path, coordinate.value)
