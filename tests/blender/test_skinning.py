"""Stroke skinning in Blender (thesis §4.3): strokes of a layer parented to a proxy follow the
proxy's evaluated deformation (shape keys, armature), are stored in the rest pose, and the
binding lives in the layer mesh."""
import math

import bpy
import numpy as np
import pytest
from mathutils import Matrix
from mathutils.bvhtree import BVHTree

from helpers import add_camera, read_image, render_to
from impasto import api
from impasto.strokes import layer_mesh
from impasto.animation.frame import FrameAnimation
from impasto.strokes import export as stroke_export


def cylinder_proxy(scene, name="Proxy", radius=0.5, length=2.0, around=24, rings=21):
    """A closed cylinder along z, centred at the origin: quads around, n-gon caps."""
    angles = 2.0 * np.pi * np.arange(around) / around
    vertices = [(radius * math.cos(a), radius * math.sin(a), z)
                for z in np.linspace(-length / 2, length / 2, rings) for a in angles]
    faces = [(r * around + a, r * around + (a + 1) % around, (r + 1) * around + (a + 1) % around,
              (r + 1) * around + a) for r in range(rings - 1) for a in range(around)]
    faces.append(tuple(reversed(range(around))))
    faces.append(tuple((rings - 1) * around + a for a in range(around)))
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(vertices, [], faces)
    mesh.update()
    proxy = bpy.data.objects.new(name, mesh)
    scene.collection.objects.link(proxy)
    return proxy


def world_points(layer):
    """World positions of a layer's points as the render and the viewport compute them now."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = layer.evaluated_get(depsgraph)
    arrays = layer_mesh.read_strokes(evaluated.data)
    position, _ = stroke_export.layer_world_points(
        evaluated, np.array(evaluated.matrix_world, np.float64), arrays,
        FrameAnimation(depsgraph))
    return position.astype(np.float64)


def rotation(axis, angle):
    axis = np.asarray(axis, np.float64) / np.linalg.norm(axis)
    return np.array(Matrix.Rotation(angle, 3, axis), np.float64)


def ring_points(radius, z_values, angles):
    return np.array([(radius * math.cos(a), radius * math.sin(a), z)
                     for z in z_values for a in angles], np.float64)


def test_rigid_shape_key_moves_on_and_off_surface_strokes_rigidly(scene):
    proxy = cylinder_proxy(scene)
    proxy.location = (0.4, -0.3, 0.2)
    proxy.rotation_euler = (0.2, 0.0, 0.5)
    bpy.context.view_layer.update()
    layer = api.new_stroke_layer(proxy=proxy)
    to_world = np.array(proxy.matrix_world, np.float64)
    angles = np.linspace(0.1, 6.0, 7)
    z = np.linspace(-0.95, 0.95, 9)
    # On the surface (vertices and facet points), outside it, inside it and beyond the caps.
    local = np.concatenate([ring_points(0.5, z, angles[:1] * 0), ring_points(0.49, z, angles),
                            ring_points(0.8, z, angles), ring_points(1.5, z, angles),
                            ring_points(0.2, z, angles), ring_points(0.3, [1.4, -1.6], angles)])
    world = local @ to_world[:3, :3].T + to_world[:3, 3]
    api.add_strokes(layer, np.array_split(world, len(world) // 7), radius=0.02)
    np.testing.assert_allclose(world_points(layer), world, atol=1e-5)

    rigid = rotation((1.0, 2.0, 3.0), 0.7)
    shift = np.array([0.3, -0.2, 0.5])
    proxy.shape_key_add(name="Basis")
    moved = proxy.shape_key_add(name="Rigid", from_mix=False)
    rest_vertices = np.array([v.co for v in proxy.data.vertices], np.float64)
    moved.data.foreach_set("co", (rest_vertices @ rigid.T + shift).astype(np.float32).ravel())
    moved.value = 1.0
    expected = (local @ rigid.T + shift) @ to_world[:3, :3].T + to_world[:3, 3]
    np.testing.assert_allclose(world_points(layer), expected, atol=1e-5)
    moved.value = 0.0
    np.testing.assert_allclose(world_points(layer), world, atol=1e-5)


def two_bone_rig(scene, proxy):
    """An armature of two bones along the cylinder (lower: z -1..0, upper: 0..1) deforming
    the proxy with automatic (bone heat) weights."""
    armature = bpy.data.objects.new("Rig", bpy.data.armatures.new("Rig"))
    scene.collection.objects.link(armature)
    view_layer = bpy.context.view_layer
    view_layer.objects.active = armature
    bpy.ops.object.mode_set(mode='EDIT')
    lower = armature.data.edit_bones.new("lower")
    lower.head, lower.tail = (0.0, 0.0, -1.0), (0.0, 0.0, 0.0)
    upper = armature.data.edit_bones.new("upper")
    upper.head, upper.tail = (0.0, 0.0, 0.0), (0.0, 0.0, 1.0)
    upper.parent, upper.use_connect = lower, True
    bpy.ops.object.mode_set(mode='OBJECT')
    for obj in view_layer.objects:
        obj.select_set(obj in (proxy, armature))
    view_layer.objects.active = armature
    bpy.ops.object.parent_set(type='ARMATURE_AUTO')
    assert {group.name for group in proxy.vertex_groups} == {"lower", "upper"}
    return armature


def bend(armature, angle):
    bone = armature.pose.bones["upper"]
    bone.rotation_mode = 'XYZ'
    bone.rotation_euler = (angle, 0.0, 0.0)
    bpy.context.view_layer.update()


def test_armature_bend_moves_strokes_smoothly_with_the_surface(scene):
    proxy = cylinder_proxy(scene)
    armature = two_bone_rig(scene, proxy)
    layer = api.new_stroke_layer(proxy=proxy)
    spacing = 0.01
    z = np.arange(-0.95, 0.95 + 1e-9, spacing)
    lines = [np.column_stack([np.zeros_like(z), np.full_like(z, y), z]) for y in (0.6, -0.6)]
    api.add_strokes(layer, lines, radius=0.02)
    rest = world_points(layer)
    bend(armature, math.radians(60))
    posed = world_points(layer)

    # Near the end of the lower bone nothing moves; near the tip, the upper bone's motion.
    pose_bone = armature.pose.bones["upper"]
    bone_motion = np.array(armature.matrix_world @ pose_bone.matrix @
                           pose_bone.bone.matrix_local.inverted(), np.float64)
    at_base = rest[:, 2] < -0.7
    at_tip = rest[:, 2] > 0.7
    assert np.abs(posed[at_base] - rest[at_base]).max() < 0.02
    tip_expected = rest[at_tip] @ bone_motion[:3, :3].T + bone_motion[:3, 3]
    assert np.abs(posed[at_tip] - tip_expected).max() < 0.03
    assert np.abs(posed[at_tip] - rest[at_tip]).max() > 0.5

    # Continuous: neighbours stay neighbours (no jumps: the closest-triangle weights are
    # continuous). The outer line bends gradually (the binding is piecewise linear, so it turns
    # a little at each triangle boundary); the inner one folds where the proxy's own surface
    # collapses in the crease of the joint (linear-blend skinning of the armature), which is
    # what configuration keys are for (thesis §4.6), but it does not jump either.
    for line, (y, turn_limit) in zip(np.split(np.arange(len(posed)), 2), ((0.6, 5.0), (-0.6, None))):
        assert np.allclose(rest[line, 1], y)
        segments = np.diff(posed[line], axis=0)
        steps = np.linalg.norm(segments, axis=1)
        assert steps.max() < 2.5 * spacing
        if turn_limit is not None:
            assert steps.min() > 0.5 * spacing
            cosines = np.sum(segments[1:] * segments[:-1], axis=1) / (steps[1:] * steps[:-1])
            assert np.degrees(np.arccos(np.clip(cosines, -1, 1))).max() < turn_limit

    # The strokes stay at their distance (0.1) from the bent surface.
    depsgraph = bpy.context.evaluated_depsgraph_get()
    tree = BVHTree.FromObject(proxy.evaluated_get(depsgraph), depsgraph)
    to_local = np.linalg.inv(np.array(proxy.matrix_world, np.float64))
    away_from_crease = (rest[:, 1] > 0) | (np.abs(rest[:, 2]) > 0.3)
    for point in posed[away_from_crease] @ to_local[:3, :3].T + to_local[:3, 3]:
        assert abs(tree.find_nearest(point)[3] - 0.1) < 0.03


def test_strokes_painted_in_a_pose_stay_where_painted_and_store_rest_positions(scene, tmp_path):
    proxy = cylinder_proxy(scene)
    armature = two_bone_rig(scene, proxy)
    bend(armature, math.radians(-50))
    layer = api.new_stroke_layer("Posed", proxy=proxy)
    rng = np.random.default_rng(5)
    painted = [rng.uniform((-0.7, -0.7, 0.2), (0.7, 0.7, 1.0)) +
               np.cumsum(rng.normal(0.0, 0.03, (6, 3)), axis=0) for _ in range(30)]
    api.add_strokes(layer, painted, radius=0.03, color=(0.9, 0.2, 0.1))
    painted_world = np.concatenate(painted)
    np.testing.assert_allclose(world_points(layer), painted_world, atol=1e-5)
    # Stored in the rest pose: at rest the strokes are elsewhere.
    stored = api.read_strokes(layer)["position"].astype(np.float64)
    assert np.abs(stored - painted_world).max() > 0.1
    assert layer_mesh.has_skin_binding(layer.data)

    # The render in the pose equals the render of the same world strokes in a static layer.
    add_camera(scene, location=(0.0, -6.0, 0.3))
    static = api.new_stroke_layer("Static", collection=scene.collection)
    api.add_strokes(static, painted, radius=0.03, color=(0.9, 0.2, 0.1))
    static.hide_render = True
    posed_image = render_to(scene, str(tmp_path / "posed.exr"))
    static.hide_render, layer.hide_render = False, True
    static_image = render_to(scene, str(tmp_path / "static.exr"))
    assert posed_image[..., 3].max() > 0.5
    np.testing.assert_allclose(posed_image, static_image, atol=1e-5)
    static.hide_render, layer.hide_render = True, False
    bend(armature, 0.0)
    rest_image = render_to(scene, str(tmp_path / "rest.exr"))
    assert np.abs(rest_image - posed_image).max() > 0.1


def test_a_modifier_changing_the_vertex_count_is_a_clear_error(scene, tmp_path):
    proxy = cylinder_proxy(scene, name="Body")
    layer = api.new_stroke_layer("Freckles", proxy=proxy)
    api.add_strokes(layer, [ring_points(0.6, [0.0, 0.1], [0.0, 1.0])], radius=0.02)
    proxy.modifiers.new("Subdivision", 'SUBSURF')
    with pytest.raises(ValueError, match=r"proxy 'Body' of stroke layer 'Freckles' has \d+ "
                                         r"vertices after its modifiers"):
        world_points(layer)
    add_camera(scene)
    scene.render.filepath = str(tmp_path / "error.exr")
    with pytest.raises(RuntimeError, match="proxy 'Body' of stroke layer 'Freckles'"):
        bpy.ops.render.render(write_still=True)
    layer.impasto.follow_proxy_deformation = False
    world_points(layer)


def test_save_and_reload_keep_the_binding(scene, tmp_path):
    proxy = cylinder_proxy(scene)
    armature = two_bone_rig(scene, proxy)
    bend(armature, math.radians(40))
    layer = api.new_stroke_layer("Posed", proxy=proxy)
    points = [ring_points(0.7, np.linspace(0.1, 0.9, 5), [a]) for a in np.linspace(0, 6, 8)]
    api.add_strokes(layer, points, radius=0.02)
    before = layer_mesh.read_skin_binding(layer.data)
    posed_before = world_points(layer)
    path = str(tmp_path / "skinned.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=path)
    layer = bpy.data.objects["Posed"]
    after = layer_mesh.read_skin_binding(layer.data)
    assert np.array_equal(after[0], before[0]) and np.array_equal(after[1], before[1])
    assert after[2] == before[2] == len(bpy.data.objects["Proxy"].data.vertices)
    np.testing.assert_array_equal(world_points(layer), posed_before)


def test_points_added_without_binding_and_a_changed_proxy_are_bound_at_rest(scene):
    proxy = cylinder_proxy(scene)
    layer = api.new_stroke_layer(proxy=proxy)
    layer.impasto.follow_proxy_deformation = False
    api.add_strokes(layer, [ring_points(0.7, [0.0, 0.5], [0.3])], radius=0.02)
    assert not layer_mesh.has_skin_binding(layer.data)
    layer.impasto.follow_proxy_deformation = True
    proxy.shape_key_add(name="Basis")
    lifted = proxy.shape_key_add(name="Lift", from_mix=False)
    lifted.data.foreach_set("co", (np.array([v.co for v in proxy.data.vertices]) + (0, 0, 1))
                            .astype(np.float32).ravel())
    lifted.value = 1.0
    stored = api.read_strokes(layer)["position"].astype(np.float64)
    np.testing.assert_allclose(world_points(layer), stored + (0, 0, 1), atol=1e-5)
    bpy.ops.object.select_all(action='DESELECT')
    bpy.context.view_layer.objects.active = layer
    assert bpy.ops.impasto.rebind_to_proxy() == {'FINISHED'}
    assert layer_mesh.read_skin_binding(layer.data)[2] == len(proxy.data.vertices)
    np.testing.assert_allclose(world_points(layer), stored + (0, 0, 1), atol=1e-5)


def test_frame_rendered_alone_equals_the_frame_in_a_sequence(scene, tmp_path):
    proxy = cylinder_proxy(scene)
    armature = two_bone_rig(scene, proxy)
    layer = api.new_stroke_layer(proxy=proxy)
    rng = np.random.default_rng(3)
    api.add_strokes(layer, [ring_points(0.6, np.linspace(-0.9, 0.9, 12), [a])
                            for a in rng.uniform(0, 6.3, 20)], radius=0.03,
                    color=rng.uniform(0.1, 1.0, (20, 3)))
    bone = armature.pose.bones["upper"]
    bone.rotation_mode = 'XYZ'
    for frame, angle in ((1, 0.0), (4, 1.2)):
        bone.rotation_euler = (angle, 0.0, 0.0)
        bone.keyframe_insert("rotation_euler", frame=frame)
    add_camera(scene, location=(-6.0, 0.0, 0.3), rotation=(math.pi / 2, 0.0, -math.pi / 2))
    scene.frame_start, scene.frame_end = 1, 4
    scene.render.image_settings.file_format = 'OPEN_EXR'
    scene.render.image_settings.color_depth = '32'
    scene.render.filepath = str(tmp_path / "sequence_####")
    bpy.ops.render.render(animation=True)
    in_sequence = read_image(str(tmp_path / "sequence_0003.exr"))
    scene.frame_set(3)
    alone = render_to(scene, str(tmp_path / "alone.exr"))
    assert in_sequence[..., 3].max() > 0.5
    np.testing.assert_array_equal(alone, in_sequence)
    scene.frame_set(1)
    assert np.abs(render_to(scene, str(tmp_path / "first.exr")) - alone).max() > 0.1


def test_undo_restores_the_binding(scene):
    proxy = cylinder_proxy(scene)
    armature = two_bone_rig(scene, proxy)
    bend(armature, math.radians(30))
    layer = api.new_stroke_layer("Posed", proxy=proxy)
    api.add_strokes(layer, [ring_points(0.7, np.linspace(0.1, 0.9, 5), [1.0])], radius=0.02)
    bpy.ops.ed.undo_push(message="painted in a pose")
    before = layer_mesh.read_skin_binding(layer.data)
    api.add_strokes(layer, [ring_points(0.8, [0.2, 0.4], [2.0])], radius=0.02)
    bpy.ops.ed.undo_push(message="one more stroke")
    bpy.ops.ed.undo()
    after = layer_mesh.read_skin_binding(bpy.data.objects["Posed"].data)
    assert np.array_equal(after[0], before[0]) and np.array_equal(after[1], before[1])
    assert after[2] == before[2]


def test_a_proxy_hidden_from_rendering_is_a_clear_render_error(scene, tmp_path):
    proxy = cylinder_proxy(scene, name="Body")
    layer = api.new_stroke_layer("Freckles", proxy=proxy)
    api.add_strokes(layer, [ring_points(0.6, [0.0, 0.1], [0.0, 1.0])], radius=0.02)
    proxy.hide_render = True
    add_camera(scene)
    scene.render.filepath = str(tmp_path / "error.exr")
    with pytest.raises(RuntimeError, match="proxy 'Body' is disabled in rendering"):
        bpy.ops.render.render(write_still=True)


def test_a_proxy_whose_vertex_count_changed_since_binding_is_bound_again_at_rest(scene):
    proxy = cylinder_proxy(scene)
    layer = api.new_stroke_layer(proxy=proxy)
    api.add_strokes(layer, [ring_points(0.7, [-0.5, 0.0, 0.5], [0.3, 2.0])], radius=0.02)
    old_count = layer_mesh.read_skin_binding(layer.data)[2]
    # Edit the proxy's mesh: one more ring of vertices would do; a loose vertex is simplest.
    proxy.data.vertices.add(1)
    proxy.data.vertices[-1].co = (5.0, 5.0, 5.0)
    proxy.data.update()
    assert len(proxy.data.vertices) == old_count + 1
    stored = api.read_strokes(layer)["position"].astype(np.float64)
    np.testing.assert_allclose(world_points(layer), stored, atol=1e-5)
    proxy.shape_key_add(name="Basis")
    lifted = proxy.shape_key_add(name="Lift", from_mix=False)
    lifted.data.foreach_set("co", (np.array([v.co for v in proxy.data.vertices]) + (0, 0, 1))
                            .astype(np.float32).ravel())
    lifted.value = 1.0
    np.testing.assert_allclose(world_points(layer), stored + (0, 0, 1), atol=1e-5)
    # Painting again stores a binding to the new mesh.
    api.add_strokes(layer, [ring_points(0.7, [0.2], [1.0])], radius=0.02)
    assert layer_mesh.read_skin_binding(layer.data)[2] == old_count + 1
