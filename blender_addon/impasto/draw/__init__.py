"""Viewport drawing of stroke layers (nothing is registered in background mode, which has no
GPU drawing). Registered in order, unregistered in reverse."""
from . import viewport


def register():
    viewport.register()


def unregister():
    viewport.unregister()
