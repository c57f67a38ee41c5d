"""The Smudge and Expand tools (thesis §4.4.2): a tool stroke on the canvas edits the active
layer's position key, creating one at the current configuration when there is none; points
near the stroke move with the 2r^3 - 3r^2 + 1 falloff, the others stay."""
import bmesh
import bpy
import numpy as np
import pytest

from impasto import api
from impasto.animation import configuration, shaping
from impasto.paint import operators


def ball_proxy(scene, subdivisions):
    mesh = bpy.data.meshes.new("Ball")
    bm = bmesh.new()
    bmesh.ops.create_icosphere(bm, subdivisions=subdivisions, radius=1.0)
    bm.to_mesh(mesh)
    bm.free()
    proxy = bpy.data.objects.new("Ball", mesh)
    scene.collection.objects.link(proxy)
    return proxy


@pytest.fixture
def layer_on_ball(scene):
    proxy = ball_proxy(scene, 3)
    control = bpy.data.objects.new("Control", None)
    scene.collection.objects.link(control)
    control["pose"] = 0.0
    configuration.add_dimension(scene, control, '["pose"]')
    layer = api.new_stroke_layer("Skin", proxy=proxy, collection=scene.collection)
    rng = np.random.default_rng(4)
    directions = rng.normal(size=(400, 3))
    points = directions / np.linalg.norm(directions, axis=1)[:, None] * 1.02
    api.add_strokes(layer, [points[k:k + 4] for k in range(0, 400, 4)], radius=0.03)
    return layer


def tool_path():
    """A short path over the ball's +x side, along +z."""
    z = np.linspace(-0.3, 0.3, 12)
    return np.column_stack((np.sqrt(1.0 - z * z), np.zeros_like(z), z)) * 1.02


@pytest.mark.parametrize("tool", ("SMUDGE", "EXPAND"))
def test_shaping_creates_a_position_key_and_moves_only_nearby_points(scene, layer_on_ball, tool):
    layer = layer_on_ball
    before = api.read_strokes(layer)["position"].astype(np.float64)
    radius, distance = 0.3, 0.1
    index = operators.shape_position_key(layer, scene, bpy.context.evaluated_depsgraph_get(),
                                         tool_path(), tool, radius, distance)
    key = layer.impasto.configuration_keys[index]
    assert key.use_position
    after = shaping.key_positions(layer, key).astype(np.float64)
    moved = np.linalg.norm(after - before, axis=1)
    path = tool_path()
    to_path = np.min(np.linalg.norm(before[:, None, :] - path[None, :, :], axis=2), axis=1)
    assert np.all(moved[to_path > radius + 1e-6] == 0.0)        # outside the radius: still
    assert moved.max() == pytest.approx(distance, rel=0.05)       # on the path: the distance
    near = to_path < 0.05
    assert near.any() and np.all(moved[near] > 0.8 * distance)
    if tool == 'EXPAND':   # outward, along the canvas normal
        grown = np.linalg.norm(after, axis=1) - np.linalg.norm(before, axis=1)
        assert np.all(grown[near] > 0.7 * distance)
    else:                  # along the path (+z)
        assert np.all((after - before)[near, 2] > 0.7 * distance)
    # A second stroke edits the same key instead of adding one.
    operators.shape_position_key(layer, scene, bpy.context.evaluated_depsgraph_get(),
                                 tool_path(), tool, radius, distance)
    assert len(layer.impasto.configuration_keys) == 1


def test_shaping_without_a_configuration_space_is_a_clear_error(scene):
    proxy = ball_proxy(scene, 2)
    layer = api.new_stroke_layer("Skin", proxy=proxy, collection=scene.collection)
    api.add_strokes(layer, [tool_path()], radius=0.03)
    with pytest.raises(ValueError, match="dimension"):
        operators.shape_position_key(layer, scene, bpy.context.evaluated_depsgraph_get(),
                                     tool_path(), 'SMUDGE', 0.3, 0.1)
