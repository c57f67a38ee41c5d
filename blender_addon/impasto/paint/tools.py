"""The painting tools in the 3D viewport's toolbar (Object Mode): Level Set, Hair, Feather,
Sculpt Outward and Sculpt Inward. Each drags IMPASTO_OT_paint_stroke with its tool; the tool
header and the sidebar show the settings."""
import bpy

from ..strokes.layer_mesh import is_stroke_layer


def draw_tool_settings(context, layout, tool_name, header):
    settings = context.scene.impasto_paint
    layout.prop(settings, "proxy")
    if tool_name == 'LEVEL_SET':
        layout.prop(settings, "level")
        layout.prop(settings, "offset_mode", text="" if header else "Random Offset")
        if settings.offset_mode != 'NONE':
            layout.prop(settings, "offset_amplitude")
    elif tool_name in {'HAIR', 'FEATHER'}:
        layout.prop(settings, "level_start")
        layout.prop(settings, "level_end")
    elif tool_name in {'SMUDGE', 'EXPAND'}:
        layout.prop(settings, "level", text="Path Level")
        layout.prop(settings, "shaping_radius")
        layout.prop(settings, "shaping_distance")
        return
    else:
        layout.prop(settings, "sculpt_radius")
        layout.prop(settings, "sculpt_strength")
        return
    layer = context.active_object
    if not is_stroke_layer(layer):
        layout.label(text="No active stroke layer", icon='ERROR')
        return
    stroke = layer.impasto.stroke_settings
    for name in ("color", "width_px", "flow", "spacing") if header else \
            ("color", "width_px", "flow", "spacing", "brush", "pressure_width", "pressure_flow",
             "jitter_rotation", "jitter_flow", "jitter_width"):
        layout.prop(stroke, name)


def make_tool(tool_name, label, description, icon):
    def draw_settings(context, layout, tool):
        draw_tool_settings(context, layout, tool_name, header=True)

    return type(f"IMPASTO_TL_{tool_name.lower()}", (bpy.types.WorkSpaceTool,), {
        "bl_space_type": 'VIEW_3D',
        "bl_context_mode": 'OBJECT',
        "bl_idname": f"impasto.{tool_name.lower()}",
        "bl_label": label,
        "bl_description": description,
        "bl_icon": icon,
        "bl_keymap": (("impasto.paint_stroke", {"type": 'LEFTMOUSE', "value": 'PRESS'},
                       {"properties": [("tool", tool_name)]}),),
        "draw_settings": draw_settings,
        "tool_name": tool_name,
    })


TOOL_CLASSES = (
    make_tool('LEVEL_SET', "Level Set", "Paint strokes on a level set of the proxy's distance",
              "ops.gpencil.draw"),
    make_tool('HAIR', "Hair", "Paint hair and fur: strokes leaving the proxy along its normal",
              "ops.gpencil.draw.line"),
    make_tool('FEATHER', "Feather", "Paint feathers: strokes leaving the proxy tangentially",
              "ops.gpencil.draw.poly"),
    make_tool('SCULPT_OUT', "Sculpt Outward", "Push the canvas out along a stroke",
              "ops.sculpt.border_hide"),
    make_tool('SCULPT_IN', "Sculpt Inward", "Pull the canvas in along a stroke",
              "ops.sculpt.border_mask"),
    make_tool('SMUDGE', "Smudge", "Drag the layer's strokes along a stroke, as a position key "
              "at the current configuration", "ops.gpencil.sculpt_smooth"),
    make_tool('EXPAND', "Expand", "Push the layer's strokes out along the canvas normal, as a "
              "position key at the current configuration", "ops.gpencil.sculpt_thickness"),
)


class IMPASTO_PT_paint_tool(bpy.types.Panel):
    """The active painting tool's settings in the sidebar's impasto tab."""
    bl_label = "Painting Tool"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "impasto"

    @classmethod
    def poll(cls, context):
        return active_tool_name(context) is not None

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        draw_tool_settings(context, layout, active_tool_name(context), header=False)
        layout.operator("impasto.reproject_layer")


def active_tool_name(context):
    tool = context.workspace.tools.from_space_view3d_mode(context.mode, create=False)
    if tool is None:
        return None
    for cls in TOOL_CLASSES:
        if cls.bl_idname == tool.idname:
            return cls.tool_name
    return None


_tools_registered = False


def register():
    """Adds the tools to the toolbar. Without a window manager's key configuration (Blender
    started in the background with the add-on enabled in the preferences) there is no
    toolbar to add them to, and nothing to paint with: they are left out."""
    global _tools_registered
    window_manager = bpy.context.window_manager
    if window_manager is None or window_manager.keyconfigs.default is None:
        return
    for index, cls in enumerate(TOOL_CLASSES):
        bpy.utils.register_tool(cls, separator=index == 0, group=False)
    _tools_registered = True


def unregister():
    global _tools_registered
    if not _tools_registered:
        return
    for cls in reversed(TOOL_CLASSES):
        bpy.utils.unregister_tool(cls)
    _tools_registered = False
