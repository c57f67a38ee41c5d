"""Stroke skinning in Blender (thesis §4.3): a stroke layer follows its proxy's deformation.

A layer parented to a mesh proxy (api.new_stroke_layer(proxy=...)) with "Follow Proxy
Deformation" on stores its points in the proxy's rest pose, each bound to the closest
triangle of the proxy's ORIGINAL mesh (obj.data, its loop triangles) with barycentric weights
(layer_mesh.SKIN_ATTRIBUTES, so save, reload and undo keep the binding). Per frame the proxy's
EVALUATED mesh (armature, shape keys, any modifier that keeps the vertices) is the pose:
`_impasto.SkinningProxy.pose` gives the rigid motion M_i of every vertex's one-ring and each
point moves by M = sum_i w_i M_i (Eq. 4.1). Points are skinned in the proxy's object space;
the layer's matrix_world then takes them to world space as for any layer.

Points without a stored binding (added while not following, or the proxy's vertex count
changed since binding) are bound at rest when the frame is evaluated; `store_binding`
writes the binding into the mesh (api.add_strokes and the Rebind operator call it).
"""
import numpy as np

from .. import core_module
from ..strokes import layer_mesh

# Weights of a bound point sum to 1; unbound points (zeros) are far from it.
_BOUND_TOLERANCE = 1e-3
# (mesh pointer, vertex count, triangle count) -> (hash of the arrays, SkinningProxy)
_rest_proxy_cache = {}
_REST_CACHE_SIZE = 16
_IDENTITY = np.eye(4)


def layer_proxy(layer):
    """The (original) proxy object a layer follows, or None: its parent when that is a mesh
    that is not itself a stroke layer, has faces (nothing to bind to otherwise: the strokes
    follow its object transform only) and the layer's Follow Proxy Deformation is on."""
    layer = layer.original
    parent = layer.parent
    if parent is None or parent.type != 'MESH' or parent.impasto.is_layer or \
            len(parent.data.polygons) == 0:
        return None
    if not layer.impasto.follow_proxy_deformation or layer.parent_type != 'OBJECT':
        return None
    return parent


def rest_mesh_arrays(proxy):
    """(vertices (V,3) float64, triangles (F,3) int32) of the proxy's original mesh (its rest
    pose: the mesh data without modifiers, shape keys or armature)."""
    mesh = proxy.original.data
    vertices = np.empty(len(mesh.vertices) * 3, np.float64)
    mesh.vertices.foreach_get("co", vertices)
    triangles = np.empty(len(mesh.loop_triangles) * 3, np.int32)
    mesh.loop_triangles.foreach_get("vertices", triangles)
    return vertices.reshape(-1, 3), triangles.reshape(-1, 3)


def rest_proxy(proxy):
    """The `_impasto.SkinningProxy` of a proxy's rest mesh, cached while the mesh is unchanged.
    ValueError naming the proxy when it has no triangles."""
    impasto = core_module.require()
    vertices, triangles = rest_mesh_arrays(proxy)
    if len(triangles) == 0:
        raise ValueError(f"proxy '{proxy.name}' has no faces: stroke skinning needs triangles")
    key = (proxy.original.data.as_pointer(), len(vertices), len(triangles))
    digest = hash((vertices.tobytes(), triangles.tobytes()))
    cached = _rest_proxy_cache.get(key)
    if cached is not None and cached[0] == digest:
        return cached[1]
    skinning_proxy = impasto.SkinningProxy(vertices, triangles)
    if len(_rest_proxy_cache) >= _REST_CACHE_SIZE:
        _rest_proxy_cache.clear()
    _rest_proxy_cache[key] = (digest, skinning_proxy)
    return skinning_proxy


def posed_vertices(proxy, depsgraph):
    """(V,3) float64 vertices of the proxy's evaluated mesh in `depsgraph` (object space)."""
    proxy_evaluated = proxy.evaluated_get(depsgraph)
    hidden = proxy.hide_render if depsgraph.mode == 'RENDER' else proxy.hide_viewport
    if hidden or not proxy_evaluated.is_evaluated:
        # The depsgraph keeps such a proxy for its transform only: its mesh stays at rest.
        what = "rendering" if depsgraph.mode == 'RENDER' else "viewports"
        raise ValueError(f"proxy '{proxy.name}' is disabled in {what}, so Blender does not "
                         f"evaluate its deformation: enable it (the impasto engine never draws "
                         "proxies; hide it in the viewport with the eye icon instead)")
    mesh = proxy_evaluated.to_mesh()
    try:
        vertices = np.empty(len(mesh.vertices) * 3, np.float64)
        mesh.vertices.foreach_get("co", vertices)
    finally:
        proxy_evaluated.to_mesh_clear()
    return vertices.reshape(-1, 3)


def check_vertex_count(proxy, layer, posed, rest_vertex_count):
    if len(posed) != rest_vertex_count:
        raise ValueError(
            f"proxy '{proxy.name}' of stroke layer '{layer.name}' has {len(posed)} vertices after "
            f"its modifiers but its mesh, to which the strokes are bound, has "
            f"{rest_vertex_count}: skinning needs a deformation that keeps the vertices (move "
            "modifiers that add or remove vertices, e.g. Subdivision, after impasto's use, or "
            "turn off Follow Proxy Deformation)")


def proxy_from_layer(layer, proxy, depsgraph):
    """4x4 float64: layer-local coordinates to the proxy's object space (identity for a layer
    made by api.new_stroke_layer(proxy=...) and not moved)."""
    layer_world = np.array(layer.evaluated_get(depsgraph).matrix_world, np.float64)
    proxy_world = np.array(proxy.evaluated_get(depsgraph).matrix_world, np.float64)
    return np.linalg.inv(proxy_world) @ layer_world


def _transform(matrix, points):
    if np.abs(matrix - _IDENTITY).max() <= 1e-12:
        return np.asarray(points, np.float32)
    return (np.asarray(points, np.float64) @ matrix[:3, :3].T + matrix[:3, 3]).astype(np.float32)


def _is_bound(weight):
    return np.abs(weight.sum(axis=1) - 1.0) < _BOUND_TOLERANCE


def binding_for_points(layer, skinning_proxy, proxy_points, vertex_order):
    """The `_impasto.SkinBinding` of a layer's points: the stored one where valid (same proxy
    vertex count, weights summing to 1), the rest-pose closest triangle elsewhere.

    proxy_points (P,3) float32: the points in the proxy's space, in the order `vertex_order`
    (P,) gives as mesh vertex indices (layer_mesh.read_strokes' point_order).
    Returns (binding, changed): changed says whether anything was bound anew.
    """
    impasto = core_module.require()
    vertex_count = skinning_proxy.vertex_count
    stored = layer_mesh.read_skin_binding(layer.data)
    if stored is not None and stored[2] == vertex_count and len(stored[0]) == len(vertex_order):
        vertex, weight = stored[0][vertex_order], stored[1][vertex_order]
    else:
        vertex = np.zeros((len(vertex_order), 3), np.int32)
        weight = np.zeros((len(vertex_order), 3), np.float32)
    changed = _bind_unbound(skinning_proxy, vertex, weight, proxy_points) > 0
    return impasto.SkinBinding(np.ascontiguousarray(vertex), np.ascontiguousarray(weight),
                               vertex_count), changed


def _bind_unbound(skinning_proxy, vertex, weight, proxy_points):
    """Binds, in place, the points whose (vertex, weight) rows are no valid binding at rest;
    returns how many."""
    vertex_count = skinning_proxy.vertex_count
    bound = _is_bound(weight) & np.all((vertex >= 0) & (vertex < vertex_count), axis=1)
    if not bound.all():
        fresh = skinning_proxy.bind(np.ascontiguousarray(proxy_points[~bound], np.float32))
        vertex[~bound] = np.asarray(fresh.vertex)
        weight[~bound] = np.asarray(fresh.weight)
    return int((~bound).sum())


class FramePoses:
    """Poses of the proxies of one evaluation (one frame), computed once per proxy."""

    def __init__(self, depsgraph):
        self.depsgraph = depsgraph
        self._poses = {}

    def pose(self, proxy, layer):
        """(SkinningProxy, SkinPose) of `proxy` in this depsgraph; ValueError when its
        evaluated vertex count differs from its mesh's."""
        key = proxy.original.name_full
        if key not in self._poses:
            skinning_proxy = rest_proxy(proxy)
            posed = posed_vertices(proxy.original, self.depsgraph)
            check_vertex_count(proxy, layer, posed, skinning_proxy.vertex_count)
            self._poses[key] = (skinning_proxy, skinning_proxy.pose(posed), posed)
        skinning_proxy, pose, posed = self._poses[key]
        check_vertex_count(proxy, layer, posed, skinning_proxy.vertex_count)
        return skinning_proxy, pose


def skin_layer_points(layer, local_points, vertex_order, frame_poses):
    """The per-frame hook: rest-pose layer-local points (P,3) -> posed layer-local points.
    Layers that follow no proxy come back unchanged."""
    proxy = layer_proxy(layer)
    if proxy is None or len(local_points) == 0:
        return local_points
    impasto = core_module.require()
    skinning_proxy, pose = frame_poses.pose(proxy, layer.original)
    to_proxy = proxy_from_layer(layer.original, proxy, frame_poses.depsgraph)
    proxy_points = _transform(to_proxy, local_points)
    binding, _ = binding_for_points(layer, skinning_proxy, proxy_points, vertex_order)
    posed = impasto.skin_points(binding, pose, proxy_points)
    return _transform(np.linalg.inv(to_proxy), posed)


def rest_from_posed(layer, proxy, depsgraph, local_points):
    """Points painted in the proxy's current pose (layer-local, as the evaluated layer shows
    them) -> (rest-pose layer-local points (P,3) float32, binding vertex (P,3), weight (P,3),
    proxy vertex count): bound on the posed mesh and brought to rest by M^-1 p (§4.3), so that
    skinning them with this binding in this pose gives the painted points back."""
    impasto = core_module.require()
    skinning_proxy = rest_proxy(proxy)
    posed = posed_vertices(proxy, depsgraph)
    check_vertex_count(proxy, layer, posed, skinning_proxy.vertex_count)
    to_proxy = proxy_from_layer(layer, proxy, depsgraph)
    proxy_points = np.ascontiguousarray(_transform(to_proxy, local_points), np.float32)
    binding = skinning_proxy.bind_posed(posed, proxy_points)
    rest = impasto.unskin_points(binding, skinning_proxy.pose(posed), proxy_points)
    return (_transform(np.linalg.inv(to_proxy), rest), np.asarray(binding.vertex),
            np.asarray(binding.weight), skinning_proxy.vertex_count)


def store_binding(layer, depsgraph, new_vertex=None, new_weight=None):
    """Writes the binding of every point of `layer` into its mesh: the valid stored binding
    kept, the last len(new_vertex) mesh vertices given `new_vertex`/`new_weight` (points just
    painted in a pose), the others bound at rest. Returns the number of points bound anew.
    Does nothing (returns 0) for a layer that follows no proxy."""
    proxy = layer_proxy(layer)
    if proxy is None:
        return 0
    mesh = layer.data
    point_count = len(mesh.vertices)
    skinning_proxy = rest_proxy(proxy)
    vertex_count = skinning_proxy.vertex_count
    local = layer_mesh.read_positions(mesh)
    proxy_points = _transform(proxy_from_layer(layer, proxy, depsgraph), local)
    stored = layer_mesh.read_skin_binding(mesh)
    if stored is not None and stored[2] == vertex_count:
        vertex, weight = stored[0].copy(), stored[1].copy()
    else:
        vertex = np.zeros((point_count, 3), np.int32)
        weight = np.zeros((point_count, 3), np.float32)
    new_count = 0 if new_vertex is None else len(new_vertex)
    if new_count:
        vertex[point_count - new_count:] = new_vertex
        weight[point_count - new_count:] = new_weight
    bound_anew = _bind_unbound(skinning_proxy, vertex, weight, proxy_points)
    layer_mesh.write_skin_binding(mesh, vertex, weight, vertex_count)
    return bound_anew


def clear_binding(layer):
    """Forgets the stored binding (the next evaluation binds every point at rest)."""
    mesh = layer.data
    for name, _, _ in layer_mesh.SKIN_ATTRIBUTES.values():
        attribute = mesh.attributes.get(name)
        if attribute is not None:
            mesh.attributes.remove(attribute)
    if layer_mesh.SKIN_VERTEX_COUNT_PROPERTY in mesh:
        del mesh[layer_mesh.SKIN_VERTEX_COUNT_PROPERTY]
