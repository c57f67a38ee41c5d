"""Temporal keys with sentinels (thesis §4.5): timeline keys override the configuration keys
between them, blend with them between a sentinel and its neighbouring key, and the result is
continuous in time."""
import math

import bpy
import numpy as np
import pytest

from helpers import random_strokes
from impasto import api
from impasto.animation import configuration, temporal
from test_configuration_keys import control_object, evaluate

# frame -> opacity of the timeline keys, bounded by sentinels at 10 and 40.
TIMELINE = {20.0: 1.0, 30.0: 0.0}


def set_frame(scene, frame):
    whole = math.floor(frame)
    scene.frame_set(int(whole), subframe=frame - whole)


def timeline_layer(scene):
    control = control_object(scene)
    configuration.add_dimension(scene, control, "location[0]")
    layer = api.new_stroke_layer(collection=scene.collection)
    api.add_strokes(layer, random_strokes(np.random.default_rng(8), 6), radius=0.05)
    base = api.read_strokes(layer)["position"].astype(np.float64)
    configuration.key_configuration(layer, scene, opacity=0.2, positions=base)
    control.location.x = 1.0
    configuration.key_configuration(layer, scene, opacity=0.8, positions=base + 0.1)
    control.location.x = 0.5
    temporal.add_temporal_key(layer, 10.0, sentinel=True)
    for frame, opacity in TIMELINE.items():
        temporal.add_temporal_key(layer, frame, opacity=opacity,
                                  positions=base + (0.0, 0.0, opacity))
    temporal.add_temporal_key(layer, 40.0, sentinel=True)
    return layer, control, base


def test_temporal_keys_override_between_them_and_configuration_keys_outside(scene):
    layer, control, base = timeline_layer(scene)
    set_frame(scene, 1.0)
    configured = evaluate(layer)
    assert 0.2 < configured[0] < 0.8
    for frame in (1.0, 5.0, 10.0, 40.0, 45.0):
        set_frame(scene, frame)
        assert evaluate(layer)[0] == pytest.approx(configured[0], abs=1e-6)
        np.testing.assert_allclose(evaluate(layer)[1], configured[1], atol=1e-6)
    for frame, opacity in TIMELINE.items():
        set_frame(scene, frame)
        for x in (0.0, 0.5, 1.0):  # the configuration does not matter there
            control.location.x = x
            value, positions = evaluate(layer)
            assert value == pytest.approx(opacity, abs=1e-6)
            np.testing.assert_allclose(positions, base + (0.0, 0.0, opacity), atol=1e-5)
    control.location.x = 0.5
    set_frame(scene, 25.0)
    value = evaluate(layer)[0]
    control.location.x = 0.0
    assert evaluate(layer)[0] == pytest.approx(value, abs=1e-9)
    assert 0.0 < value < 1.0


def test_temporal_keys_are_continuous_across_sentinels(scene):
    layer, _, _ = timeline_layer(scene)
    frames = np.arange(0.0, 50.0, 0.1)
    values = []
    for frame in frames:
        set_frame(scene, frame)
        values.append(evaluate(layer)[0])
    jumps = np.abs(np.diff(values))
    # Bounded slope: at most 0.3 per frame (1 over 10 frames, times the S_gamma peak slope).
    assert jumps.max() < 0.3 * 0.1
    # Around each sentinel the value leaves the configuration result gradually.
    for sentinel in (10.0, 40.0):
        near = np.abs(frames - sentinel) < 0.35
        assert np.ptp(np.array(values)[near]) < 0.01


def test_removing_keys_keeps_the_slots_consistent(scene):
    layer, _, _ = timeline_layer(scene)
    slots_before = len(layer.impasto.configuration_keys)
    temporal.remove_temporal_key(layer, 1)  # the key at frame 20 and its value
    assert len(layer.impasto.configuration_keys) == slots_before - 1
    remaining = [k for k in layer.impasto.temporal_keys if not k.is_sentinel]
    assert len(remaining) == 1
    assert layer.impasto.configuration_keys[remaining[0].slot].opacity == pytest.approx(0.0)
    set_frame(scene, 30.0)
    assert evaluate(layer)[0] == pytest.approx(0.0, abs=1e-6)
    with pytest.raises(ValueError, match="already has a temporal key at frame 30"):
        temporal.add_temporal_key(layer, 30.0, opacity=0.5)


def test_operators_add_keys_at_the_current_frame(scene):
    layer = api.new_stroke_layer(collection=scene.collection)
    api.add_strokes(layer, random_strokes(np.random.default_rng(9), 3), radius=0.05)
    bpy.context.view_layer.objects.active = layer
    scene.frame_set(5)
    assert bpy.ops.impasto.add_temporal_key(sentinel=True) == {'FINISHED'}
    scene.frame_set(15)
    layer.impasto.opacity = 0.0
    assert bpy.ops.impasto.add_temporal_key() == {'FINISHED'}
    layer.impasto.opacity = 1.0
    layer.update_tag()  # Python edits of add-on properties do not tag the object
    scene.frame_set(15)
    assert evaluate(layer)[0] == pytest.approx(0.0, abs=1e-6)
    scene.frame_set(1)
    assert evaluate(layer)[0] == pytest.approx(1.0, abs=1e-6)
    layer.impasto.active_temporal_key_index = 1
    assert bpy.ops.impasto.remove_temporal_key() == {'FINISHED'}
    scene.frame_set(15)
    assert evaluate(layer)[0] == pytest.approx(1.0, abs=1e-6)
