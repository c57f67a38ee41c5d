"""Box-shutter motion blur of impasto's motion effects against Cycles' own motion blur of the
same scene (the comparison of thesis Figure 5.6), rendered in the same run.

    BLENDER_USER_SCRIPTS=build/blender_scripts blender -b --factory-startup --addons impasto \
        --python samples/motion_cycles_comparison.py -- --out samples [--samples 256]

A checkerboard square (an 8 x 8 image texture) translates along x under a stationary sun and a
uniform grey world; frame 6 is rendered with a 1-frame box shutter (0.5 units of travel) centred on it: by Cycles
(use_motion_blur, shutter 1, a flat shutter curve, a 1-pixel box filter, no denoising) and by
the IMPASTO engine (a MOTION_BLUR effect over frames -0.5..+0.5 with a flat weight curve, 16
stratified rays per pixel). SHADE uses Cycles' scaling of the lights, so the two agree up to
Cycles' sampling noise. Prints both render times and the PSNR of impasto's image against
Cycles' (over the frame, and over the pixels either covers), and writes OUT/motion_cycles_comparison.png (Cycles left, impasto right).
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile
import time

import bpy
import numpy as np

from impasto import compat
from impasto.motion import operators as motion_operators


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--samples", type=int, default=256, help="Cycles samples per pixel")
    parser.add_argument("--width", type=int, default=320)
    parser.add_argument("--height", type=int, default=180)
    return parser.parse_args(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])


def checker_material():
    size = 8
    image = bpy.data.images.new("Checker", size, size, float_buffer=True)
    cells = (np.add.outer(np.arange(size), np.arange(size)) % 2).astype(np.float32)
    rgb = np.where(cells[..., None] == 0, (0.9, 0.85, 0.2), (0.1, 0.2, 0.7))
    image.pixels.foreach_set(np.concatenate([rgb, np.ones((size, size, 1))], axis=2)
                             .astype(np.float32).ravel())
    image.pack()
    material = bpy.data.materials.new("Checker")
    tree = compat.material_node_tree(material)
    tree.nodes.remove(tree.nodes["Principled BSDF"])
    diffuse = tree.nodes.new("ShaderNodeBsdfDiffuse")  # Lambert, as SHADE
    tree.links.new(diffuse.outputs["BSDF"], tree.nodes["Material Output"].inputs["Surface"])
    node = tree.nodes.new("ShaderNodeTexImage")
    node.image = image
    node.interpolation = 'Linear'
    tree.links.new(node.outputs["Color"], diffuse.inputs["Color"])
    return material


def build_scene(width, height, reset=True):
    if reset:
        bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = True
    scene.view_settings.view_transform = 'Standard'
    world = compat.new_plain_world("World", (0.15, 0.15, 0.15))
    scene.world = world
    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(camera)
    camera.location = (0.0, -8.0, 0.0)
    camera.rotation_euler = (math.pi / 2, 0.0, 0.0)
    scene.camera = camera
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", 'SUN'))
    sun.data.energy = 2.5
    sun.data.angle = 0.0
    sun.rotation_euler = (math.radians(70), 0.0, math.radians(-20))
    scene.collection.objects.link(sun)
    mesh = bpy.data.meshes.new("Square")
    mesh.from_pydata([(-0.6, 0, -0.6), (0.6, 0, -0.6), (0.6, 0, 0.6), (-0.6, 0, 0.6)], [],
                     [(0, 1, 2, 3)])
    mesh.uv_layers.new(name="UVMap")
    square = bpy.data.objects.new("Square", mesh)
    scene.collection.objects.link(square)
    mesh.materials.append(checker_material())
    for frame, x in ((1, -2.5), (11, 2.5)):
        square.location = (x, 0.0, 0.0)
        square.keyframe_insert("location", frame=frame)
    for fcurve in compat.action_fcurves(square):
        for point in fcurve.keyframe_points:
            point.interpolation = 'LINEAR'
    scene.frame_set(6)
    # Cycles: a 1-frame box shutter centred on the frame, no denoising, a box pixel filter.
    scene.render.use_motion_blur = True
    scene.render.motion_blur_shutter = 1.0
    compat.motion_blur_settings(scene).motion_blur_position = 'CENTER'
    scene.cycles.use_denoising = False
    scene.cycles.filter_width = 1.0
    scene.cycles.pixel_filter_type = 'BOX'
    scene.cycles.max_bounces = 0
    square.cycles.use_motion_blur = True
    # impasto: the same shutter as a motion-blur effect with a flat weight curve.
    motion_operators.add_effect(square, 'MOTION_BLUR', frame_begin=-0.5, frame_end=0.5)
    square.impasto_motion.sample_count = 2  # linear motion: two samples are exact
    scene.impasto_motion.rays_per_pixel = '16'
    scene.impasto_motion.trace_time_step = 0.02
    return scene


def render(scene, engine, path):
    scene.render.engine = engine
    scene.render.image_settings.file_format = 'OPEN_EXR'
    scene.render.image_settings.color_depth = '32'
    scene.render.image_settings.color_mode = 'RGBA'
    scene.render.filepath = path
    started = time.monotonic()
    bpy.ops.render.render(write_still=True)
    seconds = time.monotonic() - started
    image = bpy.data.images.load(path, check_existing=False)
    pixels = np.empty(image.size[0] * image.size[1] * 4, np.float32)
    image.pixels.foreach_get(pixels)
    bpy.data.images.remove(image)
    return pixels.reshape(scene.render.resolution_y, scene.render.resolution_x, 4), seconds


def psnr(image, reference, where=None):
    """PSNR in dB of RGBA `image` against `reference` (values clipped to [0, 1]), over the
    pixels `where` (all by default)."""
    difference = (np.clip(image, 0, 1) - np.clip(reference, 0, 1)) ** 2
    error = np.mean(difference if where is None else difference[where])
    return math.inf if error == 0 else 10.0 * math.log10(1.0 / error)


def compare(width, height, cycles_samples, work, reset=True):
    """(psnr_db, psnr_covered_db, cycles_s, impasto_s, cycles pixels, impasto pixels) of one
    comparison (`reset`: start from factory settings)."""
    scene = build_scene(width, height, reset)
    scene.cycles.samples = cycles_samples
    scene.cycles.device = 'CPU'
    cycles, cycles_s = render(scene, 'CYCLES', os.path.join(work, "cycles.exr"))
    impasto, impasto_s = render(scene, 'IMPASTO', os.path.join(work, "impasto.exr"))
    # Premultiplied RGBA of both, over the whole frame and over the pixels either covers.
    covered = (cycles[..., 3] > 0) | (impasto[..., 3] > 0)
    return (psnr(impasto, cycles), psnr(impasto, cycles, covered), cycles_s, impasto_s, cycles,
            impasto)


def main():
    arguments = parse_arguments()
    os.makedirs(arguments.out, exist_ok=True)
    work = tempfile.mkdtemp()
    value, covered, cycles_s, impasto_s, _, _ = compare(arguments.width, arguments.height,
                                                        arguments.samples, work)
    print(f"cycles_s: {cycles_s:.2f}")
    print(f"impasto_s: {impasto_s:.2f}")
    print(f"psnr_db: {value:.2f}")
    print(f"psnr_covered_db: {covered:.2f}")
    output = os.path.join(arguments.out, "motion_cycles_comparison.png")
    paper = "0.93,0.91,0.86,1"
    panels = []
    for name in ("cycles", "impasto"):
        png = os.path.join(work, f"{name}.png")
        subprocess.run(["oiiotool", os.path.join(work, f"{name}.exr"), "--pattern",
                        f"constant:color={paper}", f"{arguments.width}x{arguments.height}", "4",
                        "--over", "--ch", "R,G,B", "--colorconvert", "linear", "sRGB", "-d",
                        "uint8", "-o", png], check=True)
        panels.append(png)
    subprocess.run(["oiiotool", *panels, "--mosaic:pad=4", "2x1", "-o", output], check=True)
    print(f"wrote {output}")


if __name__ == "__main__":
    main()
