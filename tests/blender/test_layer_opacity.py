"""Layer opacity (thesis Eq. 4.2) in the IMPASTO engine: an animatable layer setting that
applies to the layer as a whole, after its strokes are composited."""
import bpy
import numpy as np
import pytest

from helpers import add_camera, render_to
from test_render_engine import add_wall_of_strokes


@pytest.mark.parametrize("method", ("DEPTH_OFFSET", "MIXED_ORDER", "DEPTH_ONLY"))
def test_half_opaque_layer_is_half_its_opaque_render(scene, tmp_path, method):
    add_camera(scene)
    # Two overlapping walls in one layer's depth range would show through each other with a
    # lower flow; with opacity the layer composites first, then fades as a whole.
    layer = add_wall_of_strokes(scene, rows=30)
    scene.impasto.method = method
    opaque = render_to(scene, str(tmp_path / "opaque.exr"))
    assert opaque[60, 80, 3] > 0.95
    layer.impasto.opacity = 0.5
    half = render_to(scene, str(tmp_path / "half.exr"))
    np.testing.assert_allclose(half, 0.5 * opaque, atol=1e-6)


def test_opacity_is_keyframed_and_saved(scene, tmp_path):
    add_camera(scene)
    layer = add_wall_of_strokes(scene)
    layer.impasto.opacity = 1.0
    layer.impasto.keyframe_insert("opacity", frame=1)
    layer.impasto.opacity = 0.0
    layer.impasto.keyframe_insert("opacity", frame=11)
    path = str(tmp_path / "keyed.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.open_mainfile(filepath=path)
    scene = bpy.context.scene
    alphas = []
    for frame in (1, 6, 11):
        scene.frame_set(frame)
        alphas.append(render_to(scene, str(tmp_path / f"frame{frame}.exr"))[60, 80, 3])
    assert alphas[0] > 0.95
    assert 0.3 < alphas[1] < 0.7  # Blender's Bezier ease through the middle
    assert alphas[2] == 0.0       # opacity 0 hides the layer
