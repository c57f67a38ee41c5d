"""pytest on the animation part of the _impasto module: configuration-space interpolation,
temporal keys, skinning, keyed positions and the shaping tools (thesis ch. 4)."""
import threading

import numpy as np
import pytest

import _impasto


def cylinder(radius=0.5, length=4.0, around=16, rings=21):
    """A closed cylinder along z: (V,3) float64 vertices and (F,3) int32 triangles."""
    angles = 2.0 * np.pi * np.arange(around) / around
    z = np.linspace(0.0, length, rings)
    ring = np.stack([radius * np.cos(angles), radius * np.sin(angles)], axis=1)
    vertices = [np.column_stack([ring, np.full(around, zi)]) for zi in z]
    vertices.append([[0.0, 0.0, 0.0], [0.0, 0.0, length]])
    vertices = np.vstack(vertices)
    at = lambda r, a: r * around + a % around
    triangles = []
    for r in range(rings - 1):
        for a in range(around):
            triangles += [[at(r, a), at(r, a + 1), at(r + 1, a + 1)], [at(r, a), at(r + 1, a + 1), at(r + 1, a)]]
    bottom, top = len(vertices) - 2, len(vertices) - 1
    for a in range(around):
        triangles += [[bottom, at(0, a + 1), at(0, a)], [top, at(rings - 1, a), at(rings - 1, a + 1)]]
    return vertices, np.array(triangles, dtype=np.int32)


def random_rotation(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q *= np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] *= -1
    return q


def test_interpolation_weights_exact_at_keys_and_batched():
    rng = np.random.default_rng(1)
    keys = rng.uniform(-1, 1, size=(10, 4))
    interpolator = _impasto.ConfigurationInterpolator(keys)
    assert (interpolator.key_count, interpolator.dimension) == (10, 4)
    np.testing.assert_allclose(interpolator.weights(keys), np.eye(10), atol=1e-12)
    queries = rng.uniform(-1.5, 1.5, size=(50, 4))
    batch = interpolator.weights(queries)
    assert batch.shape == (50, 10)
    np.testing.assert_allclose(batch.sum(axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(batch[7], interpolator.weights(queries[7]), atol=0)
    phi = interpolator.bumps(queries[0])
    assert phi.min() >= 0.0 and abs(phi.sum() - 1.0) < 1e-12


def test_interpolation_independent_of_an_unkeyed_dimension():
    rng = np.random.default_rng(2)
    keys = rng.uniform(-1, 1, size=(6, 2))
    lifted = _impasto.ConfigurationInterpolator(np.column_stack([keys, np.full(6, 0.3)]))
    flat = _impasto.ConfigurationInterpolator(keys)
    x = np.array([0.2, -0.1])
    for z in (-4.0, 0.3, 9.0):
        np.testing.assert_allclose(lifted.weights(np.array([*x, z])), flat.weights(x), atol=1e-10)


def test_interpolation_bad_input_raises_value_error():
    with pytest.raises(ValueError, match="same position"):
        _impasto.ConfigurationInterpolator(np.array([[0.0], [1.0], [0.0]]))
    with pytest.raises(ValueError, match="no keys"):
        _impasto.ConfigurationInterpolator(np.zeros((0, 2)))
    with pytest.raises(ValueError, match="not finite"):
        _impasto.ConfigurationInterpolator(np.array([[0.0], [np.nan]]))
    interpolator = _impasto.ConfigurationInterpolator(np.array([[0.0, 0.0], [1.0, 0.0]]))
    with pytest.raises(ValueError, match="dimensions"):
        interpolator.weights(np.zeros(3))


def test_smooth_step_and_falloff_are_vectorised():
    t = np.linspace(-0.5, 1.5, 41)
    s = _impasto.smooth_step(t)
    assert s.shape == t.shape and s[0] == 0.0 and s[-1] == 1.0
    np.testing.assert_allclose(s + _impasto.smooth_step(1.0 - t), 1.0, atol=1e-12)
    c = _impasto.shaping_falloff(np.array([0.0, 0.5, 1.0, 2.0]))
    np.testing.assert_allclose(c, [1.0, 0.5, 0.0, 0.0])


def test_temporal_track_overrides_and_blends():
    track = _impasto.TemporalTrack(frames=np.array([10.0, 20.0, 30.0, 40.0]),
                                   value_index=np.array([-1, 1, 2, -1], dtype=np.int32),
                                   is_sentinel=np.array([True, False, False, True]), value_count=3)
    configuration = np.array([1.0, 0.0, 0.0])
    np.testing.assert_allclose(track.blend(5.0, configuration), configuration)
    np.testing.assert_allclose(track.blend(20.0, configuration), [0.0, 1.0, 0.0], atol=1e-12)
    assert 0.0 < track.temporal_share(15.0) < 1.0
    assert track.temporal_share(25.0) == 1.0
    np.testing.assert_allclose(_impasto.slot_weights(np.array([0.5, 0.5]), [1, 1], 3), [0.0, 1.0, 0.0])
    with pytest.raises(ValueError, match="two keys"):
        _impasto.TemporalTrack(np.array([1.0, 1.0]), np.array([0, 0], dtype=np.int32),
                               np.array([False, False]), 1)


def test_skinning_rigid_motion_and_round_trip():
    rng = np.random.default_rng(3)
    vertices, triangles = cylinder()
    proxy = _impasto.SkinningProxy(vertices, triangles)
    assert proxy.vertex_count == len(vertices)
    angle = rng.uniform(0, 2 * np.pi, 500)
    radius = 0.5 + rng.uniform(-0.1, 0.3, 500)
    points = np.column_stack([radius * np.cos(angle), radius * np.sin(angle),
                              rng.uniform(0.1, 3.9, 500)]).astype(np.float32)
    binding = proxy.bind(points)
    assert binding.point_count == 500 and binding.vertex.shape == (500, 3)
    np.testing.assert_allclose(binding.weight.sum(axis=1), 1.0, atol=1e-6)
    rotation, translation = random_rotation(rng), rng.normal(size=3)
    pose = proxy.pose(vertices @ rotation.T + translation)
    assert pose.matrices.shape == (len(vertices), 3, 4)
    posed = _impasto.skin_points(binding, pose, points)
    assert posed.dtype == np.float32 and posed.shape == (500, 3)
    np.testing.assert_allclose(posed, points @ rotation.T + translation, atol=1e-5)
    # Painted in the pose, stored at rest, skinned back.
    painted_binding = proxy.bind_posed(vertices @ rotation.T + translation, posed)
    rest = _impasto.unskin_points(painted_binding, pose, posed)
    np.testing.assert_allclose(_impasto.skin_points(painted_binding, pose, rest), posed, atol=1e-5)
    # A binding restored from its stored attributes behaves the same.
    restored = _impasto.SkinBinding(binding.vertex, binding.weight, binding.vertex_count)
    np.testing.assert_array_equal(_impasto.skin_points(restored, pose, points), posed)


def test_skinning_bad_input():
    vertices, triangles = cylinder()
    proxy = _impasto.SkinningProxy(vertices, triangles)
    binding = proxy.bind(np.zeros((3, 3), dtype=np.float32))
    with pytest.raises(ValueError, match="vertices"):
        proxy.pose(vertices[:-1])
    other = _impasto.SkinningProxy(*cylinder(around=8))
    with pytest.raises(ValueError, match="binding was made for"):
        _impasto.skin_points(binding, other.pose(cylinder(around=8)[0]), np.zeros((3, 3), dtype=np.float32))
    with pytest.raises(ValueError):
        _impasto.SkinBinding(np.full((1, 3), 10**6, dtype=np.int32), np.ones((1, 3), dtype=np.float32), 10)
    with pytest.raises(ValueError, match="shape"):
        proxy.bind(np.zeros((3, 2), dtype=np.float32))


def test_keyed_points_fused_path_and_opacity():
    rng = np.random.default_rng(4)
    vertices, triangles = cylinder()
    proxy = _impasto.SkinningProxy(vertices, triangles)
    base = rng.uniform([-0.6, -0.6, 0.2], [0.6, 0.6, 3.8], size=(300, 3)).astype(np.float32)
    slots = np.stack([base, base + np.float32(0.1), base - np.float32(0.05)])
    binding = proxy.bind(base)
    pose = proxy.pose(vertices + np.array([0.0, 0.0, 1.0]))
    weights = np.array([0.2, 0.5, 0.3])
    rest = _impasto.blend_keyed_points(weights, slots)
    np.testing.assert_allclose(rest, np.tensordot(weights, slots, axes=1), atol=1e-6)
    np.testing.assert_allclose(_impasto.pose_keyed_points(weights, slots, binding, pose),
                               rest + np.array([0.0, 0.0, 1.0]), atol=1e-5)
    assert _impasto.keyed_opacity(weights, [1.0, 0.0, 0.5]) == pytest.approx(0.35)
    with pytest.raises(ValueError, match="weights"):
        _impasto.blend_keyed_points(np.ones(2), slots)


def test_smudge_and_expand():
    points = np.array([[0.5, 0.0, 0.0], [0.5, 2.0, 0.0]], dtype=np.float32)
    path = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    moved = _impasto.smudge_points(points, path, radius=0.5, distance=0.1)
    np.testing.assert_allclose(moved, [[0.6, 0.0, 0.0], [0.5, 2.0, 0.0]], atol=1e-6)
    normals = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]], dtype=np.float32)
    expanded = _impasto.expand_points(points, normals, path, radius=0.5, distance=0.1)
    np.testing.assert_allclose(expanded, [[0.5, 0.0, 0.1], [0.5, 2.0, 0.0]], atol=1e-6)
    with pytest.raises(ValueError, match="radius"):
        _impasto.smudge_points(points, path, radius=0.0, distance=0.1)


def test_skinning_releases_the_gil():
    vertices, triangles = cylinder(around=64, rings=200)
    proxy = _impasto.SkinningProxy(vertices, triangles)
    points = np.random.default_rng(5).uniform(-0.7, 0.7, size=(200000, 3)).astype(np.float32)
    points[:, 2] += 2.0
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(1)
            done.wait(0.001)

    thread = threading.Thread(target=tick)
    thread.start()
    try:
        before = len(ticks)
        proxy.bind(points)
        during = len(ticks) - before
    finally:
        done.set()
        thread.join()
    assert during > 0
