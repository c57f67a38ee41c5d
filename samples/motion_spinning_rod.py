"""A spinning rod: weighted blur with an instant render, the same with time shift, and
stroboscopic images with time shift (thesis Figure 5.9).

    BLENDER_USER_SCRIPTS=build/blender_scripts blender -b --factory-startup --addons impasto \
        --python samples/motion_spinning_rod.py -- --out samples

A rod of 10 segments (about 80 triangles) swings 130 degrees about an axis near its lower end,
easing in and out over 24 frames; frame 15 (fast) is rendered with 100 uniform TAO samples.
Writes OUT/motion_spinning_rod.png:
  (a) blur + instant     a slightly ramped w(t) over the last 8 frames and a crisp rod;
  (b) time shift         the same with time shift -8: fast parts (the tip) lag behind;
  (c) stroboscopic       copies every 2 frames fading over 14 frames and towards the trailing
                         edge (angle falloff), with time shift.
"""
import math
import os
import sys
import tempfile

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import motion_common as common  # noqa: E402
from impasto.motion import weights  # noqa: E402

PANELS = ("(a) blur + instant", "(b) time shift", "(c) stroboscopic")


def build_rod(scene, segments=10, half=0.07, bottom=-0.25, length=2.3):
    vertices, faces = [], []
    corners = [(-half, -half), (half, -half), (half, half), (-half, half)]
    for k in range(segments + 1):
        z = bottom + length * k / segments
        vertices += [(x, y, z) for x, y in corners]
    for k in range(segments):
        for c in range(4):
            a, b = 4 * k + c, 4 * k + (c + 1) % 4
            faces.append((a, b, b + 4, a + 4))
    faces += [(3, 2, 1, 0), tuple(4 * segments + c for c in range(4))]
    mesh = bpy.data.meshes.new("Rod")
    mesh.from_pydata(vertices, [], faces)
    rod = bpy.data.objects.new("Rod", mesh)
    scene.collection.objects.link(rod)
    mesh.materials.append(common.plain_material("Rod", (0.85, 0.55, 0.1)))
    rod.location = (0.0, 0.0, -1.1)
    rod.rotation_euler = (0.0, -1.1, 0.0)
    rod.keyframe_insert("rotation_euler", frame=1)  # Bezier keys: eases in and out
    rod.rotation_euler = (0.0, 1.17, 0.0)
    rod.keyframe_insert("rotation_euler", frame=24)
    rod.impasto_motion.sample_count = 100
    return rod


def set_stack(rod, panel):
    stack = rod.impasto_motion
    while len(stack.effects):
        stack.effects.remove(0)
    shift = 0.0 if panel == 0 else -8.0
    if panel < 2:
        blur = common.add_effect(rod, 'MOTION_BLUR', frame_begin=-8.0, frame_end=0.0,
                                 weight_scale=1.6, time_shift=shift, opacity=0.8)
        weights.set_weight_curve(rod, blur, [(0.0, 0.35), (1.0, 1.0)])
    else:
        common.add_effect(rod, 'STROBOSCOPIC', frame_begin=-14.0, frame_end=0.0, strobe_spacing=2.0,
                          strobe_length=1.0, strobe_fade_time=14.0, angle_falloff=0.6,
                          time_shift=shift)
    common.add_effect(rod, 'INSTANT_RENDER', frame_begin=-6.0, frame_end=1.0, time_shift=shift)


def main():
    arguments = common.parse_arguments(__doc__.splitlines()[0])
    os.makedirs(arguments.out, exist_ok=True)
    scene = common.empty_scene(480, 360, arguments.scale)
    scene.camera.location = (0.0, -9.0, 0.0)
    rod = build_rod(scene)
    scene.frame_set(15)
    work = tempfile.mkdtemp()  # the panels before the mosaic
    panels = []
    for index, label in enumerate(PANELS):
        set_stack(rod, index)
        panels.append(common.render_panel(scene, os.path.join(work, f"{index}.png"), label))
    common.mosaic(panels, os.path.join(arguments.out, "motion_spinning_rod.png"))


if __name__ == "__main__":
    main()
