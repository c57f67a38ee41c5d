"""Stroke layer settings (Object.impasto): the layer mark, its brushes and the settings used
for new strokes. The strokes themselves live in the layer's mesh (see layer_mesh.py)."""
import math

import bpy



class IMPASTO_PG_brush(bpy.types.PropertyGroup):
    """One brush of a layer; a stroke's brush index points into the layer's brush list."""
    kind: bpy.props.EnumProperty(
        name="Kind",
        items=[('SOFT_ROUND', "Soft Round", "Built-in round brush with a soft edge"),
               ('IMAGE', "Image", "An image's alpha (its luminance when it has no alpha)")],
        default='SOFT_ROUND',
    )
    image: bpy.props.PointerProperty(
        name="Image", type=bpy.types.Image,
        description="Brush texture; pack it into the .blend to keep it with the file",
    )


class IMPASTO_PG_stroke_settings(bpy.types.PropertyGroup):
    """Settings of one stroke (thesis Eq. 2.1 and §2.1.3-2.1.4)."""
    color: bpy.props.FloatVectorProperty(
        name="Colour", subtype='COLOR', size=3, min=0.0, soft_max=1.0,
        default=(0.8, 0.35, 0.2), description="Stroke colour, linear RGB",
    )
    width_px: bpy.props.FloatProperty(
        name="Width", subtype='PIXEL', default=12.0, min=0.1, soft_max=200.0,
        description="Painted screen width rho of the brush, in pixels",
    )
    spacing: bpy.props.FloatProperty(
        name="Spacing", default=0.1, min=0.01, soft_max=2.0,
        description="Distance between splats as a fraction of the splat width (sigma)",
    )
    flow: bpy.props.FloatProperty(
        name="Flow", default=1.0, min=0.0, max=1.0, subtype='FACTOR',
        description="Alpha factor of each splat",
    )
    brush: bpy.props.IntProperty(
        name="Brush", default=0, min=0, description="Index into the layer's brush list",
    )
    pressure_width: bpy.props.FloatProperty(
        name="Pressure → Width", default=0.0, min=0.0, max=1.0, subtype='FACTOR',
        description="How much pen pressure scales the width",
    )
    pressure_flow: bpy.props.FloatProperty(
        name="Pressure → Flow", default=0.0, min=0.0, max=1.0, subtype='FACTOR',
        description="How much pen pressure scales the flow",
    )
    jitter_rotation: bpy.props.FloatProperty(
        name="Rotation Jitter", subtype='ANGLE', default=0.0, min=0.0, max=math.pi,
        description="Random rotation of each splat, up to this angle",
    )
    jitter_flow: bpy.props.FloatProperty(
        name="Flow Jitter", default=0.0, min=0.0, max=1.0, subtype='FACTOR',
        description="Random reduction of each splat's flow, as a fraction of the flow",
    )
    jitter_width: bpy.props.FloatProperty(
        name="Width Jitter", default=0.0, min=0.0, max=1.0, subtype='FACTOR',
        description="Random change of each splat's width, as a fraction of the width",
    )

    # Names of the settings that map one-to-one onto per-stroke mesh attributes.
    stroke_attribute_names = ("color", "width_px", "spacing", "flow", "brush", "pressure_width",
                              "pressure_flow", "jitter_rotation", "jitter_flow", "jitter_width")


class IMPASTO_PG_layer(bpy.types.PropertyGroup):
    """A stroke layer's settings. The animation package adds the layer's configuration and
    temporal keys (animation/properties.py, layer_properties)."""
    is_layer: bpy.props.BoolProperty(
        name="Stroke Layer", default=False,
        description="This mesh object holds impasto strokes (its vertices are stroke points)",
    )
    opacity: bpy.props.FloatProperty(
        name="Opacity", default=1.0, min=0.0, max=1.0, subtype='FACTOR',
        description="Opacity of the whole layer, applied after its strokes are composited, so "
                    "they never show through each other (animatable; the viewport shows it "
                    "as flow)",
    )
    follow_proxy_deformation: bpy.props.BoolProperty(
        name="Follow Proxy Deformation", default=True,
        description="Strokes follow the deformation of the proxy (the mesh parent) by stroke "
                    "skinning: armature, shape keys and modifiers that keep its vertices move "
                    "them; strokes are stored in the proxy's rest pose",
    )
    brushes: bpy.props.CollectionProperty(type=IMPASTO_PG_brush, name="Brushes")
    active_brush_index: bpy.props.IntProperty(name="Active Brush", default=0, min=0)
    stroke_settings: bpy.props.PointerProperty(
        type=IMPASTO_PG_stroke_settings, name="Stroke Settings",
        description="Settings for new strokes, and the values applied to existing strokes",
    )
