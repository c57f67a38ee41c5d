"""A rigged painted character (thesis ch. 4): an arm-like proxy bent by a two-bone armature
with automatic weights, painted with strokes that follow it by skinning, a configuration key
that fixes the collapsing crease of the joint, an opacity key that blushes the elbow when it
bends, and a one-off flash on the timeline bounded by sentinels.

    BLENDER_USER_SCRIPTS=build/blender_scripts blender -b --factory-startup --addons impasto \
        --python samples/rigged_character.py -- --out /tmp/rigged
    BLENDER_USER_SCRIPTS=build/blender_scripts blender -b --factory-startup --addons impasto \
        /tmp/rigged/rigged_character.blend -a

The first command builds OUT/rigged_character.blend (frames 1-48, output OUT/frames/####.png);
with --render it also renders the sequence itself.
"""
import argparse
import math
import os
import sys

import bpy
import numpy as np

from impasto import api, compat
from impasto.animation import configuration, temporal

BEND = math.radians(100)  # the elbow's bend at the middle of the animation
SKIN, CREASE, BLUSH, FLASH = (0.85, 0.6, 0.45), (0.7, 0.45, 0.35), (0.9, 0.2, 0.25), (1.0, 0.95, 0.4)


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--render", action="store_true", help="render the sequence too")
    return parser.parse_args(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])


def arm_proxy(scene, radius=0.5, length=3.0, around=24, rings=31):
    """A closed cylinder along z from -length/2 to length/2 (quads around, n-gon caps)."""
    angles = 2.0 * np.pi * np.arange(around) / around
    vertices = [(radius * math.cos(a), radius * math.sin(a), z)
                for z in np.linspace(-length / 2, length / 2, rings) for a in angles]
    faces = [(r * around + a, r * around + (a + 1) % around, (r + 1) * around + (a + 1) % around,
              (r + 1) * around + a) for r in range(rings - 1) for a in range(around)]
    faces += [tuple(reversed(range(around))), tuple((rings - 1) * around + a for a in range(around))]
    mesh = bpy.data.meshes.new("Arm")
    mesh.from_pydata(vertices, [], faces)
    proxy = bpy.data.objects.new("Arm", mesh)
    scene.collection.objects.link(proxy)
    return proxy


def armature_with_automatic_weights(scene, proxy):
    armature = bpy.data.objects.new("Rig", bpy.data.armatures.new("Rig"))
    scene.collection.objects.link(armature)
    view_layer = bpy.context.view_layer
    view_layer.objects.active = armature
    bpy.ops.object.mode_set(mode='EDIT')
    upper = armature.data.edit_bones.new("upper_arm")
    upper.head, upper.tail = (0.0, 0.0, -1.5), (0.0, 0.0, 0.0)
    fore = armature.data.edit_bones.new("forearm")
    fore.head, fore.tail = (0.0, 0.0, 0.0), (0.0, 0.0, 1.5)
    fore.parent, fore.use_connect = upper, True
    bpy.ops.object.mode_set(mode='OBJECT')
    for obj in view_layer.objects:
        obj.select_set(obj in (proxy, armature))
    view_layer.objects.active = armature
    bpy.ops.object.parent_set(type='ARMATURE_AUTO')
    bone = armature.pose.bones["forearm"]
    bone.rotation_mode = 'XYZ'
    return armature


def surface_strokes(rng, count, radius, z_range, length=0.35, points=8):
    """Short strokes running around the arm at `radius` from its axis."""
    strokes = []
    for _ in range(count):
        angle, z = rng.uniform(0, 2 * math.pi), rng.uniform(*z_range)
        sweep = angle + np.linspace(0.0, length / radius, points)
        strokes.append(np.column_stack([radius * np.cos(sweep), radius * np.sin(sweep),
                                        z + np.linspace(0, rng.normal(0, 0.05), points)]))
    return strokes


def set_bend(armature, angle):
    armature.pose.bones["forearm"].rotation_euler[0] = angle
    bpy.context.view_layer.update()


def build_scene(out):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = 'IMPASTO'
    scene.render.resolution_x, scene.render.resolution_y = 480, 360
    scene.render.film_transparent = False
    scene.frame_start, scene.frame_end = 1, 48
    scene.render.image_settings.file_format = 'PNG'
    scene.render.filepath = os.path.join(out, "frames", "####")
    world = compat.new_plain_world("Paper", (0.93, 0.9, 0.82))
    scene.world = world
    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(camera)
    camera.location = (-7.5, 0.0, 0.6)
    camera.rotation_euler = (math.pi / 2, 0.0, -math.pi / 2)
    scene.camera = camera

    proxy = arm_proxy(scene)
    armature = armature_with_automatic_weights(scene, proxy)
    rng = np.random.default_rng(4)

    # Skin: painted at rest, follows the arm by skinning.
    skin = api.new_stroke_layer("Skin", proxy=proxy)
    api.add_strokes(skin, surface_strokes(rng, 500, 0.53, (-1.45, 1.45)), radius=0.05,
                    color=np.clip(SKIN + rng.normal(0, 0.05, (500, 3)), 0, 1))

    # Crease: strokes near the joint whose skinned positions collapse into the inner side of
    # the bend; a position key at the bent pose pushes them out along their radius.
    configuration.add_dimension(scene, armature, 'pose.bones["forearm"].rotation_euler[0]')
    crease = api.new_stroke_layer("Crease", proxy=proxy)
    api.add_strokes(crease, surface_strokes(rng, 120, 0.55, (-0.4, 0.4)), radius=0.045,
                    color=np.clip(CREASE + rng.normal(0, 0.04, (120, 3)), 0, 1))
    rest = api.read_strokes(crease)["position"].astype(np.float64)
    set_bend(armature, 0.0)
    configuration.key_configuration(crease, scene, positions=rest, name="Straight")
    set_bend(armature, BEND)
    pushed = rest.copy()
    inner = rest[:, 1] < 0  # the side the forearm bends towards (-y)
    pushed[inner, :2] *= 1.0 + 0.35 * np.exp(-(rest[inner, 2] / 0.3) ** 2)[:, None]
    configuration.key_configuration(crease, scene, positions=pushed, name="Bent")

    # Blush: an expression keyed to the bend, invisible when straight.
    blush = api.new_stroke_layer("Blush", proxy=proxy)
    api.add_strokes(blush, surface_strokes(rng, 60, 0.56, (-0.3, 0.3)), radius=0.04, color=BLUSH)
    set_bend(armature, 0.0)
    configuration.key_configuration(blush, scene, opacity=0.0, name="Calm")
    set_bend(armature, BEND)
    configuration.key_configuration(blush, scene, opacity=0.8, name="Strained")

    # Flash: a one-off effect on the timeline, frames 30-40, bounded by sentinels.
    set_bend(armature, 0.0)
    flash = api.new_stroke_layer("Flash", proxy=proxy)
    api.add_strokes(flash, surface_strokes(rng, 40, 0.62, (0.8, 1.4)), radius=0.05, color=FLASH)
    flash.impasto.opacity = 0.0
    temporal.add_temporal_key(flash, 30.0, sentinel=True)
    temporal.add_temporal_key(flash, 35.0, opacity=1.0, name="Flash")
    temporal.add_temporal_key(flash, 40.0, sentinel=True)

    # The animation: the elbow bends and straightens again.
    bone = armature.pose.bones["forearm"]
    for frame, angle in ((1, 0.0), (24, BEND), (48, 0.0)):
        bone.rotation_euler[0] = angle
        bone.keyframe_insert("rotation_euler", index=0, frame=frame)
    scene.frame_set(1)
    return scene


def main():
    arguments = parse_arguments()
    os.makedirs(arguments.out, exist_ok=True)
    scene = build_scene(os.path.abspath(arguments.out))
    path = os.path.join(os.path.abspath(arguments.out), "rigged_character.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    print(f"rigged_character: wrote {path}")
    if arguments.render:
        bpy.ops.render.render(animation=True)
        print(f"rigged_character: rendered frames {scene.frame_start}-{scene.frame_end}")


main()
