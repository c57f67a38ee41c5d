"""The add-on package: one version for Blender 3.x (bl_info) and the extension manifest of 4.2+,
and a clear refusal on a Blender older than the oldest supported one."""
import os
import tomllib

import bpy

import impasto
from impasto import compat


def manifest():
    with open(os.path.join(os.path.dirname(impasto.__file__), "blender_manifest.toml"),
              "rb") as file:
        return tomllib.load(file)


def test_manifest_and_bl_info_give_one_version():
    fields = manifest()
    assert fields["id"] == "impasto" and fields["type"] == "add-on"
    assert tuple(map(int, fields["version"].split("."))) == impasto.bl_info["version"]
    # Extensions exist from 4.2 on; bl_info names the oldest Blender for the legacy add-on.
    assert tuple(map(int, fields["blender_version_min"].split("."))) == (4, 2, 0)
    assert impasto.bl_info["blender"] == compat.OLDEST_SUPPORTED
    assert len(fields["tagline"]) <= 64 and not fields["tagline"].endswith(".")


def test_older_blender_is_refused_with_a_message():
    message = compat.unsupported_version_message((3, 3, 1))
    assert message == "impasto needs Blender 3.4.0 or newer; this is Blender 3.3.1"
    assert compat.unsupported_version_message((3, 4, 0)) is None
    assert compat.unsupported_version_message() is None  # the Blender running this test
    assert tuple(bpy.app.version) >= compat.OLDEST_SUPPORTED
