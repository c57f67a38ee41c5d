"""Final renders of stroke layers through `_impasto.FrameRenderer`.

One frame: camera and strokes from the depsgraph, then `FrameRenderer.render`: stamping and
binning, and all tiles in one parallel loop while this (Blender's render) thread reports
progress and stats and checks Esc every PROGRESS_INTERVAL_S; then the Combined and Depth
passes of the render window (the border when one is set).
"""
import os
import re
import time

import bpy
import numpy as np

from .. import compat, core_module
from ..motion import export as motion_export, programmable, sampling as motion_sampling
from ..strokes import brushes as brush_export, export as stroke_export
from . import camera as camera_export, world as world_export

# Seconds between two progress reports and checks for Esc during the tiles.
PROGRESS_INTERVAL_S = 0.05
# Depth where nothing is painted (the core's value, also Blender's empty Z).
EMPTY_DEPTH = 1e10


def deep_output_path(template, frame):
    """The deep EXR path of `frame`: Blender-relative paths made absolute, the last run of #
    replaced by the zero-padded frame number (four digits appended when there is none)."""
    path = bpy.path.abspath(template)
    runs = list(re.finditer(r"#+", path))
    if not runs:
        root, extension = os.path.splitext(path)
        return f"{root}{frame:04d}{extension or '.exr'}"
    run = runs[-1]
    return f"{path[:run.start()]}{frame:0{len(run.group())}d}{path[run.end():]}"


def deep_output_problem(settings, strokes):
    """Why this frame cannot have a deep EXR, or None."""
    if settings.method == 'DEPTH_OFFSET':
        return "deep EXR needs the Mixed Order or Depth Only method"
    opacity = np.asarray(strokes.opacity)
    if np.any((opacity > 0.0) & (opacity < 1.0)):
        return "deep EXR needs opaque layers (opacity 1 or 0): translucent layers are summed in passes"
    return None


def core_render_settings(settings, background, deep_samples):
    """The core's RenderSettings for the scene's impasto settings (render/properties.py)."""
    return core_module.require().RenderSettings(
        method=settings.method, depth_offset_per_stroke=settings.depth_offset_per_stroke,
        paint_order_window=settings.paint_order_window,
        paint_order_window_growth=settings.paint_order_window_growth,
        smoothing=settings.smoothing,
        fragment_memory_budget=settings.fragment_memory_budget_mib << 20,
        tile_size=settings.tile_size, background=background, deep_samples=deep_samples)


def background_color(scene):
    """Premultiplied RGBA under the painting: transparent with Film > Transparent, else the
    world colour (black without a world), opaque."""
    if scene.render.film_transparent:
        return (0.0, 0.0, 0.0, 0.0)
    return (*world_export.world_color(scene.world), 1.0)


class IMPASTO_RenderEngine(bpy.types.RenderEngine):
    bl_idname = "IMPASTO"
    bl_label = "impasto"
    bl_use_preview = False
    bl_use_postprocess = True
    bl_use_eevee_viewport = True

    def update_render_passes(self, scene=None, renderlayer=None):
        self.register_pass(scene, renderlayer, "Combined", 4, "RGBA", 'COLOR')
        if renderlayer.use_pass_z:
            self.register_pass(scene, renderlayer, "Depth", 1, "Z", 'VALUE')

    def render(self, depsgraph):
        try:
            self._render_frame(depsgraph)
        except (ValueError, RuntimeError) as error:
            message = f"impasto: {error}"
            self.error_set(message)
            self.report({'ERROR'}, message)

    def _render_frame(self, depsgraph):
        impasto = core_module.require()
        scene = depsgraph.scene
        render = scene.render
        x0, y0, width, height = camera_export.render_window(render)
        if width <= 0 or height <= 0:
            raise ValueError("the render border is empty")
        if scene.camera is None:
            raise ValueError("the scene has no camera")
        camera_object = scene.camera.evaluated_get(depsgraph)
        camera = camera_export.camera_from_object(camera_object, render)
        background = background_color(scene)

        # Motion objects first: sampling their meshes over time moves the frame (restored).
        motion_objects = self._export_motion_objects(depsgraph, scene, camera)

        self.update_stats("", "impasto: gathering strokes")
        gathered = stroke_export.gather_strokes(depsgraph)
        if motion_objects:
            self._render_with_motion(scene, camera, (x0, y0, width, height), background,
                                     gathered, motion_objects)
            return
        if gathered.stroke_count == 0:
            combined = np.empty((height, width, 4), np.float32)
            combined[:] = background
            self._write_result(scene, width, height, combined,
                               np.full((height, width), EMPTY_DEPTH, np.float32))
            return

        settings = scene.impasto
        write_deep = settings.use_deep_output
        if write_deep:
            problem = deep_output_problem(settings, gathered.strokes)
            if problem is not None:
                self.report({'WARNING'}, f"impasto: {problem}; no deep file written")
                write_deep = False
        renderer = impasto.FrameRenderer(
            camera, gathered.strokes, gathered.brushes,
            canvas_texture=brush_export.canvas_texture(settings),
            settings=core_render_settings(settings, background, deep_samples=write_deep),
            window=(x0, y0, width, height))
        self.update_stats("", f"impasto: stamping {gathered.stroke_count} strokes")
        started = time.monotonic()
        if not renderer.render(self._stroke_progress(renderer, 1.0), PROGRESS_INTERVAL_S):
            # Esc: show the tiles finished so far, as Blender's own engines do.
            self.update_stats("", "impasto: render cancelled")
            self._write_result(scene, width, height, np.asarray(renderer.combined()),
                               np.asarray(renderer.depth()))
            return
        self.update_stats("", f"impasto: {renderer.stroke_count} strokes / {renderer.splat_count}"
                              f" splats / {renderer.tile_count} tiles in "
                              f"{time.monotonic() - started:.2f} s")
        self._write_result(scene, width, height, np.asarray(renderer.combined()),
                           np.asarray(renderer.depth()))
        if write_deep:
            self._write_deep(renderer, scene)

    def _export_motion_objects(self, depsgraph, scene, camera):
        """The frame's motion objects (motion.export); an object that cannot be rendered is
        reported and left out, and the render goes on."""
        motion_export.last_render_problems.clear()

        def report(message):
            self._report_motion_problem(f"{message}; rendered without it")

        if not any(motion_export.has_motion_effects(instance.object)
                   for instance in depsgraph.object_instances):
            return []
        self.update_stats("", "impasto: sampling motion objects over time")
        return motion_export.export_motion_objects(
            depsgraph, scene, motion_sampling.engine_time_setter(self, depsgraph), camera,
            report=report)

    def _report_motion_problem(self, message):
        motion_export.last_render_problems.append(message)
        self.report({'WARNING'}, f"impasto: {message}")

    def _render_with_motion(self, scene, camera, window, background, gathered, motion_objects):
        """Strokes (if any) and motion effects in one frame, merged per pixel front to back
        (core/render/frame_merge.h): every stroke fragment with deep samples (Mixed Order or
        Depth Only, opaque layers), else the painting as one layer at its depth."""
        impasto = core_module.require()
        x0, y0, width, height = window
        settings = scene.impasto
        motion_settings = scene.impasto_motion
        rays_per_pixel = int(motion_settings.rays_per_pixel)
        motion = impasto.MotionRenderer(
            camera, [m.core_object for m in motion_objects],
            impasto.MotionRenderSettings(
                trace_time_step=motion_settings.trace_time_step,
                rays_per_pixel=rays_per_pixel,
                skip_hidden_back_faces=motion_settings.skip_hidden_back_faces),
            window=window)
        strokes, deep_samples, write_deep = None, False, False
        started = time.monotonic()
        if gathered.stroke_count > 0:
            deep_samples = deep_output_problem(settings, gathered.strokes) is None
            write_deep = settings.use_deep_output and deep_samples
            strokes = impasto.FrameRenderer(
                camera, gathered.strokes, gathered.brushes,
                canvas_texture=brush_export.canvas_texture(settings),
                settings=core_render_settings(settings, (0.0, 0.0, 0.0, 0.0), deep_samples),
                window=window)
            if not strokes.render(self._stroke_progress(strokes, 0.5), PROGRESS_INTERVAL_S):
                self.update_stats("", "impasto: render cancelled")
                combined = np.asarray(strokes.combined())
                combined += (1.0 - combined[..., 3:4]) * np.asarray(background, np.float32)
                self._write_result(scene, width, height, combined, np.asarray(strokes.depth()))
                return
        merged = impasto.MergedFrameRenderer(motion, strokes, deep_samples=deep_samples,
                                             rays_per_pixel=rays_per_pixel, background=background)
        first = 0.5 if strokes is not None else 0.0
        frame = motion_sampling.current_time(scene)
        python_effects = [
            programmable.PythonEffect(k, m.name, index, effect, frame, m.shading)
            for k, m in enumerate(motion_objects) for index, effect in m.python_effects]
        if python_effects:
            self.update_stats("", "impasto: Python motion effects")
            if not programmable.run_python_effects(
                    motion, merged, window, python_effects,
                    lambda message: self._report_motion_problem(message),
                    keep_going=lambda: not self.test_break()):
                self.update_stats("", "impasto: render cancelled")
                return

        def motion_progress(tiles_done, tile_count):
            self.update_stats("", f"impasto: {len(motion_objects)} motion object(s) / tile "
                                  f"{tiles_done} of {tile_count}")
            self.update_progress(first + (1.0 - first) * tiles_done / tile_count)
            return not self.test_break()

        finished = merged.render(motion_progress, PROGRESS_INTERVAL_S)
        self.update_stats("", "impasto: render cancelled" if not finished else
                          f"impasto: {len(motion_objects)} motion object(s)"
                          f" ({motion.memory_bytes / 2 ** 20:.1f} MiB) in "
                          f"{time.monotonic() - started:.2f} s")
        self._write_result(scene, width, height, np.asarray(merged.combined()),
                           np.asarray(merged.depth()))
        if finished and write_deep:
            self._write_deep(strokes, scene)

    def _stroke_progress(self, renderer, share):
        """The progress callback of a FrameRenderer's render that makes up `share` of the
        frame's progress bar: the status line shows its tiles; Esc stops it."""
        def progress(tiles_done, tile_count):
            self.update_stats("", f"impasto: {renderer.stroke_count} strokes / "
                                  f"{renderer.splat_count} splats / tile {tiles_done} of "
                                  f"{tile_count}")
            self.update_progress(share * tiles_done / tile_count)
            return not self.test_break()
        return progress

    def _write_deep(self, renderer, scene):
        path = deep_output_path(scene.impasto.deep_output_path, scene.frame_current)
        os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
        renderer.write_deep_exr(path)
        self.report({'INFO'}, f"impasto: deep EXR of the strokes written to {path}")

    def _write_result(self, scene, width, height, combined, depth):
        # The result covers the render window; Blender places it in the full frame (border
        # without crop) itself.
        result = self.begin_result(0, 0, width, height)
        layer = result.layers[0]
        compat.set_pass_pixels(layer.passes["Combined"],
                               np.ascontiguousarray(combined, np.float32).reshape(-1, 4))
        depth_pass = layer.passes.find_by_name("Depth", "")
        if depth_pass is not None:
            compat.set_pass_pixels(depth_pass,
                                   np.ascontiguousarray(depth, np.float32).reshape(-1, 1))
        self.end_result(result)
