"""Blender's own panels shown for the IMPASTO engine (COMPAT_ENGINES)."""
from bl_ui import (properties_data_camera, properties_output, properties_render,
                   properties_view_layer, properties_world)

ENGINE = "IMPASTO"

COMPATIBLE_PANELS = (
    properties_output.RENDER_PT_format,
    properties_output.RENDER_PT_frame_range,
    properties_output.RENDER_PT_time_stretching,
    properties_output.RENDER_PT_stereoscopy,
    properties_output.RENDER_PT_output,
    properties_output.RENDER_PT_output_views,
    properties_output.RENDER_PT_output_color_management,
    properties_output.RENDER_PT_encoding,
    properties_output.RENDER_PT_encoding_video,
    properties_output.RENDER_PT_encoding_audio,
    properties_output.RENDER_PT_post_processing,
    properties_output.RENDER_PT_stamp,
    properties_output.RENDER_PT_stamp_note,
    properties_output.RENDER_PT_stamp_burn,
    properties_render.RENDER_PT_color_management,
    properties_render.RENDER_PT_color_management_curves,
    properties_data_camera.DATA_PT_context_camera,
    properties_data_camera.DATA_PT_lens,
    properties_data_camera.DATA_PT_camera,
    properties_data_camera.DATA_PT_camera_display,
    properties_data_camera.DATA_PT_camera_display_composition_guides,
    properties_data_camera.DATA_PT_camera_safe_areas,
    properties_data_camera.DATA_PT_camera_safe_areas_center_cut,
    properties_data_camera.DATA_PT_camera_background_image,
    properties_data_camera.DATA_PT_custom_props_camera,
    properties_data_camera.CAMERA_PT_presets,
    properties_data_camera.SAFE_AREAS_PT_presets,
    properties_world.WORLD_PT_context_world,
    properties_world.WORLD_PT_custom_props,
    properties_view_layer.VIEWLAYER_PT_layer,
)


def register():
    for panel in COMPATIBLE_PANELS:
        panel.COMPAT_ENGINES.add(ENGINE)


def unregister():
    for panel in COMPATIBLE_PANELS:
        panel.COMPAT_ENGINES.discard(ENGINE)
