"""Motion effects written in Python.

An effect of kind PYTHON names a function `module.function`: `module` is a text block of the
.blend (its name, with or without ".py", so the effect travels with the file) or an importable
module. For every block of pixels the engine calls

    function(fragments, context) -> (color (n, 3), coverage (n,))  or  (color, coverage, depth)

with `fragments` a dict of numpy arrays, one row per trace fragment of this object (thesis
§5.3.4) in the effect's time range, visible ones only unless Include Occluded is set:
  pixel_x, pixel_y (n,) int32    full-frame pixel whose centre ray found the fragment
  time, time_left, time_right    (n,) frames: centre and end points of the fragment
  depth, position, normal, uv, motion, reference   the centre point's view depth (n,),
                                 world position (n,3), unit normal (n,3), uv (n,2), motion vector
                                 (n,3, world units per frame), rest-pose position (n,3);
                                 left_* and right_* give the same at the end points
  visible (n,) bool, component, triangle (n,) int32
and `context` a dict: frame (the current frame), time_begin, time_end (the effect's range in
frames), object (name), duration (time_end - time_begin), and shade(normal, uv) -> (n,3) (the
object's SHADE: base colour or texture, Lambert lights plus ambient). The function returns each
fragment's lit colour and coverage in [0, 1] (and optionally its depth, default the centre
depth); the fragments are merged per pixel with every other fragment, front to back, with
clamped additive coverage (§5.3.6), times the effect's opacity. Python effects run on pixel
centres (one ray per pixel). An effect that raises, or returns arrays of the wrong shape or
non-finite values, is reported with its object, number and function, and the frame renders
without it.
"""
import importlib
import math

import bpy
import numpy as np

from .. import core_module

# Rows of pixels handed to the effect functions at a time.
BLOCK_SIZE = 64


class PythonEffectError(ValueError):
    pass


def _text_block(name):
    return bpy.data.texts.get(name) or bpy.data.texts.get(name + ".py")


def resolve_function(path):
    """The callable named by 'module.function' (a text block or an importable module)."""
    module_name, _, function_name = path.strip().rpartition(".")
    if not module_name or not function_name:
        raise PythonEffectError(f"'{path}' is not of the form module.function")
    text = _text_block(module_name)
    if text is not None:
        namespace = {"__name__": f"impasto_effect_{module_name}", "np": np, "math": math}
        exec(compile(text.as_string(), text.name, "exec"), namespace)
        function = namespace.get(function_name)
    else:
        try:
            module = importlib.import_module(module_name)
        except ImportError as error:
            raise PythonEffectError(f"no text block or module '{module_name}' ({error})") from None
        function = getattr(module, function_name, None)
    if not callable(function):
        raise PythonEffectError(f"'{module_name}' has no function '{function_name}'")
    return function


def shade_function(shader_arrays):
    """shade(normal (n,3), uv (n,2)) -> (n,3): base colour (or nearest texel of the texture,
    wrapping) x (ambient + sum of max(0, n . l) x light colour); point lights use their
    direction from the origin of the arrays' positions, so they read `position` if given."""
    base, texture, ambient, lights = shader_arrays

    def shade(normal, uv, position=None):
        normal = np.asarray(normal, np.float64)
        light = np.broadcast_to(np.asarray(ambient, np.float64), normal.shape).copy()
        for directional, vector, color in lights:
            if directional:
                direction = np.broadcast_to(np.asarray(vector, np.float64), normal.shape)
            else:
                origin = np.zeros_like(normal) if position is None else np.asarray(position)
                direction = np.asarray(vector, np.float64) - origin
                direction = direction / np.maximum(np.linalg.norm(direction, axis=1, keepdims=True), 1e-12)
            cosine = np.abs(np.sum(normal * direction, axis=1, keepdims=True))  # two-sided
            light += cosine * np.asarray(color, np.float64)
        if texture is None:
            albedo = np.asarray(base, np.float64)
        else:
            height, width = texture.shape[:2]
            uv = np.asarray(uv, np.float64)
            x = np.floor(np.mod(uv[:, 0], 1.0) * width).astype(int) % width
            y = np.floor(np.mod(uv[:, 1], 1.0) * height).astype(int) % height
            albedo = texture[y, x, :3]
        return albedo * light

    return shade


class PythonEffect:
    """One enabled PYTHON effect of an exported object, ready to run."""

    def __init__(self, object_index, object_name, effect_index, effect, frame, shader_arrays):
        self.object_index = object_index
        self.object_name = object_name
        self.label = f"effect {effect_index + 1} (python {effect.python_function or '?'})"
        self.path = effect.python_function
        self.time_begin = frame + effect.frame_begin
        self.time_end = frame + effect.frame_end
        self.include_occluded = effect.include_occluded
        self.opacity = effect.opacity
        self.context = dict(frame=frame, time_begin=self.time_begin, time_end=self.time_end,
                            duration=self.time_end - self.time_begin, object=object_name,
                            shade=shade_function(shader_arrays))
        self.function = None

    def describe(self, problem):
        return f"motion object '{self.object_name}': {self.label}: {problem}"


FRAGMENT_KEYS = ("time", "depth", "position", "normal", "uv", "motion", "reference")


def fragments_of(arrays, selection):
    fragments = {name: arrays[name][selection] for name in
                 ("pixel_x", "pixel_y", "visible", "component", "triangle")}
    for point in ("left", "right", "center"):
        for key in FRAGMENT_KEYS:
            fragments[f"{point}_{key}"] = arrays[f"{point}_{key}"][selection]
    for key in FRAGMENT_KEYS:
        fragments[key] = fragments[f"center_{key}"]
    fragments["time_left"] = fragments["left_time"]
    fragments["time_right"] = fragments["right_time"]
    return fragments


def checked_result(result, count):
    if not isinstance(result, (tuple, list)) or len(result) not in (2, 3):
        raise PythonEffectError("must return (color, coverage) or (color, coverage, depth)")
    color = np.asarray(result[0], np.float32)
    coverage = np.asarray(result[1], np.float32)
    if color.shape != (count, 3):
        raise PythonEffectError(f"returned colours of shape {color.shape}, expected ({count}, 3)")
    if coverage.shape != (count,):
        raise PythonEffectError(f"returned coverage of shape {coverage.shape}, expected ({count},)")
    depth = None
    if len(result) == 3:
        depth = np.asarray(result[2], np.float64)
        if depth.shape != (count,):
            raise PythonEffectError(f"returned depths of shape {depth.shape}, expected ({count},)")
    if not (np.all(np.isfinite(color)) and np.all(np.isfinite(coverage))
            and (depth is None or np.all(np.isfinite(depth)))):
        raise PythonEffectError("returned values that are not finite")
    return color, np.clip(coverage, 0.0, 1.0), depth


def run_python_effects(motion, merged, window, effects, report, keep_going=lambda: True):
    """Runs `effects` (PythonEffect) over the window's pixels in blocks and adds what they emit
    to `merged`; an effect that fails is reported (report(message)) and dropped. Returns False if
    keep_going() asked to stop."""
    impasto = core_module.require()
    live = []
    for effect in effects:
        try:
            effect.function = resolve_function(effect.path)
            live.append(effect)
        except Exception as error:  # noqa: BLE001 - any error of the user's module
            report(effect.describe(f"{error}; rendered without it"))
    if not live:
        return True
    motion.prepare()
    emitted = {id(effect): [] for effect in live}  # added once an effect has run everywhere
    x0, y0, width, height = window
    for by in range(y0, y0 + height, BLOCK_SIZE):
        for bx in range(x0, x0 + width, BLOCK_SIZE):
            if not keep_going():
                return False
            arrays = impasto.trace_fragment_arrays(motion, bx, by, min(BLOCK_SIZE, x0 + width - bx),
                                                   min(BLOCK_SIZE, y0 + height - by))
            for effect in list(live):
                time = arrays["center_time"]
                selection = ((arrays["object"] == effect.object_index)
                             & (time >= effect.time_begin) & (time <= effect.time_end))
                if not effect.include_occluded:
                    selection &= arrays["visible"]
                count = int(np.count_nonzero(selection))
                if count == 0:
                    continue
                fragments = fragments_of(arrays, selection)
                try:
                    color, coverage, depth = checked_result(
                        effect.function(fragments, effect.context), count)
                except Exception as error:  # noqa: BLE001 - the user's code may raise anything
                    report(effect.describe(f"{type(error).__name__}: {error}; rendered without it"))
                    live.remove(effect)
                    continue
                emitted[id(effect)].append((
                    fragments["pixel_x"].astype(np.int32), fragments["pixel_y"].astype(np.int32),
                    color, coverage * np.float32(effect.opacity),
                    fragments["depth"] if depth is None else depth))
    for effect in live:
        for pixel_x, pixel_y, color, coverage, depth in emitted[id(effect)]:
            merged.add_fragments(pixel_x, pixel_y, color, coverage, depth)
    return True
