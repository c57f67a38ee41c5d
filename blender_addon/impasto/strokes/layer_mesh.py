"""Strokes stored in a stroke layer's mesh (DESIGN.md, "Blender data model").

The mesh's vertices are the stroke points in the layer's local (rest) space, stroke after
stroke; loose edges join consecutive points of a stroke so Blender draws the centerlines.
Everything else lives in POINT-domain mesh attributes named ``impasto_*``, so save, reload,
undo, append and link keep the strokes bit-exact:

- per point: world radius r_i (in the layer's local units, equal to world units when the
  layer is not scaled), pressure, reference screen position, stroke index (the stroke's
  position in this layer);
- per stroke: colour, width rho, spacing sigma, flow, stroke number s, seed, brush index,
  pressure amounts and jitter amplitudes, written on every point of the stroke and read back
  from its first point.

Points of one stroke are contiguous and in order; ``read_strokes`` sorts by stroke index
(stable) so that meshes edited by hand still read as whole strokes.
"""
import numpy as np

# key: (attribute name, attribute type, shape of one element)
POINT_ATTRIBUTES = {
    "world_radius": ("impasto_world_radius", 'FLOAT', ()),
    "pressure": ("impasto_pressure", 'FLOAT', ()),
    "reference_screen": ("impasto_reference_screen", 'FLOAT2', (2,)),
    "stroke_index": ("impasto_stroke_index", 'INT', ()),
}
STROKE_ATTRIBUTES = {
    "color": ("impasto_color", 'FLOAT_VECTOR', (3,)),
    "width_px": ("impasto_width_px", 'FLOAT', ()),
    "spacing": ("impasto_spacing", 'FLOAT', ()),
    "flow": ("impasto_flow", 'FLOAT', ()),
    "stroke_number": ("impasto_stroke_number", 'INT', ()),
    "seed": ("impasto_seed", 'INT', ()),  # uint32 bits stored as int32
    "brush": ("impasto_brush", 'INT', ()),
    "pressure_width": ("impasto_pressure_width", 'FLOAT', ()),
    "pressure_flow": ("impasto_pressure_flow", 'FLOAT', ()),
    "jitter_rotation": ("impasto_jitter_rotation", 'FLOAT', ()),
    "jitter_flow": ("impasto_jitter_flow", 'FLOAT', ()),
    "jitter_width": ("impasto_jitter_width", 'FLOAT', ()),
}
ALL_ATTRIBUTES = {**POINT_ATTRIBUTES, **STROKE_ATTRIBUTES}

_FIELD = {'FLOAT': "value", 'INT': "value", 'FLOAT2': "vector", 'FLOAT_VECTOR': "vector"}
_DTYPE = {'FLOAT': np.float32, 'INT': np.int32, 'FLOAT2': np.float32, 'FLOAT_VECTOR': np.float32}


def is_stroke_layer(obj):
    """Whether `obj` is a stroke layer: a mesh object marked as one (Object.impasto.is_layer)."""
    return obj is not None and obj.type == 'MESH' and obj.impasto.is_layer


def ensure_attributes(mesh):
    """Creates the impasto attributes that `mesh` lacks (POINT domain)."""
    for name, attribute_type, _ in ALL_ATTRIBUTES.values():
        existing = mesh.attributes.get(name)
        if existing is not None and (existing.data_type != attribute_type or
                                     existing.domain != 'POINT'):
            raise ValueError(f"mesh '{mesh.name}' has an attribute '{name}' of type "
                             f"{existing.data_type} on {existing.domain}; impasto needs "
                             f"{attribute_type} on POINT")
        if existing is None:
            mesh.attributes.new(name, attribute_type, 'POINT')


def _read_attribute(mesh, key):
    name, attribute_type, shape = ALL_ATTRIBUTES[key]
    attribute = mesh.attributes.get(name)
    if attribute is None:
        raise ValueError(f"stroke layer mesh '{mesh.name}' lacks the attribute '{name}'")
    values = np.empty(len(mesh.vertices) * int(np.prod(shape, dtype=int)),
                      _DTYPE[attribute_type])
    attribute.data.foreach_get(_FIELD[attribute_type], values)
    return values.reshape((len(mesh.vertices),) + shape)


def _write_attribute(mesh, key, values):
    name, attribute_type, _ = ALL_ATTRIBUTES[key]
    mesh.attributes[name].data.foreach_set(
        _FIELD[attribute_type], np.ascontiguousarray(values, _DTYPE[attribute_type]).ravel())


def read_positions(mesh):
    positions = np.empty(len(mesh.vertices) * 3, np.float32)
    mesh.vertices.foreach_get("co", positions)
    return positions.reshape(-1, 3)


def stroke_count(mesh):
    """Number of strokes in a layer mesh (0 for a mesh without impasto attributes)."""
    if len(mesh.vertices) == 0 or mesh.attributes.get(POINT_ATTRIBUTES["stroke_index"][0]) is None:
        return 0
    stroke_index = _read_attribute(mesh, "stroke_index")
    return int(np.count_nonzero(np.diff(np.sort(stroke_index)))) + 1


def read_strokes(mesh):
    """All strokes of a layer mesh as numpy arrays in the layer's local space.

    Returns a dict with ``position`` (P,3) float32, the POINT_ATTRIBUTES keys per point,
    ``stroke_start`` (S+1,) int32 and the STROKE_ATTRIBUTES keys per stroke (``seed`` as
    uint32), and ``point_order`` (P,) the vertex index of each returned point.
    """
    point_count = len(mesh.vertices)
    result = {"position": read_positions(mesh)}
    for key in POINT_ATTRIBUTES:
        result[key] = _read_attribute(mesh, key) if point_count else \
            np.zeros((0,) + POINT_ATTRIBUTES[key][2], _DTYPE[POINT_ATTRIBUTES[key][1]])
    stroke_index = result["stroke_index"]
    if point_count and np.any(np.diff(stroke_index) < 0):
        order = np.argsort(stroke_index, kind="stable").astype(np.int32)
    else:
        order = np.arange(point_count, dtype=np.int32)
    for key in ("position",) + tuple(POINT_ATTRIBUTES):
        result[key] = result[key][order]
    result["point_order"] = order
    sorted_index = result["stroke_index"]
    first_points = np.flatnonzero(np.diff(sorted_index, prepend=sorted_index[:1] - 1)) \
        if point_count else np.zeros(0, np.int64)
    result["stroke_start"] = np.append(first_points, point_count).astype(np.int32)
    for key, (_, attribute_type, shape) in STROKE_ATTRIBUTES.items():
        if point_count:
            result[key] = _read_attribute(mesh, key)[order[first_points]]
        else:
            result[key] = np.zeros((0,) + shape, _DTYPE[attribute_type])
    result["seed"] = result["seed"].view(np.uint32)
    return result


def append_strokes(mesh, positions, stroke_lengths, point_values, stroke_values):
    """Appends strokes to a layer mesh.

    positions (P,3) local space; stroke_lengths (S,) points per stroke (>= 1, sum P);
    point_values: dict world_radius (P,), pressure (P,), reference_screen (P,2);
    stroke_values: dict of every STROKE_ATTRIBUTES key, (S,) or (S,3) for colour, seed uint32.
    Stroke indices continue after the layer's last stroke.
    """
    ensure_attributes(mesh)
    old_points = len(mesh.vertices)
    old_edges = len(mesh.edges)
    stroke_lengths = np.asarray(stroke_lengths, np.int64)
    new_points = int(stroke_lengths.sum())
    starts = np.concatenate(([0], np.cumsum(stroke_lengths)[:-1])).astype(np.int64)

    old_arrays = {key: _read_attribute(mesh, key) for key in ALL_ATTRIBUTES} if old_points else {}
    first_stroke_index = int(old_arrays["stroke_index"].max()) + 1 if old_points else 0
    new_stroke_index = np.repeat(np.arange(first_stroke_index, first_stroke_index + len(stroke_lengths),
                                           dtype=np.int32), stroke_lengths)
    # Edges join consecutive points within each stroke.
    point_ids = np.arange(new_points, dtype=np.int64)
    not_last = np.ones(new_points, bool)
    not_last[starts + stroke_lengths - 1] = False
    edge_starts = point_ids[not_last] + old_points
    new_edges = np.stack((edge_starts, edge_starts + 1), axis=1).astype(np.int32)
    old_edge_vertices = np.empty(old_edges * 2, np.int32)
    mesh.edges.foreach_get("vertices", old_edge_vertices)

    mesh.vertices.add(new_points)
    mesh.edges.add(len(new_edges))
    co = np.concatenate((read_positions(mesh)[:old_points],
                         np.asarray(positions, np.float32).reshape(-1, 3)))
    mesh.vertices.foreach_set("co", co.ravel())
    mesh.edges.foreach_set("vertices", np.concatenate((old_edge_vertices, new_edges.ravel())))

    new_arrays = dict(point_values)
    new_arrays["stroke_index"] = new_stroke_index
    for key, values in stroke_values.items():
        values = np.asarray(values)
        if key == "seed":
            values = values.astype(np.uint32).view(np.int32)
        new_arrays[key] = np.repeat(values, stroke_lengths, axis=0)
    for key, (_, attribute_type, shape) in ALL_ATTRIBUTES.items():
        new = np.asarray(new_arrays[key], _DTYPE[attribute_type]).reshape((new_points,) + shape)
        combined = np.concatenate((old_arrays[key], new)) if old_points else new
        _write_attribute(mesh, key, combined)
    mesh.update()
    return np.arange(first_stroke_index, first_stroke_index + len(stroke_lengths), dtype=np.int32)


def write_stroke_values(mesh, stroke_mask, stroke_values, radius_scale=None):
    """Overwrites per-stroke settings of the strokes selected by `stroke_mask`.

    stroke_mask (S,) bool over the strokes as ``read_strokes`` orders them; stroke_values: a
    dict of STROKE_ATTRIBUTES keys to one value for all selected strokes; radius_scale (S,)
    optional factor for the world radii of each stroke's points (used when the width changes).
    """
    strokes = read_strokes(mesh)
    lengths = np.diff(strokes["stroke_start"])
    point_mask_sorted = np.repeat(stroke_mask, lengths)
    point_mask = np.zeros(len(mesh.vertices), bool)
    point_mask[strokes["point_order"]] = point_mask_sorted
    for key, value in stroke_values.items():
        values = _read_attribute(mesh, key)
        if key == "seed":
            value = np.uint32(value).view(np.int32)
        values[point_mask] = value
        _write_attribute(mesh, key, values)
    if radius_scale is not None:
        radius = _read_attribute(mesh, "world_radius")
        factor = np.ones(len(mesh.vertices), np.float32)
        factor[strokes["point_order"]] = np.repeat(np.asarray(radius_scale, np.float32), lengths)
        _write_attribute(mesh, "world_radius", radius * factor)
    mesh.update()


def selected_stroke_mask(mesh):
    """(S,) bool: strokes with at least one selected vertex."""
    strokes = read_strokes(mesh)
    selected = np.empty(len(mesh.vertices), bool)
    mesh.vertices.foreach_get("select", selected)
    selected_sorted = selected[strokes["point_order"]]
    starts = strokes["stroke_start"]
    if len(starts) < 2:
        return np.zeros(0, bool)
    return np.logical_or.reduceat(selected_sorted, starts[:-1])


# The skin binding of each point (thesis §4.3, see animation/skinning.py): the proxy vertices
# of its closest triangle and their barycentric weights. Kept apart from ALL_ATTRIBUTES: only
# layers that follow a proxy have them. A point whose weights do not sum to 1 (e.g. the zeros
# Blender gives points added later) is unbound. The proxy vertex count the binding refers to
# is the mesh's custom property SKIN_VERTEX_COUNT_PROPERTY.
SKIN_ATTRIBUTES = {
    "skin_vertex_0": ("impasto_skin_vertex_0", 'INT', ()),
    "skin_vertex_1": ("impasto_skin_vertex_1", 'INT', ()),
    "skin_vertex_2": ("impasto_skin_vertex_2", 'INT', ()),
    "skin_weight": ("impasto_skin_weight", 'FLOAT_VECTOR', (3,)),
}
SKIN_VERTEX_COUNT_PROPERTY = "impasto_skin_vertex_count"


def has_skin_binding(mesh):
    return all(mesh.attributes.get(name) is not None for name, _, _ in SKIN_ATTRIBUTES.values())


def read_skin_binding(mesh):
    """(vertex (P,3) int32, weight (P,3) float32, proxy vertex count) in vertex order, or None
    when the mesh has no binding attributes."""
    if not has_skin_binding(mesh):
        return None
    point_count = len(mesh.vertices)
    vertex = np.empty((point_count, 3), np.int32)
    for column in range(3):
        values = np.empty(point_count, np.int32)
        mesh.attributes[SKIN_ATTRIBUTES[f"skin_vertex_{column}"][0]].data.foreach_get("value", values)
        vertex[:, column] = values
    weight = np.empty(point_count * 3, np.float32)
    mesh.attributes[SKIN_ATTRIBUTES["skin_weight"][0]].data.foreach_get("vector", weight)
    return vertex, weight.reshape(-1, 3), int(mesh.get(SKIN_VERTEX_COUNT_PROPERTY, -1))


def write_skin_binding(mesh, vertex, weight, proxy_vertex_count):
    """Stores a binding of every point (vertex order): vertex (P,3) int32, weight (P,3)."""
    for name, attribute_type, _ in SKIN_ATTRIBUTES.values():
        existing = mesh.attributes.get(name)
        if existing is not None and (existing.data_type != attribute_type or
                                     existing.domain != 'POINT'):
            mesh.attributes.remove(existing)
            existing = None
        if existing is None:
            mesh.attributes.new(name, attribute_type, 'POINT')
    vertex = np.ascontiguousarray(vertex, np.int32).reshape(-1, 3)
    for column in range(3):
        mesh.attributes[SKIN_ATTRIBUTES[f"skin_vertex_{column}"][0]].data.foreach_set(
            "value", np.ascontiguousarray(vertex[:, column]))
    mesh.attributes[SKIN_ATTRIBUTES["skin_weight"][0]].data.foreach_set(
        "vector", np.ascontiguousarray(weight, np.float32).ravel())
    mesh[SKIN_VERTEX_COUNT_PROPERTY] = int(proxy_vertex_count)
    mesh.update()
