"""Per-frame cost of the add-on's animation path inside Blender (not a test: prints
`name: value` lines like the benchmarks of tests/bench).

    BLENDER_USER_SCRIPTS=build/blender_scripts blender -b --factory-startup --addons impasto \
        --python tests/blender/bench_animation_frame.py

10 layers x 2000 strokes x 10 points (200k points) on an armature-deformed proxy, each layer
with 3 configuration keys (opacity and positions); gather_strokes (what the render and the
viewport call per frame) timed with and without the animation (follow off, no keys).
"""
import math
import os
import sys
import time

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_skinning import bend, cylinder_proxy, two_bone_rig  # noqa: E402
from impasto import api  # noqa: E402
from impasto.animation import configuration  # noqa: E402
from impasto.strokes.export import gather_strokes  # noqa: E402

LAYERS, STROKES, POINTS, REPEATS = 10, 2000, 10, 7


def median_seconds(function):
    times = []
    for _ in range(REPEATS):
        started = time.perf_counter()
        function()
        times.append(time.perf_counter() - started)
    return float(np.median(times))


def main():
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    proxy = cylinder_proxy(scene, around=64, rings=81)  # 5184 vertices
    armature = two_bone_rig(scene, proxy)
    configuration.add_dimension(scene, armature, 'pose.bones["upper"].rotation_euler[0]')
    armature.pose.bones["upper"].rotation_mode = 'XYZ'
    rng = np.random.default_rng(1)
    layers = []
    for number in range(LAYERS):
        layer = api.new_stroke_layer(f"Layer{number}", proxy=proxy)
        angles = rng.uniform(0, 2 * math.pi, STROKES)[:, None] + np.linspace(0, 0.3, POINTS)
        z = rng.uniform(-0.9, 0.9, STROKES)[:, None] + np.zeros(POINTS)
        points = np.stack([0.55 * np.cos(angles), 0.55 * np.sin(angles), z], axis=2)
        api.add_strokes(layer, list(points), radius=0.01)
        base = api.read_strokes(layer)["position"].astype(np.float64)
        for key, angle in enumerate((0.0, 0.5, 1.0)):
            bend(armature, angle)
            configuration.key_configuration(layer, scene, opacity=0.3 + 0.3 * key,
                                            positions=base + rng.normal(0, 0.01, base.shape))
        layers.append(layer)
    bend(armature, 0.7)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    animated = median_seconds(lambda: gather_strokes(depsgraph))
    for layer in layers:
        layer.impasto.follow_proxy_deformation = False
        layer.impasto.configuration_keys.clear()
        layer.update_tag()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    static = median_seconds(lambda: gather_strokes(depsgraph))
    print(f"addon_points: {LAYERS * STROKES * POINTS}")
    print(f"addon_gather_animated_ms: {animated * 1e3:.1f}")
    print(f"addon_gather_static_ms: {static * 1e3:.1f}")
    print(f"addon_animation_overhead_ms: {(animated - static) * 1e3:.1f}")


main()
