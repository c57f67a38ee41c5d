"""A painted head: a few thousand brush strokes on and around a Suzanne proxy.

    blender -b --factory-startup --addons impasto --python samples/portrait_head.py -- --out DIR

(with BLENDER_USER_SCRIPTS=build/blender_scripts). Builds the scene from nothing, saves
DIR/portrait_head.blend and renders the front, three-quarter and profile views into
DIR/portrait_<view>.png with the IMPASTO engine. The saved file renders a 24-frame turntable
into DIR/turntable/frame_####.png (the add-on must be enabled for the IMPASTO engine):

    blender -b DIR/portrait_head.blend --addons impasto -a
"""
import argparse
import math
import os
import sys

import bpy
import numpy as np
from mathutils import Vector

from impasto import api, compat

HEAD_CENTER = Vector((0.0, 0.0, 0.1))
LIGHT_DIRECTION = np.array((-0.5, -0.6, 0.62)) / np.linalg.norm((-0.5, -0.6, 0.62))
SKIN_LIT = np.array((0.85, 0.42, 0.24))
SKIN_SHADOW = np.array((0.10, 0.045, 0.085))
CHEEK = np.array((0.62, 0.12, 0.09))
EYE_WHITE = np.array((0.75, 0.72, 0.62))
PUPIL = np.array((0.02, 0.02, 0.04))
HAIR_COLORS = np.array(((0.09, 0.05, 0.03), (0.16, 0.09, 0.05), (0.28, 0.16, 0.08)))


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--surface-strokes", type=int, default=4200)
    parser.add_argument("--hair-strokes", type=int, default=300)
    parser.add_argument("--resolution-percentage", type=int, default=100)
    parser.add_argument("--seed", type=int, default=2024)
    return parser.parse_args(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])


def make_proxy():
    bpy.ops.mesh.primitive_monkey_add(size=2.0, location=(0.0, 0.0, 0.0))
    proxy = bpy.context.active_object
    proxy.name = "Head proxy"
    subdivision = proxy.modifiers.new("Subdivision", 'SUBSURF')
    subdivision.levels = subdivision.render_levels = 2
    bpy.ops.object.shade_smooth()
    return proxy


def sample_surface(proxy, count, rng):
    """`count` area-uniform points on the evaluated (subdivided) proxy, with smooth normals."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    mesh = proxy.evaluated_get(depsgraph).to_mesh()
    mesh.calc_loop_triangles()
    vertices = np.empty(len(mesh.vertices) * 3)
    mesh.vertices.foreach_get("co", vertices)
    vertices = vertices.reshape(-1, 3)
    normals = np.empty(len(mesh.vertices) * 3)
    mesh.vertices.foreach_get("normal", normals)
    normals = normals.reshape(-1, 3)
    triangles = np.empty(len(mesh.loop_triangles) * 3, np.int32)
    mesh.loop_triangles.foreach_get("vertices", triangles)
    triangles = triangles.reshape(-1, 3)
    proxy.evaluated_get(depsgraph).to_mesh_clear()

    corners = vertices[triangles]
    areas = 0.5 * np.linalg.norm(np.cross(corners[:, 1] - corners[:, 0],
                                          corners[:, 2] - corners[:, 0]), axis=1)
    chosen = rng.choice(len(triangles), count, p=areas / areas.sum())
    weights = rng.dirichlet((1.0, 1.0, 1.0), count)
    points = np.einsum("ij,ijk->ik", weights, corners[chosen])
    point_normals = np.einsum("ij,ijk->ik", weights, normals[triangles[chosen]])
    point_normals /= np.linalg.norm(point_normals, axis=1, keepdims=True)
    matrix = np.array(proxy.matrix_world)
    return points @ matrix[:3, :3].T + matrix[:3, 3], point_normals @ matrix[:3, :3].T


def surface_strokes(points, normals, rng):
    """Short dabs along the surface: a curved path in each point's tangent plane, following a
    flow field that wraps around the head, lifted slightly off the surface."""
    up = np.array((0.0, 0.0, 1.0))
    around = np.cross(up, normals)
    around /= np.maximum(np.linalg.norm(around, axis=1, keepdims=True), 1e-6)
    angle = rng.normal(0.0, 0.5, len(points)) + 0.6 * np.sin(3.0 * points[:, 2])
    tangent_up = np.cross(normals, around)
    direction = np.cos(angle)[:, None] * around + np.sin(angle)[:, None] * tangent_up
    length = rng.uniform(0.08, 0.2, len(points))
    bend = rng.normal(0.0, 0.25, len(points))
    t = np.linspace(-0.5, 0.5, 5)
    strokes = []
    for i in range(len(points)):
        side = np.cross(normals[i], direction[i])
        path = (points[i] + 0.012 * normals[i] +
                np.outer(t * length[i], direction[i]) +
                np.outer((t ** 2 - 0.25) * bend[i] * length[i], side) +
                np.outer(-(t ** 2) * 0.3 * length[i] ** 2, normals[i]))
        strokes.append(path)
    return strokes


def surface_colors(points, normals, rng):
    """Painterly skin: warm lit side, cool purple shadows, red cheeks, dark eye sockets."""
    light = np.clip(normals @ LIGHT_DIRECTION, 0.0, 1.0)
    shade = 0.15 + 0.85 * light ** 0.8
    colors = SKIN_SHADOW + (SKIN_LIT - SKIN_SHADOW) * shade[:, None]
    # Cheeks: below and beside the eyes on the front.
    for cheek_x in (-0.55, 0.55):
        distance = np.linalg.norm(points - (cheek_x, -0.7, -0.15), axis=1)
        weight = np.clip(1.0 - distance / 0.4, 0.0, 1.0)[:, None] * 0.6
        colors = colors * (1.0 - weight) + CHEEK * weight * (0.5 + 0.5 * shade[:, None])
    # Eyes: the most forward surface points of the upper face, one per side.
    for side in (-1.0, 1.0):
        candidates = np.flatnonzero((points[:, 2] > 0.05) & (side * points[:, 0] > 0.15))
        pupil = points[candidates[np.argmin(points[candidates, 1])]]
        distance = np.linalg.norm(points - pupil, axis=1)
        eye = np.clip(1.0 - distance / 0.2, 0.0, 1.0)[:, None] ** 0.5
        colors = colors * (1.0 - eye) + EYE_WHITE * (0.4 + 0.6 * shade[:, None]) * eye
        colors[distance < 0.07] = PUPIL
    colors *= rng.uniform(0.85, 1.15, (len(points), 1))
    colors += rng.normal(0.0, 0.03, colors.shape)
    return np.clip(colors, 0.0, 1.0), shade


def hair_strokes(points, normals, rng):
    """Off-surface strands rising from the crown and falling backwards."""
    strokes = []
    for point, normal in zip(points, normals):
        steps = rng.integers(8, 13)
        backward = np.array((rng.normal(0.0, 0.3), 1.0, -0.2))
        position = point + 0.02 * normal
        velocity = 0.05 * normal + 0.02 * backward
        path = []
        for _ in range(steps):
            path.append(position.copy())
            position = position + velocity
            velocity = velocity * 0.95 + np.array((0.0, 0.006, -0.012)) + rng.normal(0, 0.004, 3)
        strokes.append(np.array(path))
    return strokes


def look_at(obj, target):
    direction = Vector(target) - obj.location
    obj.rotation_euler = direction.to_track_quat('-Z', 'Y').to_euler()


def add_camera(scene, name, location, parent=None):
    camera = bpy.data.objects.new(name, bpy.data.cameras.new(name))
    scene.collection.objects.link(camera)
    camera.data.lens = 50.0
    camera.location = location
    look_at(camera, HEAD_CENTER if parent is None else HEAD_CENTER - parent.location)
    camera.parent = parent
    return camera


def add_turntable(scene):
    pivot = bpy.data.objects.new("Turntable pivot", None)
    scene.collection.objects.link(pivot)
    pivot.location = HEAD_CENTER
    pivot.rotation_euler = (0.0, 0.0, 0.0)
    pivot.keyframe_insert("rotation_euler", index=2, frame=1)
    pivot.rotation_euler.z = 2.0 * math.pi
    pivot.keyframe_insert("rotation_euler", index=2, frame=25)  # frame 25 = frame 1 again
    for fcurve in compat.action_fcurves(pivot):
        for key in fcurve.keyframe_points:
            key.interpolation = 'LINEAR'
    camera = add_camera(scene, "Turntable camera", (0.0, -7.0, 0.3), parent=pivot)
    camera.location = (0.0, -7.0, 0.2)
    look_at(camera, (0.0, 0.0, 0.0))
    return camera


def main():
    arguments = parse_arguments()
    out_dir = os.path.abspath(arguments.out)
    os.makedirs(out_dir, exist_ok=True)
    rng = np.random.default_rng(arguments.seed)

    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = 'IMPASTO'
    scene.render.resolution_x, scene.render.resolution_y = 960, 720
    scene.render.resolution_percentage = arguments.resolution_percentage
    scene.render.film_transparent = False
    scene.render.image_settings.file_format = 'PNG'
    scene.view_settings.view_transform = 'Standard'
    scene.world = compat.new_plain_world("Canvas", (0.30, 0.26, 0.19))
    scene.frame_start, scene.frame_end = 1, 24

    proxy = make_proxy()
    front = add_camera(scene, "Front", (0.0, -7.0, 0.3))
    three_quarter = add_camera(scene, "Three-quarter", (4.6, -5.3, 0.8))
    profile = add_camera(scene, "Profile", (7.0, 0.0, 0.3))
    turntable = add_turntable(scene)
    bpy.context.view_layer.update()

    layer = api.new_stroke_layer("Head strokes", proxy=proxy)
    # The proxy is not rigged, and its Subdivision modifier changes its vertex count: the
    # strokes follow its object transform only.
    layer.impasto.follow_proxy_deformation = False
    points, normals = sample_surface(proxy, arguments.surface_strokes, rng)
    colors, shade = surface_colors(points, normals, rng)
    order = np.argsort(shade + rng.normal(0.0, 0.1, len(shade)))  # dark underpainting first
    strokes = surface_strokes(points[order], normals[order], rng)
    count = len(strokes)
    taper = [np.array((0.6, 0.9, 1.0, 0.9, 0.6))] * count
    api.add_strokes(layer, strokes, width_px=rng.uniform(9.0, 16.0, count), camera=front,
                    color=colors[order], pressure=taper, pressure_width=0.5, spacing=0.12,
                    flow=rng.uniform(0.6, 0.9, count), jitter_rotation=0.4, jitter_width=0.15,
                    jitter_flow=0.2, seed=rng.integers(0, 2**32, count))

    crown = (normals[:, 2] > 0.55) & (points[:, 1] > -0.5)
    crown_points, crown_normals = points[crown], normals[crown]
    picks = rng.choice(len(crown_points), arguments.hair_strokes)
    hair = hair_strokes(crown_points[picks], crown_normals[picks], rng)
    api.add_strokes(layer, hair, width_px=rng.uniform(3.0, 6.0, len(hair)), camera=front,
                    color=HAIR_COLORS[rng.integers(0, len(HAIR_COLORS), len(hair))] *
                    rng.uniform(0.8, 1.2, (len(hair), 1)),
                    spacing=0.15, flow=0.85, jitter_width=0.2,
                    seed=rng.integers(0, 2**32, len(hair)))

    for camera, name in ((front, "front"), (three_quarter, "three_quarter"), (profile, "profile")):
        scene.camera = camera
        scene.render.filepath = os.path.join(out_dir, f"portrait_{name}.png")
        bpy.ops.render.render(write_still=True)

    scene.camera = turntable
    scene.render.filepath = "//turntable/frame_####"
    bpy.ops.wm.save_as_mainfile(filepath=os.path.join(out_dir, "portrait_head.blend"))
    print(f"portrait_head: {len(strokes) + len(hair)} strokes; wrote {out_dir}")


main()
