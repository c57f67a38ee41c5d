"""A frame renders the same alone as inside an animation."""
import os

import bpy
import numpy as np

from impasto import api
from helpers import add_camera, random_strokes, read_image


def test_frame_alone_equals_frame_in_animation(scene, tmp_path):
    rng = np.random.default_rng(5)
    camera = add_camera(scene)
    camera.keyframe_insert("location", frame=1)
    camera.location = (1.0, -4.0, 0.5)
    camera.keyframe_insert("location", frame=10)

    proxy = bpy.data.objects.new("Proxy", bpy.data.meshes.new("Proxy"))
    scene.collection.objects.link(proxy)
    proxy.keyframe_insert("rotation_euler", frame=1)
    proxy.rotation_euler = (0.0, 0.0, 1.2)
    proxy.keyframe_insert("rotation_euler", frame=10)
    layer = api.new_stroke_layer(proxy=proxy)
    api.add_strokes(layer, random_strokes(rng, 150), radius=0.07,
                    color=rng.uniform(0.1, 1.0, (150, 3)), jitter_rotation=0.5,
                    jitter_width=0.3, jitter_flow=0.3, seed=rng.integers(0, 2**32, 150))

    render = scene.render
    render.image_settings.file_format = 'OPEN_EXR'
    render.image_settings.color_depth = '32'
    render.image_settings.color_mode = 'RGBA'
    scene.frame_start, scene.frame_end = 1, 10

    scene.frame_set(5)
    render.filepath = str(tmp_path / "still.exr")
    bpy.ops.render.render(write_still=True)

    render.filepath = str(tmp_path / "animation" / "frame_####")
    bpy.ops.render.render(animation=True)

    still = read_image(str(tmp_path / "still.exr"))
    in_animation = read_image(os.path.join(tmp_path, "animation", "frame_0005.exr"))
    assert still[:, :, 3].max() > 0.5, "frame 5 shows strokes"
    assert np.array_equal(still.view(np.uint32), in_animation.view(np.uint32))
    # The animation moves: frame 5 differs from frame 1.
    first = read_image(os.path.join(tmp_path, "animation", "frame_0001.exr"))
    assert not np.array_equal(first, in_animation)
