"""Configuration-space keys of stroke layers (thesis §4.4): opacity and positions keyed to
points of the scene's configuration space are reproduced exactly at the keys, vary smoothly
between them, level off outside, survive save and reload, and come before skinning."""
import math

import bpy
import numpy as np
import pytest

from helpers import add_camera, random_strokes, render_to
from impasto import api
from impasto.strokes import layer_mesh
from impasto.animation import configuration
from impasto.animation.frame import FrameAnimation

KEYS = ((0.0, 0.2), (1.0, 0.9), (3.0, 0.5))  # (control location x, opacity)


def evaluate(layer):
    """(opacity, local positions (P,3)) of the layer as the frame evaluates them now."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    frame = FrameAnimation(depsgraph)
    evaluated = layer.evaluated_get(depsgraph)
    arrays = layer_mesh.read_strokes(evaluated.data)
    return frame.layer_opacity(evaluated), frame.posed_local_points(evaluated, arrays)


def control_object(scene, name="Control"):
    control = bpy.data.objects.new(name, None)
    scene.collection.objects.link(control)
    return control


def keyed_layer(scene, rng, stroke_count=12):
    """A layer with three keys on the control's x location: opacity KEYS and random offsets.
    Returns (layer, control, base positions, keyed positions per key)."""
    control = control_object(scene)
    configuration.add_dimension(scene, control, "location[0]")
    layer = api.new_stroke_layer(collection=scene.collection)
    api.add_strokes(layer, random_strokes(rng, stroke_count), radius=0.05,
                    color=rng.uniform(0.2, 1.0, (stroke_count, 3)))
    base = api.read_strokes(layer)["position"].astype(np.float64)
    keyed = []
    for x, opacity in KEYS:
        control.location.x = x
        positions = base + rng.normal(0.0, 0.15, base.shape)
        configuration.key_configuration(layer, scene, opacity=opacity, positions=positions)
        keyed.append(positions)
    return layer, control, base, keyed


def test_keys_are_exact_at_their_configurations(scene):
    layer, control, _, keyed = keyed_layer(scene, np.random.default_rng(1))
    for (x, opacity), positions in zip(KEYS, keyed):
        control.location.x = x
        evaluated_opacity, evaluated_positions = evaluate(layer)
        assert abs(evaluated_opacity - opacity) < 1e-6  # stored as a float32 property
        np.testing.assert_allclose(evaluated_positions, positions, atol=1e-5)


def test_keys_vary_smoothly_between_and_level_off_outside(scene):
    layer, control, _, keyed = keyed_layer(scene, np.random.default_rng(2))
    xs = np.linspace(-2.0, 5.0, 701)
    opacities, positions = [], []
    for x in xs:
        control.location.x = x
        opacity, points = evaluate(layer)
        opacities.append(opacity)
        positions.append(points)
    opacities, positions = np.array(opacities), np.array(positions)
    step = xs[1] - xs[0]
    # Continuous: bounded slope everywhere (no jumps), here < 2 per unit of x.
    assert np.abs(np.diff(opacities)).max() < 2.0 * step
    assert np.abs(np.diff(positions, axis=0)).max() < 2.0 * step
    # Level outside the keys (requirement 4). Between them the interpolant may overshoot a
    # little next to the middle key, a local maximum whose estimated gradient is not zero (the
    # thesis says so at the end of §4.4.3): bounded here by 5% of the keyed range.
    assert opacities.min() >= 0.2 - 1e-6 and opacities.max() <= 0.9 + 0.05 * 0.7
    np.testing.assert_allclose(opacities[xs <= 0.0], 0.2, atol=1e-6)
    np.testing.assert_allclose(opacities[xs >= 3.0], 0.5, atol=1e-6)
    np.testing.assert_allclose(positions[xs >= 3.0], np.broadcast_to(
        keyed[2], positions[xs >= 3.0].shape), atol=1e-5)
    # No stepping: between two keys the interpolant keeps moving.
    between = (xs > 0.1) & (xs < 0.9)
    assert np.abs(np.diff(opacities[between])).min() > 1e-4 * step


def test_render_at_a_key_equals_a_static_layer_with_the_keyed_values(scene, tmp_path):
    add_camera(scene)
    layer, control, _, keyed = keyed_layer(scene, np.random.default_rng(3))
    control.location.x = KEYS[1][0]
    keyed_image = render_to(scene, str(tmp_path / "keyed.exr"))
    strokes = api.read_strokes(layer)
    static = api.new_stroke_layer("Static", collection=scene.collection)
    starts = strokes["stroke_start"]
    api.add_strokes(static, [keyed[1][a:b] for a, b in zip(starts[:-1], starts[1:])],
                    radius=0.05, color=strokes["color"])
    static.impasto.opacity = KEYS[1][1]
    layer.hide_render = True
    static_image = render_to(scene, str(tmp_path / "static.exr"))
    assert keyed_image[..., 3].max() > 0.3
    np.testing.assert_allclose(keyed_image, static_image, atol=1e-5)


def test_save_and_reload_keep_the_keys(scene, tmp_path):
    layer, control, _, _ = keyed_layer(scene, np.random.default_rng(4))
    control.location.x = 1.7
    before = evaluate(layer)
    path = str(tmp_path / "keys.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=path)
    layer = bpy.data.objects["Strokes"]
    assert len(layer.impasto.configuration_keys) == 3
    assert bpy.context.scene.impasto_configuration.dimensions[0].target.name == "Control"
    after = evaluate(layer)
    assert after[0] == before[0]
    np.testing.assert_array_equal(after[1], before[1])


def test_keys_apply_in_the_rest_pose_before_skinning(scene):
    from test_skinning import cylinder_proxy, ring_points
    proxy = cylinder_proxy(scene)
    control = control_object(scene)
    configuration.add_dimension(scene, control, "location[2]")
    layer = api.new_stroke_layer(proxy=proxy)
    api.add_strokes(layer, [ring_points(0.7, [-0.5, 0.0, 0.5], [0.0, 2.0])], radius=0.02)
    base = api.read_strokes(layer)["position"].astype(np.float64)
    configuration.key_configuration(layer, scene, positions=base)
    control.location.z = 1.0
    configuration.key_configuration(layer, scene, positions=base * (1.3, 1.3, 1.0))
    proxy.shape_key_add(name="Basis")
    lift = proxy.shape_key_add(name="Lift", from_mix=False)
    lift.data.foreach_set("co", (np.array([v.co for v in proxy.data.vertices]) + (0, 0, 2))
                          .astype(np.float32).ravel())
    lift.value = 1.0
    np.testing.assert_allclose(evaluate(layer)[1], base * (1.3, 1.3, 1.0) + (0, 0, 2), atol=1e-5)


def test_operators_key_update_jump_and_delete(scene):
    control = control_object(scene)
    control["smile"] = 0.0
    bpy.context.view_layer.objects.active = control
    assert bpy.ops.impasto.add_configuration_dimension(data_path='["smile"]') == {'FINISHED'}
    layer = api.new_stroke_layer(collection=scene.collection)
    api.add_strokes(layer, random_strokes(np.random.default_rng(5), 4), radius=0.05)
    bpy.context.view_layer.objects.active = layer
    layer.impasto.opacity = 0.3
    assert bpy.ops.impasto.key_configuration() == {'FINISHED'}
    control["smile"] = 1.0
    layer.impasto.opacity = 0.8
    assert bpy.ops.impasto.key_configuration(use_position=False) == {'FINISHED'}
    keys = layer.impasto.configuration_keys
    assert [k.opacity for k in keys] == pytest.approx([0.3, 0.8])
    assert keys[0].use_position and not keys[1].use_position
    assert layer.data.attributes.get(keys[0].position_attribute) is not None
    control["smile"] = 0.5
    assert 0.3 < evaluate(layer)[0] < 0.8
    layer.impasto.active_configuration_key_index = 0
    assert bpy.ops.impasto.jump_to_configuration_key() == {'FINISHED'}
    assert control["smile"] == 0.0
    assert evaluate(layer)[0] == pytest.approx(0.3)
    layer.impasto.opacity = 0.1
    assert bpy.ops.impasto.update_configuration_key() == {'FINISHED'}
    assert evaluate(layer)[0] == pytest.approx(0.1)
    attribute = keys[0].position_attribute
    assert bpy.ops.impasto.remove_configuration_key() == {'FINISHED'}
    assert len(keys) == 1 and layer.data.attributes.get(attribute) is None
    # A key at the same configuration twice is refused with a clear message.
    control["smile"] = 1.0
    with pytest.raises(RuntimeError, match="already has key"):
        bpy.ops.impasto.key_configuration()


def test_bad_configuration_input_is_a_clear_error(scene, tmp_path):
    armature = bpy.data.objects.new("Rig", bpy.data.armatures.new("Rig"))
    scene.collection.objects.link(armature)
    bpy.context.view_layer.objects.active = armature
    bpy.ops.object.mode_set(mode='EDIT')
    bone = armature.data.edit_bones.new("elbow")
    bone.head, bone.tail = (0, 0, 0), (0, 0, 1)
    bpy.ops.object.mode_set(mode='OBJECT')
    with pytest.raises(ValueError, match="does not resolve"):
        configuration.add_dimension(scene, armature, 'pose.bones["knee"].rotation_euler[0]')
    with pytest.raises(ValueError, match="not a number"):
        configuration.add_dimension(scene, armature, 'pose.bones["elbow"].rotation_euler')
    configuration.add_dimension(scene, armature, 'pose.bones["elbow"].rotation_euler[0]')
    layer = api.new_stroke_layer(collection=scene.collection)
    api.add_strokes(layer, random_strokes(np.random.default_rng(6), 3), radius=0.05)
    # A single key holds everywhere.
    configuration.key_configuration(layer, scene, opacity=0.4)
    armature.pose.bones["elbow"].rotation_euler[0] = 1.0
    assert evaluate(layer)[0] == pytest.approx(0.4)
    # A renamed bone: the render names the dimension.
    armature.data.bones["elbow"].name = "forearm"
    with pytest.raises(ValueError, match=r"configuration dimension 0 \('pose.bones\[\"elbow\"\]"):
        evaluate(layer)
    add_camera(scene)
    scene.render.filepath = str(tmp_path / "error.exr")
    with pytest.raises(RuntimeError, match="does not resolve"):
        bpy.ops.render.render(write_still=True)


def test_undo_restores_keys_and_their_positions(scene):
    layer, control, _, keyed = keyed_layer(scene, np.random.default_rng(7))
    bpy.context.view_layer.objects.active = layer
    bpy.ops.ed.undo_push(message="keyed layer")
    control.location.x = 2.0
    before = evaluate(layer)
    layer.impasto.active_configuration_key_index = 1
    assert bpy.ops.impasto.remove_configuration_key() == {'FINISHED'}
    bpy.ops.ed.undo_push(message="key removed")
    bpy.ops.ed.undo()
    layer = bpy.data.objects["Strokes"]
    bpy.data.objects["Control"].location.x = 2.0
    assert len(layer.impasto.configuration_keys) == 3
    after = evaluate(layer)
    assert after[0] == before[0]
    np.testing.assert_array_equal(after[1], before[1])


def test_an_animated_configuration_drives_a_rendered_sequence(scene, tmp_path):
    from helpers import read_image
    add_camera(scene)
    control = control_object(scene)
    configuration.add_dimension(scene, control, "location[0]")
    layer = api.new_stroke_layer(collection=scene.collection)
    api.add_strokes(layer, random_strokes(np.random.default_rng(10), 20), radius=0.08)
    configuration.key_configuration(layer, scene, opacity=0.0)
    control.location.x = 1.0
    configuration.key_configuration(layer, scene, opacity=1.0)
    for frame, x in ((1, 0.0), (3, 1.0)):
        control.location.x = x
        control.keyframe_insert("location", index=0, frame=frame)
    scene.frame_start, scene.frame_end = 1, 3
    scene.render.image_settings.file_format = 'OPEN_EXR'
    scene.render.filepath = str(tmp_path / "keyed_####")
    bpy.ops.render.render(animation=True)
    first, last = (read_image(str(tmp_path / f"keyed_{n:04d}.exr")) for n in (1, 3))
    assert first[..., 3].max() < 1e-6 and last[..., 3].max() > 0.5
    # Any frame rendered alone equals the same frame of the sequence.
    in_sequence = read_image(str(tmp_path / "keyed_0002.exr"))
    scene.frame_set(2)
    alone = render_to(scene, str(tmp_path / "alone.exr"))
    assert 0.05 < alone[..., 3].max() < last[..., 3].max()
    np.testing.assert_array_equal(alone, in_sequence)
    # A control disabled in renders is not animated there: a clear error, not stale values.
    control.hide_render = True
    with pytest.raises(RuntimeError, match="'Control' is disabled in rendering"):
        bpy.ops.render.render(animation=True)
