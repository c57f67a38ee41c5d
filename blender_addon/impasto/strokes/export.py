"""Stroke layers of a depsgraph gathered into one `_impasto.Strokes` in world space."""
import numpy as np

from .. import core_module
from ..animation.frame import FrameAnimation
from . import brushes as brush_export, layer_mesh
from .layer_mesh import is_stroke_layer


def visible_layer_instances(depsgraph):
    """(evaluated layer object, 4x4 world matrix as numpy) of every visible stroke layer,
    instanced ones included, in depsgraph order."""
    instances = []
    for instance in depsgraph.object_instances:
        obj = instance.object
        if is_stroke_layer(obj):
            instances.append((obj, np.array(instance.matrix_world, dtype=np.float64)))
    return instances


def layer_to_world(strokes, matrix_world):
    """Local layer arrays (layer_mesh.read_strokes) to world positions and radii: positions
    through the 4x4 matrix, radii scaled by the matrix's mean scale (cube root of |det|)."""
    linear = matrix_world[:3, :3]
    position = strokes["position"].astype(np.float64) @ linear.T + matrix_world[:3, 3]
    radius_scale = abs(np.linalg.det(linear)) ** (1.0 / 3.0)
    return position.astype(np.float32), (strokes["world_radius"] * radius_scale).astype(np.float32)


def layer_world_points(obj, matrix_world, arrays, frame):
    """World positions (P,3) and radii (P,) of a layer's points this frame: the rest-pose
    local points with the layer's configuration keys applied and skinned to the proxy's pose
    (thesis §4.3-4.4, animation/frame.py), then through `matrix_world`. arrays:
    layer_mesh.read_strokes of the layer; frame: an animation.frame.FrameAnimation."""
    posed = dict(arrays)
    posed["position"] = frame.posed_local_points(obj, arrays)
    return layer_to_world(posed, matrix_world)


def core_stroke_arrays(arrays, position, world_radius, brush_offset=0, opacity=1.0):
    """Keyword arrays of `_impasto.Strokes` from layer arrays with the given world positions
    and radii, every stroke with the layer's `opacity`."""
    return dict(
        position=position, world_radius=world_radius, pressure=arrays["pressure"],
        reference_screen=arrays["reference_screen"], stroke_start=arrays["stroke_start"],
        color=arrays["color"], width_px=arrays["width_px"], spacing=arrays["spacing"],
        flow=arrays["flow"], stroke_number=arrays["stroke_number"], seed=arrays["seed"],
        brush=(arrays["brush"] + brush_offset).astype(np.int32),
        pressure_width=arrays["pressure_width"], pressure_flow=arrays["pressure_flow"],
        jitter_rotation=arrays["jitter_rotation"], jitter_flow=arrays["jitter_flow"],
        jitter_width=arrays["jitter_width"],
        opacity=np.full(len(arrays["color"]), opacity, np.float32))


class GatheredStrokes:
    """All visible strokes of a depsgraph: `strokes` (_impasto.Strokes, world space),
    `brushes` (list of _impasto.Brush) and, when asked for, `brush_alphas` (list of (H,W)
    float32 arrays, same order) for viewport textures."""

    def __init__(self, strokes, brushes, brush_alphas):
        self.strokes = strokes
        self.brushes = brushes
        self.brush_alphas = brush_alphas

    @property
    def stroke_count(self):
        return 0 if self.strokes is None else self.strokes.stroke_count


def layer_stroke_arrays(depsgraph):
    """Every visible stroke layer of `depsgraph` with at least one stroke, in depsgraph order,
    as (layer object, its IMPASTO_PG_brush list, keyword arrays of `_impasto.Strokes`): world
    positions = evaluated matrix_world @ local, the local points first keyed and skinned to
    the proxy's pose (animation/frame.py), the layer's keyed opacity on every stroke, and
    brush indices offset by the brushes of the layers before it. Raises ValueError naming the
    layer and stroke on a brush index the layer lacks."""
    frame = FrameAnimation(depsgraph)
    brush_offset = 0
    for obj, matrix_world in visible_layer_instances(depsgraph):
        arrays = layer_mesh.read_strokes(obj.data)
        if len(arrays["stroke_start"]) < 2:
            continue
        layer_brushes = list(obj.impasto.brushes)
        used = np.unique(arrays["brush"])
        if used[0] < 0 or used[-1] >= len(layer_brushes):
            bad = int(used[0] if used[0] < 0 else used[-1])
            stroke = int(np.flatnonzero(arrays["brush"] == bad)[0])
            raise ValueError(f"stroke layer '{obj.name}': stroke {stroke} uses brush {bad} but "
                             f"the layer has {len(layer_brushes)} brush(es)")
        position, world_radius = layer_world_points(obj, matrix_world, arrays, frame)
        yield obj, layer_brushes, core_stroke_arrays(arrays, position, world_radius,
                                                     brush_offset, frame.layer_opacity(obj))
        brush_offset += len(layer_brushes)


def gather_strokes(depsgraph, with_brush_alphas=False):
    """Every visible stroke layer of `depsgraph` (layer_stroke_arrays) in one
    `_impasto.Strokes`, with the brushes of all layers concatenated. Raises ValueError naming
    the layer and stroke on bad strokes (the proxy or configuration key on bad animation
    data), RuntimeError on brush images that cannot be loaded."""
    impasto = core_module.require()
    combined = None
    brushes, brush_alphas = [], []
    for obj, layer_brushes, arrays in layer_stroke_arrays(depsgraph):
        layer_name = obj.name
        strokes = impasto.Strokes(**arrays)
        for brush in layer_brushes:
            brushes.append(brush_export.core_brush(brush, layer_name))
            if with_brush_alphas:
                brush_alphas.append(brush_export.brush_alpha(brush, layer_name))
        try:
            strokes.validate(len(brushes))
        except ValueError as error:
            raise ValueError(f"stroke layer '{layer_name}': {error}") from None
        if combined is None:
            combined = strokes
        else:
            combined.append(strokes)
    if combined is None:
        combined = impasto.Strokes(**empty_stroke_arrays())
    return GatheredStrokes(combined, brushes, brush_alphas)


def empty_stroke_arrays():
    """Keyword arrays of a `Strokes` with no stroke."""
    float_point = np.zeros(0, np.float32)
    return dict(position=np.zeros((0, 3), np.float32), world_radius=float_point,
                pressure=float_point, reference_screen=np.zeros((0, 2), np.float32),
                stroke_start=np.zeros(1, np.int32), color=np.zeros((0, 3), np.float32),
                width_px=float_point, spacing=float_point, flow=float_point,
                stroke_number=np.zeros(0, np.int32), seed=np.zeros(0, np.uint32),
                brush=np.zeros(0, np.int32), pressure_width=float_point,
                pressure_flow=float_point, jitter_rotation=float_point, jitter_flow=float_point,
                jitter_width=float_point, opacity=float_point)
