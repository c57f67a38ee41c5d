"""The compositing order conflict of thesis Figure 2.9, rendered four ways side by side.

    BLENDER_USER_SCRIPTS=build/blender_scripts blender -b --factory-startup --addons impasto \
        --python samples/compositing_orders.py -- --out samples

Two planes, A in front of B, both tilted away from the camera; strokes painted in the order
yellow (on A), red (on B), purple (on A), blue (on B), so that on each plane the later colour
crosses over the earlier one and plane A hides part of plane B. Writes
OUT/compositing_orders.png, left to right:
  paint order   strokes in the order painted: blue, painted last, wrongly covers plane A;
  depth order   splats by depth: crossing strokes on one plane z-fight splat by splat;
  depth offset  Eq. 2.3 with an offset chosen for this scene: right here, but the offset
                must stay below the planes' separation and above the splat depth noise;
  mixed order   §2.2.5 (d = 0.2, gamma = 0.5): paint order within each plane, depth order
                between them, with no parameter tied to the stroke count.
"""
import argparse
import math
import os
import shutil
import subprocess
import sys
import tempfile

import bpy
import numpy as np

from impasto import api, compat

YELLOW, RED, PURPLE, BLUE = (0.95, 0.8, 0.1), (0.85, 0.12, 0.08), (0.45, 0.12, 0.6), (0.1, 0.3, 0.9)
FONT = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
PANELS = (  # (label, method, render settings)
    ("paint order", 'DEPTH_OFFSET', {"depth_offset_per_stroke": 1.0}),
    ("depth order", 'DEPTH_OFFSET', {"depth_offset_per_stroke": 0.0}),
    ("depth offset", 'DEPTH_OFFSET', {"depth_offset_per_stroke": 0.005}),
    ("mixed order", 'MIXED_ORDER', {"paint_order_window": 0.2, "smoothing": 0.5}),
)


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="output directory")
    return parser.parse_args(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])


def plane_depth(plane, x):
    """y (the viewing axis) of a point at x on plane 'A' or 'B': both tilted by 0.35 per unit."""
    return (-0.4 if plane == 'A' else 0.6) + 0.35 * x


def stroke(plane, start, end, count=40):
    """Points of a straight stroke on `plane` from (x, z) `start` to `end`."""
    t = np.linspace(0.0, 1.0, count)[:, None]
    xz = np.asarray(start) * (1.0 - t) + np.asarray(end) * t
    return np.column_stack((xz[:, 0], plane_depth(plane, xz[:, 0]), xz[:, 1]))


def build_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = 'IMPASTO'
    scene.render.resolution_x, scene.render.resolution_y = 360, 300
    scene.render.film_transparent = False
    scene.world = compat.new_plain_world("Paper", (0.92, 0.9, 0.85))
    scene.view_settings.view_transform = 'Standard'  # the paint colours as given
    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(camera)
    camera.location = (0.0, -6.0, 0.0)
    camera.rotation_euler = (math.pi / 2, 0.0, 0.0)
    camera.data.lens = 45.0
    scene.camera = camera
    bpy.context.view_layer.update()

    layer = api.new_stroke_layer(name="Two planes", collection=scene.collection)
    # Plane A spans x in [-1.6, 0.4], plane B x in [-0.4, 1.6]: they overlap in the middle.
    horizontal_z = np.linspace(-0.9, 0.9, 6)
    paint = (
        (YELLOW, [stroke('A', (-1.5, z), (0.35, z + 0.1)) for z in horizontal_z]),
        (RED, [stroke('B', (-0.35, z + 0.08), (1.5, z - 0.05)) for z in horizontal_z]),
        (PURPLE, [stroke('A', (x, -1.1), (x + 0.15, 1.1)) for x in np.linspace(-1.35, 0.25, 5)]),
        (BLUE, [stroke('B', (x, -1.1), (x - 0.1, 1.1)) for x in np.linspace(-0.3, 1.4, 5)]),
    )
    for color, strokes in paint:
        api.add_strokes(layer, strokes, radius=0.13, color=color, spacing=0.15, flow=1.0)
    return scene


def render_panel(scene, path, method, settings):
    scene.impasto.method = method
    for name, value in settings.items():
        setattr(scene.impasto, name, value)
    scene.render.image_settings.file_format = 'PNG'
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)


def main():
    arguments = parse_arguments()
    os.makedirs(arguments.out, exist_ok=True)
    scene = build_scene()
    work = tempfile.mkdtemp()
    panels = []
    for index, (label, method, settings) in enumerate(PANELS):
        path = os.path.join(work, f"panel_{index}.png")
        render_panel(scene, path, method, settings)
        if os.path.exists(FONT):
            labelled = os.path.join(work, f"labelled_{index}.png")
            subprocess.run(["oiiotool", path, f"--text:x=12:y=28:size=22:color=0,0,0:font={FONT}",
                            label, "-o", labelled], check=True)
            path = labelled
        panels.append(path)
    output = os.path.join(arguments.out, "compositing_orders.png")
    subprocess.run(["oiiotool", *panels, "--mosaic:pad=4", f"{len(panels)}x1", "-o", output],
                   check=True)
    shutil.rmtree(work)
    print(f"wrote {output}")


if __name__ == "__main__":
    main()
