"""Render settings of the IMPASTO engine (Scene.impasto)."""
import bpy


class IMPASTO_PG_render_settings(bpy.types.PropertyGroup):
    method: bpy.props.EnumProperty(
        name="Method",
        description="How overlapping strokes are composited",
        items=[('DEPTH_OFFSET', "Depth Offset",
                "Sort splats by depth, each stroke pushed back by its stroke number times the "
                "depth offset, so later strokes paint over earlier ones on the same surface")],
        default='DEPTH_OFFSET',
    )
    depth_offset_per_stroke: bpy.props.FloatProperty(
        name="Depth Offset per Stroke",
        description="Depth (scene units) by which each later stroke is moved towards the camera",
        default=1e-5, min=0.0, soft_max=1e-2, precision=7, step=0.001,
    )
    tile_size: bpy.props.IntProperty(
        name="Tile Size", description="Side of the square render tiles, in pixels",
        default=64, min=8, max=1024,
    )
    use_canvas_texture: bpy.props.BoolProperty(
        name="Canvas Texture",
        description="Modulate every splat's alpha by a paper-like texture that stays fixed to "
                    "each stroke as painted, carried into other views by a similarity transform",
        default=False,
    )
    canvas_texture: bpy.props.PointerProperty(
        name="Canvas Image", type=bpy.types.Image,
        description="Image whose alpha (or luminance, without alpha) is the canvas texture",
    )
    canvas_tile_px: bpy.props.FloatProperty(
        name="Canvas Tile Size",
        description="Screen pixels, at paint time, over which the canvas image repeats once",
        default=256.0, min=1.0, soft_max=4096.0,
    )
    show_in_viewport: bpy.props.BoolProperty(
        name="Show Strokes in Viewport",
        description="Draw the stroke layers' brush splats in the 3D viewport",
        default=True,
    )
