"""Installs the add-on zip the way Preferences > Add-ons > Install does, into an empty user
scripts folder, enables it and checks that the engine and the core module work.

    BLENDER_USER_SCRIPTS=$(mktemp -d) blender -b --factory-startup \
        --python tests/blender/zip_install.py -- build/impasto-<version>.zip

Exits 0 on success, 1 with a message otherwise.
"""
import sys
import traceback

import bpy


def main(zip_path):
    result = bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
    if result != {'FINISHED'}:
        raise RuntimeError(f"addon_install returned {result}")
    bpy.ops.preferences.addon_enable(module="impasto")
    import impasto
    from impasto import core_module
    if core_module.import_error is not None:
        raise RuntimeError(core_module.import_error)
    if "IMPASTO" not in {engine.bl_idname for engine in bpy.types.RenderEngine.__subclasses__()}:
        raise RuntimeError("the IMPASTO render engine is not registered")
    print(f"zip_install: PASS: installed {zip_path} as {impasto.__file__}")


try:
    main(sys.argv[sys.argv.index("--") + 1])
except Exception:  # report any failure as a non-zero exit for the calling script
    traceback.print_exc()
    sys.exit(1)
sys.exit(0)
