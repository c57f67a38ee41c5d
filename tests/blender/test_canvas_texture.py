"""Canvas texture (thesis §2.1.5) through the IMPASTO engine: a paper texture fixed to each
stroke's paint-time screen space modulates splat alpha; a missing image is a clear error."""
import bpy
import numpy as np
import pytest

from impasto import api
from helpers import add_camera, render_to

STRIPE_PX = 8  # stripe width in reference (paint-time) pixels


def striped_image(name="stripes"):
    """A 16 x 16 image: left half alpha 1, right half alpha 0 (vertical stripes)."""
    image = bpy.data.images.new(name, 16, 16, alpha=True)
    pixels = np.ones((16, 16, 4), np.float32)
    pixels[:, 8:, 3] = 0.0
    image.pixels.foreach_set(pixels.ravel())
    image.pack()
    return image


def add_wall(scene):
    layer = api.new_stroke_layer(collection=scene.collection)
    points = [np.array([(x, 0.0, z) for x in np.linspace(-1.0, 1.0, 6)])
              for z in np.linspace(-0.8, 0.8, 20)]
    api.add_strokes(layer, points, radius=0.15, color=(0.2, 0.4, 0.9))
    return layer


def enable_canvas(scene, image):
    settings = scene.impasto
    settings.use_canvas_texture = True
    settings.canvas_texture = image
    settings.canvas_tile_px = 2 * STRIPE_PX


def test_canvas_texture_cuts_stripes_into_the_strokes(scene, tmp_path):
    add_camera(scene)
    add_wall(scene)
    plain = render_to(scene, str(tmp_path / "plain.exr"))
    enable_canvas(scene, striped_image())
    textured = render_to(scene, str(tmp_path / "textured.exr"))
    inside = plain[:, :, 3] > 0.99  # pixels the wall covers opaquely without the texture
    assert inside.sum() > 2000
    alpha = textured[:, :, 3][inside]
    # Half of every 16-pixel period is cut away; the rest keeps its full coverage.
    assert 0.3 < np.mean(alpha < 0.05) < 0.7
    assert np.mean(alpha > 0.9) > 0.25
    # Painted in this view, the texture lies in screen space: columns alternate every
    # STRIPE_PX pixels along x, and rows of one column agree.
    rows, columns = np.nonzero(inside)
    row = int(np.median(rows))
    line = textured[row, :, 3][inside[row]]
    changes = np.count_nonzero(np.diff(line > 0.5))
    assert changes >= 4


def test_missing_canvas_image_is_a_clear_error(scene, tmp_path):
    add_camera(scene)
    add_wall(scene)
    image = bpy.data.images.new("Paper", 4, 4)
    image.source = 'FILE'
    image.filepath = str(tmp_path / "missing_paper.png")
    enable_canvas(scene, image)
    scene.render.filepath = str(tmp_path / "error.exr")
    with pytest.raises(RuntimeError) as error:
        bpy.ops.render.render(write_still=True)
    message = str(error.value)
    assert "canvas texture image 'Paper'" in message and "missing_paper.png" in message
