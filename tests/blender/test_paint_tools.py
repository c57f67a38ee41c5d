"""The painting tools' embedding and sculpting, without the mouse (paint_ui.py drags the
mouse under Xvfb): hair and feather end on their levels, sculpt strokes are kept on the proxy
and move its canvas, re-projection puts a layer on the surface."""
import math

import bpy
import numpy as np
import pytest

from impasto import api
from impasto.render import camera as camera_export
from impasto.paint import canvas_cache, operators

from helpers import add_camera


def sphere_proxy(scene, radius=1.0):
    mesh = bpy.data.meshes.new("Ball")
    obj = bpy.data.objects.new("Ball", mesh)
    scene.collection.objects.link(obj)
    import bmesh
    bm = bmesh.new()
    bmesh.ops.create_icosphere(bm, subdivisions=4, radius=radius)
    bm.to_mesh(mesh)
    bm.free()
    return obj


def painted_path(camera, count=20):
    x = np.linspace(0.35, 0.65, count) * camera.width
    y = (0.5 + 0.05 * np.sin(np.linspace(0.0, math.pi, count))) * camera.height
    return np.column_stack((x, y))


@pytest.fixture
def painting(scene):
    add_camera(scene)
    proxy = sphere_proxy(scene)
    camera = camera_export.camera_from_object(scene.camera, scene.render)
    field = canvas_cache.canvas_field(proxy, bpy.context.evaluated_depsgraph_get())
    return proxy, camera, field


@pytest.mark.parametrize("tool", ("HAIR", "FEATHER"))
def test_hair_and_feather_end_on_their_levels(scene, painting, tool):
    proxy, camera, field = painting
    settings = scene.impasto_paint
    settings.level_start, settings.level_end = 0.0, 0.2
    strokes = operators.embed(tool, field, camera, painted_path(camera), None, settings, 10.0, 1)
    assert len(strokes) == 1
    values, _ = field.sample(strokes[0]["position"])
    assert abs(values[0] - 0.0) < 1e-3 and abs(values[-1] - 0.2) < 1e-3
    # Every point projects back to where it was painted.
    projected = np.array(camera.project(strokes[0]["position"]))[:, :2]
    assert np.allclose(projected[[0, -1]], painted_path(camera)[[0, -1]], atol=1e-3)


def test_sculpt_strokes_are_kept_and_move_the_canvas(scene, painting, tmp_path):
    proxy, camera, field = painting
    settings = scene.impasto_paint
    strokes = operators.embed('SCULPT_OUT', field, camera, painted_path(camera), None, settings, 1.0, 0)
    points = np.concatenate([s["position"] for s in strokes])
    radius, strength = 0.3, 0.4
    canvas_cache.add_sculpt_stroke(proxy, points, radius, strength, True)
    sculpted = canvas_cache.canvas_field(proxy, bpy.context.evaluated_depsgraph_get())
    # Near the stroke the zero level set moved out by about strength x radius.
    middle = points[len(points) // 2]
    normal = middle / np.linalg.norm(middle)
    t = sculpted.sphere_trace(np.array([middle + normal]), np.array([-normal]))[0]
    moved = 1.0 - t
    assert moved == pytest.approx(strength * radius, rel=0.15)
    # Saved with the proxy.
    path = str(tmp_path / "sculpted.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.open_mainfile(filepath=path)
    kept = canvas_cache.sculpt_strokes(bpy.data.objects["Ball"])
    assert len(kept) == 1 and np.allclose(kept[0][0], points)
    assert kept[0][1:] == (radius, pytest.approx(strength), True)


def test_reproject_puts_a_layer_on_the_proxy(scene, painting):
    proxy, camera, field = painting
    layer = api.new_stroke_layer("Off surface", proxy=proxy, collection=scene.collection)
    rng = np.random.default_rng(3)
    directions = rng.normal(size=(30, 3))
    points = directions / np.linalg.norm(directions, axis=1)[:, None] * 1.2
    api.add_strokes(layer, [points[:15], points[15:]], radius=0.05)
    bpy.context.view_layer.objects.active = layer
    assert bpy.ops.impasto.reproject_layer() == {'FINISHED'}
    values, _ = field.sample(api.read_strokes(layer)["position"].astype(np.float64))
    assert np.max(np.abs(values)) < 1e-5


def test_proxy_without_faces_is_a_clear_error(scene):
    mesh = bpy.data.meshes.new("Points")
    mesh.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [], [])
    obj = bpy.data.objects.new("Points", mesh)
    scene.collection.objects.link(obj)
    with pytest.raises(ValueError, match="Points"):
        canvas_cache.canvas_field(obj, bpy.context.evaluated_depsgraph_get())


def test_open_proxy_is_reported_once(scene):
    bpy.ops.mesh.primitive_monkey_add()
    monkey = bpy.context.active_object
    reports = []
    for _ in range(2):
        canvas_cache._cache.clear()
        canvas_cache.canvas_field(monkey, bpy.context.evaluated_depsgraph_get(),
                                  lambda level, message: reports.append(message))
    assert len(reports) == 1 and "winding number" in reports[0]
