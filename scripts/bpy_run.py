"""Runs a script the way `blender -b --factory-startup --addons impasto` does, in a Python
whose site-packages hold PyPI's `bpy` (Blender as a Python module, which has no command line):

    python scripts/bpy_run.py [FILE.blend] [--python SCRIPT] [-f FRAME | -a] [-- ARGS...]

The add-on is enabled from the folder that BLENDER_USER_SCRIPTS names (its addons/impasto).
SCRIPT sees sys.argv as under Blender (ARGS after "--"), and a SystemExit it raises ends this
process with its code, as Blender's --python-exit-code does. -f and -a render like Blender's
flags and exit non-zero when the render fails.
"""
import argparse
import os
import runpy
import sys


def parse_arguments(argv):
    ours, script_arguments = (argv[:argv.index("--")], argv[argv.index("--"):]) \
        if "--" in argv else (argv, [])
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("blend_file", nargs="?")
    parser.add_argument("--python", dest="script")
    parser.add_argument("-f", "--render-frame", type=int, dest="frame")
    parser.add_argument("-a", "--render-anim", action="store_true", dest="animation")
    parser.add_argument("--addons", default="impasto",
                        help="comma-separated add-ons to enable (default: impasto)")
    return parser.parse_args(ours), script_arguments


def main(argv):
    arguments, script_arguments = parse_arguments(argv)
    import bpy  # first: it puts Blender's own modules (addon_utils) on sys.path
    import addon_utils
    modules = list(filter(None, arguments.addons.split(",")))

    def enable_addons(*_):
        for module in modules:
            if addon_utils.check(module)[1]:
                continue
            if addon_utils.enable(module, default_set=True, handle_error=None) is None:
                raise SystemExit(f"bpy_run: add-on '{module}' could not be enabled (BLENDER_USER_"
                                 f"SCRIPTS={os.environ.get('BLENDER_USER_SCRIPTS')})")

    # As with Blender's --addons, the add-ons stay enabled when a script resets to the factory
    # settings (which, in bpy, also resets the preferences that list them).
    bpy.app.handlers.load_factory_preferences_post.append(
        bpy.app.handlers.persistent(enable_addons))
    bpy.ops.wm.read_factory_settings(use_empty=False)
    enable_addons()
    if arguments.blend_file:
        bpy.ops.wm.open_mainfile(filepath=os.path.abspath(arguments.blend_file))
    if arguments.script:
        sys.argv = [arguments.script, *script_arguments]
        runpy.run_path(arguments.script, run_name="__main__")
    if arguments.frame is not None or arguments.animation:
        scene = bpy.context.scene
        if arguments.frame is not None:
            scene.frame_set(arguments.frame)
        result = bpy.ops.render.render(animation=arguments.animation,
                                       write_still=not arguments.animation)
        if result != {'FINISHED'}:
            raise SystemExit(f"bpy_run: render returned {result}")


if __name__ == "__main__":
    try:
        main(sys.argv[1:])
        code = 0
    except SystemExit as exit_request:
        code = exit_request.code
        if not isinstance(code, int):
            print(code, file=sys.stderr)
            code = 0 if code is None else 1
    # bpy (4.5, 5.3) can hang at interpreter exit in a static destructor (a file-closing
    # thread's condition variable): flush and leave without running exit handlers.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)
