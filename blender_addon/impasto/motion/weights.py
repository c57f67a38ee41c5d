"""Weight curves w(t) of motion-blur effects, edited in the panel as curves.

Blender keeps a CurveMapping only inside nodes (and a few other structs), so each object with
blur effects owns a hidden node group (name starting with a dot) whose Float Curve nodes hold
one curve per effect; the panel draws a node's mapping with template_curve_mapping. The group
is an ID datablock pointed to by Object.impasto_motion.weight_curves: it is saved, undone,
appended and linked with the object.
"""
import bpy
import numpy as np


def weight_curve_group(obj, create=True):
    """The node group holding `obj`'s weight curves (created on demand), or None."""
    settings = obj.impasto_motion
    group = settings.weight_curves
    if group is None and create:
        group = bpy.data.node_groups.new(f".impasto weights {obj.name}", 'ShaderNodeTree')
        settings.weight_curves = group
    return group


def weight_curve_node(obj, effect, create=True):
    """The Float Curve node of `effect` (one of obj's effects), created flat at 1 on demand;
    None when it does not exist and `create` is False."""
    group = weight_curve_group(obj, create)
    if group is None:
        return None
    node = group.nodes.get(effect.weight_curve_node) if effect.weight_curve_node else None
    if node is None and create:
        node = group.nodes.new("ShaderNodeFloatCurve")
        curve = node.mapping.curves[0]
        # Flat at 1: a box shutter.
        curve.points[0].location = (0.0, 1.0)
        curve.points[1].location = (1.0, 1.0)
        node.mapping.update()
        effect.weight_curve_node = node.name
    return node


def remove_weight_curve(obj, effect):
    """Deletes the curve node of `effect`, if any."""
    group = weight_curve_group(obj, create=False)
    if group is not None and effect.weight_curve_node:
        node = group.nodes.get(effect.weight_curve_node)
        if node is not None:
            group.nodes.remove(node)
    effect.weight_curve_node = ""


def set_weight_curve(obj, effect, points):
    """Replaces the curve of `effect` by the points [(x, y), ...] with x in [0, 1] over the
    effect's range (for scripts and samples). Lifts the curve's clipping when y leaves [0, 1]."""
    node = weight_curve_node(obj, effect)
    mapping = node.mapping
    curve = mapping.curves[0]
    while len(curve.points) > 2:
        curve.points.remove(curve.points[-1])
    points = sorted(points)
    curve.points[0].location = points[0]
    curve.points[1].location = points[-1]
    for x, y in points[1:-1]:
        curve.points.new(x, y)
    ys = [y for _, y in points]
    if min(ys) < 0.0 or max(ys) > 1.0:
        mapping.use_clip = False
    mapping.update()


def sampled_weights(obj, effect, duration):
    """w(t) at effect.weight_samples evenly spaced times over the effect's range (duration
    frames): scale x curve / duration, so a flat curve at 1 is a box shutter; flat when the
    effect has no curve node (for example, made by a script without one)."""
    count = effect.weight_samples
    node = weight_curve_node(obj, effect, create=False)
    if node is None:
        values = np.ones(count)
    else:
        mapping = node.mapping
        mapping.initialize()
        curve = mapping.curves[0]
        values = np.array([mapping.evaluate(curve, float(x)) for x in np.linspace(0.0, 1.0, count)])
    return np.maximum(values, 0.0) * effect.weight_scale / duration
