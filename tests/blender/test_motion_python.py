"""Motion effects written in Python: a function over one block's trace fragments returns
colour and coverage; errors name the effect and the frame renders without it."""
import bpy
import numpy as np
import pytest

from impasto.motion import export as motion_export
from helpers import add_camera, render_to
from motion_helpers import add_effect, add_square, animate_location, column_of, plain_world

EFFECTS = '''
import numpy as np

def box_blur(fragments, context):
    """The built-in box blur written in Python: coverage = duration of the fragment / range."""
    dt = fragments["time_right"] - fragments["time_left"]
    color = context["shade"](fragments["normal"], fragments["uv"])
    return color, dt / context["duration"]

def red_by_age(fragments, context):
    age = context["frame"] - fragments["time"]
    color = np.zeros((len(age), 3))
    color[:, 0] = 1.0
    return color, np.full(len(age), 1.0), fragments["depth"]

def raises(fragments, context):
    raise RuntimeError("boom")

def wrong_shape(fragments, context):
    return np.zeros((2, 3)), np.zeros(2)
'''


def scene_with_square(scene, function, include_builtin=False):
    add_camera(scene)
    plain_world(scene)
    text = bpy.data.texts.new("my_effects.py")
    text.from_string(EFFECTS)
    square = add_square(scene, color=(0.2, 0.6, 0.9))
    animate_location(square, {1: (-1.0, 0.0, 0.0), 21: (1.0, 0.0, 0.0)})
    square.impasto_motion.sample_count = 3
    scene.impasto_motion.trace_time_step = 0.05
    scene.frame_set(11)
    add_effect(square, 'PYTHON', frame_begin=-10.0, frame_end=10.0,
               python_function=f"my_effects.{function}")
    return square


def test_python_box_blur_equals_the_built_in_one(scene, tmp_path):
    square = scene_with_square(scene, "box_blur")
    python = render_to(scene, str(tmp_path / "python.exr"))
    assert motion_export.last_render_problems == []
    square.impasto_motion.effects.remove(0)
    add_effect(square, 'MOTION_BLUR', frame_begin=-10.0, frame_end=10.0)
    built_in = render_to(scene, str(tmp_path / "built_in.exr"))
    assert python[60, 80, 3] > 0.3
    np.testing.assert_allclose(python, built_in, atol=0.02)


def test_python_effect_colours_and_depths(scene, tmp_path):
    scene_with_square(scene, "red_by_age")
    pixels = render_to(scene, str(tmp_path / "red.exr"))
    # Full coverage wherever the square passed in the range, in red.
    assert pixels[60, column_of(-1.2), 3] == pytest.approx(1.0)
    np.testing.assert_allclose(pixels[60, column_of(0.3), :3], (1.0, 0.0, 0.0), atol=1e-5)
    assert pixels[60, column_of(1.7), 3] == 0.0


@pytest.mark.parametrize("function, message", [
    ("raises", r"effect 1 \(python my_effects.raises\): RuntimeError: boom"),
    ("wrong_shape", r"returned colours of shape \(2, 3\), expected \(\d+, 3\)"),
    ("missing", r"'my_effects' has no function 'missing'"),
])
def test_failing_python_effects_are_reported_and_left_out(scene, tmp_path, function, message):
    square = scene_with_square(scene, function)
    add_effect(square, 'INSTANT_RENDER')
    pixels = render_to(scene, str(tmp_path / f"{function}.exr"))
    problems = " | ".join(motion_export.last_render_problems)
    assert "'Square'" in problems
    assert __import__("re").search(message, problems), problems
    # The rest of the stack still renders: the instant render of the square at frame 11.
    assert pixels[60, 80, 3] == pytest.approx(1.0)
    assert pixels[60, column_of(-1.2), 3] == 0.0
