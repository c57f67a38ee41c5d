"""The proxy signed distance inside Blender: |f| against mathutils' BVHTree.find_nearest, the
sign against ray parity (closed meshes) or a numpy winding number (Suzanne, which is open),
on the evaluated, triangulated meshes the add-on will hand to the core."""
import bpy
import numpy as np
import pytest
from mathutils import Vector
from mathutils.bvhtree import BVHTree

from impasto.core_module import _impasto


def triangulated_arrays(obj):
    """World-space vertices (V,3) float64 and loop triangles (F,3) int32 of the evaluated mesh."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        mesh.calc_loop_triangles()
        vertices = np.empty(len(mesh.vertices) * 3, np.float64)
        mesh.vertices.foreach_get("co", vertices)
        vertices = vertices.reshape(-1, 3)
        matrix = np.array(obj.matrix_world)
        vertices = vertices @ matrix[:3, :3].T + matrix[:3, 3]
        triangles = np.empty(len(mesh.loop_triangles) * 3, np.int32)
        mesh.loop_triangles.foreach_get("vertices", triangles)
        return vertices, triangles.reshape(-1, 3)
    finally:
        evaluated.to_mesh_clear()


def points_around(vertices, rng, count):
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    margin = 0.3 * (hi - lo)
    return rng.uniform(lo - margin, hi + margin, (count, 3))


def nearest_distances(tree, points):
    return np.array([tree.find_nearest(Vector(p))[3] for p in points])


def ray_parity_inside(tree, point):
    """Inside a closed mesh when a ray crosses it an odd number of times; the majority of three
    rays in unrelated directions, since a ray through an edge or vertex may count wrongly."""
    votes = 0
    for direction in ((0.5773, 0.5774, 0.5775), (-0.31, 0.82, -0.48), (0.67, -0.23, -0.71)):
        direction = Vector(direction).normalized()
        origin, crossings = Vector(point), 0
        while True:
            hit, _normal, _index, _distance = tree.ray_cast(origin, direction)
            if hit is None:
                break
            crossings += 1
            origin = hit + 1e-6 * direction
        votes += crossings % 2
    return votes >= 2


def winding_numbers(vertices, triangles, points):
    """Exact generalized winding number (Σ solid angles / 4π) of every point, in numpy."""
    out = np.empty(len(points))
    for i, p in enumerate(points):
        a, b, c = (vertices[triangles[:, k]] - p for k in range(3))
        la, lb, lc = (np.linalg.norm(x, axis=1) for x in (a, b, c))
        det = np.einsum("ij,ij->i", a, np.cross(b, c))
        div = (la * lb * lc + np.einsum("ij,ij->i", a, b) * lc + np.einsum("ij,ij->i", b, c) * la
               + np.einsum("ij,ij->i", c, a) * lb)
        out[i] = np.sum(2.0 * np.arctan2(det, div)) / (4.0 * np.pi)
    return out


def add_primitive(kind, subdivisions=1):
    if kind == "uv_sphere":
        bpy.ops.mesh.primitive_uv_sphere_add(segments=24, ring_count=12, radius=1.0, location=(0.3, -0.2, 0.1))
    elif kind == "cube":
        bpy.ops.mesh.primitive_cube_add(size=1.5, location=(-0.2, 0.1, 0.4), rotation=(0.3, 0.2, 0.1))
    else:
        bpy.ops.mesh.primitive_monkey_add(size=2.0)
        if subdivisions:
            bpy.context.active_object.modifiers.new("Subdivision", 'SUBSURF').levels = subdivisions
    obj = bpy.context.active_object
    bpy.context.view_layer.update()
    return obj


@pytest.mark.parametrize("kind", ["uv_sphere", "cube"])
def test_closed_mesh_distance_and_sign_match_blender(scene, kind):
    vertices, triangles = triangulated_arrays(add_primitive(kind))
    mesh = _impasto.ProxyMesh(vertices, triangles)
    assert mesh.topology.closed_manifold, mesh.topology.describe()
    proxy = _impasto.ProxySignedDistance(mesh)
    tree = BVHTree.FromPolygons(vertices.tolist(), triangles.tolist(), epsilon=0.0)
    points = points_around(vertices, np.random.default_rng(1), 400)
    values, gradients = proxy.signed_distance(points)
    np.testing.assert_allclose(np.abs(values), nearest_distances(tree, points), rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(np.linalg.norm(gradients, axis=1), 1.0, atol=1e-9)
    decided = np.abs(values) > 1e-3
    inside = np.array([ray_parity_inside(tree, p) for p in points[decided]])
    assert inside.any() and not inside.all()
    np.testing.assert_array_equal(values[decided] < 0.0, inside)


@pytest.mark.parametrize("subdivisions", [0, 1])
def test_suzanne_is_reported_open_and_signed_by_its_winding_number(scene, capsys, subdivisions):
    vertices, triangles = triangulated_arrays(add_primitive("suzanne", subdivisions))
    mesh = _impasto.ProxyMesh(vertices, triangles)
    topology = mesh.topology
    with capsys.disabled():
        print(f"\nSuzanne ({subdivisions} subdivisions, triangulated): {topology.describe()}")
    assert not topology.closed_manifold
    proxy = _impasto.ProxySignedDistance(mesh)
    assert proxy.sign_from_winding_number
    tree = BVHTree.FromPolygons(vertices.tolist(), triangles.tolist(), epsilon=0.0)
    points = points_around(vertices, np.random.default_rng(2), 300)
    values, _ = proxy.signed_distance(points)
    np.testing.assert_allclose(np.abs(values), nearest_distances(tree, points), rtol=1e-5, atol=1e-6)
    # Away from the surface, where the winding number is clearly on one side of 1/2.
    w = winding_numbers(vertices, triangles, points)
    decided = (np.abs(values) > 0.02) & (np.abs(w - 0.5) > 0.1)
    agreement = np.mean((values[decided] < 0.0) == (w[decided] > 0.5))
    with capsys.disabled():
        print(f"Suzanne ({subdivisions} subdivisions): sign agrees with the numpy winding number on {agreement:.4f} of "
              f"{decided.sum()} points away from the surface ({(w[decided] > 0.5).sum()} inside)")
    assert decided.sum() > 200 and (w[decided] > 0.5).sum() > 10
    assert agreement == 1.0
