"""Time aggregate objects sampled from Blender animation (thesis §5.3.1): subframe sampling
of the evaluated mesh in world space, uniform and adaptive sample times, static topology,
uvs, base colours, lights."""
import math

import bpy
import numpy as np
import pytest

from impasto.render import camera as camera_export
from impasto.motion import export as motion_export
from impasto.motion import sampling as motion_sampling
from impasto.motion import shading as motion_shading
from helpers import add_camera
from motion_helpers import add_effect, add_square, animate_location


def test_samples_follow_the_animation_at_subframes_in_world_space(scene):
    square = add_square(scene)
    animate_location(square, {1: (-2.0, 0.0, 0.0), 11: (2.0, 0.0, 0.0)})
    square.scale = (2.0, 1.0, 1.0)
    scene.frame_set(5)
    sampler = motion_sampling.ObjectSampler(square, motion_sampling.scene_time_setter(scene))
    rest = np.array([v.co[:] for v in square.data.vertices])
    for time in (1.0, 3.25, 7.5, 10.9):
        sample = sampler.sample(time)
        offset = -2.0 + 4.0 * (time - 1.0) / 10.0
        expected = rest * (2.0, 1.0, 1.0) + (offset, 0.0, 0.0)
        np.testing.assert_allclose(sample.positions, expected, atol=1e-5)
    assert sample.triangles.shape == (2, 3)


def test_uniform_tao_covers_the_effect_ranges_and_restores_the_frame(scene):
    add_camera(scene)
    square = add_square(scene)
    animate_location(square, {1: (-2.0, 0.0, 0.0), 21: (2.0, 0.0, 0.0)})
    add_effect(square, 'MOTION_BLUR', frame_begin=-6.0, frame_end=0.0)
    add_effect(square, 'INSTANT_RENDER', frame_begin=-1.0, frame_end=2.0)
    square.impasto_motion.sample_count = 13
    scene.frame_set(10)
    camera = camera_export.camera_from_object(scene.camera, scene.render)
    exported = motion_export.export_motion_objects(
        bpy.context.evaluated_depsgraph_get(), scene, motion_sampling.scene_time_setter(scene),
        camera)
    assert scene.frame_current == 10 and scene.frame_subframe == 0.0
    assert len(exported) == 1
    tao = exported[0].tao
    assert tao.sample_count == 13 and tao.vertex_count == 4 and tao.triangle_count == 2
    np.testing.assert_allclose(tao.times, np.linspace(4.0, 12.0, 13))


def test_adaptive_sampling_places_samples_where_the_motion_turns(scene):
    square = add_square(scene)
    # Straight, then a sharp turn at frame 11, then straight again.
    animate_location(square, {1: (-2.0, 0.0, 0.0), 11: (0.0, 0.0, 0.0), 21: (0.0, 0.0, 2.0)})
    settings = square.impasto_motion
    settings.sampling = 'ADAPTIVE'
    settings.initial_count, settings.max_samples = 9, 20
    add_effect(square, 'MOTION_BLUR', frame_begin=-10.0, frame_end=10.0)
    scene.frame_set(11)
    sampler = motion_sampling.ObjectSampler(square, motion_sampling.scene_time_setter(scene))
    times = motion_sampling.sample_times(square, sampler, 1.0, 21.0)
    assert times[0] == 1.0 and times[-1] == 21.0
    assert 11.0 in times  # the corner is kept
    assert len(times) <= 20
    # Straight runs are coarsened and the corner refined: most samples lie near it.
    near = sum(abs(t - 11.0) <= 1.0 for t in times)
    assert near > len(times) - near


def test_topology_change_names_the_object_and_the_frame(scene):
    square = add_square(scene, name="Growing")
    array = square.modifiers.new("Array", 'ARRAY')
    array.count = 1
    array.keyframe_insert("count", frame=1)
    array.count = 3
    array.keyframe_insert("count", frame=10)
    add_effect(square, 'MOTION_BLUR', frame_begin=-9.0, frame_end=0.0)
    scene.frame_set(10)
    with pytest.raises(motion_export.MotionExportError,
                       match=r"'Growing': its topology changes at frame \d+\.\d+"):
        motion_sampling.build_tao(square, motion_sampling.scene_time_setter(scene), 10.0)


def test_zero_length_range_is_a_clear_error(scene):
    square = add_square(scene, name="Flat")
    add_effect(square, 'MOTION_BLUR', frame_begin=0.0, frame_end=0.0)
    with pytest.raises(motion_export.MotionExportError,
                       match=r"'Flat': effect 1 \(motion blur\) has a zero-length time range"):
        motion_sampling.object_time_range(square, 1.0)


def test_uvs_base_colour_texture_and_lights(scene):
    square = add_square(scene, color=(0.1, 0.2, 0.3))
    uvs = motion_sampling.per_vertex_uvs(square, bpy.context.evaluated_depsgraph_get())
    assert uvs.shape == (4, 2)
    assert set(map(tuple, np.round(uvs))) == {(0, 0), (1, 0), (0, 1), (1, 1)}
    color, texture = motion_shading.base_color(square)
    assert color == pytest.approx((0.1, 0.2, 0.3)) and texture is None

    image = bpy.data.images.new("Checker", 4, 2, float_buffer=True)
    pixels = np.zeros((2, 4, 4), np.float32)
    pixels[0, :, 0] = 1.0
    pixels[..., 3] = 1.0
    image.pixels.foreach_set(pixels.ravel())
    tree = square.active_material.node_tree
    node = tree.nodes.new("ShaderNodeTexImage")
    node.image = image
    tree.links.new(node.outputs["Color"], tree.nodes["Principled BSDF"].inputs["Base Color"])
    _, texture = motion_shading.base_color(square)
    assert texture.shape == (2, 4, 4)
    np.testing.assert_allclose(texture, pixels)

    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", 'SUN'))
    sun.data.energy = 3.0
    sun.rotation_euler = (math.pi / 2, 0.0, 0.0)  # shines along +y
    lamp = bpy.data.objects.new("Lamp", bpy.data.lights.new("Lamp", 'POINT'))
    lamp.data.energy = 100.0
    lamp.location = (0.0, -2.0, 0.0)
    for obj in (sun, lamp):
        scene.collection.objects.link(obj)
    bpy.context.view_layer.update()
    lights = sorted(motion_shading.scene_lights(bpy.context.evaluated_depsgraph_get(),
                                               np.zeros(3)), key=lambda light: not light[0])
    directional, direction, rgb = lights[0]
    assert directional and direction == pytest.approx((0.0, -1.0, 0.0), abs=1e-6)
    assert rgb == pytest.approx((3.0 / math.pi,) * 3)  # Cycles: a sun of strength S gives S / pi
    directional, position, rgb = lights[1]
    assert not directional and position == pytest.approx((0.0, -2.0, 0.0))
    assert rgb[0] == pytest.approx(100.0 / (4 * math.pi ** 2 * 4.0))
