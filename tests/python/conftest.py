"""Shared builders for the tests of the _impasto module. Run with the build's add-on folder on
PYTHONPATH:
  PYTHONPATH=build/blender_scripts/addons/impasto /usr/bin/python3 -m pytest -q tests/python
"""
import numpy as np

import _impasto  # a missing module fails the suite; it is never skipped


def camera_at(eye=(0.0, 0.0, 5.0), width=160, height=120, perspective=True, **overrides):
    """A Blender camera at `eye` looking down -z, 50 mm lens on a 36 mm sensor."""
    world_from_camera = np.eye(4)
    world_from_camera[:3, 3] = eye
    params = dict(world_from_camera=world_from_camera, perspective=perspective, lens_mm=50.0,
                  ortho_scale=6.0, sensor_width_mm=36.0, sensor_height_mm=24.0,
                  sensor_fit="AUTO", shift_x=0.0, shift_y=0.0, clip_start=0.1, clip_end=100.0,
                  resolution_x=width, resolution_y=height)
    params.update(overrides)
    return _impasto.Camera.from_blender(**params)


def stroke_arrays(strokes, radius=0.05):
    """Keyword arrays for _impasto.Strokes from a list of (points (n,3), options dict)."""
    position, world_radius, pressure, reference, start = [], [], [], [], [0]
    per_stroke = {name: [] for name in ("color", "width_px", "spacing", "flow", "stroke_number",
                                        "seed", "brush", "pressure_width", "pressure_flow",
                                        "jitter_rotation", "jitter_flow", "jitter_width")}
    for k, (points, options) in enumerate(strokes):
        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        position.append(points)
        world_radius.append(np.full(len(points), options.get("radius", radius)))
        pressure.append(np.ones(len(points)))
        reference.append(np.zeros((len(points), 2)))
        start.append(start[-1] + len(points))
        per_stroke["color"].append(options.get("color", (1.0, 0.5, 0.25)))
        per_stroke["width_px"].append(options.get("width_px", 10.0))
        per_stroke["spacing"].append(options.get("spacing", 0.1))
        per_stroke["flow"].append(options.get("flow", 1.0))
        per_stroke["stroke_number"].append(options.get("stroke_number", k))
        per_stroke["seed"].append(options.get("seed", k))
        per_stroke["brush"].append(options.get("brush", 0))
        for name in ("pressure_width", "pressure_flow", "jitter_rotation", "jitter_flow",
                     "jitter_width"):
            per_stroke[name].append(options.get(name, 0.0))
    arrays = dict(
        position=np.concatenate(position).astype(np.float32),
        world_radius=np.concatenate(world_radius).astype(np.float32),
        pressure=np.concatenate(pressure).astype(np.float32),
        reference_screen=np.concatenate(reference).astype(np.float32),
        stroke_start=np.asarray(start, dtype=np.int32),
        color=np.asarray(per_stroke["color"], dtype=np.float32),
        stroke_number=np.asarray(per_stroke["stroke_number"], dtype=np.int32),
        seed=np.asarray(per_stroke["seed"], dtype=np.uint32),
        brush=np.asarray(per_stroke["brush"], dtype=np.int32),
    )
    for name in ("width_px", "spacing", "flow", "pressure_width", "pressure_flow",
                 "jitter_rotation", "jitter_flow", "jitter_width"):
        arrays[name] = np.asarray(per_stroke[name], dtype=np.float32)
    return arrays


def make_strokes(strokes, radius=0.05):
    return _impasto.Strokes(**stroke_arrays(strokes, radius))
