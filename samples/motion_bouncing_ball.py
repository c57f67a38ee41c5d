"""A bouncing ball with non-uniform blur (thesis Figure 5.8).

    BLENDER_USER_SCRIPTS=build/blender_scripts blender -b --factory-startup --addons impasto \
        --python samples/motion_bouncing_ball.py -- --out samples

A striped ball bounces from left to right (a Bezier keyframe per frame on |sin| arcs); frame 44 is
rendered, its TAO sampled adaptively (Eq. 5.1) so the samples gather at the bounces. Writes
OUT/motion_bouncing_ball.png:
  box shutter     conventional motion blur: a flat w(t) over the last 2 frames (a box filter
                  that keeps the ball's brightness);
  weighted blur   a long trail (24 frames) whose weight curve rises towards the current frame,
                  so the trail thickens and sharpens as it nears the ball, plus an instant
                  render of the ball.
"""
import math
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import motion_common as common  # noqa: E402
from impasto.motion import weights  # noqa: E402

FRAMES = 48


def build_ball(scene):
    ball = common.add_sphere(scene, "Ball", radius=0.45, segments=32, rings=16, material=common.
                             striped_material("Ball", (0.1, 0.35, 0.85), (0.95, 0.9, 0.8), 6))
    keys = {f: (-3.8 + 7.0 * (f - 1) / (FRAMES - 1), 0.0, -1.6 + 2.6 * abs(math.sin(math.pi * f / 16)))
            for f in range(1, FRAMES + 1)}
    common.linear_keys(ball, "location", keys, interpolation='BEZIER')  # smooth between bounces
    common.linear_keys(ball, "rotation_euler", {1: (0.0, 0.0, 0.0), FRAMES: (0.0, 3 * math.pi, 0.0)})
    settings = ball.impasto_motion
    settings.sampling = 'ADAPTIVE'
    settings.initial_count, settings.max_samples = 48, 160
    return ball


def main():
    arguments = common.parse_arguments(__doc__.splitlines()[0])
    os.makedirs(arguments.out, exist_ok=True)
    scene = common.empty_scene(640, 360, arguments.scale)
    ball = build_ball(scene)
    scene.frame_set(44)
    work = tempfile.mkdtemp()  # the panels before the mosaic
    panels = []

    common.add_effect(ball, 'MOTION_BLUR', frame_begin=-2.0, frame_end=0.0)
    panels.append(common.render_panel(scene, os.path.join(work, "0_box.png"), "box shutter"))

    ball.impasto_motion.effects.remove(0)
    blur = common.add_effect(ball, 'MOTION_BLUR', frame_begin=-24.0, frame_end=0.0,
                             weight_scale=10.0, weight_samples=128)
    weights.set_weight_curve(ball, blur, [(0.0, 0.0), (0.6, 0.12), (0.9, 0.45), (1.0, 1.0)])
    common.add_effect(ball, 'INSTANT_RENDER', frame_begin=-1.0, frame_end=1.0)
    panels.append(common.render_panel(scene, os.path.join(work, "1_weighted.png"), "weighted blur"))
    common.mosaic(panels, os.path.join(arguments.out, "motion_bouncing_ball.png"))


if __name__ == "__main__":
    main()
