"""The IMPASTO engine: output size and window, background, cameras, passes."""
import bpy
import numpy as np
import pytest

from impasto import api, compat
from helpers import add_camera, read_image, render_to, write_depth_with_compositor

STROKE_COLOR = (0.9, 0.2, 0.1)


def add_wall_of_strokes(scene, rows=24, color=STROKE_COLOR, y=0.0):
    """Horizontal strokes covering x, z in [-1, 1] on the plane y = `y`."""
    layer = api.new_stroke_layer(collection=scene.collection)
    points = [np.array([(x, y, z) for x in np.linspace(-1.0, 1.0, 6)])
              for z in np.linspace(-1.0, 1.0, rows)]
    api.add_strokes(layer, points, radius=0.12, color=color)
    return layer


def test_strokes_render_where_they_are(scene, tmp_path):
    add_camera(scene)
    add_wall_of_strokes(scene)
    pixels = render_to(scene, str(tmp_path / "wall.exr"))
    assert pixels.shape == (120, 160, 4)
    center = pixels[60, 80]
    assert center[3] > 0.95
    np.testing.assert_allclose(center[:3] / center[3], STROKE_COLOR, atol=1e-3)
    assert pixels[2, 2, 3] == 0.0  # the corner is empty and transparent


def test_resolution_percentage_scales_the_output(scene, tmp_path):
    add_camera(scene)
    add_wall_of_strokes(scene)
    scene.render.resolution_percentage = 50
    pixels = render_to(scene, str(tmp_path / "half.exr"))
    assert pixels.shape == (60, 80, 4)
    assert pixels[30, 40, 3] > 0.95


@pytest.mark.parametrize("crop", (False, True))
def test_border_renders_only_its_window(scene, tmp_path, crop):
    add_camera(scene)
    add_wall_of_strokes(scene, rows=30)
    full = render_to(scene, str(tmp_path / "full.exr"))
    render = scene.render
    render.use_border = True
    render.use_crop_to_border = crop
    render.border_min_x, render.border_max_x = 0.25, 0.75
    render.border_min_y, render.border_max_y = 0.1, 0.6
    x0, x1, y0, y1 = 40, 120, 12, 72  # border x frame size, truncated
    pixels = render_to(scene, str(tmp_path / f"border_{crop}.exr"))
    if crop:
        assert pixels.shape == (y1 - y0, x1 - x0, 4)
        window = pixels
    else:
        assert pixels.shape == full.shape
        outside = np.ones(full.shape[:2], bool)
        outside[y0:y1, x0:x1] = False
        assert np.all(pixels[outside] == 0.0)
        window = pixels[y0:y1, x0:x1]
    np.testing.assert_allclose(window, full[y0:y1, x0:x1], atol=1e-5)


def test_film_transparent_or_world_colour(scene, tmp_path):
    add_camera(scene)
    add_wall_of_strokes(scene)
    world = compat.new_plain_world("World", (0.1, 0.3, 0.5))
    scene.world = world
    transparent = render_to(scene, str(tmp_path / "transparent.exr"))
    assert np.all(transparent[0, 0] == 0.0)

    scene.render.film_transparent = False
    opaque = render_to(scene, str(tmp_path / "opaque.exr"))
    np.testing.assert_allclose(opaque[0, 0], (0.1, 0.3, 0.5, 1.0), atol=1e-6)
    assert np.all(opaque[:, :, 3] > 0.999)
    # Premultiplied over: the painting composited over the world colour.
    expected = transparent + (1.0 - transparent[:, :, 3:4]) * np.array((0.1, 0.3, 0.5, 1.0))
    np.testing.assert_allclose(opaque, expected, atol=1e-4)


def test_orthographic_camera_renders(scene, tmp_path):
    add_camera(scene, orthographic=True)
    add_wall_of_strokes(scene, rows=4)
    # A stroke at the top edge z = 1 of an ortho_scale 4 frame (4 x 3 units) lands at
    # y = (1 + 1.5) / 3 * 120 = 100 px; the frame centre row z = 0 has none with 4 rows.
    pixels = render_to(scene, str(tmp_path / "ortho.exr"))
    assert pixels[100, 80, 3] > 0.99
    assert pixels[60, 80, 3] < 0.01
    # Same picture whatever the distance: orthographic.
    scene.camera.location.y = -9.0
    farther = render_to(scene, str(tmp_path / "ortho_far.exr"))
    np.testing.assert_allclose(farther, pixels, atol=1e-4)


def test_depth_pass_holds_painted_depth(scene, tmp_path):
    add_camera(scene)
    add_wall_of_strokes(scene, y=0.5)
    depth_path = write_depth_with_compositor(scene, str(tmp_path))
    combined = render_to(scene, str(tmp_path / "combined.exr"))
    depth = read_image(depth_path)[:, :, 0]
    painted = combined[:, :, 3] > 0.5
    assert painted.any() and (~painted).any()
    # The wall is 5.5 units in front of the camera, minus the tiny per-stroke depth offsets.
    np.testing.assert_allclose(depth[painted], 5.5, atol=1e-3)
    assert np.all(depth[combined[:, :, 3] == 0.0] == np.float32(1e10))


def test_depth_pass_is_registered_for_the_compositor(scene):
    scene.view_layers[0].use_pass_z = True
    tree = compat.compositor_node_tree(scene)
    render_layers = next(node for node in tree.nodes if node.type == 'R_LAYERS')
    assert render_layers.outputs["Depth"].enabled


def test_proxies_are_not_rendered(scene, tmp_path):
    add_camera(scene)
    bpy.ops.mesh.primitive_cube_add(size=1.0)
    pixels = render_to(scene, str(tmp_path / "proxy_only.exr"))
    assert np.all(pixels == 0.0)

