"""Smudging and expansion (thesis §4.4.2) edit a layer's position key: points within the tool
radius move by distance x (2r^3 - 3r^2 + 1), along the tool path or the canvas normal; the
key then shows the shaped strokes at its configuration."""
import numpy as np
import pytest

from impasto import api
from impasto.animation import configuration, shaping
from test_configuration_keys import control_object, evaluate
from test_skinning import cylinder_proxy, ring_points


def falloff(r):
    return np.where(r < 1.0, 2 * r**3 - 3 * r**2 + 1, 0.0)


def keyed_cylinder_layer(scene):
    proxy = cylinder_proxy(scene)
    control = control_object(scene)
    configuration.add_dimension(scene, control, "location[0]")
    layer = api.new_stroke_layer(proxy=proxy)
    angles = np.linspace(0.0, 2 * np.pi, 24, endpoint=False)
    strokes = [ring_points(0.5, np.linspace(-0.8, 0.8, 9), [a]) for a in angles]
    api.add_strokes(layer, strokes, radius=0.02)
    base = api.read_strokes(layer)["position"].astype(np.float64)
    configuration.key_configuration(layer, scene, positions=base)
    control.location.x = 1.0
    configuration.key_configuration(layer, scene, positions=base)
    return layer, control, base


def test_smudge_moves_points_along_the_path_with_the_falloff(scene):
    layer, _, base = keyed_cylinder_layer(scene)
    path = np.array([(0.5, 0.0, -0.5), (0.5, 0.0, 0.5)])  # along z on the +x side
    moved = shaping.smudge_key(layer, 1, path, radius=0.3, distance=0.2)
    distance = np.linalg.norm(base[:, :2] - (0.5, 0.0), axis=1)
    distance = np.where(np.abs(base[:, 2]) <= 0.5, distance,
                        np.hypot(distance, np.abs(base[:, 2]) - 0.5))
    expected = base + 0.2 * falloff(distance / 0.3)[:, None] * (0.0, 0.0, 1.0)
    np.testing.assert_allclose(moved, expected, atol=1e-5)
    assert np.count_nonzero(np.any(moved != base, axis=1)) > 0
    np.testing.assert_allclose(evaluate(layer)[1], expected, atol=1e-5)


def test_expansion_moves_points_along_the_canvas_normal(scene):
    layer, control, base = keyed_cylinder_layer(scene)
    path = np.array([(0.5, 0.0, 0.0), (0.5, 0.0, 0.01)])
    moved = shaping.expand_key(layer, 1, path, radius=0.4, distance=0.1)
    radial = np.linalg.norm(moved[:, :2], axis=1) - np.linalg.norm(base[:, :2], axis=1)
    shift = np.linalg.norm(moved - base, axis=1)
    assert radial.max() > 0.09
    # Along the normal: the whole displacement is radial here (points on the side, not caps).
    np.testing.assert_allclose(radial, shift, atol=2e-3)
    assert np.all(shift[np.linalg.norm(base - (0.5, 0.0, 0.0), axis=1) > 0.45] < 1e-6)
    control.location.x = 0.0
    np.testing.assert_allclose(evaluate(layer)[1], base, atol=1e-5)  # the other key unchanged


def test_shaping_needs_a_position_key(scene):
    layer, _, _ = keyed_cylinder_layer(scene)
    layer.impasto.configuration_keys[0].use_position = False
    with pytest.raises(ValueError, match="is no position key"):
        shaping.smudge_key(layer, 0, [(0, 0, 0), (0, 0, 1)], 0.3, 0.1)
