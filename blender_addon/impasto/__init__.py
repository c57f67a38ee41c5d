"""impasto: painterly 3D animation. Brush strokes painted in space around proxy meshes,
rendered by the IMPASTO engine and drawn in the 3D viewport.

Blender 3.4 reads ``bl_info``; 4.2 and later install the package as an extension from
``blender_manifest.toml`` (then its name is ``bl_ext.<repository>.impasto``: imports inside it
are relative). ``compat`` holds what differs between the supported Blenders.

The add-on is split by role (as BlendLuxCore is): ``properties`` (data stored in the .blend),
``operators``, ``engine`` (the render engine), ``ui`` (panels), ``draw`` (viewport drawing),
``paint`` (the painting tools) register Blender classes; ``export`` turns depsgraph data into arrays for the core module;
``api`` is the Python API that samples and tools use; ``layer_mesh`` stores strokes in mesh
attributes.
"""

bl_info = {
    "name": "impasto",
    "author": "impasto developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "Render Properties > Render Engine > impasto; 3D View > Sidebar > impasto",
    "description": "Painterly 3D animation: brush strokes in space, rendered by brush stamping",
    "category": "Render",
}

from . import compat  # noqa: E402

# A Blender older than the oldest supported one stops here with a message that says so (Blender
# shows it when enabling fails), before the modules that use newer API are imported.
if compat.unsupported_version_message() is not None:
    raise ImportError(compat.unsupported_version_message())

from . import core_module, properties, operators, engine, ui, draw, paint, motion  # noqa: E402

# Registered in this order, unregistered in reverse.
# motion last: its render panel is a child of the ui package's impasto panel.
_packages = (properties, operators, engine, ui, draw, paint, motion)


def register():
    for package in _packages:
        package.register()
    if core_module.import_error is not None:
        print(f"impasto: {core_module.import_error}")


def unregister():
    for package in reversed(_packages):
        package.unregister()
