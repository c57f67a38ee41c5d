"""pytest on the embedding tools of _impasto (thesis §3.3): strokes painted in a camera land
on their level set, project back to where they were painted, and bad input raises ValueError."""
import numpy as np
import pytest

import _impasto
from conftest import camera_at


def painted_line(a, b, n, bow=6.0):
    a, b = np.asarray(a, float), np.asarray(b, float)
    f = np.linspace(0.0, 1.0, n)[:, None]
    normal = np.array([-(b - a)[1], (b - a)[0]]) / np.linalg.norm(b - a)
    return a + f * (b - a) + bow * np.sin(np.pi * f) * normal


@pytest.fixture
def sphere():
    return _impasto.SphereField((0.0, 0.0, 0.0), 1.0)


@pytest.mark.parametrize("perspective", [True, False])
def test_level_set_stroke_lies_on_level_and_projects_back(sphere, perspective):
    camera = camera_at(eye=(0.0, 0.0, 5.0), width=320, height=240, perspective=perspective,
                       ortho_scale=4.0)
    pixels = painted_line((120, 100), (205, 135), 60)
    pressure = np.linspace(0.2, 1.0, len(pixels))
    result = _impasto.embed_level_set(sphere, camera, pixels, pressure, width_px=8.0, level=0.2)
    assert len(result["strokes"]) == 1
    stroke = result["strokes"][0]
    assert result["field_queries"] > 0
    values, _ = sphere.sample(stroke["position"])
    assert np.all(np.abs(values - 0.2) <= 1e-3)
    projected = camera.project(stroke["position"])
    assert np.all(np.linalg.norm(projected[:, :2] - stroke["reference_screen"], axis=1) < 1e-3)
    radius_px = stroke["world_radius"] * camera.pixels_per_unit(projected[:, 2])
    np.testing.assert_allclose(radius_px, 4.0, rtol=1e-9)
    assert np.all((stroke["pressure"] >= 0.2) & (stroke["pressure"] <= 1.0))


@pytest.mark.parametrize("tool", ["embed_hair", "embed_feather"])
def test_hair_and_feather_end_on_their_levels(sphere, tool):
    camera = camera_at(eye=(0.0, 0.0, 5.0), width=320, height=240)
    pixels = painted_line((175, 130), (225, 165), 30, bow=4.0)
    result = getattr(_impasto, tool)(sphere, camera, pixels, width_px=8.0, level_start=0.0,
                                     level_end=0.3)
    position = result["strokes"][0]["position"]
    values, _ = sphere.sample(position[[0, -1]])
    np.testing.assert_allclose(values, [0.0, 0.3], atol=1e-3)


def test_torus_field_is_a_canvas_field():
    torus = _impasto.TorusField((0.0, 0.0, 0.0), 1.5, 0.5)
    assert isinstance(torus, _impasto.CanvasField)
    values, gradients = torus.sample(np.array([[2.0, 0.0, 0.0], [1.5, 0.0, 0.0]]))
    np.testing.assert_allclose(values, [0.0, -0.5])
    np.testing.assert_allclose(np.linalg.norm(gradients, axis=1), 1.0)


def test_random_offsets_are_deterministic(sphere):
    camera = camera_at(eye=(0.0, 0.0, 5.0), width=320, height=240)
    pixels = painted_line((120, 100), (205, 135), 40)
    run = lambda seed: _impasto.embed_level_set(sphere, camera, pixels, width_px=8.0, level=0.1,
                                                offset_mode="PER_POINT", offset_amplitude=0.05,
                                                seed=seed)["strokes"][0]["position"]
    np.testing.assert_array_equal(run(3), run(3))
    assert not np.allclose(run(3), run(4))


def test_bad_input_raises_value_error(sphere):
    camera = camera_at(eye=(0.0, 0.0, 5.0), width=320, height=240)
    pixels = painted_line((120, 100), (205, 135), 10)
    nan = pixels.copy()
    nan[3, 0] = np.nan
    with pytest.raises(ValueError, match="point 3"):
        _impasto.embed_level_set(sphere, camera, nan, width_px=8.0)
    with pytest.raises(ValueError):
        _impasto.embed_hair(sphere, camera, np.zeros((0, 2)), width_px=8.0)
    with pytest.raises(ValueError):
        _impasto.embed_feather(sphere, camera, pixels, np.full(len(pixels), 2.0), width_px=8.0)
    with pytest.raises(ValueError):
        _impasto.embed_level_set(sphere, camera, pixels[:, :1], width_px=8.0)
    with pytest.raises(ValueError):
        _impasto.embed_level_set(sphere, camera, pixels, width_px=0.0)
    with pytest.raises(ValueError, match="offset mode"):
        _impasto.embed_level_set(sphere, camera, pixels, width_px=8.0, offset_mode="RANDOM")
    with pytest.raises(ValueError):
        _impasto.SphereField((0.0, 0.0, 0.0), -1.0)


def test_stroke_off_the_silhouette_is_finite(sphere):
    camera = camera_at(eye=(0.0, 0.0, 5.0), width=320, height=240)
    result = _impasto.embed_level_set(sphere, camera, painted_line((5, 5), (60, 30), 20),
                                      width_px=8.0)
    position = result["strokes"][0]["position"]
    assert np.all(np.isfinite(position))
    projected = camera.project(position)
    assert np.all(np.linalg.norm(projected[:, :2] - result["strokes"][0]["reference_screen"],
                                 axis=1) < 1e-3)


@pytest.mark.parametrize("tool", ["embed_level_set", "embed_hair", "embed_feather"])
def test_single_point_and_zero_length_strokes_give_one_point(sphere, tool):
    camera = camera_at(eye=(0.0, 0.0, 5.0), width=320, height=240)
    for pixels in (np.array([[170.0, 125.0]]), np.tile([150.0, 110.0], (5, 1))):
        result = getattr(_impasto, tool)(sphere, camera, pixels, width_px=6.0)
        position = result["strokes"][0]["position"]
        assert position.shape == (1, 3)
        values, _ = sphere.sample(position)
        assert abs(values[0]) <= 1e-3
