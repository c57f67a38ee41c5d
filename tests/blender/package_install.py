"""Installs the add-on package as an artist does, into an empty user folder, enables it and
renders a frame with it: through Preferences > Add-ons > Install (a legacy add-on) in Blender
3.x, through Get Extensions > Install from Disk (an extension) in 4.2 and later.

    BLENDER_USER_SCRIPTS=$(mktemp -d) blender -b --factory-startup \\
        --python tests/blender/package_install.py -- build/impasto-<version>.zip \
        [--no-module | --other-python-only]
    BLENDER_USER_RESOURCES=$(mktemp -d) python scripts/bpy_run.py --addons "" \\
        --python tests/blender/package_install.py -- build/impasto-<version>.zip

With --no-module a copy of the package without the compiled core is installed, with
--other-python-only one whose core is built for other Pythons only: the add-on must still
enable, and the render must fail with the message that says what is wrong (not a traceback,
not a blank frame).
Exits 0 on success, 1 with a message otherwise.
"""
import importlib
import math
import os
import sys
import tempfile
import traceback
import zipfile

import bpy

EXTENSIONS = bpy.app.version >= (4, 2, 0)


def install(zip_path):
    """Installs and enables the package; returns the add-on's Python package."""
    if EXTENSIONS:
        result = bpy.ops.extensions.package_install_files(
            filepath=zip_path, repo="user_default", enable_on_install=True)
        module = "bl_ext.user_default.impasto"
    else:
        result = bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
        bpy.ops.preferences.addon_enable(module="impasto")
        module = "impasto"
    if result != {'FINISHED'}:
        raise RuntimeError(f"installing {zip_path} returned {result}")
    if module not in bpy.context.preferences.addons:
        raise RuntimeError(f"{module} is installed but not enabled")
    return importlib.import_module(module)


def render_one_stroke(impasto, directory):
    """Renders a small frame of one red stroke; returns its pixels' largest red value."""
    scene = bpy.context.scene
    scene.render.engine = 'IMPASTO'
    scene.render.resolution_x, scene.render.resolution_y = 64, 48
    scene.render.resolution_percentage = 100
    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(camera)
    camera.location, camera.rotation_euler = (0.0, -5.0, 0.0), (math.pi / 2, 0.0, 0.0)
    scene.camera = camera
    layer = impasto.api.new_stroke_layer(collection=scene.collection)
    impasto.api.add_strokes(layer, [[(-1.0, 0.0, 0.0), (1.0, 0.0, 0.0)]], radius=0.2,
                            color=[(1.0, 0.0, 0.0)])
    scene.render.image_settings.file_format = 'PNG'
    scene.render.filepath = os.path.join(directory, "stroke.png")
    bpy.ops.render.render(write_still=True)
    image = bpy.data.images.load(scene.render.filepath)
    red = max(tuple(image.pixels)[0::4])
    bpy.data.images.remove(image)
    return red


def running_python_tag():
    return f"cpython-{sys.version_info.major}{sys.version_info.minor}-"


def stripped_package(zip_path, directory, keep_module):
    """A copy of the package keeping only the _impasto modules for which keep_module(name)."""
    stripped = os.path.join(directory, os.path.basename(zip_path))
    with zipfile.ZipFile(zip_path) as source, zipfile.ZipFile(stripped, "w") as target:
        for item in source.infolist():
            name = os.path.basename(item.filename)
            if not name.startswith("_impasto") or keep_module(name):
                target.writestr(item, source.read(item))
    return stripped


def main(zip_path, broken):
    """broken: None, "missing" (no module) or "built for Python" (other Pythons' only)."""
    directory = tempfile.mkdtemp()
    if broken == "missing":
        zip_path = stripped_package(zip_path, directory, lambda name: False)
    elif broken == "built for Python":
        zip_path = stripped_package(zip_path, directory,
                                    lambda name: running_python_tag() not in name)
    impasto = install(zip_path)
    if "IMPASTO" not in {getattr(engine, "bl_idname", None)
                         for engine in bpy.types.RenderEngine.__subclasses__()}:
        raise RuntimeError("the IMPASTO render engine is not registered")
    if broken is not None:
        message = impasto.core_module.import_error
        if message is None or broken not in message:
            raise RuntimeError(f"no clear message for the broken package: {message!r}")
        try:
            render_one_stroke(impasto, directory)
        except RuntimeError as error:  # the render's error_set, raised by render.render
            if broken not in str(error):
                raise RuntimeError(f"the render failed without saying why: {error}")
        else:
            raise RuntimeError("a render without a usable core module did not fail")
        if os.path.exists(os.path.join(directory, "stroke.png")):
            raise RuntimeError("a render without a usable core module wrote an image")
        print(f"package_install: PASS: {impasto.__name__} enabled, render error: {message}")
        return
    if impasto.core_module.import_error is not None:
        raise RuntimeError(impasto.core_module.import_error)
    red = render_one_stroke(impasto, directory)
    if red < 0.5:
        raise RuntimeError(f"the rendered stroke is missing (largest red {red})")
    print(f"package_install: PASS: installed {zip_path} as {impasto.__name__} "
          f"({'extension' if EXTENSIONS else 'legacy add-on'}) in Blender "
          f"{bpy.app.version_string}, rendered a stroke (red {red:.2f})")


if __name__ == "__main__":
    arguments = sys.argv[sys.argv.index("--") + 1:]
    try:
        main(arguments[0], "missing" if "--no-module" in arguments else
             "built for Python" if "--other-python-only" in arguments else None)
    except Exception:  # report any failure as a non-zero exit for the calling script
        traceback.print_exc()
        sys.exit(1)
    sys.exit(0)
