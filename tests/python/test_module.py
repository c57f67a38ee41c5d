"""pytest on the _impasto module: shapes, values and errors of the Python API
(docs/python_module.md)."""
import sys
import threading

import numpy as np
import pytest

import _impasto
from conftest import camera_at, make_strokes, stroke_arrays


def test_module_imports_for_this_python():
    import sys
    assert _impasto.PYTHON_VERSION.split(".")[:2] == [str(sys.version_info.major),
                                                      str(sys.version_info.minor)]
    for name in ("Camera", "Strokes", "Brush", "CanvasTexture", "RenderSettings",
                 "FrameRenderer", "stamp", "world_radius_for_width"):
        assert hasattr(_impasto, name)


# --- Camera -------------------------------------------------------------------------------

def test_camera_project_shapes_and_frame_centre():
    camera = camera_at(width=640, height=480)
    assert (camera.width, camera.height, camera.perspective) == (640, 480, True)
    projected = camera.project(np.array([[0.0, 0.0, 0.0], [3.6, 0.0, 0.0], [0.0, 0.0, 10.0]]))
    assert projected.shape == (3, 3)
    assert projected.dtype == np.float64
    np.testing.assert_allclose(projected[0], [320.0, 240.0, 5.0], atol=1e-9)
    # 50 mm on 36 mm: tan(half angle) = 18/50, so x = 1.8 at depth 5 is the right edge.
    np.testing.assert_allclose(camera.project(np.array([[1.8, 0.0, 0.0]]))[0, :2], [640.0, 240.0],
                               atol=1e-9)
    assert projected[2, 2] < 0.0  # behind the camera


def test_camera_world_to_camera_view_matches_blender_convention():
    camera = camera_at(width=640, height=480)
    view = camera.world_to_camera_view(np.array([[0.0, 0.0, 0.0], [1.8, 1.35, 0.0]]))
    assert view.shape == (2, 3)
    np.testing.assert_allclose(view, [[0.5, 0.5, 5.0], [1.0, 1.0, 5.0]], atol=1e-9)


def test_camera_unproject_round_trip():
    rng = np.random.default_rng(1)
    for perspective in (True, False):
        camera = camera_at(eye=(0.3, -0.2, 4.0), width=200, height=100, perspective=perspective,
                           shift_x=0.1, pixel_aspect_x=1.3)
        points = rng.uniform(-1.0, 1.0, size=(50, 3))
        projected = camera.project(points)
        back = camera.unproject(projected[:, :2], projected[:, 2])
        assert back.shape == (50, 3)
        np.testing.assert_allclose(back, points, atol=1e-9)


def test_camera_from_matrices_matches_from_blender():
    # The viewport's OpenGL matrices for the same view plane as a 640 x 480 render camera.
    camera = camera_at(width=640, height=480, clip_start=0.1, clip_end=100.0)
    n, f = 0.1, 100.0
    right = 0.5 * 36.0 * n / 50.0
    top = right * 480.0 / 640.0
    projection = np.array([[n / right, 0.0, 0.0, 0.0],
                           [0.0, n / top, 0.0, 0.0],
                           [0.0, 0.0, -(f + n) / (f - n), -2.0 * f * n / (f - n)],
                           [0.0, 0.0, -1.0, 0.0]])
    view = np.eye(4)
    view[2, 3] = -5.0  # world to view: the camera sits at z = 5
    viewport = _impasto.Camera.from_matrices(view, projection, 640, 480)
    assert viewport.perspective
    assert viewport.clip_start == pytest.approx(0.1)
    assert viewport.clip_end == pytest.approx(100.0)
    points = np.random.default_rng(2).uniform(-1.0, 1.0, size=(20, 3))
    np.testing.assert_allclose(viewport.project(points), camera.project(points), atol=1e-9)


def test_camera_rejects_bad_values():
    with pytest.raises(ValueError):
        camera_at(width=0)
    with pytest.raises(ValueError):
        camera_at(lens_mm=-1.0)
    with pytest.raises(ValueError, match="DIAGONAL"):
        camera_at(sensor_fit="DIAGONAL")
    with pytest.raises(ValueError):
        _impasto.Camera.from_blender(np.eye(3), True, 50.0, 6.0, 36.0, 24.0, "AUTO", 0.0, 0.0,
                                     0.1, 100.0, 64, 64)
    with pytest.raises(ValueError):
        camera_at().project(np.zeros((4, 2)))
    with pytest.raises(ValueError):
        camera_at().unproject(np.zeros((4, 2)), np.zeros(3))


def test_pixels_per_unit_and_world_radius_for_width():
    camera = camera_at(width=640, height=480)
    ppu = camera.pixels_per_unit(np.array([5.0, 10.0]))
    assert ppu.shape == (2,)
    np.testing.assert_allclose(ppu, [640.0 / 0.72 / 5.0, 640.0 / 0.72 / 10.0])
    radius = _impasto.world_radius_for_width(camera, np.array([[0.0, 0.0, 0.0], [0.0, 0.0, -5.0]]),
                                             12.0)
    np.testing.assert_allclose(radius, [6.0 / ppu[0], 6.0 / ppu[1]])
    with pytest.raises(ValueError, match="behind"):
        _impasto.world_radius_for_width(camera, np.array([[0.0, 0.0, 9.0]]), 12.0)


# --- Strokes ------------------------------------------------------------------------------

def test_strokes_construction_and_counts():
    strokes = make_strokes([([[0, 0, 0], [1, 0, 0]], {}), ([[0, 1, 0]], {}),
                            ([[0, 2, 0], [1, 2, 0], [2, 2, 0]], {})])
    assert strokes.stroke_count == 3
    assert strokes.point_count == 6
    strokes.validate(1)
    other = make_strokes([([[5, 5, 5]], {})])
    strokes.append(other)
    assert strokes.stroke_count == 4
    assert strokes.point_count == 7
    strokes.validate(1)
    assert _impasto.Strokes().stroke_count == 0


@pytest.mark.parametrize("name,bad", [
    ("position", np.zeros((3, 2), np.float32)),
    ("position", np.zeros(9, np.float32)),
    ("reference_screen", np.zeros((3, 3), np.float32)),
    ("color", np.zeros((2, 4), np.float32)),
    ("world_radius", np.zeros((3, 1), np.float32)),
    ("stroke_start", np.zeros((3, 1), np.int32)),
])
def test_strokes_construction_checks_shapes(name, bad):
    arrays = stroke_arrays([([[0, 0, 0], [1, 0, 0]], {}), ([[0, 1, 0]], {})])
    arrays[name] = bad
    with pytest.raises(ValueError, match=name):
        _impasto.Strokes(**arrays)


def test_nan_position_raises_value_error_naming_stroke_and_point():
    arrays = stroke_arrays([([[0, 0, 0], [1, 0, 0]], {}), ([[0, 1, 0], [1, 1, 0], [2, 1, 0]], {})])
    arrays["position"][3, 1] = np.nan  # stroke 1, point 1
    strokes = _impasto.Strokes(**arrays)
    with pytest.raises(ValueError, match=r"stroke 1 point 1"):
        strokes.validate(1)
    with pytest.raises(ValueError, match=r"stroke 1"):
        _impasto.stamp(camera_at(), strokes, [_impasto.Brush.soft_round()])
    renderer = _impasto.FrameRenderer(camera_at(), strokes, [_impasto.Brush.soft_round()])
    with pytest.raises(ValueError, match=r"stroke 1 point 1"):
        renderer.prepare()


def test_other_bad_strokes_raise_value_error():
    arrays = stroke_arrays([([[0, 0, 0], [1, 0, 0]], {"brush": 2})])
    with pytest.raises(ValueError, match="stroke 0"):
        _impasto.Strokes(**arrays).validate(1)
    arrays = stroke_arrays([([[0, 0, 0], [1, 0, 0]], {})])
    arrays["world_radius"][1] = -1.0
    with pytest.raises(ValueError, match="stroke 0 point 1"):
        _impasto.Strokes(**arrays).validate(1)


# --- Brushes ------------------------------------------------------------------------------

def test_brush_constructors():
    assert (_impasto.Brush.soft_round(16).width, _impasto.Brush.soft_round(16).height) == (16, 16)
    brush = _impasto.Brush.from_alpha(np.ones((8, 12), np.float32))
    assert (brush.width, brush.height) == (12, 8)
    with pytest.raises(ValueError):
        _impasto.Brush.from_alpha(np.ones(8, np.float32))
    with pytest.raises(ValueError):
        _impasto.Brush.soft_round(2)
    texture = _impasto.CanvasTexture.from_alpha(np.full((4, 4), 0.5, np.float32), 16.0)
    assert texture is not None
    with pytest.raises(ValueError):
        _impasto.CanvasTexture.from_alpha(np.full((4, 4), 0.5, np.float32), 0.0)


def test_brush_from_missing_file_raises_runtime_error_naming_path(tmp_path):
    path = str(tmp_path / "no_such_brush.png")
    with pytest.raises(RuntimeError, match="no_such_brush.png"):
        _impasto.Brush.from_file(path)
    with pytest.raises(RuntimeError, match="no_such_brush.png"):
        _impasto.CanvasTexture.from_file(path, 10.0)


# --- Rendering ------------------------------------------------------------------------------

def small_painting():
    # One stroke in the lower half of a 160 x 120 frame (y < 0 in the world).
    return make_strokes([([[-1.0, -0.6, 0.0], [1.0, -0.6, 0.0]], {"color": (0.0, 0.0, 1.0)})],
                        radius=0.08)


def test_frame_renderer_renders_bottom_up_float32_images():
    renderer = _impasto.FrameRenderer(camera_at(), small_painting(), [_impasto.Brush.soft_round()])
    renderer.prepare()
    assert renderer.tile_count == 3 * 2  # 64-pixel tiles over 160 x 120
    assert renderer.stroke_count == 1
    assert renderer.splat_count > 10
    renderer.render_tiles(0, renderer.tile_count)
    color, depth = renderer.combined(), renderer.depth()
    assert color.shape == (120, 160, 4) and color.dtype == np.float32
    assert depth.shape == (120, 160) and depth.dtype == np.float32
    painted = color[..., 3] > 0.5
    rows = np.nonzero(painted.any(axis=1))[0]
    assert rows.size > 0
    # The stroke lies in the lower half of the frame: row 0 is the bottom.
    assert rows.max() < 60
    expected_row = camera_at().project(np.array([[0.0, -0.6, 0.0]]))[0, 1]
    assert rows.min() <= expected_row <= rows.max()
    np.testing.assert_allclose(color[painted][:, :3], np.tile([0.0, 0.0, 1.0], (painted.sum(), 1))
                               * color[painted][:, 3:4], atol=1e-5)  # premultiplied blue
    assert np.all(depth[painted] == pytest.approx(5.0))
    assert np.all(depth[color[..., 3] == 0.0] == np.float32(1e10))


def test_frame_renderer_border_window_and_settings():
    settings = _impasto.RenderSettings(depth_offset_per_stroke=1e-4, tile_size=16,
                                       background=(0.0, 0.0, 0.0, 1.0))
    full = _impasto.FrameRenderer(camera_at(), small_painting(), [_impasto.Brush.soft_round()],
                                  settings=settings)
    full.prepare()
    full.render_tiles(0, full.tile_count)
    border = _impasto.FrameRenderer(camera_at(), small_painting(), [_impasto.Brush.soft_round()],
                                    settings=settings, window=(32, 16, 64, 48))
    border.prepare()
    border.render_tiles(0, border.tile_count)
    assert border.combined().shape == (48, 64, 4)
    np.testing.assert_allclose(border.combined(), full.combined()[16:64, 32:96], atol=1e-5)
    assert np.all(full.combined()[..., 3] == 1.0)  # opaque background
    with pytest.raises(ValueError, match="window"):
        _impasto.FrameRenderer(camera_at(), small_painting(), [_impasto.Brush.soft_round()],
                               window=(150, 0, 20, 10))
    with pytest.raises(ValueError):
        _impasto.FrameRenderer(camera_at(), small_painting(), [])
    with pytest.raises(ValueError):
        _impasto.RenderSettings(method="MIXED_ORDER_TYPO")


def test_mixed_order_settings_and_limits():
    """Mixed order with d far beyond the depth range is paint order, which the depth offset
    method gives with an offset per stroke larger than the depth range."""
    strokes = make_strokes([
        ([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]], {"stroke_number": 0}),
        ([[-1.0, 0.1, 1.0], [1.0, 0.1, 1.0]], {"stroke_number": 1}),
        ([[-1.0, -0.1, 0.0], [1.0, -0.1, 0.0]], {"stroke_number": 2}),
    ])
    brushes = [_impasto.Brush.soft_round()]

    def render(**kwargs):
        renderer = _impasto.FrameRenderer(camera_at(), strokes, brushes,
                                          settings=_impasto.RenderSettings(**kwargs))
        assert renderer.render()
        return renderer.combined(), renderer.depth()

    settings = _impasto.RenderSettings(method="MIXED_ORDER", paint_order_window=0.2, smoothing=0.25)
    assert settings.paint_order_window == 0.2 and settings.smoothing == 0.25
    assert settings.fragment_memory_budget == 2 ** 31
    paint_order, _ = render(method="DEPTH_OFFSET", depth_offset_per_stroke=10.0)
    mixed, mixed_depth = render(method="MIXED_ORDER", paint_order_window=1e3)
    np.testing.assert_allclose(mixed, paint_order, atol=2.0 / 1024)
    depth_only, _ = render(method="DEPTH_ONLY", paint_order_window=0.05, fragment_memory_budget=4096)
    assert np.all(np.isfinite(depth_only))
    np.testing.assert_allclose(depth_only[..., 3], mixed[..., 3], atol=1e-6)
    assert np.any(mixed_depth < 1e10)
    for bad in ({"paint_order_window": 0.0}, {"smoothing": 0.0}, {"smoothing": 1.5}):
        with pytest.raises(ValueError):
            _impasto.FrameRenderer(camera_at(), strokes, brushes,
                                   settings=_impasto.RenderSettings(method="MIXED_ORDER", **bad))


def test_stamp_returns_front_to_back_arrays():
    # Two overlapping strokes at different depths, and a later stroke on the same plane.
    strokes = make_strokes([
        ([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]], {"stroke_number": 0}),
        ([[-1.0, 0.1, 1.0], [1.0, 0.1, 1.0]], {"stroke_number": 1}),
        ([[-1.0, -0.1, 0.0], [1.0, -0.1, 0.0]], {"stroke_number": 2}),
    ])
    c = 1e-3
    out = _impasto.stamp(camera_at(), strokes, [_impasto.Brush.soft_round()],
                         depth_offset_per_stroke=c)
    k = out["radius"].shape[0]
    assert k > 30
    shapes = {"center": (k, 2), "radius": (k,), "depth": (k,), "rotation": (k,), "alpha": (k,),
              "color": (k, 3), "stroke": (k,), "brush": (k,)}
    for name, shape in shapes.items():
        assert out[name].shape == shape, name
    assert out["stroke"].dtype == np.int32
    stroke_numbers = np.array([0, 1, 2])[out["stroke"]]
    offset = out["depth"].astype(np.float64) - c * stroke_numbers
    assert np.all(np.diff(offset) >= 0.0)  # nearest first, by offset depth
    # The nearer stroke (1) comes first, then the later stroke on the back plane (2), then 0.
    first_of = {s: int(np.argmax(out["stroke"] == s)) for s in (0, 1, 2)}
    assert first_of[1] < first_of[2] < first_of[0]
    with pytest.raises(ValueError):
        _impasto.stamp(camera_at(), strokes, [_impasto.Brush.soft_round()],
                       depth_offset_per_stroke=-1.0)


def test_render_tiles_releases_the_gil():
    # A heavy frame: while render_tiles works, another Python thread keeps running.
    rng = np.random.default_rng(3)
    strokes = []
    for k in range(400):
        start = rng.uniform([-2.0, -1.5, -1.0], [2.0, 1.5, 1.0])
        strokes.append(([start, start + rng.uniform(-0.5, 0.5, 3)], {"flow": 0.05, "spacing": 0.02}))
    renderer = _impasto.FrameRenderer(camera_at(width=480, height=360), make_strokes(strokes, 0.15),
                                      [_impasto.Brush.soft_round()])
    renderer.prepare()
    counter = [0]
    stop = threading.Event()
    # Short switch interval: a call that held the GIL would let the worker count only in
    # microsecond slices around it.
    switch_interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)

    def count():
        while not stop.is_set():
            counter[0] += 1

    worker = threading.Thread(target=count)
    worker.start()
    while counter[0] < 1000:  # the worker runs
        pass
    before = counter[0]
    renderer.render_tiles(0, renderer.tile_count)
    during = counter[0] - before
    stop.set()
    worker.join()
    sys.setswitchinterval(switch_interval)
    # With the GIL held for the whole call the worker could count only in the slices around it
    # (a few thousand here, where a GIL-free half-second render lets it count millions).
    assert during > 100000


def test_render_reports_progress_on_the_calling_thread_and_cancels():
    caller = threading.get_ident()
    reports = []

    def progress(done, total):
        reports.append((done, total, threading.get_ident()))
        return True

    renderer = _impasto.FrameRenderer(camera_at(), small_painting(), [_impasto.Brush.soft_round()])
    assert renderer.render(progress, 0.001) is True
    assert reports[0][0] == 0 and reports[-1][0] == reports[-1][1] == renderer.tile_count
    assert all(thread == caller for _, _, thread in reports)
    assert [done for done, _, _ in reports] == sorted({done for done, _, _ in reports})
    full = renderer.combined()

    cancelled = _impasto.FrameRenderer(camera_at(), small_painting(),
                                       [_impasto.Brush.soft_round()])
    assert cancelled.render(lambda done, total: False) is False
    assert full[..., 3].max() > 0.5 and cancelled.combined()[..., 3].max() == 0.0


def test_render_propagates_an_exception_from_progress():
    renderer = _impasto.FrameRenderer(camera_at(), small_painting(), [_impasto.Brush.soft_round()])

    def progress(done, total):
        raise KeyError("from progress")

    with pytest.raises(KeyError, match="from progress"):
        renderer.render(progress)
