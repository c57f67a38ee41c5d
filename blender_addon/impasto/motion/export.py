"""Motion objects from Blender: time aggregate objects (thesis §5.3.1) sampled from evaluated
meshes over their effects' time range, their surface shaders (Principled base colour or image
texture, the scene's lights, the world as ambient) and their effect stacks, as core objects.

Times are frames (with subframes). Sampling sets the scene's frame for every sample time through
a `set_time(t) -> depsgraph` callable: inside a render RenderEngine.frame_set (see
`engine_time_setter`), elsewhere Scene.frame_set (`scene_time_setter`); the caller restores
the frame afterwards.
"""
import math

import bpy
import numpy as np

from .. import compat, core_module
from ..export import world as world_export
from . import weights


# The messages of the motion objects the last render left out (for scripts and tests).
last_render_problems = []


class MotionExportError(ValueError):
    """A motion object that cannot be rendered; the message names it."""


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


def has_motion_effects(obj):
    """A mesh (not a stroke layer) with at least one enabled motion effect."""
    return (obj is not None and obj.type == 'MESH' and not obj.impasto.is_layer
            and any(effect.enabled for effect in obj.impasto_motion.effects))


def motion_objects(depsgraph):
    """The original objects of `depsgraph`'s visible (non-instanced) motion objects."""
    found = []
    for instance in depsgraph.object_instances:
        if instance.is_instance:
            continue
        obj = instance.object.original
        if has_motion_effects(obj) and obj not in found:
            found.append(obj)
    return found


def effect_label(index, effect):
    return f"effect {index + 1} ({effect.kind.replace('_', ' ').lower()})"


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


# --- shading ---------------------------------------------------------------------------------

def srgb_to_linear(values):
    values = np.asarray(values, np.float32)
    return np.where(values <= 0.04045, values / 12.92, ((values + 0.055) / 1.055) ** 2.4)


def image_texture(image):
    """(h, w, 4) float32 linear RGBA of a Blender image, row 0 at v = 0, or None."""
    width, height = image.size
    if width == 0 or height == 0:
        return None
    pixels = np.empty(width * height * 4, np.float32)
    image.pixels.foreach_get(pixels)
    pixels = pixels.reshape(height, width, 4)
    if not image.is_float and image.colorspace_settings.name == 'sRGB':
        pixels[..., :3] = srgb_to_linear(pixels[..., :3])
    return np.ascontiguousarray(pixels)


def base_color(obj):
    """(rgb, texture or None): the base colour of the first Principled (or Diffuse) BSDF of the
    object's first material (its value, or an Image Texture linked to it), else the material's
    viewport colour, else 0.8 grey."""
    material = obj.active_material if obj.active_material is not None else (
        obj.material_slots[0].material if obj.material_slots else None)
    if material is None:
        return (0.8, 0.8, 0.8), None
    if compat.uses_nodes(material):
        for node in material.node_tree.nodes:
            if node.type not in {'BSDF_PRINCIPLED', 'BSDF_DIFFUSE'}:
                continue
            socket = node.inputs["Base Color" if node.type == 'BSDF_PRINCIPLED' else "Color"]
            if socket.is_linked:
                source = socket.links[0].from_node
                if source.type == 'TEX_IMAGE' and source.image is not None:
                    texture = image_texture(source.image)
                    if texture is not None:
                        return tuple(socket.default_value[:3]), texture
            return tuple(socket.default_value[:3]), None
    return tuple(material.diffuse_color[:3]), None


def scene_lights(depsgraph, target):
    """Core light tuples (directional, vector, rgb) of the visible lights, scaled as Cycles
    lights a diffuse surface (measured: a white plane facing a sun of strength 1 renders 1 / pi,
    one 2 units from a 100 W point light 100 / (16 pi^2)): a sun is directional (towards the
    light, colour x strength / pi); other lights are point lights at their position with
    colour x power / (4 pi^2 d^2), d their distance to `target` (the core has no falloff). The
    world colour as ambient matches Cycles' unoccluded uniform world light likewise."""
    lights = []
    for instance in depsgraph.object_instances:
        obj = instance.object
        if obj.type != 'LIGHT':
            continue
        light = obj.data
        matrix = np.array(instance.matrix_world, dtype=np.float64)
        color = np.array(light.color[:3], np.float64)
        if light.type == 'SUN':
            direction = matrix[:3, :3] @ np.array((0.0, 0.0, 1.0))
            direction /= np.linalg.norm(direction)
            lights.append((True, tuple(direction), tuple(color * light.energy / math.pi)))
        else:
            position = matrix[:3, 3]
            distance_sq = max(float(np.sum((position - target) ** 2)), 1e-8)
            lights.append((False, tuple(position),
                           tuple(color * light.energy / (4.0 * math.pi ** 2 * distance_sq))))
    return lights


def shader_arrays(obj, depsgraph, scene):
    """(base colour, texture or None, ambient, lights) of SHADE: the base colour (or texture)
    lit by the lights, the world colour as ambient."""
    color, texture = base_color(obj)
    ambient = world_export.world_color(scene.world)
    target = np.array(obj.evaluated_get(depsgraph).matrix_world.translation, np.float64)
    return color, texture, ambient, scene_lights(depsgraph, target)


def surface_shader(arrays):
    """The core SurfaceShader of shader_arrays(...)."""
    impasto = core_module.require()
    color, texture, ambient, lights = arrays
    return impasto.SurfaceShader(base_color=color, ambient=ambient, lights=lights,
                                 texture=texture)


# --- effects ---------------------------------------------------------------------------------

def seed_vertices(obj, effect, index):
    group = obj.vertex_groups.get(effect.seed_group) if effect.seed_group else None
    if group is None:
        raise MotionExportError(
            f"motion object '{obj.name}': {effect_label(index, effect)} needs a vertex group of "
            f"seed vertices" + (f" ('{effect.seed_group}' does not exist)" if effect.seed_group
                                else ""))
    seeds = [v.index for v in obj.data.vertices
             if any(g.group == group.index and g.weight > 0.0 for g in v.groups)]
    if not seeds:
        raise MotionExportError(f"motion object '{obj.name}': vertex group '{group.name}' of "
                                f"{effect_label(index, effect)} has no vertices")
    return seeds


def core_effects(obj, frame):
    """The core MotionEffect list of `obj`'s enabled built-in effects at `frame`, and the
    (index, effect) pairs of its Python effects."""
    impasto = core_module.require()
    built_in, python = [], []
    for index, effect in enumerate(obj.impasto_motion.effects):
        if not effect.enabled:
            continue
        common = dict(time_begin=frame + effect.frame_begin, time_end=frame + effect.frame_end,
                      include_occluded=effect.include_occluded, opacity=effect.opacity,
                      time_shift=effect.time_shift)
        if effect.kind == 'PYTHON':
            # The function runs in Python (programmable.py); this silent stand-in (weights 0,
            # opacity 0) makes the core trace the object over the effect's range.
            python.append((index, effect))
            core = impasto.MotionEffect("MOTION_BLUR", weights=[0.0, 0.0],
                                        **dict(common, opacity=0.0, time_shift=0.0))
        elif effect.kind == 'INSTANT_RENDER':
            core = impasto.MotionEffect("INSTANT_RENDER", time=frame + effect.time_offset, **common)
        elif effect.kind == 'MOTION_BLUR':
            duration = effect.frame_end - effect.frame_begin
            core = impasto.MotionEffect(
                "MOTION_BLUR", weights=list(weights.sampled_weights(obj, effect, duration)),
                **common)
        elif effect.kind == 'SPEED_LINES':
            core = impasto.MotionEffect(
                "SPEED_LINES", time=frame, seed_vertices=seed_vertices(obj, effect, index),
                line_width=effect.line_width, line_length=effect.line_length, **common)
        else:
            core = impasto.MotionEffect(
                "STROBOSCOPIC", time=frame, strobe_spacing=effect.strobe_spacing,
                strobe_length=effect.strobe_length, strobe_fade_time=effect.strobe_fade_time,
                angle_falloff=effect.angle_falloff, **common)
        built_in.append(core)
    return built_in, python


class ExportedMotionObject:
    def __init__(self, name, tao, core_object, python_effects, shading):
        self.name = name
        self.tao = tao
        self.shading = shading
        self.core_object = core_object
        self.python_effects = python_effects


def export_motion_objects(depsgraph, scene, set_time, camera, report=None):
    """Every motion object of `depsgraph` as an ExportedMotionObject (core MotionObject with
    TAO, shader and built-in effects). An object that cannot be rendered (topology change,
    zero-length range, bad effect settings) is left out and `report(message)` is called with a
    message naming it. Restores the scene's frame through `set_time`."""
    impasto = core_module.require()
    frame = current_time(scene)
    objects = motion_objects(depsgraph)
    exported = []
    taos = {}
    try:
        for obj in objects:
            try:
                object_time_range(obj, frame)
                taos[obj.name] = build_tao(obj, set_time, frame)
            except (ValueError, RuntimeError) as error:  # MotionExportError, or from the core
                message = str(error)
                if not message.startswith("motion object"):
                    message = f"motion object '{obj.name}': {message}"
                if report is None:
                    raise MotionExportError(message) from None
                report(message)
    finally:
        if objects:
            depsgraph = set_time(frame)
    for obj in objects:
        if obj.name not in taos:
            continue
        try:
            effects, python = core_effects(obj, frame)
            shading = shader_arrays(obj, depsgraph, scene)
            core_object = impasto.MotionObject(taos[obj.name], surface_shader(shading), effects)
            # Validates the effects against the TAO now, so one bad object spares the others.
            impasto.MotionRenderer(camera, [core_object])
        except ValueError as error:
            message = str(error)
            if not message.startswith("motion object"):
                message = f"motion object '{obj.name}': {message}"
            if report is None:
                raise MotionExportError(message) from None
            report(message)
            continue
        exported.append(ExportedMotionObject(obj.name, taos[obj.name], core_object, python,
                                             shading))
    return exported
