"""Brushes of a stroke layer as alpha arrays and `_impasto.Brush` objects.

An image brush hands the image's alpha channel (its luminance when it has no alpha) to
`Brush.from_alpha`; rows are bottom-up as Blender stores them. Converted brushes are cached
per image and dropped when the image changes (see `forget_image`).
"""
import os

import bpy
import numpy as np

from .. import core_module

SOFT_ROUND_SIZE = 64
_LUMINANCE = np.array([0.2126, 0.7152, 0.0722], np.float32)

_alpha_cache = {}  # image key -> (H, W) float32 alpha
_brush_cache = {}  # image key -> _impasto.Brush


def soft_round_alpha(size=SOFT_ROUND_SIZE):
    """(size, size) float32 alpha of the core's built-in soft round brush."""
    return np.asarray(core_module.require().Brush.soft_round(size).alpha)


def _image_key(image):
    return (image.name_full, image.filepath_raw, image.source, image.packed_file is not None)


def forget_image(image):
    """Drops the cached conversions of `image` (after its pixels or file changed)."""
    for cache in (_alpha_cache, _brush_cache):
        for key in [key for key in cache if key[0] == image.name_full]:
            del cache[key]


def _describe(brush, layer_name):
    return f"brush '{brush.name}' of stroke layer '{layer_name}'"


def image_alpha(image, description="brush image"):
    """(H, W) float32 alpha of a Blender image; RuntimeError when it cannot be loaded."""
    key = _image_key(image)
    if key in _alpha_cache:
        return _alpha_cache[key]
    width, height = image.size
    if width == 0 or height == 0:
        if image.packed_file is None and image.source == 'FILE':
            path = bpy.path.abspath(image.filepath, library=image.library)
            reason = "its file is missing" if not os.path.exists(path) else "its file cannot be read"
            raise RuntimeError(f"{description} '{image.name}' cannot be loaded: {reason} "
                               f"('{os.path.normpath(path)}')")
        raise RuntimeError(f"{description} '{image.name}' has no pixels")
    pixels = np.empty(width * height * 4, np.float32)
    image.pixels.foreach_get(pixels)
    pixels = pixels.reshape(height, width, 4)
    has_alpha = image.depth in (32, 128) and image.alpha_mode != 'NONE'
    alpha = pixels[:, :, 3] if has_alpha else pixels[:, :, :3] @ _LUMINANCE
    alpha = np.ascontiguousarray(np.clip(alpha, 0.0, 1.0), np.float32)
    _alpha_cache[key] = alpha
    return alpha


def brush_alpha(brush, layer_name):
    """(H, W) float32 alpha texture of a layer's brush (IMPASTO_PG_brush)."""
    if brush.kind == 'SOFT_ROUND':
        return soft_round_alpha()
    if brush.image is None:
        raise ValueError(f"{_describe(brush, layer_name)} has no image")
    return image_alpha(brush.image.original, _describe(brush, layer_name) + " image")


def core_brush(brush, layer_name):
    """`_impasto.Brush` of a layer's brush (IMPASTO_PG_brush)."""
    impasto = core_module.require()
    if brush.kind == 'SOFT_ROUND':
        return impasto.Brush.soft_round(SOFT_ROUND_SIZE)
    alpha = brush_alpha(brush, layer_name)
    key = _image_key(brush.image.original)
    if key not in _brush_cache:
        _brush_cache[key] = impasto.Brush.from_alpha(alpha)
    return _brush_cache[key]


def canvas_texture(render_settings):
    """`_impasto.CanvasTexture` of the scene's render settings (Scene.impasto), or None when
    the canvas texture is off. RuntimeError when its image cannot be loaded."""
    if not render_settings.use_canvas_texture:
        return None
    image = render_settings.canvas_texture
    if image is None:
        raise ValueError("the canvas texture is on but has no image (Render Properties > impasto)")
    alpha = image_alpha(image.original, "canvas texture image")
    return core_module.require().CanvasTexture.from_alpha(alpha, render_settings.canvas_tile_px)
