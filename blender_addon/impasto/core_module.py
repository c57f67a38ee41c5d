"""Imports the compiled core module ``_impasto`` and explains clearly why it is unusable when
it cannot be imported (missing, or built for another Python than the one Blender runs).

The add-on registers either way; everything that needs the core calls ``require()``, which
raises ``RuntimeError`` with that explanation.
"""
import glob
import os
import sys

_package_dir = os.path.dirname(os.path.abspath(__file__))


def _python_of(module_file):
    """'3.11' for _impasto.cpython-311-x86_64-linux-gnu.so, None for an untagged name."""
    tag = module_file.split(".")[1] if module_file.count(".") >= 2 else ""
    digits = tag[len("cpython-"):].split("-")[0] if tag.startswith("cpython-") else ""
    return f"{digits[0]}.{digits[1:]}" if len(digits) >= 2 else None


def _describe_import_failure(error):
    running = f"{sys.version_info.major}.{sys.version_info.minor}"
    candidates = sorted(os.path.basename(path) for path in
                        glob.glob(os.path.join(_package_dir, "_impasto*.so")) +
                        glob.glob(os.path.join(_package_dir, "_impasto*.pyd")))
    if not candidates:
        return (f"impasto's core module _impasto is missing from {_package_dir}: install an "
                f"impasto package built for Python {running}, or build one (cmake --build build "
                "--target addon_zip)")
    built_for = sorted({_python_of(name) for name in candidates} - {None},
                       key=lambda version: tuple(map(int, version.split("."))))
    if built_for and running not in built_for:
        return (f"impasto's core module was built for Python {' and '.join(built_for)} "
                f"({', '.join(candidates)}), this Blender runs Python {running}; rebuild it for "
                f"Python {running} (cmake -DIMPASTO_PYTHONS=...) or use a Blender whose Python "
                f"is {' or '.join(built_for)}")
    return f"impasto's core module {candidates[0]} cannot be imported: {error}"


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
