"""Motion objects sampled over time: the time aggregate object (thesis §5.3.1) of a mesh, from
its evaluated mesh at sample times chosen over its effects' time range (uniform or adaptive).

Times are frames (with subframes). Sampling sets the scene's frame for every sample time through
a `set_time(t) -> depsgraph` callable: inside a render RenderEngine.frame_set (see
`engine_time_setter`), elsewhere Scene.frame_set (`scene_time_setter`); the caller restores
the frame afterwards.
"""
import math

import bpy
import numpy as np

from .. import core_module


class MotionExportError(ValueError):
    """A motion object that cannot be rendered; the message names it."""


def effect_label(index, effect):
    return f"effect {index + 1} ({effect.kind.replace('_', ' ').lower()})"


def split_frame(time):
    frame = math.floor(time)
    return int(frame), float(time - frame)


def scene_time_setter(scene):
    """set_time(t) for use outside a render: Scene.frame_set, the view layer's depsgraph."""
    def set_time(time):
        frame, subframe = split_frame(time)
        scene.frame_set(frame, subframe=subframe)
        return bpy.context.evaluated_depsgraph_get()
    return set_time


def engine_time_setter(engine, depsgraph):
    """set_time(t) inside RenderEngine.render: RenderEngine.frame_set re-evaluates `depsgraph`."""
    def set_time(time):
        frame, subframe = split_frame(time)
        engine.frame_set(frame, subframe)
        return depsgraph
    return set_time


def current_time(scene):
    return scene.frame_current + scene.frame_subframe


def object_time_range(obj, frame):
    """[begin, end] in frames covering every enabled effect of `obj` at `frame`; raises
    MotionExportError for an effect with an empty range or when the union is zero-length."""
    begin, end = math.inf, -math.inf
    for index, effect in enumerate(obj.impasto_motion.effects):
        if not effect.enabled:
            continue
        if not effect.frame_end > effect.frame_begin:
            raise MotionExportError(
                f"motion object '{obj.name}': {effect_label(index, effect)} has a zero-length "
                f"time range (from {effect.frame_begin:g} to {effect.frame_end:g} frames)")
        begin = min(begin, frame + effect.frame_begin)
        end = max(end, frame + effect.frame_end)
        if effect.kind == 'INSTANT_RENDER':
            instant = frame + effect.time_offset
            begin, end = min(begin, instant), max(end, instant)
    if not end > begin:
        raise MotionExportError(f"motion object '{obj.name}': no enabled effect with a time range")
    return begin, end


class MeshSample:
    """World positions (V,3) float64 and triangles (F,3) int32 of an evaluated mesh."""

    def __init__(self, positions, triangles):
        self.positions = positions
        self.triangles = triangles


def read_mesh(obj, depsgraph, read_topology=True):
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        count = len(mesh.vertices)
        local = np.empty(count * 3, np.float64)
        mesh.vertices.foreach_get("co", local)
        matrix = np.array(evaluated.matrix_world, dtype=np.float64)
        positions = local.reshape(-1, 3) @ matrix[:3, :3].T + matrix[:3, 3]
        triangles = None
        if read_topology:
            mesh.calc_loop_triangles()
            triangles = np.empty(len(mesh.loop_triangles) * 3, np.int32)
            mesh.loop_triangles.foreach_get("vertices", triangles)
            triangles = triangles.reshape(-1, 3)
    finally:
        evaluated.to_mesh_clear()
    return MeshSample(positions, triangles)


def per_vertex_uvs(obj, depsgraph):
    """(V,2) uvs of the active UV map (a vertex on a seam takes one of its loops' uvs), or None."""
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        layer = mesh.uv_layers.active
        if layer is None:
            return None
        loop_uv = np.empty(len(mesh.loops) * 2, np.float64)
        layer.data.foreach_get("uv", loop_uv)
        loop_vertex = np.empty(len(mesh.loops), np.int32)
        mesh.loops.foreach_get("vertex_index", loop_vertex)
        uvs = np.zeros((len(mesh.vertices), 2))
        uvs[loop_vertex] = loop_uv.reshape(-1, 2)
        return uvs
    finally:
        evaluated.to_mesh_clear()


def spread_vertices(vertex_count, count):
    """`count` vertex indices spread evenly over the mesh (all when count is 0 or too large)."""
    if count <= 0 or count >= vertex_count:
        return []
    return [int(i) for i in np.linspace(0, vertex_count - 1, count).round()]


class ObjectSampler:
    """Samples one object's evaluated mesh at given times, checking its topology."""

    def __init__(self, obj, set_time):
        self.obj = obj
        self.set_time = set_time
        self.samples = {}
        self.first = None  # (time, MeshSample) of the first sample, for the topology check

    def sample(self, time):
        if time in self.samples:
            return self.samples[time]
        depsgraph = self.set_time(time)
        sample = read_mesh(self.obj, depsgraph)
        if self.first is None:
            self.first = (time, sample)
        else:
            first_time, first = self.first
            if (sample.positions.shape != first.positions.shape
                    or sample.triangles.shape != first.triangles.shape
                    or not np.array_equal(sample.triangles, first.triangles)):
                raise MotionExportError(
                    f"motion object '{self.obj.name}': its topology changes at frame {time:.3f} "
                    f"({len(sample.positions)} vertices, {len(sample.triangles)} triangles) "
                    f"from frame {first_time:.3f} ({len(first.positions)} vertices, "
                    f"{len(first.triangles)} triangles); motion effects need a static topology")
        self.samples[time] = sample
        return sample


def sample_times(obj, sampler, begin, end):
    """The object's TAO sample times over [begin, end]: uniform, or adaptive (Eq. 5.1)."""
    impasto = core_module.require()
    settings = obj.impasto_motion
    if settings.sampling == 'UNIFORM':
        return list(impasto.uniform_sample_times(begin, end, settings.sample_count))
    first = sampler.sample(begin)
    subset = spread_vertices(len(first.positions), settings.adaptive_vertices)
    return list(impasto.adaptive_sample_times(
        lambda t: sampler.sample(t).positions, begin, end,
        initial_count=settings.initial_count,
        coarsen_threshold_rad=settings.coarsen_threshold,
        refine_threshold_rad=settings.refine_threshold,
        max_samples=settings.max_samples, vertex_subset=subset))


def build_tao(obj, set_time, frame):
    """The TAO of `obj` over its effects' range at `frame` (frames), and its sample times.
    Leaves the scene at the last sample time: the caller restores the frame."""
    impasto = core_module.require()
    begin, end = object_time_range(obj, frame)
    sampler = ObjectSampler(obj, set_time)
    times = sample_times(obj, sampler, begin, end)
    if len(times) < 2:
        raise MotionExportError(f"motion object '{obj.name}': fewer than 2 samples")
    samples = [sampler.sample(t) for t in times]
    depsgraph = set_time(times[0])
    uvs = per_vertex_uvs(obj, depsgraph)
    triangles = samples[0].triangles
    if len(triangles) == 0:
        raise MotionExportError(f"motion object '{obj.name}' has no faces")
    positions = np.stack([s.positions for s in samples])
    try:
        tao = impasto.TimeAggregateObject(np.asarray(times, np.float64), positions, triangles,
                                          uvs=uvs)
    except ValueError as error:
        raise MotionExportError(f"motion object '{obj.name}': {error}") from None
    return tao
