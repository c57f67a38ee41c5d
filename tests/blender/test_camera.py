"""The add-on's render camera projects exactly as Blender does (world_to_camera_view)."""
import itertools
import zlib

import bpy
import numpy as np
import pytest
from bpy_extras.object_utils import world_to_camera_view
from mathutils import Euler, Vector

from impasto.render import camera as camera_export
from impasto.render.camera import render_resolution

# mathutils computes in float32: on 640 x 480-sized frames its rounding reaches ~1.5e-4 px, so
# the exact 1e-4 px bound is checked against the same algorithm in float64 (from Blender's own
# camera frame), and mathutils' result within its float32 rounding.
MATHUTILS_FLOAT32_TOLERANCE_PX = 5e-4
CASES = list(itertools.product(
    ('PERSP', 'ORTHO'), ('AUTO', 'HORIZONTAL', 'VERTICAL'),
    ((640, 480), (480, 640)),             # landscape, portrait
    (100, 50),                            # resolution percentage
    ((0.0, 0.0, 1.0, 1.0), (0.12, -0.07, 1.0, 1.5), (-0.2, 0.1, 2.0, 1.0)),  # shift, aspect
))


@pytest.mark.parametrize("camera_type, sensor_fit, resolution, percentage, shift_aspect", CASES)
def test_projection_matches_world_to_camera_view(scene, camera_type, sensor_fit, resolution,
                                                 percentage, shift_aspect):
    # A seed from the case itself (Python's str hash changes from run to run).
    rng = np.random.default_rng(zlib.crc32(repr((camera_type, sensor_fit, resolution, percentage,
                                                 shift_aspect)).encode()))
    shift_x, shift_y, aspect_x, aspect_y = shift_aspect
    render = scene.render
    render.resolution_x, render.resolution_y = resolution
    render.resolution_percentage = percentage
    render.pixel_aspect_x, render.pixel_aspect_y = aspect_x, aspect_y

    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(camera)
    scene.camera = camera
    # Small coordinates keep mathutils' float32 rounding small.
    camera.location = (0.3, -0.2, 0.1)
    camera.rotation_euler = Euler((1.45, 0.1, 0.2))
    data = camera.data
    data.type = camera_type
    data.lens = 42.0
    data.ortho_scale = 5.5
    data.sensor_width, data.sensor_height = 33.0, 21.0
    data.sensor_fit = sensor_fit
    data.shift_x, data.shift_y = shift_x, shift_y
    data.clip_start, data.clip_end = 0.05, 200.0
    bpy.context.view_layer.update()

    # Random points in front of the camera, 1.5 to 5 units away, most of them in the frame.
    forward = camera.matrix_world.to_3x3() @ Vector((0, 0, -1))
    points = np.array(camera.matrix_world.translation) + \
        np.outer(rng.uniform(1.5, 5.0, 200), np.array(forward)) + rng.normal(0.0, 0.4, (200, 3))

    core_camera = camera_export.camera_from_object(camera, render)
    width, height = render_resolution(render)
    assert (core_camera.width, core_camera.height) == (width, height)
    projected = np.asarray(core_camera.project(points))

    # world_to_camera_view itself (mathutils, float32) ...
    expected = np.array([tuple(world_to_camera_view(scene, camera, Vector(point)))
                         for point in points])
    np.testing.assert_allclose(projected[:, :2], expected[:, :2] * (width, height), rtol=0,
                               atol=MATHUTILS_FLOAT32_TOLERANCE_PX)
    np.testing.assert_allclose(projected[:, 2], expected[:, 2], rtol=1e-5, atol=1e-5)
    # ... and its algorithm in float64, from the same Blender camera frame (view_frame).
    expected64 = world_to_camera_view_float64(scene, camera, points)
    np.testing.assert_allclose(projected[:, :2], expected64[:, :2] * (width, height), rtol=0,
                               atol=1e-4)
    np.testing.assert_allclose(projected[:, 2], expected64[:, 2], rtol=1e-9, atol=1e-9)


def world_to_camera_view_float64(scene, camera, points):
    """bpy_extras.object_utils.world_to_camera_view computed in float64 for many points."""
    camera_from_world = np.linalg.inv(np.array(camera.matrix_world.normalized(), np.float64))
    local = points @ camera_from_world[:3, :3].T + camera_from_world[:3, 3]
    depth = -local[:, 2]
    frame = np.array([tuple(corner) for corner in camera.data.view_frame(scene=scene)], np.float64)
    if camera.data.type != 'ORTHO':
        frame = frame[None, :, :] / -frame[None, :, 2:3] * depth[:, None, None]
    else:
        frame = np.broadcast_to(frame, (len(points),) + frame.shape)
    min_x, max_x = frame[:, 2, 0], frame[:, 1, 0]
    min_y, max_y = frame[:, 1, 1], frame[:, 0, 1]
    x = (local[:, 0] - min_x) / (max_x - min_x)
    y = (local[:, 1] - min_y) / (max_y - min_y)
    return np.stack((x, y, depth), axis=1)


def test_panoramic_camera_is_a_clear_error(scene):
    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(camera)
    camera.data.type = 'PANO'
    with pytest.raises(ValueError, match="perspective and orthographic"):
        camera_export.camera_from_object(camera, scene.render)
