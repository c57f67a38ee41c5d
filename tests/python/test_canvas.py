"""pytest on the canvas part of the _impasto module: proxy meshes, signed distance, sculpting."""
import numpy as np
import pytest

import _impasto


def cube(half=1.0):
    v = np.array([[x, y, z] for z in (-half, half) for y in (-half, half) for x in (-half, half)],
                 dtype=np.float64)
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    f = np.array([t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))], dtype=np.int32)
    return v, f


def box_signed_distance(points, half=1.0):
    q = np.abs(points) - half
    outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
    inside = np.minimum(q.max(axis=1), 0.0)
    return outside + inside


def test_proxy_mesh_validates_its_arrays():
    v, f = cube()
    with pytest.raises(ValueError, match="no triangles"):
        _impasto.ProxyMesh(v, np.zeros((0, 3), np.int32))
    bad = v.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="vertex 2"):
        _impasto.ProxyMesh(bad, f)
    bad_f = f.copy()
    bad_f[4, 2] = 99
    with pytest.raises(ValueError, match="triangle 4"):
        _impasto.ProxyMesh(v, bad_f)
    with pytest.raises(ValueError, match="shape"):
        _impasto.ProxyMesh(v[:, :2], f)


def test_topology_report_closed_and_open():
    v, f = cube()
    closed = _impasto.ProxyMesh(v, f).topology
    assert closed.closed_manifold and closed.boundary_edges == 0
    assert closed.triangle_count == 12
    assert closed.signed_volume == pytest.approx(8.0)
    assert "closed 2-manifold" in closed.describe()
    open_ = _impasto.ProxyMesh(v, f[2:]).topology
    assert not open_.closed_manifold
    assert open_.boundary_edges == 4
    assert "winding number" in open_.describe()


def test_signed_distance_matches_the_box_formula():
    v, f = cube()
    proxy = _impasto.ProxySignedDistance(_impasto.ProxyMesh(v, f))
    rng = np.random.default_rng(1)
    points = rng.uniform(-2.5, 2.5, (2000, 3))
    values, gradients = proxy.signed_distance(points)
    assert values.shape == (2000,) and gradients.shape == (2000, 3)
    np.testing.assert_allclose(values, box_signed_distance(points), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(gradients, axis=1), 1.0, atol=1e-12)
    # The same through the CanvasField interface and through Embree's point queries.
    np.testing.assert_array_equal(proxy.sample(points)[0], values)
    embree = _impasto.ProxySignedDistance(_impasto.ProxyMesh(v, f), method="embree")
    np.testing.assert_allclose(embree.signed_distance(points)[0], values, atol=1e-12)
    closest, triangles = proxy.closest_points(points)
    np.testing.assert_allclose(np.linalg.norm(closest - points, axis=1), np.abs(values), atol=1e-12)
    assert triangles.dtype == np.int32 and triangles.min() >= 0 and triangles.max() < 12
    assert proxy.lipschitz_bound == 1.0
    assert proxy.vertex_normals.shape == (8, 3)
    with pytest.raises(ValueError):
        _impasto.ProxySignedDistance(_impasto.ProxyMesh(v, f), method="octree")


def test_open_proxy_uses_the_winding_number():
    v, f = cube()
    proxy = _impasto.ProxySignedDistance(_impasto.ProxyMesh(v, f[2:]))  # no bottom face
    assert proxy.sign_from_winding_number
    inside = np.array([[0.0, 0.0, 0.5], [0.5, -0.5, 0.6]])
    outside = np.array([[0.0, 0.0, 3.0], [2.0, 0.0, 0.5]])
    assert (proxy.signed_distance(inside)[0] < 0).all()
    assert (proxy.signed_distance(outside)[0] > 0).all()
    w = proxy.winding_number(np.vstack([inside, outside]))
    assert (w[:2] > 0.5).all() and (w[2:] < 0.5).all()


def test_sphere_trace_reaches_the_level():
    v, f = cube()
    proxy = _impasto.ProxySignedDistance(_impasto.ProxyMesh(v, f))
    origins = np.array([[0.2, 0.1, 5.0], [0.0, 0.0, 5.0]])
    directions = np.array([[0.0, 0.0, -2.0], [0.0, 1.0, 0.0]])  # the second one misses
    t = proxy.sphere_trace(origins, directions, level=0.5, tolerance=1e-9)
    assert t[0] == pytest.approx(3.5 / 2.0, abs=1e-8)  # t is in units of the given direction
    assert np.isnan(t[1])


def test_sculpted_canvas_moves_the_surface_and_the_display_copy():
    v, f = cube()
    proxy = _impasto.ProxySignedDistance(_impasto.ProxyMesh(v, f))
    canvas = _impasto.SculptedCanvas(proxy)
    assert canvas.lipschitz_bound == 1.0
    stroke = np.array([[-0.3, 0.0, 1.0], [0.0, 0.0, 1.0], [0.3, 0.0, 1.0]])
    canvas.add_sculpt_stroke(stroke, radius=0.2, strength=0.5, outward=True)
    assert canvas.sculpt_stroke_count == 1
    np.testing.assert_allclose(canvas.magnitudes(0), 0.2, atol=1e-12)  # d R / C(d R, R) = 0.1 / 0.5
    assert canvas.lipschitz_bound == pytest.approx(1.0 + 0.2 * 3.0 / (2.0 * 0.2))
    t = canvas.sphere_trace(np.array([[0.0, 0.0, 3.0]]), np.array([[0.0, 0.0, -1.0]]), tolerance=1e-10,
                            max_steps=10000)
    assert t[0] == pytest.approx(3.0 - 1.1, abs=1e-8)
    values, gradients = canvas.sample(np.array([[0.0, 0.0, 1.1], [0.0, 0.0, 1.5]]))
    assert values[0] == pytest.approx(0.0, abs=1e-12) and values[1] == pytest.approx(0.5)
    # The cube's vertices are beyond R of the stroke: the display copy is the proxy.
    np.testing.assert_array_equal(canvas.display_vertices(), v)
    with pytest.raises(ValueError, match="strength"):
        canvas.add_sculpt_stroke(stroke, radius=0.2, strength=1.0)
    with pytest.raises(IndexError):
        canvas.magnitudes(3)
    canvas.clear()
    assert canvas.sculpt_stroke_count == 0
