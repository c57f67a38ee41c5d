"""Strokes survive save/reload, undo, append and link bit-exactly."""
import os

import bpy
import numpy as np

from impasto import api
from impasto.strokes import layer_mesh

STROKE_COUNT = 10_000


def raw_layer_data(mesh):
    """Every stored array of a layer mesh, as raw bits (uint32 views of the float32/int32)."""
    data = {"co": layer_mesh.read_positions(mesh)}
    edges = np.empty(len(mesh.edges) * 2, np.int32)
    mesh.edges.foreach_get("vertices", edges)
    data["edges"] = edges
    for key in layer_mesh.ALL_ATTRIBUTES:
        data[key] = layer_mesh._read_attribute(mesh, key)
    return {key: np.ascontiguousarray(value).view(np.uint32) for key, value in data.items()}


def assert_bit_exact(actual, expected):
    assert actual.keys() == expected.keys()
    for key in expected:
        assert actual[key].shape == expected[key].shape, key
        assert np.array_equal(actual[key], expected[key]), f"{key} differs"


def make_random_layer(scene, rng, name="Strokes"):
    layer = api.new_stroke_layer(name, collection=scene.collection)
    lengths = rng.integers(1, 8, STROKE_COUNT)
    points = [rng.normal(0.0, 2.0, (length, 3)).astype(np.float32) for length in lengths]
    api.add_strokes(
        layer, points,
        radius=[rng.uniform(0.001, 0.2, length).astype(np.float32) for length in lengths],
        pressure=[rng.uniform(0.0, 1.0, length).astype(np.float32) for length in lengths],
        color=rng.uniform(0.0, 1.0, (STROKE_COUNT, 3)).astype(np.float32),
        width_px=rng.uniform(1.0, 60.0, STROKE_COUNT).astype(np.float32),
        spacing=rng.uniform(0.01, 1.0, STROKE_COUNT).astype(np.float32),
        flow=rng.uniform(0.0, 1.0, STROKE_COUNT).astype(np.float32),
        seed=rng.integers(0, 2**32, STROKE_COUNT, dtype=np.uint64),
        brush=rng.integers(0, 2, STROKE_COUNT),
        pressure_width=rng.uniform(0.0, 1.0, STROKE_COUNT).astype(np.float32),
        pressure_flow=rng.uniform(0.0, 1.0, STROKE_COUNT).astype(np.float32),
        jitter_rotation=rng.uniform(0.0, 3.0, STROKE_COUNT).astype(np.float32),
        jitter_flow=rng.uniform(0.0, 1.0, STROKE_COUNT).astype(np.float32),
        jitter_width=rng.uniform(0.0, 1.0, STROKE_COUNT).astype(np.float32))
    api.add_soft_round_brush(layer, "Second")
    return layer, points


def test_random_strokes_are_stored_as_given(scene):
    rng = np.random.default_rng(7)
    layer, points = make_random_layer(scene, rng)
    strokes = api.read_strokes(layer)
    assert len(strokes["stroke_start"]) == STROKE_COUNT + 1
    assert np.array_equal(strokes["position"], np.concatenate(points))
    assert np.array_equal(strokes["stroke_number"], np.arange(STROKE_COUNT))
    assert len(layer.data.edges) == sum(len(p) - 1 for p in points)


def test_save_and_reload_keep_every_attribute_bit_exact(scene, tmp_path):
    rng = np.random.default_rng(11)
    layer, _ = make_random_layer(scene, rng)
    before = raw_layer_data(layer.data)
    path = str(tmp_path / "layer.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=path)
    reloaded = bpy.data.objects["Strokes"]
    assert reloaded.impasto.is_layer
    assert [brush.name for brush in reloaded.impasto.brushes] == ["Soft Round", "Second"]
    assert_bit_exact(raw_layer_data(reloaded.data), before)


def test_append_and_link_keep_every_attribute_bit_exact(scene, tmp_path):
    rng = np.random.default_rng(13)
    layer, _ = make_random_layer(scene, rng)
    before = raw_layer_data(layer.data)
    path = str(tmp_path / "library.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    for link in (False, True):
        bpy.ops.wm.read_homefile(use_empty=True)
        with bpy.data.libraries.load(path, link=link) as (source, target):
            target.objects = ["Strokes"]
        obj = target.objects[0]
        bpy.context.scene.collection.objects.link(obj)
        assert obj.impasto.is_layer
        assert (obj.library is not None) == link
        assert_bit_exact(raw_layer_data(obj.data), before)


def test_undo_restores_strokes_bit_exact(scene):
    rng = np.random.default_rng(17)
    layer, _ = make_random_layer(scene, rng)
    bpy.ops.ed.undo_push(message="random layer")
    before = raw_layer_data(layer.data)

    api.add_strokes(layer, [rng.normal(size=(4, 3))], radius=0.1)
    bpy.ops.ed.undo_push(message="one more stroke")
    bpy.ops.ed.undo()
    assert_bit_exact(raw_layer_data(bpy.data.objects["Strokes"].data), before)


def test_undo_of_apply_stroke_settings_operator(scene):
    rng = np.random.default_rng(19)
    layer, _ = make_random_layer(scene, rng)
    bpy.context.view_layer.objects.active = layer
    bpy.ops.ed.undo_push(message="random layer")
    before = raw_layer_data(layer.data)

    layer.impasto.stroke_settings.color = (0.0, 1.0, 0.0)
    assert bpy.ops.impasto.apply_stroke_settings(scope='ALL', apply_brush=False) == {'FINISHED'}
    assert np.all(api.read_strokes(bpy.data.objects["Strokes"])["color"] == (0.0, 1.0, 0.0))
    # Operators called from Python in background mode push no undo step of their own.
    bpy.ops.ed.undo_push(message="apply stroke settings")
    bpy.ops.ed.undo()
    assert_bit_exact(raw_layer_data(bpy.data.objects["Strokes"].data), before)
