"""Viewport drawing of skinned strokes under Xvfb: strokes of a layer that follows its proxy
move with the proxy's deformation when the frame changes (shape key animated over frames).

    xvfb-run -a -s "-screen 0 1280x800x24" env BLENDER_USER_SCRIPTS=build/blender_scripts \
        blender --factory-startup --addons impasto --python tests/blender/viewport_skinning_ui.py \
        [-- OUTPUT_DIR]

Exits 0 when the red strokes drawn at frame 10 are higher in the view than at frame 1.
"""
import math
import os
import sys
import tempfile
import traceback

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from impasto import api  # noqa: E402
from viewport_ui import count_color, finish, look_through_camera, screenshot  # noqa: E402

RED = (1.0, 0.0, 0.0)


def build_scene():
    scene = bpy.context.scene
    for obj in list(scene.objects):
        if obj.type != 'CAMERA':
            bpy.data.objects.remove(obj)
    scene.camera.location = (0.0, -8.0, 0.0)
    scene.camera.rotation_euler = (math.pi / 2, 0.0, 0.0)
    bpy.ops.mesh.primitive_cube_add(size=1.0)
    proxy = bpy.context.active_object
    proxy.name = "Proxy"
    layer = api.new_stroke_layer(proxy=proxy)
    points = [np.array([(x, -0.6, z) for x in np.linspace(-1.0, 1.0, 8)])
              for z in np.linspace(-0.4, 0.4, 5)]
    api.add_strokes(layer, points, radius=0.1, color=RED)
    proxy.shape_key_add(name="Basis")
    lift = proxy.shape_key_add(name="Lift", from_mix=False)
    for point in lift.data:
        point.co.z += 1.5
    for frame, value in ((1, 0.0), (10, 1.0)):
        lift.value = value
        lift.keyframe_insert("value", frame=frame)
    proxy.hide_set(True)  # hidden in the viewport, still evaluated
    scene.render.engine = 'IMPASTO'
    scene.frame_set(1)


def red_height(pixels):
    rows = np.flatnonzero(np.all(np.abs(pixels[:, :, :3] - RED) < 0.15, axis=2).any(axis=1))
    return float(rows.mean()) if len(rows) else float("nan")


class Steps:
    def __init__(self):
        self.step = 0
        self.first = None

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
            path, pixels = screenshot("skinned_frame_1.png")
            self.first = (count_color(pixels, RED), red_height(pixels))
            print(f"viewport_skinning_ui: {path}: red {self.first[0]} px at row {self.first[1]}")
            bpy.context.scene.frame_set(10)
            return 1.0
        path, pixels = screenshot("skinned_frame_10.png")
        later = (count_color(pixels, RED), red_height(pixels))
        print(f"viewport_skinning_ui: {path}: red {later[0]} px at row {later[1]}")
        if min(self.first[0], later[0]) < 1000:
            finish(1, f"strokes missing from the viewport (red px: {self.first[0]}, {later[0]})")
        if not later[1] > self.first[1] + 20:
            finish(1, f"strokes did not follow the proxy (rows {self.first[1]} -> {later[1]})")
        finish(0, f"strokes followed the proxy up (rows {self.first[1]:.0f} -> {later[1]:.0f})")


bpy.context.preferences.view.show_splash = False
build_scene()
bpy.app.timers.register(Steps(), first_interval=1.0)
