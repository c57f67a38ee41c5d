"""Deep OpenEXR output of the IMPASTO engine: flattened by OpenImageIO's oiiotool, as a
compositor would, the deep file gives back the Combined pass."""
import os
import shutil
import subprocess

import numpy as np
import pytest

from helpers import add_camera, read_image, render_to
from test_render_engine import add_wall_of_strokes


def flatten(deep_path, flat_path):
    subprocess.run(["oiiotool", deep_path, "--flatten", "--ch", "R,G,B,A", "-o", flat_path],
                   check=True, capture_output=True)
    return read_image(flat_path)


@pytest.mark.skipif(shutil.which("oiiotool") is None, reason="oiiotool (openimageio-tools) missing")
@pytest.mark.parametrize("method", ("MIXED_ORDER", "DEPTH_ONLY"))
def test_flattened_deep_exr_equals_combined(scene, tmp_path, method):
    add_camera(scene)
    # Two walls close in depth (within the paint order window: their colours mix by paint
    # order) in front of a third far behind, partly uncovered.
    add_wall_of_strokes(scene, color=(0.9, 0.2, 0.1), y=0.0)
    add_wall_of_strokes(scene, rows=9, color=(0.1, 0.3, 0.9), y=0.02)
    add_wall_of_strokes(scene, rows=5, color=(0.2, 0.8, 0.2), y=2.0)
    settings = scene.impasto
    settings.method = method
    settings.use_deep_output = True
    settings.deep_output_path = str(tmp_path / "deep" / "frame_###.exr")
    scene.frame_set(7)
    combined = render_to(scene, str(tmp_path / "combined.exr"))
    deep_path = str(tmp_path / "deep" / "frame_007.exr")
    assert os.path.exists(deep_path)
    flat = flatten(deep_path, str(tmp_path / "flat.exr"))
    assert combined[:, :, 3].max() > 0.95 and combined[:, :, 3].min() == 0.0
    np.testing.assert_allclose(flat, combined, atol=1e-5)


def test_deep_output_with_depth_offset_warns_and_renders(scene, tmp_path):
    add_camera(scene)
    add_wall_of_strokes(scene)
    scene.impasto.method = 'DEPTH_OFFSET'
    scene.impasto.use_deep_output = True
    scene.impasto.deep_output_path = str(tmp_path / "deep_####.exr")
    pixels = render_to(scene, str(tmp_path / "combined.exr"))
    assert pixels[60, 80, 3] > 0.95
    assert not any(name.startswith("deep_") for name in os.listdir(tmp_path))


def test_deep_output_path_numbers_frames():
    from impasto.render.engine import deep_output_path
    assert deep_output_path("/tmp/x/deep_####.exr", 12) == "/tmp/x/deep_0012.exr"
    assert deep_output_path("/tmp/x/a#_b##.exr", 3) == "/tmp/x/a#_b03.exr"
    assert deep_output_path("/tmp/x/deep.exr", 5) == "/tmp/x/deep0005.exr"
    assert deep_output_path("/tmp/x/deep", 5) == "/tmp/x/deep0005.exr"
