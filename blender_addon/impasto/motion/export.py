"""Motion objects from Blender as core objects: each mesh with motion effects becomes its time
aggregate object (sampling.py), its surface shader (shading.py) and its effect stack
(core_effects). The frame's motion objects are gathered by export_motion_objects.
"""
from .. import core_module
from . import weights
from .sampling import (MotionExportError, build_tao, current_time, effect_label,
                       object_time_range)
from .shading import shader_arrays, surface_shader


# The messages of the motion objects the last render left out (for scripts and tests).
last_render_problems = []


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


# --- shading ---------------------------------------------------------------------------------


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
