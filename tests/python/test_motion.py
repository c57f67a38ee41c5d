"""pytest on the motion part of the _impasto module: TAOs from numpy arrays, effect stacks,
rendering to numpy RGBA (thesis chapter 5)."""
import threading

import numpy as np
import pytest

import _impasto
from conftest import camera_at

SQUARE = np.array([[-0.5, -0.5, 0.0], [0.5, -0.5, 0.0], [0.5, 0.5, 0.0], [-0.5, 0.5, 0.0]])
SQUARE_TRIANGLES = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int32)


def sliding_square(count=50):
    """The unit square sliding along x from -2 to 2 over t in [0, 1]."""
    times = np.linspace(0.0, 1.0, count)
    positions = SQUARE[None, :, :] + np.stack([-2 + 4 * times, 0 * times, 0 * times], axis=1)[:, None, :]
    return _impasto.TimeAggregateObject(times, positions, SQUARE_TRIANGLES,
                                        uvs=np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float))


def test_tao_from_arrays():
    tao = sliding_square(10)
    assert (tao.sample_count, tao.vertex_count, tao.triangle_count, tao.edge_count) == (10, 4, 2, 5)
    assert tao.times[0] == 0.0 and tao.times[-1] == 1.0
    assert tao.memory_bytes > 0


def test_tao_rejects_bad_input():
    times = np.linspace(0.0, 1.0, 3)
    positions = np.repeat(SQUARE[None], 3, axis=0)
    with pytest.raises(ValueError, match="zero-length|increase"):
        _impasto.TimeAggregateObject(np.zeros(3), positions, SQUARE_TRIANGLES)
    bad = positions.copy()
    bad[1, 2, 0] = np.nan
    with pytest.raises(ValueError, match="sample 1"):
        _impasto.TimeAggregateObject(times, bad, SQUARE_TRIANGLES)
    with pytest.raises(ValueError, match="shape"):
        _impasto.TimeAggregateObject(times, positions[:, :, :2], SQUARE_TRIANGLES)
    with pytest.raises(ValueError, match="out of range"):
        _impasto.TimeAggregateObject(times, positions, np.array([[0, 1, 9]], dtype=np.int32))


def test_motion_blur_coverage_is_the_fraction_of_time_covered():
    camera = camera_at(width=40, height=30)
    blur = _impasto.MotionEffect("MOTION_BLUR", time_begin=0.0, time_end=1.0, weights=[1.0, 1.0])
    shader = _impasto.SurfaceShader(base_color=(1, 1, 1), ambient=(1, 1, 1))
    renderer = _impasto.MotionRenderer(camera, [_impasto.MotionObject(sliding_square(), shader, [blur])],
                                       _impasto.MotionRenderSettings(trace_time_step=0.005))
    assert renderer.render()
    rgba = renderer.combined()
    assert rgba.shape == (30, 40, 4) and rgba.dtype == np.float32
    depth = renderer.depth()
    assert depth.shape == (30, 40)
    # The pixel row through y = 0: x of each pixel centre on the plane z = 0.
    row = 15
    centres = camera.unproject(np.array([[x + 0.5, row + 0.5] for x in range(40)]), np.full(40, 5.0))
    for x, px in enumerate(centres):
        t0 = np.clip((px[0] + 1.5) / 4, 0, 1)
        t1 = np.clip((px[0] + 2.5) / 4, 0, 1)
        assert abs(rgba[row, x, 3] - (t1 - t0)) < 1e-3
    assert np.all(rgba[..., 3] <= 1.0 + 1e-6)
    fragments = renderer.coverage_fragments(20.5, 15.5)
    assert fragments.shape[1] == 5 and fragments[:, 3].sum() == pytest.approx(rgba[15, 20, 3], abs=1e-5)
    assert np.all(depth[rgba[..., 3] > 0] == pytest.approx(5.0, abs=1e-5))


def test_instant_render_and_effect_stack_release_the_gil_and_report_progress():
    camera = camera_at(width=64, height=48)
    effects = [_impasto.MotionEffect("INSTANT_RENDER", time=0.5),
               _impasto.MotionEffect("STROBOSCOPIC", time=1.0, strobe_spacing=0.25, strobe_length=0.3,
                                     strobe_fade_time=1.0),
               _impasto.MotionEffect("SPEED_LINES", time=1.0, time_end=1.0, seed_vertices=[0, 2],
                                     line_width=0.05, line_length=0.5)]
    light = (True, (0.0, 0.0, 1.0), (1.0, 1.0, 1.0))
    objects = [_impasto.MotionObject(sliding_square(), _impasto.SurfaceShader(lights=[light]), effects)]
    renderer = _impasto.MotionRenderer(camera, objects, _impasto.MotionRenderSettings(tile_size=16))
    reports = []
    # Another Python thread runs while the frame renders: the GIL is released.
    ticks = []
    ticker = threading.Thread(target=lambda: [ticks.append(1) for _ in range(1000)])
    ticker.start()
    assert renderer.render(progress=lambda done, total: reports.append((done, total)) or True)
    ticker.join()
    assert len(ticks) == 1000
    assert reports[0][0] == 0 and reports[-1] == (renderer.tile_count, renderer.tile_count)
    rgba = renderer.combined()
    # The square at t = 0.5 is centred in the frame and fully covers the centre pixel.
    assert rgba[24, 32, 3] == pytest.approx(1.0)
    assert rgba[24, 32, 0] == pytest.approx(0.8 * 1.1, abs=1e-4)  # base 0.8, ambient 0.1 + light 1
    cancelled = _impasto.MotionRenderer(camera, objects)
    assert cancelled.render(progress=lambda done, total: False) is False


def test_bad_effects_raise_value_error():
    camera = camera_at(width=8, height=8)
    with pytest.raises(ValueError, match="unknown motion effect"):
        _impasto.MotionEffect("BLUR")
    objects = [_impasto.MotionObject(sliding_square(5), _impasto.SurfaceShader(),
                                     [_impasto.MotionEffect("MOTION_BLUR")])]
    with pytest.raises(ValueError, match="finite time range"):
        _impasto.MotionRenderer(camera, objects)
    with pytest.raises(ValueError, match="square"):
        _impasto.MotionRenderer(camera, [], _impasto.MotionRenderSettings(rays_per_pixel=2))


def test_sample_times():
    times = _impasto.uniform_sample_times(0.0, 2.0, 5)
    assert times == pytest.approx([0.0, 0.5, 1.0, 1.5, 2.0])
    linear = lambda t: SQUARE + np.array([t, 0.0, 0.0])
    assert _impasto.adaptive_sample_times(linear, 0.0, 1.0) == pytest.approx([0.0, 1.0])
