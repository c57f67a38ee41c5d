"""Animating paintings in Blender (thesis ch. 4): stroke skinning to the proxy's deformation
(skinning.py). The maths is in the core module (_impasto, core/animation); this package reads
the depsgraph into arrays and stores bindings in the layer meshes."""
