"""Shared scene building of the motion-effect samples (samples/motion_*.py): an empty IMPASTO
scene with a camera, a sun and a dark world as ambient light, textured spheres, panels
rendered to PNG, labelled and laid side by side on light paper with oiiotool."""
import argparse
import math
import os
import subprocess
import sys

import bmesh
import bpy
import numpy as np

from impasto import compat
from impasto.motion import operators as motion_operators

FONT = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
PAPER = "0.93,0.91,0.86,1"


def parse_arguments(description):
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--scale", type=int, default=100, help="resolution percentage")
    return parser.parse_args(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])


def empty_scene(width, height, scale=100):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = 'IMPASTO'
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = scale
    scene.render.film_transparent = True
    scene.render.dither_intensity = 0.0
    scene.view_settings.view_transform = 'Standard'
    world = compat.new_plain_world("World", (0.12, 0.12, 0.14))  # the ambient light of SHADE
    scene.world = world
    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(camera)
    camera.location = (0.0, -12.0, 0.0)
    camera.rotation_euler = (math.pi / 2, 0.0, 0.0)
    scene.camera = camera
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", 'SUN'))
    sun.data.energy = 3.0  # Cycles' scale: a white surface facing it renders 3 / pi
    sun.rotation_euler = (math.radians(60), 0.0, math.radians(-35))
    scene.collection.objects.link(sun)
    return scene


def striped_material(name, color_a, color_b, stripes=8):
    """A Principled material whose base colour is an image of `stripes` vertical stripes
    (u direction), packed into the .blend: the texture path of SHADE."""
    width, height = 16 * stripes, 4
    image = bpy.data.images.new(f"{name} stripes", width, height, float_buffer=True)
    u = (np.arange(width) * stripes // width) % 2
    rgba = np.where(u[None, :, None] == 0, (*color_a, 1.0), (*color_b, 1.0))
    image.pixels.foreach_set(np.broadcast_to(rgba, (height, width, 4)).astype(np.float32).ravel())
    image.pack()
    material = bpy.data.materials.new(name)
    tree = compat.material_node_tree(material)
    node = tree.nodes.new("ShaderNodeTexImage")
    node.image = image
    tree.links.new(node.outputs["Color"], tree.nodes["Principled BSDF"].inputs["Base Color"])
    return material


def plain_material(name, color):
    material = bpy.data.materials.new(name)
    principled = compat.material_node_tree(material).nodes["Principled BSDF"]
    principled.inputs["Base Color"].default_value = (*color, 1.0)
    return material


def add_sphere(scene, name, radius=1.0, segments=32, rings=20, material=None):
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    bm.loops.layers.uv.new("UVMap")  # create_uvsphere fills the uvs of an existing layer
    bmesh.ops.create_uvsphere(bm, u_segments=segments, v_segments=rings, radius=radius,
                              calc_uvs=True)
    bm.to_mesh(mesh)
    bm.free()
    obj = bpy.data.objects.new(name, mesh)
    scene.collection.objects.link(obj)
    if material is not None:
        mesh.materials.append(material)
    return obj


def add_effect(obj, kind, **settings):
    return motion_operators.add_effect(obj, kind, **settings)


def linear_keys(obj, path, values_by_frame, interpolation='LINEAR'):
    """Keyframes {frame: value} on `path` with linear (or the given) interpolation."""
    for frame, value in values_by_frame.items():
        setattr(obj, path, value)
        obj.keyframe_insert(path, frame=frame)
    for fcurve in compat.action_fcurves(obj):
        if fcurve.data_path == path:
            for point in fcurve.keyframe_points:
                point.interpolation = interpolation


def render_panel(scene, path, label=None):
    """Renders the current frame to PNG `path` over paper, with `label`; returns the path."""
    scene.render.image_settings.file_format = 'PNG'
    scene.render.image_settings.color_mode = 'RGBA'
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    width = scene.render.resolution_x * scene.render.resolution_percentage // 100
    height = scene.render.resolution_y * scene.render.resolution_percentage // 100
    command = ["oiiotool", path, "--pattern", f"constant:color={PAPER}", f"{width}x{height}", "4",
               "--over"]
    if label and os.path.exists(FONT):
        size = max(12, height // 16)
        command += [f"--text:x={size // 2}:y={size + 4}:size={size}:color=0,0,0:font={FONT}", label]
    command += ["--ch", "R,G,B", "-o", path]
    subprocess.run(command, check=True)
    return path


def mosaic(panels, output, columns=None):
    columns = columns or len(panels)
    rows = (len(panels) + columns - 1) // columns
    subprocess.run(["oiiotool", *panels, "--mosaic:pad=4", f"{columns}x{rows}", "-o", output],
                   check=True)
    print(f"wrote {output}")
