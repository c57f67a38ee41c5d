"""Writes the default sample's strokes, brushes, render settings and render cameras to a
sample strokes file (tests/bench/sample_strokes_file.{py,h}) for the C++ benchmarks:

    BLENDER_USER_SCRIPTS=build/blender_scripts blender -b --factory-startup --addons impasto \\
        --python tests/bench/export_sample_strokes.py -- --out FILE [--strokes N]

Builds samples/painted_head.py's painting session (its own functions, --no-render), then
exports exactly what the IMPASTO engine hands to `FrameRenderer` for a 960x720 frame: the
gathered world-space stroke arrays of every visible layer (strokes/export.py), the layers'
brushes as alpha images, the canvas texture when on, the scene's render settings, and the
camera parameters of each of the sample's render views. `export_scene` exports any scene.
"""
import argparse
import importlib.util
import os
import sys
import tempfile
import time

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import sample_strokes_file  # noqa: E402

from impasto.render.engine import background_color  # noqa: E402
from impasto.strokes import brushes as brush_export  # noqa: E402
from impasto.render import camera as camera_export  # noqa: E402
from impasto.strokes import export as stroke_export  # noqa: E402

SAMPLE = os.path.join(HERE, "..", "..", "samples", "painted_head.py")
STROKE_FIELDS = ("position", "world_radius", "pressure", "reference_screen", "stroke_start",
                 "color", "width_px", "spacing", "flow", "stroke_number", "seed", "brush",
                 "pressure_width", "pressure_flow", "jitter_rotation", "jitter_flow",
                 "jitter_width", "opacity")
STROKE_DTYPES = {"stroke_start": np.int32, "stroke_number": np.int32, "brush": np.int32,
                 "seed": np.uint32}


def concatenated_stroke_arrays(layers):
    """One set of `_impasto.Strokes` keyword arrays from per-layer ones, as Strokes.append
    joins them (stroke_start offset by the points before each layer)."""
    joined = {}
    points = 0
    for index, arrays in enumerate(layers):
        for field in STROKE_FIELDS:
            value = np.asarray(arrays[field], STROKE_DTYPES.get(field, np.float32))
            if field == "stroke_start":
                value = (value if index == 0 else value[1:]) + points
            joined.setdefault(field, []).append(value)
        points += len(arrays["position"])
    if not joined:
        return stroke_export.empty_stroke_arrays()
    return {field: np.concatenate(values) for field, values in joined.items()}


def scene_entries(scene, depsgraph, camera_objects):
    """The entries of a sample strokes file for `scene` rendered through each of
    `camera_objects` (dict view name -> camera object) at the scene's render size."""
    layers, brush_alphas = [], []
    for obj, layer_brushes, arrays in stroke_export.layer_stroke_arrays(depsgraph):
        layers.append(arrays)
        brush_alphas += [brush_export.brush_alpha(brush, obj.name) for brush in layer_brushes]
    entries = {f"strokes.{field}": value
               for field, value in concatenated_stroke_arrays(layers).items()}
    entries["brush_count"] = len(brush_alphas)
    for index, alpha in enumerate(brush_alphas):
        entries[f"brush.{index}.alpha"] = np.asarray(alpha, np.float32)
    settings = scene.impasto
    if settings.use_canvas_texture:
        if settings.canvas_texture is None:
            raise ValueError("the canvas texture is on but has no image")
        entries["canvas_texture.alpha"] = brush_export.image_alpha(settings.canvas_texture.original)
        entries["canvas_texture.tile_px"] = float(settings.canvas_tile_px)
    entries.update({
        "settings.method": settings.method,
        "settings.depth_offset_per_stroke": float(settings.depth_offset_per_stroke),
        "settings.paint_order_window": float(settings.paint_order_window),
        "settings.paint_order_window_growth": float(settings.paint_order_window_growth),
        "settings.smoothing": float(settings.smoothing),
        "settings.fragment_memory_budget": float(settings.fragment_memory_budget_mib << 20),
        "settings.tile_size": int(settings.tile_size),
        "settings.background": np.array(background_color(scene), np.float32)})
    entries["views"] = "\n".join(camera_objects)
    for name, camera_object in camera_objects.items():
        params = camera_export.blender_camera_params(camera_object.evaluated_get(depsgraph),
                                                     scene.render)
        for key, value in params.items():
            entries[f"view.{name}.{key}"] = value if isinstance(value, (str, np.ndarray)) \
                else (int(value) if isinstance(value, (bool, int)) else float(value))
    return entries


def export_scene(path, scene, camera_objects):
    """Writes the sample strokes file of `scene` (scene_entries) to `path`, atomically (a
    temporary file renamed), and returns its entries."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    entries = scene_entries(scene, depsgraph, camera_objects)
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=directory, suffix=".part")
    os.close(handle)
    try:
        sample_strokes_file.write(temporary, entries)
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise
    return entries


def load_sample():
    spec = importlib.util.spec_from_file_location("painted_head_sample", SAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="sample strokes file to write")
    parser.add_argument("--strokes", type=int, default=None,
                        help="painted dabs (default: the sample's default)")
    arguments = parser.parse_args(argv)
    sample = load_sample()
    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as blend_dir:
        options = ["--out", blend_dir, "--no-render"]
        if arguments.strokes is not None:
            options += ["--strokes", str(arguments.strokes)]
        sample.main(options)
    built = time.perf_counter() - started
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = sample.WIDTH, sample.HEIGHT
    scene.render.resolution_percentage = 100
    cameras = {name: bpy.data.objects[title] for name, title in
               ((name, name.replace("_", " ").title()) for name in sample.RENDER_VIEWS)}
    started = time.perf_counter()
    entries = export_scene(arguments.out, scene, cameras)
    print(f"export_sample_strokes: sample built in {built:.1f} s; wrote {arguments.out} "
          f"({len(entries['strokes.stroke_number'])} strokes, "
          f"{len(entries['strokes.position'])} points, {len(cameras)} views, "
          f"{os.path.getsize(arguments.out) / 2**20:.1f} MiB) in {time.perf_counter() - started:.2f} s")


if __name__ == "__main__":
    # Run with blender --python-exit-code 1 so that an error fails the command.
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
