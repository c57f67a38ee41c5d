"""Pose-space drivers: a corrective shape key driven through Blender's driver system by the
configuration-space interpolation of an elbow's bend reaches its keyed values exactly at the
keyed poses and varies smoothly between them."""
import math

import bpy
import numpy as np
import pytest

from impasto.animation import configuration, pose_space
from impasto.core_module import require
from test_skinning import cylinder_proxy, two_bone_rig

KEYED = ((0.0, 0.0), (math.radians(45), 0.35), (math.radians(90), 1.0))  # bend -> value
PATH = 'key_blocks["Corrective"].value'


def corrective_rig(scene):
    proxy = cylinder_proxy(scene)
    armature = two_bone_rig(scene, proxy)
    proxy.shape_key_add(name="Basis")
    corrective = proxy.shape_key_add(name="Corrective", from_mix=False)
    rest = np.array([v.co for v in proxy.data.vertices])
    corrective.data.foreach_set("co", (rest * (1.2, 1.2, 1.0)).astype(np.float32).ravel())
    bone = armature.pose.bones["upper"]
    bone.rotation_mode = 'XYZ'
    configuration.add_dimension(scene, armature, 'pose.bones["upper"].rotation_euler[0]')
    key = proxy.data.shape_keys
    pose_space.add_driver(key, PATH, scene)
    for angle, value in KEYED:
        bone.rotation_euler[0] = angle
        bpy.context.view_layer.update()
        pose_space.add_key(key, PATH, value)
    return proxy, armature


def driven_value(proxy, armature, angle):
    armature.pose.bones["upper"].rotation_euler[0] = angle
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = proxy.evaluated_get(depsgraph)
    return evaluated.data.shape_keys.key_blocks["Corrective"].value


def test_corrective_shape_key_is_exact_at_keyed_poses(scene):
    proxy, armature = corrective_rig(scene)
    for angle, value in KEYED:
        assert driven_value(proxy, armature, angle) == pytest.approx(value, abs=1e-6)
    # The shape key acts on the evaluated mesh: the proxy widens at the keyed value.
    driven_value(proxy, armature, KEYED[2][0])
    depsgraph = bpy.context.evaluated_depsgraph_get()
    mesh = proxy.evaluated_get(depsgraph).to_mesh()
    assert max(v.co.z for v in mesh.vertices) > 0.5  # bent upward


def test_corrective_shape_key_varies_smoothly_between_keyed_poses(scene):
    proxy, armature = corrective_rig(scene)
    angles = np.radians(np.linspace(-20.0, 110.0, 261))
    values = np.array([driven_value(proxy, armature, a) for a in angles])
    step = angles[1] - angles[0]
    assert np.abs(np.diff(values)).max() < 2.0 * step  # bounded slope, no jumps
    between = (angles > 0.05) & (angles < math.radians(85))
    assert np.diff(values[between]).min() > 0.0       # no plateaus (stepping) between keys
    np.testing.assert_allclose(values[angles <= 0.0], 0.0, atol=1e-6)  # levels off outside
    np.testing.assert_allclose(values[angles >= math.radians(90)], 1.0, atol=1e-6)
    # The same interpolation as the core's, within the shape key's range [0, 1] (Blender clamps
    # the slight undershoot next to the first key).
    points = np.array([[a] for a, _ in KEYED])
    interpolator = require().ConfigurationInterpolator(points, np.ones(1))
    expected = interpolator.weights(angles[:, None]) @ np.array([v for _, v in KEYED])
    np.testing.assert_allclose(values, np.clip(expected, 0.0, 1.0), atol=1e-6)


def test_keys_are_saved_with_the_driven_id(scene, tmp_path):
    proxy, armature = corrective_rig(scene)
    path = str(tmp_path / "driver.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=path)
    proxy, armature = bpy.data.objects["Proxy"], bpy.data.objects["Rig"]
    assert driven_value(proxy, armature, KEYED[1][0]) == pytest.approx(KEYED[1][1], abs=1e-6)


def test_bad_pose_space_input(scene):
    proxy = cylinder_proxy(scene)
    proxy.shape_key_add(name="Basis")
    proxy.shape_key_add(name="Corrective")
    with pytest.raises(ValueError, match="no dimensions"):
        pose_space.add_driver(proxy.data.shape_keys, PATH, scene)
    with pytest.raises(ValueError, match="no pose-space driver"):
        pose_space.add_key(proxy.data.shape_keys, PATH, 1.0)


def test_operators_add_a_driver_and_keys(scene):
    proxy = cylinder_proxy(scene)
    armature = two_bone_rig(scene, proxy)
    proxy.shape_key_add(name="Basis")
    proxy.shape_key_add(name="Corrective")
    armature.pose.bones["upper"].rotation_mode = 'XYZ'
    configuration.add_dimension(scene, armature, 'pose.bones["upper"].rotation_euler[0]')
    names = dict(id_type='KEY', id_name=proxy.data.shape_keys.name, data_path=PATH)
    assert bpy.ops.impasto.add_pose_space_driver(**names) == {'FINISHED'}
    assert bpy.ops.impasto.key_pose_space_value(value=0.0, **names) == {'FINISHED'}
    armature.pose.bones["upper"].rotation_euler[0] = 1.0
    bpy.context.view_layer.update()
    assert bpy.ops.impasto.key_pose_space_value(value=0.8, **names) == {'FINISHED'}
    assert driven_value(proxy, armature, 1.0) == pytest.approx(0.8, abs=1e-6)
    assert 0.0 < driven_value(proxy, armature, 0.5) < 0.8
