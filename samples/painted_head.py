"""A painted head: a scripted painting session with the real embedding tools (thesis ch. 3).

    BLENDER_USER_SCRIPTS=build/blender_scripts blender -b --factory-startup --addons impasto \\
        --python samples/painted_head.py -- --out DIR [--strokes N] [--resolution-percentage P]

Builds a closed head proxy (a deformed icosphere), sculpts its nose with one Sculpt Outward
stroke painted in the front view, then paints the head as an artist would: in several camera
views, short 2D dabs that follow the form, embedded by the Level Set tool with a random level
offset per stroke; hair strokes (Hair tool) on the crown and the back of the head; feather
strokes (Feather tool) for a beard. Every stroke is a 2D path in a 960x720 view's pixel frame
given to `impasto.paint.operators.embed`, exactly what the viewport tools do with a mouse
drag. Prints the embedding timings, saves DIR/painted_head.blend (IMPASTO, Mixed Order) and
renders DIR/painted_head_<view>.png for the front, three-quarter and profile views.
"""
import argparse
import math
import os
import sys
import time
import types

import bpy
import numpy as np
from mathutils import Vector

import impasto
from impasto import api, compat
from impasto.render.camera import camera_from_object
from impasto.paint import canvas_cache
from impasto.paint.operators import embed

WIDTH, HEIGHT = 960, 720
LENS_MM = 65.0
HAIR_END_LEVELS = (0.1, 0.15)   # Hair strokes go from level 0 to a level in this range
BEARD_END_LEVELS = (0.03, 0.07)  # Feather strokes likewise
MIN_FACING = 0.12  # dabs start where the surface faces the view at least this much (cosine)
# Hair roots face the view more: a root's ray that grazes the scalp may miss level 0 (sphere
# tracing gives up), and a strand with a free root loops off the head.
MIN_HAIR_FACING = 0.35
DEFAULT_STROKES = 14500
LIGHT_DIRECTION = np.array((-0.5, -0.6, 0.62)) / np.linalg.norm((-0.5, -0.6, 0.62))
SKIN_LIT = np.array((0.85, 0.42, 0.24))
SKIN_SHADOW = np.array((0.10, 0.045, 0.085))
CHEEK = np.array((0.62, 0.12, 0.09))
LIPS = np.array((0.45, 0.07, 0.07))
EYE_WHITE = np.array((0.72, 0.68, 0.58))
IRIS = np.array((0.10, 0.06, 0.03))
BROW = np.array((0.07, 0.04, 0.025))
HAIR_COLORS = np.array(((0.06, 0.035, 0.02), (0.13, 0.07, 0.035), (0.24, 0.13, 0.06)))
BEARD_COLORS = np.array(((0.05, 0.03, 0.02), (0.11, 0.06, 0.03), (0.19, 0.10, 0.05)))
EYE_CENTERS = np.array(((-0.30, -0.80, 0.13), (0.30, -0.80, 0.13)))

# Paint views: name, camera location (all look at the head's centre). The session paints the
# far views first and the front last, as an artist finishes the face.
VIEWS = (("back", (0.0, 7.0, 0.9)),
         ("top", (0.0, -2.6, 6.5)),
         ("profile_left", (-7.0, 0.0, 0.3)),
         ("profile", (7.0, 0.0, 0.3)),
         ("three_quarter_left", (-4.8, -5.1, 0.7)),
         ("three_quarter", (4.8, -5.1, 0.7)),
         ("front", (0.0, -7.0, 0.3)))
RENDER_VIEWS = ("front", "three_quarter", "profile")
# Dabs per view at the default stroke count: skin, detail (eyes, brows, lips), hair, beard.
PLAN = {"back": (500, 0, 700, 0),
        "top": (350, 0, 600, 0),
        "profile_left": (900, 0, 450, 200),
        "profile": (900, 0, 450, 200),
        "three_quarter_left": (1500, 250, 350, 250),
        "three_quarter": (1500, 250, 350, 250),
        "front": (2900, 650, 300, 350)}


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--strokes", type=int, default=DEFAULT_STROKES,
                        help="number of painted dabs (the session plan is scaled to it)")
    parser.add_argument("--resolution-percentage", type=int, default=100,
                        help="render size in percent of 960x720 (painting is always 960x720)")
    parser.add_argument("--seed", type=int, default=2025)
    parser.add_argument("--no-render", action="store_true", help="build and save only")
    return parser.parse_args(argv)


# --- the proxy -----------------------------------------------------------------------------

def bump(points, center, radius):
    """Smooth bump exp(-|p - c|^2 / (2 r^2)) at each point."""
    return np.exp(-np.sum((points - center) ** 2, axis=1) / (2.0 * radius ** 2))


def head_shape(unit):
    """Deforms points of the unit sphere (V,3) into a head: an elongated skull, a narrower
    jaw with a slight chin, cheekbones, a brow and smooth dents for the eye sockets. Only the
    vertices move, so the icosphere stays closed and manifold."""
    x, y, z = unit.T
    jaw = np.clip(-z, 0.0, 1.0) ** 1.5
    back = np.clip(y, 0.0, 1.0) * np.clip(z + 0.3, 0.0, 1.3)
    shaped = np.stack((x * 0.80 * (1.0 - 0.28 * jaw),
                       y * 0.95 * (1.0 - 0.12 * jaw * (y > 0)) * (1.0 + 0.14 * back),
                       z * 1.08 + 0.06 * back), axis=1)
    normal = shaped / np.linalg.norm(shaped, axis=1, keepdims=True)
    push = (0.10 * bump(shaped, (0.0, -0.80, -0.80), 0.16)           # chin
            + 0.035 * bump(shaped, (-0.45, -0.66, -0.06), 0.14)      # cheekbones
            + 0.035 * bump(shaped, (0.45, -0.66, -0.06), 0.14)
            + 0.04 * bump(shaped, (0.0, -0.92, 0.33), 0.22)          # brow
            + 0.03 * bump(shaped, (0.0, -0.86, -0.46), 0.12)         # mouth
            - 0.085 * bump(shaped, EYE_CENTERS[0] + (0, -0.1, 0), 0.11)  # eye sockets
            - 0.085 * bump(shaped, EYE_CENTERS[1] + (0, -0.1, 0), 0.11))
    return shaped + push[:, None] * normal


def make_proxy(scene):
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=5, radius=1.0, location=(0, 0, 0))
    proxy = bpy.context.active_object
    proxy.name = "Head proxy"
    mesh = proxy.data
    vertices = np.empty(len(mesh.vertices) * 3)
    mesh.vertices.foreach_get("co", vertices)
    vertices = vertices.reshape(-1, 3)
    unit = vertices / np.linalg.norm(vertices, axis=1, keepdims=True)
    mesh.vertices.foreach_set("co", head_shape(unit).ravel())
    mesh.update()
    bpy.ops.object.shade_smooth()
    # The impasto engine never draws proxies; it must stay enabled for rendering so that the
    # strokes can follow its (evaluated) deformation.
    proxy.display_type = 'WIRE'
    scene.impasto_paint.proxy = proxy
    return proxy


def check_closed(proxy, depsgraph):
    vertices, triangles = canvas_cache.proxy_arrays(proxy, depsgraph)
    topology = impasto.core_module.require().ProxyMesh(vertices, triangles).topology
    if not topology.closed_manifold:
        raise RuntimeError(f"head proxy is not closed: {topology.describe()}")
    return len(triangles)


# --- cameras -------------------------------------------------------------------------------

def add_camera(scene, name, location):
    camera = bpy.data.objects.new(name, bpy.data.cameras.new(name))
    scene.collection.objects.link(camera)
    camera.data.lens = LENS_MM
    camera.location = location
    direction = Vector((0.0, 0.0, 0.0)) - camera.location
    camera.rotation_euler = direction.to_track_quat('-Z', 'Y').to_euler()
    return camera


# --- where to paint ------------------------------------------------------------------------

def surface_samples(field, triangles, count, rng):
    """`count` area-uniform points on the sculpted zero level set with their unit normals."""
    vertices = np.asarray(field.display_vertices())
    corners = vertices[triangles]
    areas = 0.5 * np.linalg.norm(np.cross(corners[:, 1] - corners[:, 0],
                                          corners[:, 2] - corners[:, 0]), axis=1)
    chosen = rng.choice(len(triangles), count, p=areas / areas.sum())
    weights = rng.dirichlet((1.0, 1.0, 1.0), count)
    points = np.einsum("ij,ijk->ik", weights, corners[chosen])
    _, gradient = field.sample(points)
    gradient = np.asarray(gradient)
    return points, gradient / np.linalg.norm(gradient, axis=1, keepdims=True)


def visible(field, eye, points, normals):
    """Facing factor (0 where hidden or back-facing) of surface points seen from `eye`. Only
    front-facing points are traced, from the head's bounding sphere on."""
    offset = points - eye
    distance = np.linalg.norm(offset, axis=1)
    direction = offset / distance[:, None]
    facing = -np.einsum("ij,ij->i", normals, direction)
    front = np.flatnonzero(facing > 0.05)
    start = max(0.0, float(np.linalg.norm(eye)) - 1.8)
    hit = np.asarray(field.sphere_trace(np.repeat(eye[None], len(front), 0), direction[front],
                                        t_min=start, t_max=2.0 * distance.max(),
                                        tolerance=1e-4, max_steps=128))
    seen = np.zeros(len(points), bool)
    seen[front] = np.isfinite(hit) & (np.abs(hit - distance[front]) < 0.02)
    return np.where(seen, facing, 0.0)


def around_angle(points):
    """Angle around the vertical axis: 0 at the front (-y), +-pi at the back."""
    return np.arctan2(points[:, 0], -points[:, 1])


def hair_weight(points):
    """1 on the scalp (crown, sides above the ears, back of the head), 0 on the face."""
    phi = np.abs(around_angle(points))
    hairline = 0.52 - 0.95 * np.clip((phi - 0.55) / 2.2, 0.0, 1.0)
    return np.clip((points[:, 2] - hairline) / 0.08, 0.0, 1.0)


def beard_weight(points):
    """1 on the chin, jaw and sideburns, 0 elsewhere (lips stay bare)."""
    phi = np.abs(around_angle(points))
    beardline = -0.62 + 0.5 * np.clip((phi - 0.35) / 0.9, 0.0, 1.0)
    front = np.clip((1.9 - phi) / 0.3, 0.0, 1.0)
    lips = bump(points * (1.0, 1.0, 1.8), (0.0, -0.9, -0.47 * 1.8), 0.13)
    return np.clip((beardline - points[:, 2]) / 0.08, 0.0, 1.0) * front * (1.0 - lips)


def skin_colors(points, normals, rng):
    """Painterly skin: warm lit side, cool purple shadows, red cheeks, nose and lips, eyes,
    brows; dark hair colour under the hair and beard."""
    light = np.clip(normals @ LIGHT_DIRECTION, 0.0, 1.0)
    shade = 0.15 + 0.85 * light ** 0.8
    colors = SKIN_SHADOW + (SKIN_LIT - SKIN_SHADOW) * shade[:, None]

    def mix(target, weight):
        nonlocal colors
        colors = colors * (1.0 - weight[:, None]) + target * weight[:, None]

    for side in (-1.0, 1.0):
        mix(CHEEK * (0.5 + 0.5 * shade[:, None]), 0.5 * bump(points, (side * 0.5, -0.7, -0.2), 0.15))
    mix(CHEEK * (0.6 + 0.5 * shade[:, None]), 0.5 * bump(points, (0.0, -1.1, -0.12), 0.07))
    mix(LIPS * (0.6 + 0.6 * shade[:, None]), np.clip(1.6 * bump(points * (1, 1, 2.2),
                                                              (0, -0.9, -0.47 * 2.2), 0.11), 0, 1))
    mix(SKIN_SHADOW, 0.8 * bump(points * (1, 1, 2.5), (0, -0.9, -0.40 * 2.5), 0.06))  # under nose
    for center in EYE_CENTERS:
        socket = bump(points, center, 0.13)
        mix(SKIN_SHADOW * 1.3, 0.6 * socket)
        stretched = (points - center) * (1.0, 1.0, 2.2)
        eye = np.exp(-np.sum(stretched ** 2, axis=1) / (2 * 0.07 ** 2))
        mix(EYE_WHITE * (0.45 + 0.55 * shade[:, None]), np.clip(1.5 * eye, 0, 1))
        mix(IRIS, np.clip(2.0 * bump(points, center, 0.035), 0, 1))
        brow = np.exp(-np.sum(((points - center - (0, -0.06, 0.17)) * (0.8, 1.0, 3.5)) ** 2,
                              axis=1) / (2 * 0.09 ** 2))
        mix(BROW, np.clip(1.4 * brow, 0, 1))
    mix(HAIR_COLORS[0] * (0.7 + 0.6 * shade[:, None]), hair_weight(points))
    mix(BEARD_COLORS[1] * (0.7 + 0.6 * shade[:, None]), 0.9 * beard_weight(points))
    colors *= rng.uniform(0.85, 1.15, (len(points), 1))
    colors *= rng.normal(1.0, 0.05, colors.shape)
    return np.clip(colors, 0.0, 1.0), shade


def tangent_frame(points, normals):
    """Unit tangents around the head (horizontal) and up along it (vertical)."""
    up = np.array((0.0, 0.0, 1.0))
    around = np.cross(up, normals)
    around /= np.maximum(np.linalg.norm(around, axis=1, keepdims=True), 1e-6)
    return around, np.cross(normals, around)


def dab_path(camera, point, direction, length_px, world_per_px, bend_px, rng, count):
    """A 2D dab: the projection of a short curve along `direction` on the surface around
    `point`, `length_px` long, with an arc of `bend_px` and `count` points."""
    t = np.linspace(-0.5, 0.5, count)
    curve = point + np.outer(t * length_px * world_per_px, direction)
    pixels = np.asarray(camera.project(curve))[:, :2]
    chord = pixels[-1] - pixels[0]
    side = np.array((-chord[1], chord[0])) / max(np.linalg.norm(chord), 1e-9)
    pixels = pixels + np.outer((0.25 - t ** 2) * 4.0 * bend_px, side)
    return pixels + rng.normal(0.0, 0.25, pixels.shape)


def dab_pressure(count, rng):
    t = np.linspace(0.0, 1.0, count)
    peak = rng.uniform(0.7, 1.0)
    pressure = peak * (0.45 + 0.55 * np.sin(math.pi * (0.1 + 0.8 * t)))
    return np.clip(pressure + rng.normal(0.0, 0.03, count), 0.05, 1.0)


class Session:
    """Embeds painted 2D paths and collects the strokes per layer and view, timing each tool."""

    def __init__(self, field, proxy, layers):
        self.field, self.proxy, self.layers = field, proxy, layers
        self.tool_seconds = {}
        self.tool_dabs = {}
        self.tool_strokes = {}
        self.skipped = 0
        self.pending = {name: [] for name in layers}

    def paint(self, layer, tool, camera, pixels, pressure, settings, width_px, seed, look):
        started = time.perf_counter()
        try:
            strokes = embed(tool, self.field, camera, pixels, pressure, settings, width_px, seed)
        except ValueError:
            strokes = []
        self.tool_seconds[tool] = self.tool_seconds.get(tool, 0.0) + time.perf_counter() - started
        self.tool_dabs[tool] = self.tool_dabs.get(tool, 0) + 1
        strokes = [s for s in strokes if len(s["position"]) >= 2]
        if not strokes:
            self.skipped += 1
            return
        self.tool_strokes[tool] = self.tool_strokes.get(tool, 0) + len(strokes)
        for stroke in strokes:
            self.pending[layer].append((stroke, look))

    def flush(self, camera):
        """Adds the strokes painted in one view to their layers (one call per layer)."""
        for name, items in self.pending.items():
            if not items:
                continue
            looks = [look for _, look in items]
            api.add_strokes(
                self.layers[name], [s["position"] for s, _ in items],
                radius=[s["world_radius"] for s, _ in items],
                pressure=[s["pressure"] for s, _ in items], camera=camera,
                color=np.array([look["color"] for look in looks]),
                width_px=np.array([look["width_px"] for look in looks]),
                flow=np.array([look["flow"] for look in looks]),
                pressure_width=0.6, pressure_flow=0.3, spacing=0.12,
                jitter_rotation=0.4, jitter_width=0.15, jitter_flow=0.2,
                seed=np.array([look["seed"] for look in looks], np.int64))
            items.clear()


def evenly_spaced(points, spacing):
    """The polyline resampled at about `spacing` along its length. The sculpted canvas's
    Lipschitz bound grows with |K_(i+1) - K_i| / segment length, so the very short segments
    refinement can leave would make sphere tracing crawl; even spacing keeps the bound low."""
    lengths = np.linalg.norm(np.diff(points, axis=0), axis=1)
    arc = np.concatenate(([0.0], np.cumsum(lengths)))
    samples = np.linspace(0.0, arc[-1], max(2, int(math.ceil(arc[-1] / spacing)) + 1))
    return np.stack([np.interp(samples, arc, points[:, k]) for k in range(3)], axis=1)


def sculpt_nose(proxy, field, front_camera, depsgraph):
    """The one sculpted feature: a Sculpt Outward stroke painted down the middle of the face
    in the front view, from the brow to the tip (bridge narrow, tip wide)."""
    settings = types.SimpleNamespace(level=0.0, offset_mode='NONE', offset_amplitude=0.0,
                                     level_start=0.0, level_end=0.1)
    # Moderate strengths on wide radii: K = d R / C(d R, R) grows without bound as d -> 1, and
    # with it the Lipschitz bound that sphere tracing (so every later stroke) steps by.
    for top, bottom, radius, strength in (((0.0, -1.0, 0.10), (0.0, -1.0, -0.20), 0.17, 0.4),
                                          ((0.0, -1.0, -0.14), (0.0, -1.0, -0.25), 0.21, 0.45)):
        ends = np.asarray(front_camera.project(np.array((top, bottom))))[:, :2]
        pixels = ends[0] + np.outer(np.linspace(0.0, 1.0, 8), ends[1] - ends[0])
        strokes = embed('SCULPT_OUT', field, front_camera, pixels, np.ones(len(pixels)),
                        settings, 1.0, 0)
        points = evenly_spaced(np.concatenate([s["position"] for s in strokes]), 0.4 * radius)
        canvas_cache.add_sculpt_stroke(proxy, points, radius, strength, True)
    return canvas_cache.canvas_field(proxy, depsgraph)


def paint_view(session, name, camera, eye, points, normals, colors, shade, plan, rng):
    """All the dabs of one view: skin dabs following the form (dark ones first), detail dabs
    on eyes, brows and lips, hair strokes on the scalp and feathers for the beard."""
    facing = visible(session.field, eye, points, normals)
    around, vertical = tangent_frame(points, normals)
    depth = np.linalg.norm(points - eye, axis=1)
    # The lens on Blender's 36 mm sensor: world size of one pixel at distance d.
    world_per_px = depth * 36.0 / LENS_MM / WIDTH
    hair = hair_weight(points)
    beard = beard_weight(points)
    skin_count, detail_count, hair_count, beard_count = plan
    level_set = types.SimpleNamespace(level=0.0, offset_mode='PER_STROKE',
                                      offset_amplitude=0.012, level_start=0.0, level_end=0.1)

    def pick(weight, count, min_facing=MIN_FACING):
        weight = np.where(facing > min_facing, weight, 0.0)
        if count == 0 or weight.sum() == 0:
            return np.zeros(0, np.int64)
        return rng.choice(len(points), count, p=weight / weight.sum())

    # Skin: broad dabs, dark underpainting first, turning with the form.
    chosen = pick(np.ones(len(points)), skin_count)
    chosen = chosen[np.argsort(shade[chosen] + rng.normal(0.0, 0.12, len(chosen)))]
    for i in chosen:
        angle = rng.normal(0.0, 0.45) + 0.6 * math.sin(3.0 * points[i, 2])
        if hair[i] > 0.5:
            angle = math.pi / 2 + rng.normal(0.0, 0.3)      # scalp underpainting runs down
        direction = math.cos(angle) * around[i] + math.sin(angle) * vertical[i]
        count = int(rng.integers(6, 11))
        pixels = dab_path(camera, points[i], direction, rng.uniform(15, 40), world_per_px[i],
                          rng.normal(0.0, 3.0), rng, count)
        look = {"color": colors[i], "width_px": rng.uniform(9.0, 16.0),
                "flow": rng.uniform(0.6, 0.9), "seed": int(rng.integers(0, 2**31))}
        session.paint("skin", 'LEVEL_SET', camera, pixels, dab_pressure(count, rng), level_set,
                      look["width_px"], look["seed"], look)

    # Details: small horizontal dabs on eyes, brows, lips and the nose tip.
    feature = sum(bump(points, center, 0.12) for center in EYE_CENTERS) + \
        bump(points * (1, 1, 2.2), (0, -0.9, -0.47 * 2.2), 0.14) + \
        0.5 * bump(points, (0.0, -1.1, -0.2), 0.1)
    for i in pick(feature * (1.0 - hair), detail_count):
        angle = rng.normal(0.0, 0.25)
        direction = math.cos(angle) * around[i] + math.sin(angle) * vertical[i]
        count = int(rng.integers(6, 9))
        pixels = dab_path(camera, points[i], direction, rng.uniform(10, 20), world_per_px[i],
                          rng.normal(0.0, 1.5), rng, count)
        look = {"color": colors[i], "width_px": rng.uniform(4.0, 7.0),
                "flow": rng.uniform(0.75, 0.95), "seed": int(rng.integers(0, 2**31))}
        session.paint("skin", 'LEVEL_SET', camera, pixels, dab_pressure(count, rng), level_set,
                      look["width_px"], look["seed"], look)

    # Hair: strands starting on the scalp and flowing down and back, leaving the surface.
    gravity = np.array((0.0, 0.35, -1.0))
    for i in pick(hair, hair_count, MIN_HAIR_FACING):
        flow_direction = gravity - (gravity @ normals[i]) * normals[i] + rng.normal(0, 0.3, 3)
        flow_direction -= (flow_direction @ normals[i]) * normals[i]
        flow_direction /= np.linalg.norm(flow_direction)
        count = int(rng.integers(8, 13))
        length = rng.uniform(30, 55)
        pixels = dab_path(camera, points[i] + 0.5 * length * world_per_px[i] * flow_direction,
                          flow_direction, length, world_per_px[i], rng.normal(0.0, 5.0), rng,
                          count)
        settings = types.SimpleNamespace(level=0.0, offset_mode='NONE', offset_amplitude=0.0,
                                         level_start=0.0, level_end=rng.uniform(*HAIR_END_LEVELS))
        shade_factor = 0.6 + 0.6 * shade[i]
        look = {"color": np.clip(HAIR_COLORS[rng.integers(0, 3)] * shade_factor *
                                 rng.uniform(0.8, 1.2), 0, 1),
                "width_px": rng.uniform(4.0, 8.0), "flow": 0.85,
                "seed": int(rng.integers(0, 2**31))}
        session.paint("hair", 'HAIR', camera, pixels, np.linspace(1.0, 0.3, count), settings,
                      look["width_px"], look["seed"], look)

    # Beard: short feathers combed downwards on the chin and jaw.
    for i in pick(beard, beard_count):
        down = np.array((0.0, 0.0, -1.0)) + rng.normal(0, 0.25, 3)
        down -= (down @ normals[i]) * normals[i]
        down /= np.linalg.norm(down)
        count = int(rng.integers(6, 10))
        length = rng.uniform(20, 35)
        pixels = dab_path(camera, points[i] + 0.5 * length * world_per_px[i] * down, down,
                          length, world_per_px[i], rng.normal(0.0, 2.0), rng, count)
        settings = types.SimpleNamespace(level=0.0, offset_mode='NONE', offset_amplitude=0.0,
                                         level_start=0.0, level_end=rng.uniform(*BEARD_END_LEVELS))
        shade_factor = 0.6 + 0.6 * shade[i]
        look = {"color": np.clip(BEARD_COLORS[rng.integers(0, 3)] * shade_factor *
                                 rng.uniform(0.8, 1.2), 0, 1),
                "width_px": rng.uniform(4.0, 7.0), "flow": 0.85,
                "seed": int(rng.integers(0, 2**31))}
        session.paint("beard", 'FEATHER', camera, pixels, np.linspace(1.0, 0.4, count),
                      settings, look["width_px"], look["seed"], look)
    session.flush(camera)


def main(argv=None):
    if argv is None:
        argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    arguments = parse_arguments(argv)
    out_dir = os.path.abspath(arguments.out)
    os.makedirs(out_dir, exist_ok=True)
    rng = np.random.default_rng(arguments.seed)
    session_started = time.perf_counter()

    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = 'IMPASTO'
    scene.impasto.method = 'MIXED_ORDER'
    scene.render.resolution_x, scene.render.resolution_y = WIDTH, HEIGHT
    scene.render.resolution_percentage = 100   # the paint views' pixel frame
    scene.render.film_transparent = False
    scene.render.image_settings.file_format = 'PNG'
    scene.view_settings.view_transform = 'Standard'
    scene.render.dither_intensity = 0.0  # the same pixels in every Blender
    scene.world = compat.new_plain_world("Canvas", (0.30, 0.26, 0.19))

    proxy = make_proxy(scene)
    cameras = {name: add_camera(scene, name.replace("_", " ").title(), location)
               for name, location in VIEWS}
    bpy.context.view_layer.update()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    triangle_count = check_closed(proxy, depsgraph)
    core_cameras = {name: camera_from_object(obj.evaluated_get(depsgraph), scene.render)
                    for name, obj in cameras.items()}

    field = canvas_cache.canvas_field(proxy, depsgraph)
    field = sculpt_nose(proxy, field, core_cameras["front"], depsgraph)
    _, triangles = canvas_cache.proxy_arrays(proxy, depsgraph)
    points, normals = surface_samples(field, triangles, 40000, rng)
    colors, shade = skin_colors(points, normals, rng)

    layers = {name: api.new_stroke_layer(title, proxy=proxy)
              for name, title in (("skin", "Skin"), ("hair", "Hair"), ("beard", "Beard"))}
    session = Session(field, proxy, layers)
    scale = arguments.strokes / sum(sum(plan) for plan in PLAN.values())
    for name, _ in VIEWS:
        plan = [int(round(count * scale)) for count in PLAN[name]]
        eye = np.array(cameras[name].location)
        paint_view(session, name, core_cameras[name], eye, points, normals, colors, shade,
                   plan, rng)
        print(f"painted_head: view {name}: {sum(plan)} dabs")
    painting_seconds = time.perf_counter() - session_started

    dabs = sum(session.tool_dabs.values())
    strokes = sum(session.tool_strokes.values())
    embed_seconds = sum(session.tool_seconds.values())
    layer_strokes = {name: len(api.read_strokes(layer)["stroke_number"])
                     for name, layer in layers.items()}
    print(f"painted_head: proxy {triangle_count} triangles, closed manifold, "
          f"{len(canvas_cache.sculpt_strokes(proxy))} sculpt strokes (nose)")
    print(f"painted_head: {dabs} dabs painted -> {strokes} strokes "
          f"({session.skipped} dabs missed the head); layers {layer_strokes}")
    print(f"painted_head: embedding {embed_seconds:.2f} s, {dabs / embed_seconds:.0f} dabs/s")
    for tool in session.tool_dabs:
        print(f"painted_head: {tool}: {session.tool_dabs[tool]} dabs, "
              f"{1e3 * session.tool_seconds[tool] / session.tool_dabs[tool]:.3f} ms per stroke")
    print(f"painted_head: painting session total {painting_seconds:.2f} s")

    scene.render.resolution_percentage = arguments.resolution_percentage
    scene.camera = cameras["front"]
    bpy.ops.wm.save_as_mainfile(filepath=os.path.join(out_dir, "painted_head.blend"))
    if not arguments.no_render:
        for name in RENDER_VIEWS:
            scene.camera = cameras[name]
            scene.render.filepath = os.path.join(out_dir, f"painted_head_{name}.png")
            started = time.perf_counter()
            bpy.ops.render.render(write_still=True)
            print(f"painted_head: rendered {name} in {time.perf_counter() - started:.2f} s")
        scene.camera = cameras["front"]
    print(f"painted_head: wrote {out_dir}")
    return {"layers": layers, "strokes": layer_strokes, "dabs": dabs}


if __name__ == "__main__":
    main()
