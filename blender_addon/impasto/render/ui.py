"""Render properties panels of the IMPASTO engine."""
import bpy

from ..panels import draw_core_status


class ImpastoRenderPanel:
    """Mixin of the panels in the Render tab, shown when the render engine is IMPASTO."""
    bl_space_type = 'PROPERTIES'
    bl_region_type = 'WINDOW'
    bl_context = "render"
    COMPAT_ENGINES = {'IMPASTO'}

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES


class IMPASTO_PT_render_settings(ImpastoRenderPanel, bpy.types.Panel):
    bl_label = "impasto"

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        draw_core_status(layout)
        settings = context.scene.impasto
        layout.prop(settings, "method")
        if settings.method == 'DEPTH_OFFSET':
            layout.prop(settings, "depth_offset_per_stroke")
        else:
            layout.prop(settings, "paint_order_window")
            layout.prop(settings, "paint_order_window_growth")
            layout.prop(settings, "smoothing")
            layout.prop(settings, "fragment_memory_budget_mib")
            layout.prop(settings, "use_deep_output")
            row = layout.row()
            row.active = settings.use_deep_output
            row.prop(settings, "deep_output_path")
        layout.prop(settings, "tile_size")
        layout.prop(settings, "use_canvas_texture")
        column = layout.column()
        column.active = settings.use_canvas_texture
        column.template_ID(settings, "canvas_texture", open="image.open")
        column.prop(settings, "canvas_tile_px")


class IMPASTO_PT_film(ImpastoRenderPanel, bpy.types.Panel):
    bl_label = "Film"

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        layout.prop(context.scene.render, "film_transparent", text="Transparent")
        if not context.scene.render.film_transparent:
            if context.scene.world is not None:
                layout.prop(context.scene.world, "color", text="Background")
            else:
                layout.label(text="No world: black background")


class IMPASTO_PT_passes(ImpastoRenderPanel, bpy.types.Panel):
    bl_label = "Passes"
    bl_context = "view_layer"

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        layout.prop(context.view_layer, "use_pass_combined")
        layout.prop(context.view_layer, "use_pass_z")
