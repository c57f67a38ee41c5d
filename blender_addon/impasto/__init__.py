"""impasto: painterly 3D animation. Brush strokes painted in space around proxy meshes,
rendered by the IMPASTO engine and drawn in the 3D viewport.

Blender 3.4 reads ``bl_info``; 4.2 and later install the package as an extension from
``blender_manifest.toml`` (then its name is ``bl_ext.<repository>.impasto``: imports inside it
are relative). ``compat`` holds what differs between the supported Blenders.

The add-on is split by feature, as Rigify keeps its parts: each package registers its own
properties, operators, tools and panels. ``strokes`` (stroke layers, their storage in mesh
attributes and export), ``render`` (the IMPASTO engine and its settings), ``viewport``
(drawing in the 3D view), ``animation`` (skinning, configuration and temporal keys, pose-space
drivers), ``paint`` (the painting tools), ``motion`` (stylized motion effects). Shared:
``api`` (the Python API that samples and tools use), ``core_module`` (the compiled module),
``panels`` and ``list_operators`` (what the packages' panels and list operators share).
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

from . import core_module, strokes, render, viewport, animation, paint, motion  # noqa: E402

# Registered in this order, unregistered in reverse: a package comes after those whose
# properties or panels it extends (animation adds keys to the layers' settings and panels to
# the layer panel; motion's render panel is a child of the render package's).
_packages = (strokes, render, viewport, animation, paint, motion)


def register():
    for package in _packages:
        package.register()
    if core_module.import_error is not None:
        print(f"impasto: {core_module.import_error}")


def unregister():
    for package in reversed(_packages):
        package.unregister()
