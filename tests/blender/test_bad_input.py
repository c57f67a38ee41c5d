"""Bad input gives clear messages, degenerate strokes still render, nothing crashes."""
import math
import os
import sys

import bpy
import numpy as np
import pytest

from impasto import api, compat, core_module
from impasto.strokes import layer_mesh
from impasto.strokes import brushes as brush_export
from helpers import add_camera, random_strokes, render_to


def render_error(scene, tmp_path):
    """The message of the error the render reports."""
    scene.render.filepath = str(tmp_path / "error.exr")
    with pytest.raises(RuntimeError) as error:
        bpy.ops.render.render(write_still=True)
    return str(error.value)


def test_zero_length_and_single_point_strokes_render_a_splat(scene, tmp_path):
    add_camera(scene)
    layer = api.new_stroke_layer(collection=scene.collection)
    api.add_strokes(layer, [np.array([(-1.0, 0.0, 0.0), (-1.0, 0.0, 0.0)]),
                            np.array([(1.0, 0.0, 0.0)])], radius=0.15, color=(0.0, 0.0, 1.0))
    pixels = render_to(scene, str(tmp_path / "dots.exr"))
    # x = +-1 at depth 5: 160 px over 3.6 units -> 80 +- 44.4 px.
    for column in (36, 124):
        assert pixels[60, column, 3] > 0.5
        assert pixels[60, column, 2] > 0.5
    assert pixels[60, 80, 3] == 0.0


def test_nan_point_is_a_clear_value_error(scene):
    layer = api.new_stroke_layer(collection=scene.collection)
    with pytest.raises(ValueError, match=r"point 1 of stroke 2 is not finite"):
        api.add_strokes(layer, [np.zeros((2, 3)), np.ones((3, 3)),
                                np.array([(0, 0, 0), (math.nan, 0, 0)])], radius=0.1)
    assert len(layer.data.vertices) == 0


def test_other_bad_api_input_names_the_problem(scene):
    layer = api.new_stroke_layer(collection=scene.collection)
    with pytest.raises(ValueError, match="stroke 1 has no points"):
        api.add_strokes(layer, [np.zeros((2, 3)), np.zeros((0, 3))], radius=0.1)
    with pytest.raises(ValueError, match="radius of stroke 0 is negative"):
        api.add_strokes(layer, [np.zeros((2, 3))], radius=-1.0)
    with pytest.raises(ValueError, match="shape"):
        api.add_strokes(layer, [np.zeros((2, 2))], radius=0.1)
    with pytest.raises(ValueError, match="width_px=..., camera="):
        api.add_strokes(layer, [np.zeros((2, 3))])
    with pytest.raises(ValueError, match="not an impasto stroke layer"):
        api.add_strokes(bpy.data.objects.new("Empty", None), [np.zeros((2, 3))], radius=0.1)


def test_nan_written_into_the_mesh_is_a_render_error(scene, tmp_path):
    add_camera(scene)
    layer = api.new_stroke_layer("Broken", collection=scene.collection)
    api.add_strokes(layer, random_strokes(np.random.default_rng(1), 3), radius=0.1)
    layer.data.vertices[4].co.x = math.nan
    message = render_error(scene, tmp_path)
    assert "impasto" in message and "Broken" in message


def test_missing_brush_image_is_a_clear_render_error(scene, tmp_path):
    add_camera(scene)
    layer = api.new_stroke_layer(collection=scene.collection)
    image = bpy.data.images.new("Bristles", 4, 4)
    image.source = 'FILE'
    image.filepath = str(tmp_path / "no_such_brush.png")
    api.add_image_brush(layer, image)
    api.add_strokes(layer, random_strokes(np.random.default_rng(2), 3), radius=0.1, brush=1)
    message = render_error(scene, tmp_path)
    assert "Bristles" in message and "missing" in message and "no_such_brush.png" in message


def test_brush_index_outside_the_layer_brushes_is_a_render_error(scene, tmp_path):
    add_camera(scene)
    layer = api.new_stroke_layer("Layer", collection=scene.collection)
    api.add_strokes(layer, random_strokes(np.random.default_rng(2), 3), radius=0.1, brush=3)
    assert "uses brush 3 but the layer has 1 brush" in render_error(scene, tmp_path)


def test_image_brush_uses_alpha_or_luminance(scene, tmp_path):
    rng = np.random.default_rng(4)
    pixels = rng.uniform(0.0, 1.0, (8, 8, 4)).astype(np.float32)
    opaque = pixels.copy()
    opaque[:, :, 3] = 1.0  # an image without alpha is saved from opaque pixels
    paths = {}
    for has_alpha in (True, False):
        image = bpy.data.images.new(f"brush_{has_alpha}", 8, 8, alpha=has_alpha, float_buffer=True)
        image.pixels.foreach_set((pixels if has_alpha else opaque).ravel())
        paths[has_alpha] = str(tmp_path / f"brush_{has_alpha}.exr")
        image.filepath_raw = paths[has_alpha]
        image.file_format = 'OPEN_EXR'
        image.save()
    for has_alpha in (True, False):
        image = bpy.data.images.load(paths[has_alpha])
        loaded = np.empty(8 * 8 * 4, np.float32)
        image.pixels.foreach_get(loaded)
        loaded = loaded.reshape(8, 8, 4)
        expected = loaded[:, :, 3] if has_alpha else \
            loaded[:, :, :3] @ np.array([0.2126, 0.7152, 0.0722], np.float32)
        np.testing.assert_allclose(brush_export.image_alpha(image), np.clip(expected, 0, 1),
                                   atol=1e-6)
        assert not np.allclose(expected, 1.0)


def test_image_brush_renders(scene, tmp_path):
    add_camera(scene)
    image = bpy.data.images.new("Square", 16, 16, alpha=True)
    image.pixels.foreach_set(np.ones(16 * 16 * 4, np.float32))
    image.pack()
    layer = api.new_stroke_layer(collection=scene.collection)
    api.add_image_brush(layer, image)
    api.add_strokes(layer, [np.array([(0.0, 0.0, 0.0)])], radius=0.5, brush=1)
    pixels = render_to(scene, str(tmp_path / "square.exr"))
    # A square brush covers its corners, which a round one would not.
    half_width_px = 0.5 * 160 / 3.6
    corner = (int(60 + 0.8 * half_width_px), int(80 + 0.8 * half_width_px))
    assert pixels[corner[0], corner[1], 3] > 0.9


def test_camera_inside_the_painting_renders(scene, tmp_path):
    add_camera(scene, location=(0.0, 0.0, 0.0))
    rng = np.random.default_rng(6)
    strokes = [rng.uniform(-2.0, 2.0, 3) + np.cumsum(rng.normal(0, 0.2, (5, 3)), axis=0)
               for _ in range(300)]
    layer = api.new_stroke_layer(collection=scene.collection)
    api.add_strokes(layer, strokes, radius=0.1, color=rng.uniform(0, 1, (300, 3)))
    pixels = render_to(scene, str(tmp_path / "inside.exr"))
    assert np.all(np.isfinite(pixels)) and pixels[:, :, 3].max() > 0.5


def test_empty_scene_renders_background(scene, tmp_path):
    add_camera(scene)
    assert np.all(render_to(scene, str(tmp_path / "empty.exr")) == 0.0)
    scene.render.film_transparent = False
    world = compat.new_plain_world("World", (0.2, 0.4, 0.6))
    scene.world = world
    pixels = render_to(scene, str(tmp_path / "empty_world.exr"))
    np.testing.assert_allclose(pixels.reshape(-1, 4) - (0.2, 0.4, 0.6, 1.0), 0.0, atol=1e-6)


def test_empty_layer_renders_background(scene, tmp_path):
    add_camera(scene)
    api.new_stroke_layer(collection=scene.collection)
    assert np.all(render_to(scene, str(tmp_path / "empty_layer.exr")) == 0.0)


def test_core_built_for_another_python_is_explained(tmp_path, monkeypatch):
    running = f"{sys.version_info.major}.{sys.version_info.minor}"
    for other in ("3.9", "3.10"):
        tag = other.replace(".", "")
        (tmp_path / f"_impasto.cpython-{tag}-x86_64-linux-gnu.so").write_bytes(b"")
    monkeypatch.setattr(core_module, "_package_dir", str(tmp_path))
    message = core_module._describe_import_failure(ImportError("No module named _impasto"))
    assert "built for Python 3.9 and 3.10" in message
    assert f"this Blender runs Python {running}" in message


def test_missing_core_is_explained(tmp_path, monkeypatch):
    monkeypatch.setattr(core_module, "_package_dir", str(tmp_path))
    message = core_module._describe_import_failure(ImportError("No module named _impasto"))
    assert "missing" in message and str(tmp_path) in message


def test_layer_mesh_without_attributes_is_a_clear_error(scene):
    obj = bpy.data.objects.new("Plain", bpy.data.meshes.new("Plain"))
    obj.data.vertices.add(2)
    with pytest.raises(ValueError, match="lacks the attribute 'impasto_world_radius'"):
        layer_mesh.read_strokes(obj.data)
