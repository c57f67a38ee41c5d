"""The implicit canvas of a proxy for the painting tools: its signed distance (built from the
evaluated mesh in world space) plus the sculpt strokes stored on the proxy, kept between
strokes while the proxy does not change.

Sculpt strokes live in the proxy's ID properties (`obj["impasto_sculpt"]`: flat world-space
points, point counts, radii, strengths, directions), so they are saved, undone and linked
with the object."""
import numpy as np

from .. import core_module

SCULPT_KEY = "impasto_sculpt"
_cache = {}      # proxy name -> (key, field)
_reported = set()  # proxies whose topology warning was shown


def proxy_arrays(proxy, depsgraph):
    """(vertices (V,3) float64 world space, triangles (F,3) int32) of the evaluated proxy."""
    evaluated = proxy.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        mesh.calc_loop_triangles()
        vertices = np.empty(len(mesh.vertices) * 3, np.float64)
        mesh.vertices.foreach_get("co", vertices)
        triangles = np.empty(len(mesh.loop_triangles) * 3, np.int32)
        mesh.loop_triangles.foreach_get("vertices", triangles)
    finally:
        evaluated.to_mesh_clear()
    matrix = np.array(evaluated.matrix_world, np.float64)
    vertices = vertices.reshape(-1, 3) @ matrix[:3, :3].T + matrix[:3, 3]
    return vertices, triangles.reshape(-1, 3)


def sculpt_strokes(proxy):
    """The proxy's sculpt strokes: list of (points (N,3), radius, strength, outward)."""
    data = proxy.get(SCULPT_KEY)
    if not data:
        return []
    points = np.asarray(data["points"], np.float64).reshape(-1, 3)
    starts = np.concatenate(([0], np.cumsum(np.asarray(data["counts"], np.int64))))
    return [(points[starts[k]:starts[k + 1]], float(data["radius"][k]),
             float(data["strength"][k]), bool(data["outward"][k]))
            for k in range(len(starts) - 1)]


def add_sculpt_stroke(proxy, points, radius, strength, outward):
    """Stores a sculpt stroke (world-space points) on the proxy."""
    strokes = sculpt_strokes(proxy) + [(np.asarray(points, np.float64), radius, strength, outward)]
    proxy[SCULPT_KEY] = {
        "points": np.concatenate([s[0] for s in strokes]).ravel().tolist(),
        "counts": [len(s[0]) for s in strokes],
        "radius": [s[1] for s in strokes],
        "strength": [s[2] for s in strokes],
        "outward": [int(s[3]) for s in strokes],
    }


def canvas_field(proxy, depsgraph, report=None):
    """The proxy's CanvasField (a SculptedCanvas when it has sculpt strokes). Raises
    ValueError for a proxy without faces. `report(level, message)` hears once per proxy
    that it is open or non-manifold (its sign then comes from the winding number)."""
    impasto = core_module.require()
    vertices, triangles = proxy_arrays(proxy, depsgraph)
    sculpt = sculpt_strokes(proxy)
    key = (hash(vertices.tobytes()), hash(triangles.tobytes()), repr(sculpt))
    cached = _cache.get(proxy.name)
    if cached is not None and cached[0] == key:
        return cached[1]
    try:
        mesh = impasto.ProxyMesh(vertices, triangles)
    except ValueError as error:
        raise ValueError(f"proxy '{proxy.name}': {error}") from None
    distance = impasto.ProxySignedDistance(mesh)
    if not mesh.topology.closed_manifold and proxy.name not in _reported and report:
        _reported.add(proxy.name)
        report({'WARNING'}, f"proxy '{proxy.name}': {mesh.topology.describe()}; inside and "
                            "outside come from the winding number")
    field = distance
    if sculpt:
        field = impasto.SculptedCanvas(distance)
        for points, radius, strength, outward in sculpt:
            field.add_sculpt_stroke(points, radius, strength, outward)
    _cache[proxy.name] = (key, field)
    return field


def proxy_distance(proxy, depsgraph):
    """The plain signed distance of the proxy (no sculpting), for re-projection."""
    impasto = core_module.require()
    vertices, triangles = proxy_arrays(proxy, depsgraph)
    return impasto.ProxySignedDistance(impasto.ProxyMesh(vertices, triangles))
