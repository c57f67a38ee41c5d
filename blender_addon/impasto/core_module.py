"""Imports the compiled core module ``_impasto`` and explains clearly why it is unusable when
it cannot be imported (missing, or built for another Python than the one Blender runs).

The add-on registers either way; everything that needs the core calls ``require()``, which
raises ``RuntimeError`` with that explanation.
"""
import glob
import os
import sys

_package_dir = os.path.dirname(os.path.abspath(__file__))


def _describe_import_failure(error):
    running = f"{sys.version_info.major}.{sys.version_info.minor}"
    candidates = sorted(glob.glob(os.path.join(_package_dir, "_impasto*.so")) +
                        glob.glob(os.path.join(_package_dir, "_impasto*.pyd")))
    if not candidates:
        return (f"impasto's core module _impasto is missing from {_package_dir}; build it with "
                "'cmake --build build --target addon' and point BLENDER_USER_SCRIPTS at "
                "build/blender_scripts")
    for path in candidates:
        name = os.path.basename(path)
        # Extension modules are tagged like _impasto.cpython-311-x86_64-linux-gnu.so.
        tag = name.split(".")[1] if name.count(".") >= 2 else ""
        if tag.startswith("cpython-") and tag[8:].split("-")[0] != running.replace(".", ""):
            digits = tag[8:].split("-")[0]
            built_for = f"{digits[0]}.{digits[1:]}" if digits else "another Python"
            return (f"impasto's core module was built for Python {built_for} ({name}), "
                    f"Blender runs Python {running}; rebuild it for Python {running}")
    return f"impasto's core module {os.path.basename(candidates[0])} cannot be imported: {error}"


try:
    from . import _impasto
    import_error = None
except ImportError as _error:
    _impasto = None
    import_error = _describe_import_failure(_error)


def require():
    """The ``_impasto`` module; raises RuntimeError saying what is wrong when it is unusable."""
    if _impasto is None:
        raise RuntimeError(import_error)
    return _impasto
