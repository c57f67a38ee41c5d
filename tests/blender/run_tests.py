"""Runs the pytest suite of tests/blender inside Blender and exits with pytest's code.

    BLENDER_USER_SCRIPTS=build/blender_scripts blender -b --factory-startup --addons impasto \
        --python tests/blender/run_tests.py -- [pytest args]
"""
import os
import sys

import pytest

sys.dont_write_bytecode = True
arguments = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
tests_dir = os.path.dirname(os.path.abspath(__file__))
exit_code = pytest.main([tests_dir, "-p", "no:cacheprovider", *arguments])
sys.exit(int(exit_code))
