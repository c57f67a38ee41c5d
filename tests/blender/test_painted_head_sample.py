"""Smoke test of samples/painted_head.py at a small stroke count: the scripted painting
session runs end to end with the real embedding tools, its strokes land in the three layers
on the sculpted head, lie near the proxy's canvas, and the .blend and renders are written."""
import importlib.util
import os

import bpy
import numpy as np

from impasto import api
from impasto.paint import canvas_cache

SAMPLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "samples",
                      "painted_head.py")


def load_sample():
    spec = importlib.util.spec_from_file_location("painted_head_sample", SAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_painted_head_session_writes_layers_blend_and_renders(tmp_path):
    sample = load_sample()
    result = sample.main(["--out", str(tmp_path), "--strokes", "300",
                          "--resolution-percentage", "20"])

    assert os.path.exists(tmp_path / "painted_head.blend")
    for view in sample.RENDER_VIEWS:
        assert os.path.getsize(tmp_path / f"painted_head_{view}.png") > 0

    scene = bpy.context.scene
    assert scene.render.engine == 'IMPASTO' and scene.impasto.method == 'MIXED_ORDER'
    proxy = bpy.data.objects["Head proxy"]
    assert len(canvas_cache.sculpt_strokes(proxy)) >= 1      # the nose
    # Every dab became at least one stroke (a dab cut at an inner silhouette makes two).
    assert result["dabs"] >= 295
    assert sum(result["strokes"].values()) >= result["dabs"] * 0.95
    field = canvas_cache.canvas_field(proxy, bpy.context.evaluated_depsgraph_get())
    for name in ("skin", "hair", "beard"):
        layer = result["layers"][name]
        strokes = api.read_strokes(layer)
        assert len(strokes["stroke_number"]) == result["strokes"][name] > 0
        # Layer space is the proxy's (identity parent), so positions are world positions.
        matrix = np.array(layer.matrix_world)
        world = strokes["position"] @ matrix[:3, :3].T + matrix[:3, 3]
        distance, _ = field.sample(world.astype(np.float64))
        distance = np.asarray(distance)
        # Level Set tool: level 0 with a random offset of at most 0.012, to 1e-3 of the head's
        # size (about 2). Points painted past a silhouette, and the smoothing term's pull on a
        # curved surface, take some off the level (about a tenth in this session); none far.
        if name == "skin":
            assert np.mean(np.abs(distance) <= 0.012 + 2e-3) >= 0.85
            assert np.all(np.abs(distance) <= 0.1)
        else:
            # Hair and feathers start on level 0 and end on their end level: where the ray of
            # an end misses its level (sphere tracing gives up after 96 steps, which oblique
            # rays need) the end is free, so most, not all, are exact.
            low, high = sample.HAIR_END_LEVELS if name == "hair" else sample.BEARD_END_LEVELS
            first = distance[strokes["stroke_start"][:-1]]
            last = distance[strokes["stroke_start"][1:] - 1]
            assert np.mean(np.abs(first) <= 2e-3) >= 0.6
            assert np.mean((last >= low - 2e-3) & (last <= high + 2e-3)) >= 0.9
            assert np.all((distance >= -0.05) & (distance <= 2.0 * high))
