"""Depsgraph and datablocks to arrays and core objects: cameras, strokes, brushes.
No Blender classes are registered here."""
