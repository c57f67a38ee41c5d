"""Settings of the painting tools (Scene.impasto_paint): which proxy shapes the canvas and
how each tool embeds a stroke (thesis §3.3.3, §3.4). How a stroke looks (colour, width, flow,
spacing, jitter, brush) comes from the active layer's stroke settings."""
import bpy


def _is_mesh(self, obj):
    return obj.type == 'MESH' and not obj.impasto.is_layer


class IMPASTO_PG_paint_settings(bpy.types.PropertyGroup):
    proxy: bpy.props.PointerProperty(
        name="Proxy", type=bpy.types.Object, poll=_is_mesh,
        description="Mesh whose signed distance is the canvas (default: the layer's parent)",
    )
    level: bpy.props.FloatProperty(
        name="Level", default=0.0, soft_min=-1.0, soft_max=1.0, subtype='DISTANCE',
        description="Distance from the proxy's surface at which Level Set strokes lie",
    )
    offset_mode: bpy.props.EnumProperty(
        name="Random Offset",
        items=[('NONE', "None", "Every stroke on the level"),
               ('PER_STROKE', "Per Stroke", "Each stroke on its own random level near the level"),
               ('PER_POINT', "Per Point", "Each point on its own random level near the level")],
        default='NONE',
    )
    offset_amplitude: bpy.props.FloatProperty(
        name="Offset", default=0.01, min=0.0, soft_max=0.2, subtype='DISTANCE',
        description="Largest random offset from the level",
    )
    level_start: bpy.props.FloatProperty(
        name="Start Level", default=0.0, soft_min=-1.0, soft_max=1.0, subtype='DISTANCE',
        description="Level where Hair and Feather strokes start",
    )
    level_end: bpy.props.FloatProperty(
        name="End Level", default=0.1, soft_min=-1.0, soft_max=1.0, subtype='DISTANCE',
        description="Level where Hair and Feather strokes end",
    )
    shaping_radius: bpy.props.FloatProperty(
        name="Shaping Radius", default=0.2, min=1e-4, soft_max=2.0, subtype='DISTANCE',
        description="Points within this distance of a Smudge or Expand stroke move, with a "
                    "smooth falloff (2r^3 - 3r^2 + 1)",
    )
    shaping_distance: bpy.props.FloatProperty(
        name="Shaping Distance", default=0.05, soft_min=-0.5, soft_max=0.5, subtype='DISTANCE',
        description="How far points on the stroke move: along the stroke (Smudge) or along "
                    "the canvas normal, outward when positive (Expand)",
    )
    sculpt_radius: bpy.props.FloatProperty(
        name="Sculpt Radius", default=0.15, min=1e-4, soft_max=2.0, subtype='DISTANCE',
        description="Radius R of a sculpt stroke's influence on the canvas",
    )
    sculpt_strength: bpy.props.FloatProperty(
        name="Sculpt Strength", default=0.3, min=0.0, max=0.95, subtype='FACTOR',
        description="How far the canvas moves near the stroke, as a fraction of the radius",
    )
