"""tests/bench/export_sample_strokes.py: a small scene's strokes, brushes, settings and cameras
written to a sample strokes file read back as what the IMPASTO engine renders: the layers'
world-space strokes joined in depsgraph order (stroke offsets and brush indices shifted per
layer), the cameras projecting exactly as the engine's, and the C++ reader
(impasto_bench_compositing_sample --check) rendering every view as the engine does."""
import importlib.util
import os
import subprocess

import bpy
import numpy as np
import pytest
from mathutils import Matrix

import impasto
from impasto import api
from impasto.render import camera as camera_export
from helpers import add_camera, random_strokes, render_to
from test_canvas_texture import striped_image

BENCH_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bench")
# The add-on runs from <build>/blender_scripts/addons/impasto.
BUILD_DIR = os.path.normpath(os.path.join(os.path.dirname(impasto.__file__), "..", "..", ".."))
CHECKER = os.path.join(BUILD_DIR, "tests", "bench", "impasto_bench_compositing_sample")


def load_bench_module(name):
    spec = importlib.util.spec_from_file_location(name, os.path.join(BENCH_DIR, f"{name}.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def small_scene(scene):
    """Two layers (the first moved and scaled, with an image brush too), canvas texture on,
    Mixed Order with a narrower window, a perspective and an orthographic camera."""
    rng = np.random.default_rng(7)
    first = api.new_stroke_layer("First", collection=scene.collection)
    first.matrix_world = Matrix.Translation((0.3, 0.2, -0.1)) @ Matrix.Diagonal((1.5, 1.5, 1.5, 1.0))
    api.add_image_brush(first, striped_image())
    api.add_strokes(first, random_strokes(rng, 6), radius=0.05, brush=[0, 1, 0, 1, 1, 0],
                    color=rng.uniform(0.1, 1.0, (6, 3)), jitter_rotation=0.3, jitter_width=0.1)
    second = api.new_stroke_layer("Second", collection=scene.collection)
    api.add_strokes(second, random_strokes(rng, 4, points_per_stroke=7), radius=0.08,
                    color=(0.2, 0.5, 0.9), flow=0.7)
    settings = scene.impasto
    settings.method = 'MIXED_ORDER'
    settings.paint_order_window = 0.03
    settings.use_canvas_texture = True
    settings.canvas_texture = striped_image()
    settings.canvas_tile_px = 12.0
    cameras = {"front": add_camera(scene, name="Front"),
               "side": add_camera(scene, location=(5.0, 0.0, 0.2), rotation=(1.5, 0.0, 1.6),
                                  orthographic=True, name="Side")}
    bpy.context.view_layer.update()
    return (first, second), cameras


def test_export_reads_back_as_the_engine_renders(scene, tmp_path):
    export = load_bench_module("export_sample_strokes")
    file_format = load_bench_module("sample_strokes_file")
    layers, cameras = small_scene(scene)
    path = str(tmp_path / "small.bin")
    export.export_scene(path, scene, cameras)
    entries = file_format.read(path)

    # Strokes: each layer's local points through its matrix_world, layer after layer.
    expected_position, expected_start, expected_brush, expected_number = [], [0], [], []
    brush_offset = 0
    for layer in layers:
        arrays = api.read_strokes(layer)
        matrix = np.array(layer.matrix_world)
        expected_position.append(arrays["position"] @ matrix[:3, :3].T + matrix[:3, 3])
        expected_start += list(arrays["stroke_start"][1:] + expected_start[-1])
        expected_brush.append(arrays["brush"] + brush_offset)
        expected_number.append(arrays["stroke_number"])
        brush_offset += len(layer.impasto.brushes)
    np.testing.assert_allclose(entries["strokes.position"], np.concatenate(expected_position),
                               atol=1e-6)
    assert entries["strokes.position"].dtype == np.float32
    np.testing.assert_array_equal(entries["strokes.stroke_start"], expected_start)
    np.testing.assert_array_equal(entries["strokes.brush"], np.concatenate(expected_brush))
    np.testing.assert_array_equal(entries["strokes.stroke_number"], np.concatenate(expected_number))
    # Radii were given in world units, stored in the scaled layer's units, and come back.
    np.testing.assert_allclose(entries["strokes.world_radius"][:30], 0.05, rtol=1e-6)
    assert entries["brush_count"] == 3 and entries["brush.1.alpha"].shape == (16, 16)
    assert entries["settings.method"] == "MIXED_ORDER"
    assert entries["settings.paint_order_window"] == pytest.approx(0.03)
    assert entries["canvas_texture.tile_px"] == 12.0
    assert entries["views"].split("\n") == ["front", "side"]

    # Cameras: the file's parameters project exactly as the engine's camera.
    core = impasto.core_module.require()
    points = np.random.default_rng(3).uniform(-1.0, 1.0, (20, 3))
    depsgraph = bpy.context.evaluated_depsgraph_get()
    for name, camera_object in cameras.items():
        prefix = f"view.{name}."
        params = {key[len(prefix):]: value.item() if isinstance(value, np.ndarray) and value.ndim == 0
                  else value for key, value in entries.items() if key.startswith(prefix)}
        params["perspective"] = bool(params["perspective"])
        from_file = core.Camera.from_blender(**params)
        engine = camera_export.camera_from_object(camera_object.evaluated_get(depsgraph),
                                                  scene.render)
        np.testing.assert_array_equal(from_file.project(points), engine.project(points))

    # The C++ reader: every view renders to the engine's image.
    assert os.path.exists(CHECKER), f"the benchmarks are not built ({CHECKER} is missing)"
    checked = subprocess.run([CHECKER, "--check", path], capture_output=True, text=True)
    assert checked.returncode == 0, checked.stderr
    lines = dict(line.split(": ", 1) for line in checked.stdout.splitlines())
    for name, camera_object in cameras.items():
        fields = lines[name].split()
        assert int(fields[fields.index("strokes") + 1]) == 10
        scene.camera = camera_object
        image = render_to(scene, str(tmp_path / f"{name}.exr"))
        assert fields[fields.index("size") + 1] == f"{image.shape[1]}x{image.shape[0]}"
        sums = np.array(fields[fields.index("sum") + 1:], float)
        assert sums[3] > 100.0  # the strokes cover pixels in every view
        np.testing.assert_allclose(sums, image.reshape(-1, 4).astype(np.float64).sum(axis=0),
                                   rtol=1e-6)


def test_python_reader_refuses_a_truncated_file(scene, tmp_path):
    export = load_bench_module("export_sample_strokes")
    file_format = load_bench_module("sample_strokes_file")
    _, cameras = small_scene(scene)
    path = tmp_path / "small.bin"
    export.export_scene(str(path), scene, cameras)
    data = path.read_bytes()
    for length in (0, 5, 12, len(data) // 2, len(data) - 1):
        path.write_bytes(data[:length])
        with pytest.raises(ValueError, match="truncated"):
            file_format.read(str(path))
    checked = subprocess.run([CHECKER, "--check", str(path)], capture_output=True, text=True)
    assert checked.returncode == 1 and "truncated" in checked.stderr
