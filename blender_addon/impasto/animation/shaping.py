"""The shaping tools of thesis §4.4.2 on a layer's position key: smudging moves the key's
points along a tool stroke's direction, expansion along the canvas normal (the proxy's
surface normal at the closest point), both by `distance` x (2r^3 - 3r^2 + 1) within `radius`
of the tool path (`_impasto.smudge_points`, `_impasto.expand_points`).

Tool paths are in the layer's local rest space (where keys live): a path painted on a posed
character is brought there by the layer's skinning first (skinning.rest_from_posed).
"""
import numpy as np
from mathutils import Vector
from mathutils.bvhtree import BVHTree

from .. import core_module
from ..strokes import layer_mesh
from . import configuration, skinning


def key_positions(layer, key):
    """(P,3) float32 rest-pose local positions of a position key (read_strokes order)."""
    arrays = layer_mesh.read_strokes(layer.data)
    offsets = configuration.read_offsets(layer.data, key)[arrays["point_order"]]
    return (arrays["position"] + offsets).astype(np.float32)


def _position_key(layer, index):
    keys = layer.impasto.configuration_keys
    if not 0 <= index < len(keys):
        raise ValueError(f"layer '{layer.name}' has no key {index}")
    key = keys[index]
    if not key.use_position or not key.position_attribute:
        raise ValueError(f"key '{key.name}' of layer '{layer.name}' is no position key")
    return key


def smudge_key(layer, index, path, radius, distance):
    """Smudges position key `index` of `layer` along `path` (M,3) local rest space."""
    key = _position_key(layer, index)
    moved = core_module.require().smudge_points(
        key_positions(layer, key), np.asarray(path, np.float64), float(radius), float(distance))
    configuration.write_key_values(layer, key, positions=moved)
    return moved


def canvas_normals(layer, points):
    """(P,3) unit normals of the layer's proxy at the points' closest surface points (the
    canvas normal near the surface, thesis §3.3.4), points in the layer's local rest space."""
    proxy = layer.parent
    if proxy is None or proxy.type != 'MESH' or len(proxy.data.polygons) == 0:
        raise ValueError(f"layer '{layer.name}' has no proxy mesh with faces for the canvas "
                         "normal")
    vertices, triangles = skinning.rest_mesh_arrays(proxy)
    tree = BVHTree.FromPolygons([Vector(v) for v in vertices], triangles.tolist())
    to_proxy = np.linalg.inv(np.array(proxy.matrix_world)) @ np.array(layer.matrix_world)
    proxy_points = points @ to_proxy[:3, :3].T + to_proxy[:3, 3]
    normals = np.array([tree.find_nearest(Vector(p))[1] for p in proxy_points], np.float64)
    # Back to the layer's space (normals by the inverse transpose).
    normals = normals @ np.linalg.inv(to_proxy[:3, :3])
    return (normals / np.linalg.norm(normals, axis=1, keepdims=True)).astype(np.float32)


def expand_key(layer, index, path, radius, distance):
    """Expands position key `index` of `layer` along the canvas normal near `path`."""
    key = _position_key(layer, index)
    points = key_positions(layer, key)
    moved = core_module.require().expand_points(
        points, canvas_normals(layer, points), np.asarray(path, np.float64), float(radius),
        float(distance))
    configuration.write_key_values(layer, key, positions=moved)
    return moved
