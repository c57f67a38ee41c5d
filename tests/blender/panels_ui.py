"""Every impasto panel drawn in Blender's UI under Xvfb, without a Python error.

    xvfb-run -a -s "-screen 0 1280x800x24" env BLENDER_USER_SCRIPTS=build/blender_scripts \
        blender --factory-startup --addons impasto --python tests/blender/panels_ui.py \
        [-- OUTPUT_DIR]

The big area of the window becomes a Properties editor showing, in turn, the Object tab of a
stroke layer (its brushes, configuration and temporal keys), the Object tab of a mesh with
motion effects, and the Render, Scene and View Layer tabs; then a 3D view with its sidebar open
(on the impasto tab where the region can be told which tab to show). A panel whose
drawing raises prints the error and draws nothing, so the script records errors through
sys.excepthook (which Blender's panel calls report to), and checks on a panel of its own that
raises that the hook sees such errors. Screenshots of each step are written to OUTPUT_DIR.
Exits 0 when the checks pass, 1 otherwise.
"""
import os
import sys
import tempfile
import traceback

import bpy
import numpy as np

from impasto import api
from impasto.animation import configuration, temporal
from impasto.motion import operators as motion_operators

arguments = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
output_dir = arguments[0] if arguments else tempfile.mkdtemp(prefix="impasto_panels_")
os.makedirs(output_dir, exist_ok=True)

errors = []


def record_error(kind, value, trace):
    errors.append("".join(traceback.format_exception(kind, value, trace)))
    sys.__excepthook__(kind, value, trace)


class IMPASTO_TEST_PT_raises(bpy.types.Panel):
    """Raises when drawn: shows that errors in panel drawing reach record_error."""
    bl_label = "Raises"
    bl_space_type = 'PROPERTIES'
    bl_region_type = 'WINDOW'
    bl_context = "render"

    def draw(self, context):
        raise RuntimeError("panels_ui: the deliberate error")


def build_scene():
    scene = bpy.context.scene
    for obj in list(scene.objects):
        bpy.data.objects.remove(obj)
    scene.render.engine = 'IMPASTO'
    bpy.ops.mesh.primitive_uv_sphere_add(radius=1.0)
    proxy = bpy.context.active_object
    layer = api.new_stroke_layer(proxy=proxy, collection=scene.collection)
    points = [np.array([(x, -1.1, z) for x in np.linspace(-0.8, 0.8, 6)]) for z in (-0.4, 0.4)]
    api.add_strokes(layer, points, radius=0.05)
    api.add_soft_round_brush(layer, name="Second")
    configuration.add_dimension(scene, proxy, "location[2]", 1.0)
    configuration.key_configuration(layer, scene, opacity=1.0)
    temporal.add_temporal_key(layer, 1.0, opacity=0.5)
    bpy.ops.mesh.primitive_cube_add(location=(3.0, 0.0, 0.0))
    moving = bpy.context.active_object
    motion_operators.add_effect(moving, 'MOTION_BLUR')
    motion_operators.add_effect(moving, 'SPEED_LINES')
    return layer, moving


def big_area():
    window = bpy.context.window_manager.windows[0]
    return window, max(window.screen.areas, key=lambda a: a.width * a.height)


def screenshot(name):
    window, area = big_area()
    with bpy.context.temp_override(window=window, area=area):
        bpy.ops.screen.screenshot(filepath=os.path.join(output_dir, name))


def finish(code, message):
    print(f"panels_ui: {'PASS' if code == 0 else 'FAIL'}: {message}", flush=True)
    os._exit(code)


class Steps:
    """Each step shows one editor state; the next step, after a redraw, screenshots it."""

    def __init__(self, layer, moving):
        self.states = [
            ("layer_object", layer, 'PROPERTIES', 'OBJECT'),
            ("motion_object", moving, 'PROPERTIES', 'OBJECT'),
            ("render", layer, 'PROPERTIES', 'RENDER'),
            ("scene", layer, 'PROPERTIES', 'SCENE'),
            ("view_layer", layer, 'PROPERTIES', 'VIEW_LAYER'),
            ("sidebar", layer, 'VIEW_3D', None),
        ]
        self.index = -1
        self.shown = False

    def __call__(self):
        try:
            return self.run()
        except Exception:
            traceback.print_exc()
            finish(1, "exception while stepping through the panels")

    def show(self, obj, editor, tab):
        """Shows the state; False when the area had to change its editor first (whose tabs
        exist only once it has been drawn)."""
        area = big_area()[1]
        if area.type != editor:
            area.type = editor
            return False
        bpy.context.view_layer.objects.active = obj
        space = area.spaces.active
        if tab is not None:
            space.context = tab
        else:
            space.show_region_ui = True
            for region in area.regions:
                if region.type == 'UI' and hasattr(region, "active_panel_category"):
                    try:
                        region.active_panel_category = "impasto"
                    except AttributeError:  # read-only in some Blenders (4.3)
                        pass
        area.tag_redraw()
        return True

    def run(self):
        if self.shown:
            screenshot(f"panels_{self.states[self.index][0]}.png")
            self.shown = False
        if self.index + 1 < len(self.states):
            _, obj, editor, tab = self.states[self.index + 1]
            if self.show(obj, editor, tab):
                self.index += 1
                self.shown = True
            return 1.0
        deliberate = [e for e in errors if "the deliberate error" in e]
        others = [e for e in errors if "the deliberate error" not in e]
        if not deliberate:
            finish(1, "the deliberately raising panel's error did not reach sys.excepthook, "
                      "so errors of other panels would go unseen")
        if others:
            finish(1, f"{len(others)} error(s) drawing impasto panels:\n" + "\n".join(others))
        finish(0, f"{len(self.states)} editor states drawn without an error; screenshots in "
                  f"{output_dir}")


if __name__ == "__main__":
    bpy.context.preferences.view.show_splash = False
    bpy.context.preferences.view.ui_scale = 0.6  # the Object tab's impasto panels on screen
    sys.excepthook = record_error
    bpy.utils.register_class(IMPASTO_TEST_PT_raises)
    bpy.app.timers.register(Steps(*build_scene()), first_interval=1.0)
