"""Blender's own panels shown for the IMPASTO engine (COMPAT_ENGINES).

Panels are named, not imported: a panel that a Blender version does not have (the camera's
SAFE_AREAS_PT_presets is gone in 4.x, for instance) is left out there.
"""
import importlib

ENGINE = "IMPASTO"

# bl_ui module -> names of its panels.
COMPATIBLE_PANELS = {
    "properties_output": (
        "RENDER_PT_format", "RENDER_PT_frame_range", "RENDER_PT_time_stretching",
        "RENDER_PT_stereoscopy", "RENDER_PT_output", "RENDER_PT_output_views",
        "RENDER_PT_output_color_management", "RENDER_PT_encoding", "RENDER_PT_encoding_video",
        "RENDER_PT_encoding_audio", "RENDER_PT_post_processing", "RENDER_PT_stamp",
        "RENDER_PT_stamp_note", "RENDER_PT_stamp_burn",
    ),
    "properties_render": (
        "RENDER_PT_color_management", "RENDER_PT_color_management_curves",
    ),
    "properties_data_camera": (
        "DATA_PT_context_camera", "DATA_PT_lens", "DATA_PT_camera", "DATA_PT_camera_display",
        "DATA_PT_camera_display_composition_guides", "DATA_PT_camera_safe_areas",
        "DATA_PT_camera_safe_areas_center_cut", "DATA_PT_camera_background_image",
        "DATA_PT_custom_props_camera", "CAMERA_PT_presets", "SAFE_AREAS_PT_presets",
    ),
    "properties_world": (
        "WORLD_PT_context_world", "WORLD_PT_custom_props",
    ),
    "properties_view_layer": (
        "VIEWLAYER_PT_layer",
    ),
}


def _panels():
    for module_name, panel_names in COMPATIBLE_PANELS.items():
        module = importlib.import_module(f"bl_ui.{module_name}")
        for name in panel_names:
            panel = getattr(module, name, None)
            if panel is not None:
                yield panel


def register():
    for panel in _panels():
        panel.COMPAT_ENGINES.add(ENGINE)


def unregister():
    for panel in _panels():
        panel.COMPAT_ENGINES.discard(ENGINE)
