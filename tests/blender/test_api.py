"""The Python API: layers, stroke numbers, local space, settings, gathering."""
import bpy
import numpy as np
import pytest
from mathutils import Matrix, Vector

from impasto import api
from impasto.strokes import export as stroke_export
from helpers import add_camera, random_strokes


def add_proxy(scene, matrix):
    proxy = bpy.data.objects.new("Proxy", bpy.data.meshes.new("Proxy"))
    scene.collection.objects.link(proxy)
    proxy.matrix_world = Matrix(matrix)
    bpy.context.view_layer.update()
    return proxy


def test_stroke_numbers_are_global_across_layers(scene):
    rng = np.random.default_rng(1)
    first = api.new_stroke_layer("First", collection=scene.collection)
    second = api.new_stroke_layer("Second", collection=scene.collection)
    assert list(api.add_strokes(first, random_strokes(rng, 3), radius=0.1)) == [0, 1, 2]
    assert list(api.add_strokes(second, random_strokes(rng, 2), radius=0.1)) == [3, 4]
    assert list(api.add_strokes(first, random_strokes(rng, 1), radius=0.1)) == [5]
    assert list(api.read_strokes(first)["stroke_number"]) == [0, 1, 2, 5]


def test_world_points_are_stored_in_the_proxy_rest_space(scene):
    matrix = Matrix.Translation((1.0, 2.0, 3.0)) @ Matrix.Rotation(0.7, 4, 'Z') @ \
        Matrix.Diagonal((2.0, 2.0, 2.0, 1.0))
    proxy = add_proxy(scene, matrix)
    layer = api.new_stroke_layer(proxy=proxy)
    assert layer.parent == proxy
    world = np.array([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 1.0, 0.5)])
    api.add_strokes(layer, [world], radius=0.2)
    local = api.read_strokes(layer)["position"]
    expected_local = np.array([tuple(matrix.inverted() @ Vector(p)) for p in world])
    np.testing.assert_allclose(local, expected_local, atol=1e-6)
    np.testing.assert_allclose(api.read_strokes(layer)["world_radius"], 0.1, rtol=1e-6)

    # Gathering brings them back to world space, radii included, and follows the proxy.
    gathered = stroke_export.gather_strokes(bpy.context.evaluated_depsgraph_get())
    assert gathered.stroke_count == 1 and len(gathered.brushes) == 1
    instances = stroke_export.visible_layer_instances(bpy.context.evaluated_depsgraph_get())
    position, radius = stroke_export.layer_to_world(api.read_strokes(layer), instances[0][1])
    np.testing.assert_allclose(position, world, atol=1e-5)
    np.testing.assert_allclose(radius, 0.2, rtol=1e-6)
    proxy.location.x += 1.0
    bpy.context.view_layer.update()
    instances = stroke_export.visible_layer_instances(bpy.context.evaluated_depsgraph_get())
    position, _ = stroke_export.layer_to_world(api.read_strokes(layer), instances[0][1])
    np.testing.assert_allclose(position, world + (1.0, 0.0, 0.0), atol=1e-5)


def test_hidden_layers_are_not_gathered(scene):
    layer = api.new_stroke_layer(collection=scene.collection)
    api.add_strokes(layer, random_strokes(np.random.default_rng(2), 4), radius=0.1)
    layer.hide_set(True)
    layer.hide_render = True
    assert stroke_export.gather_strokes(bpy.context.evaluated_depsgraph_get()).stroke_count == 0


def test_screen_widths_become_world_radii(scene):
    camera = add_camera(scene)
    layer = api.new_stroke_layer(collection=scene.collection)
    api.add_strokes(layer, [np.array([(0.0, 0.0, 0.0), (0.0, 5.0, 0.0)])], width_px=16.0,
                    camera=camera)
    strokes = api.read_strokes(layer)
    # 160 px over a 3.6-unit-wide frame at depth 5 (36 mm sensor, 50 mm lens): 8 px radius.
    np.testing.assert_allclose(strokes["world_radius"], [8 * 3.6 / 160, 8 * 7.2 / 160], rtol=1e-5)
    assert strokes["width_px"][0] == 16.0
    np.testing.assert_allclose(strokes["reference_screen"][0], (80.0, 60.0), atol=1e-4)


def test_set_stroke_settings_on_some_strokes(scene):
    layer = api.new_stroke_layer(collection=scene.collection)
    api.add_strokes(layer, random_strokes(np.random.default_rng(3), 4), radius=0.1, width_px=10.0)
    before = api.read_strokes(layer)
    assert api.set_stroke_settings(layer, [1, 3], color=(0.0, 1.0, 0.0), width_px=20.0,
                                   jitter_rotation=0.5) == 2
    after = api.read_strokes(layer)
    assert np.all(after["color"][[1, 3]] == (0.0, 1.0, 0.0))
    assert np.all(after["color"][[0, 2]] == before["color"][[0, 2]])
    assert np.all(after["width_px"] == [10.0, 20.0, 10.0, 20.0])
    owner = np.repeat(np.arange(4), np.diff(after["stroke_start"]))
    np.testing.assert_allclose(after["world_radius"], np.where(np.isin(owner, [1, 3]), 0.2, 0.1),
                               rtol=1e-6)
    with pytest.raises(ValueError, match="unknown stroke settings: colour"):
        api.set_stroke_settings(layer, colour=(1, 1, 1))


def test_apply_settings_to_selected_strokes_operator(scene):
    layer = api.new_stroke_layer(collection=scene.collection)
    api.add_strokes(layer, random_strokes(np.random.default_rng(4), 3, points_per_stroke=3),
                    radius=0.1)
    for vertex in layer.data.vertices:
        vertex.select = vertex.index == 4  # a point of stroke 1
    bpy.context.view_layer.objects.active = layer
    layer.impasto.stroke_settings.flow = 0.25
    assert bpy.ops.impasto.apply_stroke_settings(scope='SELECTED') == {'FINISHED'}
    np.testing.assert_array_equal(api.read_strokes(layer)["flow"], [1.0, 0.25, 1.0])


def test_new_stroke_layer_operator_parents_to_the_active_proxy(scene):
    bpy.ops.mesh.primitive_monkey_add()
    proxy = bpy.context.active_object
    assert bpy.ops.impasto.new_stroke_layer() == {'FINISHED'}
    layer = bpy.context.active_object
    assert layer.impasto.is_layer and layer.parent == proxy
    assert [brush.kind for brush in layer.impasto.brushes] == ['SOFT_ROUND']
