"""Painting as an artist does, under Xvfb: the Level Set tool active in the toolbar, a mouse
drag across the proxy in the 3D view adds one stroke on the level set, Ctrl+Z takes it back.

    xvfb-run -a -s "-screen 0 1280x800x24" env BLENDER_USER_SCRIPTS=build/blender_scripts \
        blender --factory-startup --enable-event-simulate --addons impasto \
        --python tests/blender/paint_ui.py [-- OUTPUT_DIR]

The script builds the scene; bpy.app.timers step through the events once the event loop
runs (window.event_simulate). Exits 0 when the checks pass, 1 otherwise; screenshots of the
painted and the undone view are left in OUTPUT_DIR.
"""
import math
import os
import sys
import tempfile
import traceback

import bpy
import numpy as np

from impasto import api, core_module
from impasto.paint import canvas_cache

arguments = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
output_dir = arguments[0] if arguments else tempfile.mkdtemp(prefix="impasto_paint_")
os.makedirs(output_dir, exist_ok=True)

LEVEL = 0.1
RADIUS = 1.0


def finish(code, message):
    print(f"paint_ui: {'PASS' if code == 0 else 'FAIL'}: {message}", flush=True)
    os._exit(code)


def build_scene():
    scene = bpy.context.scene
    for obj in list(scene.objects):
        if obj.type != 'CAMERA':
            bpy.data.objects.remove(obj)
    bpy.ops.mesh.primitive_uv_sphere_add(segments=48, ring_count=24, radius=RADIUS)
    proxy = bpy.context.active_object
    proxy.name = "Proxy"
    layer = api.new_stroke_layer("Paint", proxy=proxy, collection=scene.collection)
    stroke_settings = layer.impasto.stroke_settings
    stroke_settings.color = (0.9, 0.1, 0.05)
    stroke_settings.width_px = 14.0
    for obj in scene.objects:
        obj.select_set(False)
    layer.select_set(True)
    bpy.context.view_layer.objects.active = layer
    scene.impasto_paint.level = LEVEL
    return proxy, layer


def view3d():
    window = bpy.context.window_manager.windows[0]
    area = max((a for a in window.screen.areas if a.type == 'VIEW_3D'),
               key=lambda a: a.width * a.height)
    region = next(r for r in area.regions if r.type == 'WINDOW')
    return window, area, region


def prepare_view():
    window, area, region = view3d()
    space = area.spaces.active
    space.region_3d.view_perspective = 'PERSP'
    space.region_3d.view_rotation = (1.0, 0.0, 0.0, 0.0)  # looking down -z, from the top
    space.region_3d.view_location = (0.0, 0.0, 0.0)
    space.region_3d.view_distance = 6.0
    space.shading.type = 'SOLID'
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.wm.tool_set_by_id(name="impasto.level_set")
        # The scene built by this script becomes an undo step of its own: Ctrl+Z after the
        # stroke comes back here.
        bpy.ops.ed.undo_push(message="Scene built")
    area.tag_redraw()


def screenshot(name):
    window, area, _ = view3d()
    path = os.path.join(output_dir, name)
    with bpy.context.temp_override(window=window, area=area):
        bpy.ops.screen.screenshot(filepath=path)
    return path


def drag_events():
    """Window-space (type, value, x, y) of a drag across the middle of the view."""
    _, _, region = view3d()
    cx, cy = region.x + region.width // 2, region.y + region.height // 2
    half = int(0.12 * min(region.width, region.height))
    xs = np.linspace(cx - half, cx + half, 25).astype(int)
    ys = (cy + 0.3 * half * np.sin(np.linspace(0.0, math.pi, 25))).astype(int)
    events = [('MOUSEMOVE', 'NOTHING', xs[0], ys[0]), ('LEFTMOUSE', 'PRESS', xs[0], ys[0])]
    events += [('MOUSEMOVE', 'NOTHING', x, y) for x, y in zip(xs[1:], ys[1:])]
    events.append(('LEFTMOUSE', 'RELEASE', xs[-1], ys[-1]))
    return events


class Steps:
    def __init__(self, proxy, layer):
        self.proxy, self.layer = proxy, layer
        self.step = 0
        self.events = None

    def __call__(self):
        try:
            return self.run()
        except Exception:
            traceback.print_exc()
            finish(1, "exception while painting")

    def layer_object(self):
        return bpy.data.objects["Paint"]

    def run(self):
        self.step += 1
        window = view3d()[0]
        if self.step == 1:
            prepare_view()
            return 1.0
        if self.step == 2:
            self.events = drag_events()
            return 0.2
        if self.events:
            kind, value, x, y = self.events.pop(0)
            window.event_simulate(type=kind, value=value, x=int(x), y=int(y))
            return 0.02
        if self.step < 1000 and not hasattr(self, "painted"):
            self.painted = True
            return 1.0  # let the release finish the operator and redraw
        if not hasattr(self, "checked"):
            self.checked = True
            layer = self.layer_object()
            arrays = api.read_strokes(layer)
            count = len(arrays["stroke_start"]) - 1
            print(f"paint_ui: {screenshot('paint_level_set.png')}: {count} stroke(s), "
                  f"{len(arrays['position'])} points")
            if count != 1:
                finish(1, f"the drag added {count} strokes, expected 1")
            matrix = np.array(layer.matrix_world)
            world = arrays["position"] @ matrix[:3, :3].T + matrix[:3, 3]
            field = canvas_cache.proxy_distance(self.proxy, bpy.context.evaluated_depsgraph_get())
            values, _ = field.sample(world.astype(np.float64))
            error = float(np.max(np.abs(values - LEVEL)))
            # The proxy's size: its bounding-box diagonal.
            size = float(np.linalg.norm(np.ptp(np.array([v.co for v in self.proxy.data.vertices]), axis=0)))
            print(f"paint_ui: largest |f(p) - level| = {error:.2e} (proxy size {size:.2f})")
            if error > 1e-3 * size:
                finish(1, f"stroke points are off the level set by {error} (> 1e-3 x {size:.2f})")
            self.level_error = error
            window.event_simulate(type='Z', value='PRESS', ctrl=True)
            window.event_simulate(type='Z', value='RELEASE', ctrl=True)
            return 1.0
        layer = self.layer_object()
        count = len(api.read_strokes(layer)["stroke_start"]) - 1
        print(f"paint_ui: {screenshot('paint_undone.png')}: {count} stroke(s) after Ctrl+Z")
        if count != 0:
            finish(1, f"Ctrl+Z left {count} strokes")
        finish(0, f"one stroke painted on level {LEVEL} (error {self.level_error:.1e}), "
                  "undone by Ctrl+Z")


if core_module.import_error is not None:
    finish(1, str(core_module.import_error))
bpy.context.preferences.view.show_splash = False
proxy, layer = build_scene()
bpy.app.timers.register(Steps(proxy, layer), first_interval=1.0)
