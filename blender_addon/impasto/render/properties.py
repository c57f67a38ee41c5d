"""Render settings of the IMPASTO engine (Scene.impasto)."""
import bpy


class IMPASTO_PG_render_settings(bpy.types.PropertyGroup):
    method: bpy.props.EnumProperty(
        name="Method",
        description="How overlapping strokes are composited",
        items=[('DEPTH_OFFSET', "Depth Offset",
                "Sort splats by depth, each stroke pushed back by its stroke number times the "
                "depth offset, so later strokes paint over earlier ones on the same surface"),
               ('MIXED_ORDER', "Mixed Order",
                "Per pixel, paint order among fragments closer in depth than the paint order "
                "window and depth order between farther ones, blended smoothly (slower, "
                "free of popping)"),
               ('DEPTH_ONLY', "Depth Only",
                "Per pixel, a smooth depth order that ignores the paint order: fragments "
                "within the paint order window blend by depth")],
        default='MIXED_ORDER',
    )
    fragment_memory_budget_mib: bpy.props.IntProperty(
        name="Fragment Memory",
        description="Memory (MiB) that the per-pixel fragment lists of Mixed Order and Depth "
                    "Only may take; tiles that would need more are rendered in smaller parts, "
                    "a single pixel in depth slices",
        default=2048, min=64, soft_max=16384,
    )
    paint_order_window: bpy.props.FloatProperty(
        name="Paint Order Window",
        description="Depth range (scene units) within which fragments composite in paint "
                    "order; farther apart they composite in depth order",
        default=0.05, min=1e-6, soft_max=1.0, precision=4, step=0.1, subtype='DISTANCE',
    )
    paint_order_window_growth: bpy.props.FloatProperty(
        name="Window Growth",
        description="How much the paint order window widens per unit of depth from the "
                    "camera (the window at depth z is window + growth x z): with perspective, "
                    "far surfaces pack more depth into a pixel",
        default=0.0, min=0.0, max=0.99, precision=3, subtype='FACTOR',
    )
    smoothing: bpy.props.FloatProperty(
        name="Smoothing",
        description="Width of the blend between paint order and depth order, as a fraction "
                    "of the paint order window (lower: quicker transitions, more popping)",
        default=0.5, min=0.001, max=1.0, subtype='FACTOR',
    )
    depth_offset_per_stroke: bpy.props.FloatProperty(
        name="Depth Offset per Stroke",
        description="Depth (scene units) by which each later stroke is moved towards the camera",
        default=1e-5, min=0.0, soft_max=1e-2, precision=7, step=0.001,
    )
    use_deep_output: bpy.props.BoolProperty(
        name="Deep EXR",
        description="Also write every pixel's fragments with their mixed-order colours as a "
                    "deep OpenEXR file, to merge with other deep renders in a compositor "
                    "(Mixed Order or Depth Only, opaque layers)",
        default=False,
    )
    deep_output_path: bpy.props.StringProperty(
        name="Deep Output",
        description="Deep EXR file of each frame; # characters become the frame number "
                    "(four digits are added when there are none)",
        default="//deep/impasto_####.exr", subtype='FILE_PATH',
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
