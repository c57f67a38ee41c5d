"""Fixtures of the tests run inside Blender: a fresh empty file before each test."""
import addon_utils
import bpy
import pytest


def pytest_configure(config):
    loaded_default, loaded_state = addon_utils.check("impasto")
    if not loaded_state:
        raise pytest.UsageError("the impasto add-on is not enabled; start Blender with "
                                "--addons impasto and BLENDER_USER_SCRIPTS=build/blender_scripts")


@pytest.fixture(autouse=True)
def empty_file():
    """Every test starts from an empty file rendered by IMPASTO at a small size."""
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = 'IMPASTO'
    scene.render.resolution_x, scene.render.resolution_y = 160, 120
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = True
    scene.render.dither_intensity = 0.0
    scene.view_settings.view_transform = 'Standard'
    yield scene


@pytest.fixture
def scene(empty_file):
    return empty_file
