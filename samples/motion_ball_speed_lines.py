"""A translating and spinning ball with speed lines in three styles (thesis Figure 5.7).

    BLENDER_USER_SCRIPTS=build/blender_scripts blender -b --factory-startup --addons impasto \
        --python samples/motion_ball_speed_lines.py -- --out samples

A striped ball (about 1200 triangles) rolls from left to right over 40 frames, spinning about
the viewing axis; frame 40 is rendered. Twenty seed vertices on the hemisphere facing the camera
(the vertex group "Seeds") leave speed lines over the last 30 frames, and an instant render draws
the ball itself. Its TAO has 160 uniform samples. Writes OUT/motion_ball_speed_lines.png, left to
right:
  thin        line width 0.03, length 30 frames: long thin trails that fade in from their ends;
  broad       width 0.1, length 14 frames, opacity 0.8: short soft streaks;
  strobed     thin lines plus stroboscopic copies every 6 frames fading over 30 frames.
"""
import math
import os
import sys
import tempfile

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import motion_common as common  # noqa: E402

STYLES = (  # (label, speed line settings, extra effects)
    ("thin", dict(line_width=0.03, line_length=30.0), ()),
    ("broad", dict(line_width=0.1, line_length=14.0, opacity=0.8, frame_begin=-14.0), ()),
    ("strobed", dict(line_width=0.03, line_length=30.0),
     (('STROBOSCOPIC', dict(frame_begin=-30.0, frame_end=-3.0, strobe_spacing=6.0,
                            strobe_fade_time=30.0, opacity=0.7)),)),
)


def build_ball(scene):
    ball = common.add_sphere(scene, "Ball", radius=0.8, segments=34, rings=19, material=common.
                             striped_material("Ball", (0.9, 0.25, 0.1), (0.95, 0.85, 0.6)))
    common.linear_keys(ball, "location", {1: (-4.0, 0.0, -0.3), 40: (2.6, 0.0, 0.3)})
    common.linear_keys(ball, "rotation_euler", {1: (0.0, 0.0, 0.0), 40: (0.0, 4.0 * math.pi, 0.0)})
    # Seeds: vertices on the side facing the camera (-y), spread over it.
    rng = np.random.default_rng(7)
    front = [v.index for v in ball.data.vertices if v.co.y < -0.3]
    seeds = rng.choice(front, 20, replace=False).tolist()
    ball.vertex_groups.new(name="Seeds").add(seeds, 1.0, 'REPLACE')
    ball.impasto_motion.sample_count = 160
    return ball


def main():
    arguments = common.parse_arguments(__doc__.splitlines()[0])
    os.makedirs(arguments.out, exist_ok=True)
    scene = common.empty_scene(640, 360, arguments.scale)
    ball = build_ball(scene)
    scene.frame_set(40)
    work = tempfile.mkdtemp()  # the panels before the mosaic
    panels = []
    for index, (label, line_settings, extra) in enumerate(STYLES):
        stack = ball.impasto_motion
        while len(stack.effects):
            stack.effects.remove(0)
        settings = dict(seed_group="Seeds", frame_begin=-30.0, frame_end=0.0)
        settings.update(line_settings)
        common.add_effect(ball, 'SPEED_LINES', **settings)
        for kind, settings in extra:
            common.add_effect(ball, kind, **settings)
        common.add_effect(ball, 'INSTANT_RENDER', frame_begin=-1.0, frame_end=1.0)
        panels.append(common.render_panel(scene, os.path.join(work, f"{index}_{label}.png"), label))
    common.mosaic(panels, os.path.join(arguments.out, "motion_ball_speed_lines.png"))


if __name__ == "__main__":
    main()
