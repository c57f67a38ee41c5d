"""Viewport drawing under Xvfb: strokes appear in the 3D view, and vanish when turned off.

    xvfb-run -a -s "-screen 0 1280x800x24" env BLENDER_USER_SCRIPTS=build/blender_scripts \
        blender --factory-startup --addons impasto --python tests/blender/viewport_ui.py \
        [-- OUTPUT_DIR]

Runs in the full UI (not -b). The script only builds the scene; bpy.app.timers step through
redraws and screenshots once the event loop runs. Exits 0 when the checks pass, 1 otherwise.
"""
import math
import os
import sys
import tempfile
import traceback

import bpy
import numpy as np

from impasto import api

arguments = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
output_dir = arguments[0] if arguments else tempfile.mkdtemp(prefix="impasto_viewport_")
os.makedirs(output_dir, exist_ok=True)

RED, GREEN = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)


def build_scene():
    scene = bpy.context.scene
    for obj in list(scene.objects):
        if obj.type != 'CAMERA':
            bpy.data.objects.remove(obj)
    camera = scene.camera
    camera.location = (0.0, -6.0, 0.0)
    camera.rotation_euler = (math.pi / 2, 0.0, 0.0)
    layer = api.new_stroke_layer(collection=scene.collection)
    rows = np.linspace(-1.0, 1.0, 10)
    points = [np.array([(x, 0.0, z) for x in np.linspace(-1.5, 1.5, 8)]) for z in rows]
    colors = [RED if i < 5 else GREEN for i in range(len(rows))]
    api.add_strokes(layer, points, radius=0.12, color=colors)
    scene.render.engine = 'IMPASTO'
    bpy.context.view_layer.objects.active = layer


def view3d_area():
    window = bpy.context.window_manager.windows[0]
    area = max((a for a in window.screen.areas if a.type == 'VIEW_3D'),
               key=lambda a: a.width * a.height)
    return window, area


def look_through_camera():
    window, area = view3d_area()
    space = area.spaces.active
    space.region_3d.view_perspective = 'CAMERA'
    space.shading.type = 'SOLID'
    area.tag_redraw()
    # Show the stroke layer's panels too, so their drawing runs (errors would be printed).
    for other in window.screen.areas:
        if other.type == 'PROPERTIES':
            other.spaces.active.context = 'OBJECT'


def screenshot(name):
    window, area = view3d_area()
    path = os.path.join(output_dir, name)
    with bpy.context.temp_override(window=window, area=area):
        bpy.ops.screen.screenshot(filepath=path)
    image = bpy.data.images.load(path, check_existing=False)
    width, height = image.size
    pixels = np.empty(width * height * 4, np.float32)
    image.pixels.foreach_get(pixels)
    bpy.data.images.remove(image)
    pixels = pixels.reshape(height, width, 4)
    # The 3D view's part of the window (screenshots are bottom-up like window coordinates).
    return path, pixels[area.y:area.y + area.height, area.x:area.x + area.width]


def count_color(pixels, color):
    return int(np.count_nonzero(np.all(np.abs(pixels[:, :, :3] - color) < 0.15, axis=2)))


def finish(code, message):
    print(f"viewport_ui: {'PASS' if code == 0 else 'FAIL'}: {message}", flush=True)
    sys.stdout.flush()
    os._exit(code)


class Steps:
    def __init__(self):
        self.step = 0
        self.shown = None

    def __call__(self):
        try:
            return self.run()
        except Exception:
            traceback.print_exc()
            finish(1, "exception while checking the viewport")

    def run(self):
        self.step += 1
        if self.step == 1:
            look_through_camera()
            return 1.0
        if self.step == 2:
            path, pixels = screenshot("viewport_strokes.png")
            self.shown = (count_color(pixels, RED), count_color(pixels, GREEN))
            print(f"viewport_ui: {path}: red {self.shown[0]} px, green {self.shown[1]} px")
            bpy.context.scene.impasto.show_in_viewport = False
            view3d_area()[1].tag_redraw()
            return 1.0
        path, pixels = screenshot("viewport_hidden.png")
        hidden = (count_color(pixels, RED), count_color(pixels, GREEN))
        print(f"viewport_ui: {path}: red {hidden[0]} px, green {hidden[1]} px")
        if min(self.shown) < 2000:
            finish(1, f"strokes missing from the viewport (red, green px: {self.shown})")
        if max(hidden) > 0.05 * min(self.shown):
            finish(1, f"stroke colours remain with drawing turned off (red, green px: {hidden})")
        finish(0, f"strokes drawn (red, green px: {self.shown}), gone when off ({hidden})")


if __name__ == "__main__":  # viewport_skinning_ui.py imports the helpers above
    bpy.context.preferences.view.show_splash = False  # the splash would cover the view
    build_scene()
    bpy.app.timers.register(Steps(), first_interval=1.0)
