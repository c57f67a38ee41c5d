"""Render cameras and frame geometry from Blender's render settings."""
import numpy as np

from .. import core_module


def render_resolution(render):
    """Full-frame size in pixels after the resolution percentage (BKE_render_resolution)."""
    return (render.resolution_x * render.resolution_percentage // 100,
            render.resolution_y * render.resolution_percentage // 100)


def render_window(render):
    """The rendered window (x0, y0, width, height) in full-frame pixels: the border when
    render.use_border is on (Blender truncates border x frame size to whole pixels)."""
    width, height = render_resolution(render)
    if not render.use_border:
        return 0, 0, width, height
    x0 = int(np.float32(render.border_min_x) * np.float32(width))
    x1 = int(np.float32(render.border_max_x) * np.float32(width))
    y0 = int(np.float32(render.border_min_y) * np.float32(height))
    y1 = int(np.float32(render.border_max_y) * np.float32(height))
    return x0, y0, max(x1 - x0, 0), max(y1 - y0, 0)


def blender_camera_params(camera_object, render):
    """Keyword arguments of `_impasto.Camera.from_blender` for a camera object (evaluated for
    the frame) and render settings. Raises ValueError for objects that are not perspective or
    orthographic cameras."""
    if camera_object is None:
        raise ValueError("the scene has no camera")
    if camera_object.type != 'CAMERA':
        raise ValueError(f"the scene camera '{camera_object.name}' is a {camera_object.type.lower()}"
                         " object, not a camera")
    data = camera_object.data
    if data.type not in {'PERSP', 'ORTHO'}:
        raise ValueError(f"camera '{camera_object.name}' is {data.type.lower()}; impasto renders "
                         "perspective and orthographic cameras only")
    width, height = render_resolution(render)
    return dict(
        world_from_camera=np.array(camera_object.matrix_world.normalized(), dtype=np.float64),
        perspective=data.type == 'PERSP', lens_mm=data.lens, ortho_scale=data.ortho_scale,
        sensor_width_mm=data.sensor_width, sensor_height_mm=data.sensor_height,
        sensor_fit=data.sensor_fit, shift_x=data.shift_x, shift_y=data.shift_y,
        clip_start=data.clip_start, clip_end=data.clip_end, resolution_x=width,
        resolution_y=height, pixel_aspect_x=render.pixel_aspect_x,
        pixel_aspect_y=render.pixel_aspect_y)


def camera_from_object(camera_object, render):
    """`_impasto.Camera` for a camera object (evaluated for the frame) and render settings
    (blender_camera_params). Raises ValueError for objects that are not perspective or
    orthographic cameras."""
    params = blender_camera_params(camera_object, render)
    return core_module.require().Camera.from_blender(**params)


def camera_from_view(region, region_view):
    """`_impasto.Camera` of a 3D viewport region (RegionView3D matrices, region size)."""
    impasto = core_module.require()
    return impasto.Camera.from_matrices(np.array(region_view.view_matrix, dtype=np.float64),
                                        np.array(region_view.window_matrix, dtype=np.float64),
                                        region.width, region.height)
