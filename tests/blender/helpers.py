"""Scene building and image reading for the tests in tests/blender."""
import math
import os

import bpy
import numpy as np

from impasto import api, compat


def add_camera(scene, location=(0.0, -5.0, 0.0), rotation=(math.pi / 2, 0.0, 0.0),
               orthographic=False, name="Camera"):
    """A camera looking from `location` (default: from -y towards the origin along +y)."""
    camera = bpy.data.objects.new(name, bpy.data.cameras.new(name))
    scene.collection.objects.link(camera)
    camera.location = location
    camera.rotation_euler = rotation
    if orthographic:
        camera.data.type = 'ORTHO'
        camera.data.ortho_scale = 4.0
    scene.camera = camera
    bpy.context.view_layer.update()
    return camera


def random_strokes(rng, count, points_per_stroke=5, spread=1.2, step=0.05):
    """`count` random short strokes (list of (N,3)) near the plane y = 0."""
    strokes = []
    for _ in range(count):
        start = rng.uniform(-spread, spread, 3) * (1.0, 0.1, 0.75)
        strokes.append(start + np.cumsum(rng.normal(0.0, step, (points_per_stroke, 3)), axis=0)
                       * (1.0, 0.1, 1.0))
    return strokes


def add_random_layer(scene, rng, count=100, **settings):
    layer = api.new_stroke_layer(collection=scene.collection)
    api.add_strokes(layer, random_strokes(rng, count), radius=settings.pop("radius", 0.06),
                    color=settings.pop("color", rng.uniform(0.1, 1.0, (count, 3))), **settings)
    return layer


def render_to(scene, path, file_format='OPEN_EXR'):
    """Renders the current frame to `path` (float EXR by default) and returns its pixels."""
    scene.render.image_settings.file_format = file_format
    if file_format == 'OPEN_EXR':
        scene.render.image_settings.color_depth = '32'
        scene.render.image_settings.exr_codec = 'ZIP'
    scene.render.image_settings.color_mode = 'RGBA'
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    return read_image(path)


def read_image(path):
    """(H, W, 4) float32 pixels of an image file, row 0 at the bottom."""
    assert os.path.exists(path), f"{path} was not written"
    image = bpy.data.images.load(path, check_existing=False)
    width, height = image.size
    pixels = np.empty(width * height * 4, np.float32)
    image.pixels.foreach_get(pixels)
    bpy.data.images.remove(image)
    return pixels.reshape(height, width, 4)


def write_depth_with_compositor(scene, directory):
    """Adds a File Output node writing the Depth pass as a float EXR into `directory`;
    returns the path it writes for the current frame."""
    scene.view_layers[0].use_pass_z = True
    tree = compat.compositor_node_tree(scene)
    render_layers = next(node for node in tree.nodes if node.type == 'R_LAYERS')
    file_output, file_input, path_of_frame = compat.add_file_output(tree, directory, "depth_")
    file_output.format.color_depth = '32'
    file_output.format.color_mode = 'RGB'
    tree.links.new(render_layers.outputs["Depth"], file_input)
    return path_of_frame(scene.frame_current)
