"""The IMPASTO engine renders motion objects in the same frame as the strokes, merged per pixel
front to back by depth (thesis §5.3.6); bad motion objects are reported and left out."""
import bpy
import numpy as np
import pytest

from impasto import api, compat
from impasto.motion import export as motion_export
from impasto.motion import weights
from helpers import add_camera, read_image, render_to, write_depth_with_compositor
from motion_helpers import add_effect, add_square, animate_location, column_of, plain_world

SQUARE_COLOR = (0.2, 0.6, 0.9)
STROKE_COLOR = (0.9, 0.2, 0.1)


def moving_square(scene, y=0.0, name="Square"):
    """A unit square sliding from x = -1 (frame 1) to x = 1 (frame 21); the frame is 11."""
    square = add_square(scene, name=name, y=y, color=SQUARE_COLOR)
    animate_location(square, {1: (-1.0, 0.0, 0.0), 21: (1.0, 0.0, 0.0)})
    scene.frame_set(11)
    return square


def px_per_unit(depth):
    """Pixels per world unit at `depth` from the default test camera (50 mm on 36 mm, 160 px)."""
    return 80.0 / (0.36 * depth)


def wall_of_strokes(scene, y, color=STROKE_COLOR, opacity=1.0, half_width=0.4):
    """Horizontal strokes over x in [-half_width, half_width], z in [-1, 1] on the plane y."""
    layer = api.new_stroke_layer(collection=scene.collection)
    points = [np.array([(x, y, z) for x in np.linspace(-half_width, half_width, 5)])
              for z in np.linspace(-1.0, 1.0, 24)]
    api.add_strokes(layer, points, radius=0.12, color=color)
    layer.impasto.opacity = opacity
    return layer


def test_instant_render_shows_the_object_at_the_current_frame(scene, tmp_path):
    add_camera(scene)
    plain_world(scene)
    square = moving_square(scene)
    add_effect(square, 'INSTANT_RENDER')
    scene.frame_set(16)  # the square is centred at x = 0.5
    pixels = render_to(scene, str(tmp_path / "instant.exr"))
    assert scene.frame_current == 16
    inside, outside = column_of(0.5), column_of(-0.5)
    assert pixels[60, inside, 3] == pytest.approx(1.0)
    np.testing.assert_allclose(pixels[60, inside, :3], SQUARE_COLOR, atol=1e-4)
    assert pixels[60, outside, 3] == 0.0


def test_box_blur_coverage_is_the_fraction_of_time_covered(scene, tmp_path):
    add_camera(scene)
    plain_world(scene)
    square = moving_square(scene)
    add_effect(square, 'MOTION_BLUR', frame_begin=-10.0, frame_end=10.0)
    square.impasto_motion.sample_count = 3  # linear motion: exact with any sample count
    scene.impasto_motion.trace_time_step = 0.05
    pixels = render_to(scene, str(tmp_path / "blur.exr"))
    # Over frames 1..21 the square covers x in [-1.5, 1.5]; a point x is covered while the
    # centre is within 0.5 of it: for 1 unit of the 2-unit travel, clipped at the ends.
    for x in (-1.2, -0.8, 0.0, 0.7):
        column = column_of(x)
        centre = (column + 0.5 - 80) / (160 / 3.6)
        covered = (min(centre + 0.5, 1.0) - max(centre - 0.5, -1.0)) / 2.0
        assert pixels[60, column, 3] == pytest.approx(covered, abs=0.02)
        np.testing.assert_allclose(pixels[60, column, :3] / pixels[60, column, 3], SQUARE_COLOR,
                                   atol=1e-3)


def test_weight_curve_shapes_the_blur(scene, tmp_path):
    add_camera(scene)
    plain_world(scene)
    square = moving_square(scene)
    blur = add_effect(square, 'MOTION_BLUR', frame_begin=-10.0, frame_end=10.0)
    # w = 0 in the first half of the range: the square's early positions leave nothing.
    weights.set_weight_curve(square, blur, [(0.0, 0.0), (0.499, 0.0), (0.501, 1.0), (1.0, 1.0)])
    pixels = render_to(scene, str(tmp_path / "half.exr"))
    assert pixels[60, column_of(-1.2), 3] == 0.0
    assert pixels[60, column_of(1.2), 3] > 0.1


@pytest.mark.parametrize("method", ("MIXED_ORDER", "DEPTH_OFFSET"))
def test_strokes_and_motion_occlude_each_other_by_depth(scene, tmp_path, method):
    add_camera(scene)
    plain_world(scene)
    scene.impasto.method = method
    behind = moving_square(scene, y=1.0, name="Behind")
    front = add_square(scene, name="Front", y=-1.0, color=(0.1, 0.9, 0.1), size=0.4)
    front.location = (0.0, 0.0, 0.6)
    for obj in (behind, front):
        add_effect(obj, 'INSTANT_RENDER')
    wall_of_strokes(scene, y=0.0, half_width=0.1)
    pixels = render_to(scene, str(tmp_path / f"occlusion_{method}.exr"))
    # Centre: strokes (y = 0) in front of the square behind (y = 1): stroke colour.
    np.testing.assert_allclose(pixels[60, 80, :3], STROKE_COLOR, atol=0.02)
    # Upper part: the small square in front (y = -1) hides the strokes.
    row = 60 + int(0.6 * px_per_unit(4.0))  # z = 0.6 at depth 4
    np.testing.assert_allclose(pixels[row, 80, :3], (0.1, 0.9, 0.1), atol=1e-3)
    # Beside the strokes, the square behind shows.
    column = 80 + int(0.42 * px_per_unit(6.0))
    np.testing.assert_allclose(pixels[60, column, :3], SQUARE_COLOR, atol=0.02)


def test_translucent_layer_merges_as_one_layer_at_its_depth(scene, tmp_path):
    add_camera(scene)
    plain_world(scene)
    square = moving_square(scene, y=1.0)
    add_effect(square, 'INSTANT_RENDER')
    wall_of_strokes(scene, y=0.0, opacity=0.5)
    pixels = render_to(scene, str(tmp_path / "translucent.exr"))
    expected = 0.5 * np.array(STROKE_COLOR) + 0.5 * np.array(SQUARE_COLOR)
    np.testing.assert_allclose(pixels[60, 80, :3], expected, atol=0.03)
    assert pixels[60, 80, 3] == pytest.approx(1.0, abs=1e-4)


def test_depth_pass_holds_the_nearest_motion_fragment(scene, tmp_path):
    add_camera(scene)
    square = moving_square(scene, y=0.5)
    add_effect(square, 'INSTANT_RENDER')
    depth_path = write_depth_with_compositor(scene, str(tmp_path))
    combined = render_to(scene, str(tmp_path / "combined.exr"))
    depth = read_image(depth_path)[:, :, 0]
    assert depth[60, 80] == pytest.approx(5.5, abs=1e-4)
    assert combined[60, 80, 3] == pytest.approx(1.0)
    assert depth[5, 5] == np.float32(1e10)


def test_sub_pixel_rays_anti_alias_edges(scene, tmp_path):
    add_camera(scene)
    plain_world(scene)
    square = moving_square(scene)
    add_effect(square, 'INSTANT_RENDER')
    square.rotation_euler = (0.0, 0.3, 0.0)  # slanted edges
    one = render_to(scene, str(tmp_path / "one.exr"))[..., 3]
    scene.impasto_motion.rays_per_pixel = '9'
    nine = render_to(scene, str(tmp_path / "nine.exr"))[..., 3]
    assert set(np.unique(one)) <= {0.0, 1.0}
    partial = (nine > 0.01) & (nine < 0.99)
    assert partial.sum() > 20
    # Away from the edges both agree.
    assert np.all(np.abs(nine - one)[~partial] < 1e-6)
    assert abs(nine.sum() - one.sum()) < 0.05 * one.sum()


def test_bad_motion_objects_are_reported_and_the_render_goes_on(scene, tmp_path):
    add_camera(scene)
    plain_world(scene)
    good = moving_square(scene, name="Good")
    add_effect(good, 'INSTANT_RENDER')
    growing = add_square(scene, name="Growing", y=-0.5)
    growing.location = (0.0, 0.0, 0.8)
    array = growing.modifiers.new("Array", 'ARRAY')
    array.count = 1
    array.keyframe_insert("count", frame=1)
    array.count = 4
    array.keyframe_insert("count", frame=20)
    add_effect(growing, 'MOTION_BLUR', frame_begin=-5.0, frame_end=0.0)
    flat = add_square(scene, name="Flat", y=-0.5)
    flat.location = (-1.2, 0.0, 0.0)
    add_effect(flat, 'MOTION_BLUR', frame_begin=0.0, frame_end=0.0)
    pixels = render_to(scene, str(tmp_path / "bad.exr"))
    problems = " | ".join(motion_export.last_render_problems)
    assert "'Growing': its topology changes at frame" in problems
    assert "'Flat': effect 1 (motion blur) has a zero-length time range" in problems
    assert pixels[60, 80, 3] == pytest.approx(1.0)   # the good square
    assert pixels[110, 80, 3] == 0.0                   # no growing square
    assert pixels[60, column_of(-1.2), 3] == 0.0       # no flat square


def test_proxies_without_effects_stay_unrendered(scene, tmp_path):
    add_camera(scene)
    moving_square(scene)
    pixels = render_to(scene, str(tmp_path / "proxy.exr"))
    assert np.all(pixels == 0.0)


def test_border_render_of_motion_equals_the_crop_of_the_full_frame(scene, tmp_path):
    add_camera(scene)
    plain_world(scene)
    square = moving_square(scene)
    add_effect(square, 'MOTION_BLUR', frame_begin=-6.0, frame_end=0.0)
    add_effect(square, 'INSTANT_RENDER')
    wall_of_strokes(scene, y=0.5, half_width=0.2)
    full = render_to(scene, str(tmp_path / "full.exr"))
    render = scene.render
    render.use_border = True
    render.use_crop_to_border = True
    render.border_min_x, render.border_max_x = 0.25, 0.75
    render.border_min_y, render.border_max_y = 0.1, 0.6
    border = render_to(scene, str(tmp_path / "border.exr"))
    assert border.shape == (60, 80, 4)
    np.testing.assert_allclose(border, full[12:72, 40:120], atol=1e-5)


def test_skipping_hidden_back_faces_changes_no_pixel_of_a_spinning_cube(scene, tmp_path):
    add_camera(scene)
    plain_world(scene, ambient=0.3)
    bpy.ops.mesh.primitive_cube_add(size=0.8)
    cube = bpy.context.active_object
    material = bpy.data.materials.new("Cube")
    compat.material_node_tree(material)
    cube.data.materials.append(material)
    for frame, angle in {1: 0.0, 21: 3.0}.items():
        cube.rotation_euler = (0.4, angle, 0.2)
        cube.keyframe_insert("rotation_euler", frame=frame)
    scene.frame_set(11)
    add_effect(cube, 'MOTION_BLUR', frame_begin=-10.0, frame_end=10.0)
    add_effect(cube, 'INSTANT_RENDER')
    assert scene.impasto_motion.skip_hidden_back_faces  # on by default
    skipping = render_to(scene, str(tmp_path / "skipping.exr"))
    scene.impasto_motion.skip_hidden_back_faces = False
    tracing_all = render_to(scene, str(tmp_path / "all.exr"))
    assert np.count_nonzero(tracing_all[..., 3] > 0.0) > 1000
    np.testing.assert_array_equal(skipping, tracing_all)
