"""Brush splats of the visible stroke layers drawn over the 3D viewport.

A POST_PIXEL draw handler stamps the strokes for each region's view (`_impasto.stamp` with
`Camera.from_matrices`) and draws the splats as textured quads, back to front with
premultiplied-alpha blending, the brushes in one texture array. Stamped batches are cached per
region, keyed on the view and projection matrices, the region size and a data version that a
depsgraph_update_post / frame_change_post handler increments (it also tags 3D views for redraw).
"""
import os

import blf
import bpy
import gpu
import numpy as np
from gpu_extras.batch import batch_for_shader

from .. import core_module
from ..render import camera as camera_export
from ..strokes import brushes as brush_export, export as stroke_export

BRUSH_TEXTURE_SIZE = 128
_SHADER_FILES = ("splat_vertex.glsl", "splat_fragment.glsl")
_package_dir = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# The build puts the shaders in the add-on folder; a source checkout has them at the top.
_SHADER_DIRS = (os.path.join(_package_dir, "shaders"),
                os.path.join(os.path.dirname(os.path.dirname(_package_dir)), "shaders"))


class _ViewportState:
    def __init__(self):
        self.handle = None
        self.shader = None
        self.data_version = 0
        # region pointer -> (key, batch or None, texture or None, error message or None)
        self.region_cache = {}
        self.error = None       # last drawing error, shown in the viewport


_state = _ViewportState()


def read_shader_sources():
    """(vertex source, fragment source) of the splat shader; RuntimeError if not found."""
    for directory in _SHADER_DIRS:
        paths = [os.path.join(directory, name) for name in _SHADER_FILES]
        if all(os.path.isfile(path) for path in paths):
            sources = []
            for path in paths:
                with open(path, encoding="utf-8") as file:
                    sources.append(file.read())
            return tuple(sources)
    raise RuntimeError(f"impasto's viewport shaders {', '.join(_SHADER_FILES)} are missing from "
                       f"{' and '.join(_SHADER_DIRS)}")


def create_splat_shader():
    """The splat shader, its interface declared here and its GLSL read from shaders/ (the
    create-info form is the one that every GPU back-end accepts: OpenGL, Vulkan, Metal)."""
    vertex_source, fragment_source = read_shader_sources()
    interface = gpu.types.GPUStageInterfaceInfo("impasto_splat_interface")
    interface.smooth('VEC2', "brush_uv")
    interface.smooth('VEC4', "splat_color_alpha")
    interface.flat('FLOAT', "splat_brush_layer")
    info = gpu.types.GPUShaderCreateInfo()
    info.push_constant('VEC2', "viewport_size")
    info.sampler(0, 'FLOAT_2D_ARRAY', "brushes")
    info.vertex_in(0, 'VEC2', "position")
    info.vertex_in(1, 'VEC2', "uv")
    info.vertex_in(2, 'VEC4', "color_alpha")
    info.vertex_in(3, 'FLOAT', "brush_layer")
    info.vertex_out(interface)
    info.fragment_out(0, 'VEC4', "fragment_color")
    info.vertex_source(vertex_source)
    info.fragment_source(fragment_source)
    return gpu.shader.create_from_info(info)


def resample_alpha(alpha, size):
    """Bilinear resampling of an (H, W) alpha image to (size, size), texel centres aligned."""
    height, width = alpha.shape
    y = np.clip((np.arange(size) + 0.5) * height / size - 0.5, 0, height - 1)
    x = np.clip((np.arange(size) + 0.5) * width / size - 0.5, 0, width - 1)
    y0, x0 = np.floor(y).astype(int), np.floor(x).astype(int)
    y1, x1 = np.minimum(y0 + 1, height - 1), np.minimum(x0 + 1, width - 1)
    fy, fx = (y - y0)[:, None], (x - x0)[None, :]
    top = alpha[y0][:, x0] * (1 - fx) + alpha[y0][:, x1] * fx
    bottom = alpha[y1][:, x0] * (1 - fx) + alpha[y1][:, x1] * fx
    return (top * (1 - fy) + bottom * fy).astype(np.float32)


def splat_quads(splats):
    """Vertex arrays of the splat quads from `_impasto.stamp` output, back to front:
    (position (4K,2), uv (4K,2), color_alpha (4K,4), brush_layer (4K,), indices (2K,3))."""
    order = np.arange(len(splats["radius"]))[::-1]  # stamp returns front to back
    center = np.asarray(splats["center"], np.float32)[order]
    radius = np.asarray(splats["radius"], np.float32)[order]
    rotation = np.asarray(splats["rotation"], np.float32)[order]
    corners = np.array([(-1, -1), (1, -1), (1, 1), (-1, 1)], np.float32)
    cos, sin = np.cos(rotation)[:, None], np.sin(rotation)[:, None]
    offset_x = (corners[None, :, 0] * cos - corners[None, :, 1] * sin) * radius[:, None]
    offset_y = (corners[None, :, 0] * sin + corners[None, :, 1] * cos) * radius[:, None]
    position = np.stack((center[:, None, 0] + offset_x, center[:, None, 1] + offset_y), axis=2)
    count = len(radius)
    uv = np.broadcast_to((corners + 1) * 0.5, (count, 4, 2))
    color_alpha = np.concatenate((np.asarray(splats["color"], np.float32)[order],
                                  np.asarray(splats["alpha"], np.float32)[order, None]), axis=1)
    brush_layer = np.asarray(splats["brush"], np.float32)[order]
    base = (np.arange(count, dtype=np.int32) * 4)[:, None]
    indices = np.concatenate((base + [0, 1, 2], base + [0, 2, 3])).reshape(2, count, 3) \
        .transpose(1, 0, 2).reshape(-1, 3)
    return (position.reshape(-1, 2), np.ascontiguousarray(uv.reshape(-1, 2)),
            np.repeat(color_alpha, 4, axis=0), np.repeat(brush_layer, 4),
            np.ascontiguousarray(indices, np.int32))


def _brush_texture(brush_alphas):
    layers = np.stack([resample_alpha(alpha, BRUSH_TEXTURE_SIZE) for alpha in brush_alphas])
    data = gpu.types.Buffer('FLOAT', layers.size, layers.ravel().tolist())
    return gpu.types.GPUTexture((BRUSH_TEXTURE_SIZE, BRUSH_TEXTURE_SIZE), layers=len(layers),
                                format='R32F', data=data)


def _build_batch(context, region, region_view):
    """(batch, texture) of the splats for this view, or (None, None) when nothing is painted."""
    impasto = core_module.require()
    gathered = stroke_export.gather_strokes(context.evaluated_depsgraph_get(),
                                            with_brush_alphas=True)
    if gathered.stroke_count == 0:
        return None, None
    camera = camera_export.camera_from_view(region, region_view)
    splats = impasto.stamp(camera, gathered.strokes, gathered.brushes,
                           depth_offset_per_stroke=context.scene.impasto.depth_offset_per_stroke)
    if len(splats["radius"]) == 0:
        return None, None
    # Layer opacity is composited exactly in final renders (Eq. 4.2); the preview shows it
    # as flow.
    splats["alpha"] = splats["alpha"] * np.asarray(gathered.strokes.opacity)[splats["stroke"]]
    position, uv, color_alpha, brush_layer, indices = splat_quads(splats)
    batch = batch_for_shader(_state.shader, 'TRIS',
                             {"position": position, "uv": uv, "color_alpha": color_alpha,
                              "brush_layer": brush_layer}, indices=indices)
    return batch, _brush_texture(gathered.brush_alphas)


def _draw_error(region, message):
    blf.size(0, 12)
    blf.color(0, 1.0, 0.3, 0.3, 1.0)
    blf.position(0, 12, region.height - 60, 0)
    blf.draw(0, f"impasto: {message}")


def draw_strokes():
    """POST_PIXEL draw callback of the 3D view."""
    context = bpy.context
    region, region_view = context.region, context.region_data
    if region is None or region_view is None or not context.scene.impasto.show_in_viewport:
        return
    key = (tuple(map(tuple, region_view.view_matrix)), tuple(map(tuple, region_view.window_matrix)),
           region.width, region.height, _state.data_version)
    cached = _state.region_cache.get(region.as_pointer())
    if cached is None or cached[0] != key:
        try:
            batch, texture = _build_batch(context, region, region_view)
            error = None
        except (ValueError, RuntimeError) as exception:
            batch, texture, error = None, None, str(exception)
            if error != _state.error:
                print(f"impasto: viewport: {error}")
        _state.error = error
        cached = (key, batch, texture, error)
        _state.region_cache[region.as_pointer()] = cached
    _, batch, texture, error = cached
    if error is not None:
        _draw_error(region, error)
        return
    if batch is None:
        return
    shader = _state.shader
    shader.bind()
    shader.uniform_float("viewport_size", (region.width, region.height))
    shader.uniform_sampler("brushes", texture)
    gpu.state.blend_set('ALPHA_PREMULT')
    batch.draw(shader)
    gpu.state.blend_set('NONE')


def tag_view3d_redraw():
    window_manager = bpy.context.window_manager
    if window_manager is None:
        return
    for window in window_manager.windows:
        for area in window.screen.areas:
            if area.type == 'VIEW_3D':
                area.tag_redraw()


@bpy.app.handlers.persistent
def on_depsgraph_update(scene, depsgraph):
    changed = False
    for update in depsgraph.updates:
        if isinstance(update.id, bpy.types.Image):
            brush_export.forget_image(update.id.original)
        if isinstance(update.id, (bpy.types.Object, bpy.types.Mesh, bpy.types.Image,
                                  bpy.types.Scene, bpy.types.Collection)):
            changed = True
    if changed:
        _state.data_version += 1
        tag_view3d_redraw()


@bpy.app.handlers.persistent
def on_frame_change(scene, depsgraph=None):
    _state.data_version += 1
    tag_view3d_redraw()


@bpy.app.handlers.persistent
def on_load(*_):
    _state.region_cache.clear()
    _state.data_version += 1


def register():
    if bpy.app.background:
        return
    try:
        _state.shader = create_splat_shader()
    except Exception as error:  # shader creation raises a plain Exception on compile errors
        print(f"impasto: viewport drawing disabled: {error}")
        return
    _state.handle = bpy.types.SpaceView3D.draw_handler_add(draw_strokes, (), 'WINDOW',
                                                           'POST_PIXEL')
    bpy.app.handlers.depsgraph_update_post.append(on_depsgraph_update)
    bpy.app.handlers.frame_change_post.append(on_frame_change)
    bpy.app.handlers.load_post.append(on_load)


def unregister():
    if _state.handle is None:
        return
    bpy.types.SpaceView3D.draw_handler_remove(_state.handle, 'WINDOW')
    _state.handle = None
    for handlers, function in ((bpy.app.handlers.depsgraph_update_post, on_depsgraph_update),
                               (bpy.app.handlers.frame_change_post, on_frame_change),
                               (bpy.app.handlers.load_post, on_load)):
        if function in handlers:
            handlers.remove(function)
    _state.region_cache.clear()
    _state.shader = None
