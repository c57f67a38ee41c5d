"""The IMPASTO engine's mixed-order and depth-only compositing methods."""
import numpy as np
import pytest

from helpers import add_camera, render_to
from test_render_engine import STROKE_COLOR, add_wall_of_strokes


def test_methods_and_their_parameters_are_scene_settings(scene):
    settings = scene.impasto
    methods = settings.bl_rna.properties["method"].enum_items.keys()
    assert set(methods) == {"DEPTH_OFFSET", "MIXED_ORDER", "DEPTH_ONLY"}
    assert settings.method == 'MIXED_ORDER'  # final renders composite in mixed order
    assert settings.fragment_memory_budget_mib == 2048
    assert settings.paint_order_window == pytest.approx(0.05)
    assert settings.smoothing == pytest.approx(0.5)
    settings.smoothing = 2.0
    assert settings.smoothing == 1.0  # clamped to (0, 1]
    settings.paint_order_window = 0.0
    assert settings.paint_order_window > 0.0


@pytest.mark.parametrize("method", ("MIXED_ORDER", "DEPTH_ONLY"))
def test_one_coloured_wall_renders_alike_with_every_method(scene, tmp_path, method):
    # One colour everywhere: the order cannot change the colour, only the early-outs differ.
    add_camera(scene)
    add_wall_of_strokes(scene)
    scene.impasto.method = 'DEPTH_OFFSET'
    depth_offset = render_to(scene, str(tmp_path / "depth_offset.exr"))
    scene.impasto.method = method
    pixels = render_to(scene, str(tmp_path / f"{method}.exr"))
    assert np.all(np.isfinite(pixels))
    np.testing.assert_allclose(pixels, depth_offset, atol=2.0 / 1024)
    center = pixels[60, 80]
    assert center[3] > 0.95
    np.testing.assert_allclose(center[:3] / center[3], STROKE_COLOR, atol=1e-3)


def test_paint_order_window_reaches_the_renderer(scene, tmp_path):
    # A red wall in front, painted first; a blue wall 1 unit behind it, painted later.
    add_camera(scene)
    add_wall_of_strokes(scene, color=(1.0, 0.0, 0.0), y=-0.5)
    add_wall_of_strokes(scene, color=(0.0, 0.0, 1.0), y=0.5)
    scene.impasto.method = 'MIXED_ORDER'
    scene.impasto.paint_order_window = 0.05  # far below the walls' separation: depth order
    near = render_to(scene, str(tmp_path / "small_window.exr"))[60, 80]
    scene.impasto.paint_order_window = 50.0  # both walls in one window: paint order
    far = render_to(scene, str(tmp_path / "large_window.exr"))[60, 80]
    assert near[0] > 0.9 and near[2] < 0.1   # the front (red) wall
    assert far[2] > 0.9 and far[0] < 0.1     # the later (blue) wall


def test_window_growth_reaches_the_renderer(scene, tmp_path):
    # The walls of the test above, 1 unit apart at 4.5 and 5.5 units from the camera: a window
    # that grows by 0.6 per unit of depth (2.75 wide at 4.5) holds both over the whole of a
    # narrow box filter, so paint order shows the later one.
    add_camera(scene)
    add_wall_of_strokes(scene, color=(1.0, 0.0, 0.0), y=-0.5)
    add_wall_of_strokes(scene, color=(0.0, 0.0, 1.0), y=0.5)
    scene.impasto.method = 'MIXED_ORDER'
    scene.impasto.paint_order_window = 0.05
    scene.impasto.paint_order_window_growth = 0.6
    scene.impasto.smoothing = 0.1
    pixel = render_to(scene, str(tmp_path / "growing.exr"))[60, 80]
    assert pixel[2] > 0.9 and pixel[0] < 0.1
