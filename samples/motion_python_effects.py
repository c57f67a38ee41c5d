"""Two motion effects written in Python on the spinning rod of Figure 5.9.

    BLENDER_USER_SCRIPTS=build/blender_scripts blender -b --factory-startup --addons impasto \
        --python samples/motion_python_effects.py -- --out samples

The effect functions live in the text block "rod_effects.py" of the .blend (so they are saved
with it); each PYTHON effect names one as "rod_effects.<function>". Each function receives one
block of pixels' trace fragments as numpy arrays and returns their colour and coverage (see
blender_addon/impasto/motion/programmable.py). Writes OUT/motion_python_effects.png:
  heat trail   a blur whose colour runs from the rod's own (slow parts) to hot orange-white
               (fast parts), by the speed of the surface when it crossed the pixel;
  toon bands   a trail cut into flat bands by age (every 2 frames), alternating two tints,
               fading out with age: a cel-animation smear.
Both keep an instant render of the rod on top.
"""
import os
import sys
import tempfile

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import motion_common as common  # noqa: E402
import motion_spinning_rod as rod_sample  # noqa: E402

EFFECTS = '''
import numpy as np

def heat_trail(fragments, context):
    """Box blur over the range; colour from SHADE towards orange-white with surface speed."""
    duration = fragments["time_right"] - fragments["time_left"]
    speed = np.linalg.norm(fragments["motion"], axis=1)
    heat = np.clip(speed / 0.3, 0.0, 1.0)[:, None]
    lit = context["shade"](fragments["normal"], fragments["uv"])
    hot = np.array([1.0, 0.55, 0.15]) * (1.0 - heat) + np.array([1.0, 0.95, 0.8]) * heat
    color = lit * (1.0 - heat) + hot * heat
    return color, 2.5 * duration / context["duration"]

def toon_bands(fragments, context):
    """Flat bands by age: even bands one tint, odd bands another, fading out with age."""
    age = context["frame"] - fragments["time"]
    band = np.floor(age / 2.0).astype(int)
    tint = np.where((band % 2 == 0)[:, None], [0.2, 0.45, 0.9], [0.55, 0.8, 1.0])
    fade = np.clip(1.0 - age / context["duration"], 0.0, 1.0)
    coverage = np.where(age > 0.5, 0.9 * fade, 0.0)
    return np.broadcast_to(tint, (len(age), 3)), coverage
'''

PANELS = (("heat trail", "rod_effects.heat_trail"), ("toon bands", "rod_effects.toon_bands"))


def main():
    arguments = common.parse_arguments(__doc__.splitlines()[0])
    os.makedirs(arguments.out, exist_ok=True)
    scene = common.empty_scene(480, 360, arguments.scale)
    scene.camera.location = (0.0, -9.0, 0.0)
    text = bpy.data.texts.new("rod_effects.py")
    text.from_string(EFFECTS)
    rod = rod_sample.build_rod(scene)
    scene.frame_set(15)
    work = tempfile.mkdtemp()
    panels = []
    for index, (label, function) in enumerate(PANELS):
        stack = rod.impasto_motion
        while len(stack.effects):
            stack.effects.remove(0)
        common.add_effect(rod, 'PYTHON', frame_begin=-10.0, frame_end=0.0,
                          python_function=function)
        common.add_effect(rod, 'INSTANT_RENDER')
        panels.append(common.render_panel(scene, os.path.join(work, f"{index}.png"), label))
    common.mosaic(panels, os.path.join(arguments.out, "motion_python_effects.png"))


if __name__ == "__main__":
    main()
