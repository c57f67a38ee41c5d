"""Painting in the 3D viewport: a modal operator records a stroke as the artist drags (every
mouse and tablet event, with pressure), previews it, and on release embeds it into the
implicit canvas with the active tool (§3.3.3) and adds it to the active stroke layer, or
sculpts the canvas (§3.4). One stroke is one undo step."""
import bpy
import gpu
import numpy as np
from gpu_extras.batch import batch_for_shader

from .. import api, core_module
from ..render import camera as camera_export
from ..strokes.layer_mesh import is_stroke_layer
from . import canvas_cache

TOOLS = [('LEVEL_SET', "Level Set", "Paint on a level set of the proxy's distance"),
         ('HAIR', "Hair", "Paint from one level to another, leaving the surface along its normal"),
         ('FEATHER', "Feather", "Paint from one level to another, leaving the surface tangentially"),
         ('SCULPT_OUT', "Sculpt Outward", "Push the canvas out along the stroke"),
         ('SCULPT_IN', "Sculpt Inward", "Pull the canvas in along the stroke"),
         ('SMUDGE', "Smudge", "Move the layer's strokes along the stroke, in a position key"),
         ('EXPAND', "Expand", "Move the layer's strokes along the canvas normal, in a position key")]
SHAPING_TOOLS = {'SMUDGE', 'EXPAND'}


def shape_position_key(layer, scene, depsgraph, world_path, tool, radius, distance):
    """Smudges or expands (§4.4.2) the active layer's active position key along `world_path`
    (M,3), creating a position key at the current configuration when the active key is none.
    Returns the key's index. ValueError with the reason when there is no configuration space."""
    from ..animation import configuration, shaping, skinning
    proxy = skinning.layer_proxy(layer)
    inverse = np.linalg.inv(np.array(layer.matrix_world, np.float64))
    local_path = (world_path @ inverse[:3, :3].T + inverse[:3, 3]).astype(np.float32)
    if proxy is not None:
        # Keys live in the rest pose: a path painted on the posed character goes back there.
        local_path = skinning.rest_from_posed(layer, proxy, depsgraph, local_path)[0]
    keys = layer.impasto.configuration_keys
    index = layer.impasto.active_configuration_key_index
    if not (0 <= index < len(keys) and keys[index].use_position):
        positions = configuration.current_rest_positions(layer, scene, depsgraph)
        configuration.key_configuration(layer, scene, positions=positions)
        index = len(keys) - 1
    shape = shaping.smudge_key if tool == 'SMUDGE' else shaping.expand_key
    shape(layer, index, local_path, radius, distance)
    return index


def active_layer(context):
    obj = context.active_object
    return obj if is_stroke_layer(obj) else None


def canvas_proxy(context, layer):
    """The proxy the tools paint on: the tool setting, else the layer's mesh parent."""
    proxy = context.scene.impasto_paint.proxy
    if proxy is None and layer is not None and layer.parent is not None \
            and layer.parent.type == 'MESH' and not is_stroke_layer(layer.parent):
        proxy = layer.parent
    return proxy


def embed(tool, field, camera, pixels, pressure, settings, width_px, seed):
    """The embedded strokes (list of dicts of arrays) of a painted path."""
    impasto = core_module.require()
    if tool in {'LEVEL_SET', 'SCULPT_OUT', 'SCULPT_IN'}:
        sculpting = tool != 'LEVEL_SET'
        result = impasto.embed_level_set(
            field, camera, pixels, pressure, width_px=width_px,
            level=0.0 if sculpting else settings.level,
            offset_mode='NONE' if sculpting else settings.offset_mode,
            offset_amplitude=settings.offset_amplitude, seed=seed)
    else:
        embed_across = impasto.embed_hair if tool == 'HAIR' else impasto.embed_feather
        result = embed_across(field, camera, pixels, pressure, width_px=width_px,
                              level_start=settings.level_start, level_end=settings.level_end)
    return result["strokes"]


class IMPASTO_OT_paint_stroke(bpy.types.Operator):
    """Paint a stroke into the implicit canvas around the proxy"""
    bl_idname = "impasto.paint_stroke"
    bl_label = "Paint Stroke"
    bl_options = {'REGISTER', 'UNDO'}

    tool: bpy.props.EnumProperty(name="Tool", items=TOOLS, default='LEVEL_SET')

    @classmethod
    def poll(cls, context):
        return context.area is not None and context.area.type == 'VIEW_3D' \
            and context.region is not None and context.region.type == 'WINDOW'

    def invoke(self, context, event):
        if core_module.import_error is not None:
            self.report({'ERROR'}, f"impasto: {core_module.import_error}")
            return {'CANCELLED'}
        self.layer = active_layer(context)
        sculpting = self.tool.startswith('SCULPT')
        if self.tool in SHAPING_TOOLS and self.layer is None:
            self.report({'ERROR'}, "impasto: make the stroke layer to shape active")
            return {'CANCELLED'}
        if self.layer is None and not sculpting:
            self.report({'ERROR'}, "impasto: make a stroke layer active to paint into it "
                                   "(Add > impasto Stroke Layer)")
            return {'CANCELLED'}
        self.proxy = canvas_proxy(context, self.layer)
        if self.proxy is None:
            self.report({'ERROR'}, "impasto: pick the proxy mesh in the tool settings "
                                   "(or parent the layer to it)")
            return {'CANCELLED'}
        try:
            self.field = canvas_cache.canvas_field(self.proxy, context.evaluated_depsgraph_get(),
                                                   self.report)
        except ValueError as error:
            self.report({'ERROR'}, f"impasto: {error}")
            return {'CANCELLED'}
        self.camera = camera_export.camera_from_view(context.region, context.region_data)
        self.path = []
        self.add_event(event)
        color = (0.9, 0.9, 0.9) if sculpting else tuple(self.layer.impasto.stroke_settings.color)
        self.preview_color = (*color, 0.8)
        self.draw_handle = bpy.types.SpaceView3D.draw_handler_add(
            self.draw_preview, (), 'WINDOW', 'POST_PIXEL')
        context.window_manager.modal_handler_add(self)
        context.workspace.status_text_set("impasto: drag to paint, release to place the stroke, "
                                          "Esc to cancel")
        return {'RUNNING_MODAL'}

    def add_event(self, event):
        point = (float(event.mouse_region_x), float(event.mouse_region_y),
                 float(event.pressure) if event.pressure > 0.0 else 1.0)
        if not self.path or point[:2] != self.path[-1][:2]:
            self.path.append(point)

    def draw_preview(self):
        if len(self.path) < 2:
            return
        # A polyline shader: wide lines are drawn as triangles (line_width_set has no effect
        # on the core-profile, Vulkan and Metal back-ends).
        shader = gpu.shader.from_builtin('POLYLINE_UNIFORM_COLOR')
        batch = batch_for_shader(shader, 'LINE_STRIP',
                                 {"pos": [(p[0], p[1], 0.0) for p in self.path]})
        gpu.state.blend_set('ALPHA')
        shader.bind()
        shader.uniform_float("viewportSize", gpu.state.viewport_get()[2:])
        shader.uniform_float("lineWidth", 2.0)
        shader.uniform_float("color", self.preview_color)
        batch.draw(shader)
        gpu.state.blend_set('NONE')

    def finish(self, context):
        bpy.types.SpaceView3D.draw_handler_remove(self.draw_handle, 'WINDOW')
        context.workspace.status_text_set(None)
        context.area.tag_redraw()

    def modal(self, context, event):
        if event.type in {'MOUSEMOVE', 'INBETWEEN_MOUSEMOVE'}:
            self.add_event(event)
            context.area.tag_redraw()
            return {'RUNNING_MODAL'}
        if event.type == 'LEFTMOUSE' and event.value == 'RELEASE':
            self.add_event(event)
            self.finish(context)
            try:
                return self.place(context)
            except ValueError as error:
                self.report({'ERROR'}, f"impasto: {error}")
                return {'CANCELLED'}
        if event.type in {'ESC', 'RIGHTMOUSE'}:
            self.finish(context)
            return {'CANCELLED'}
        return {'RUNNING_MODAL'}

    def place(self, context):
        settings = context.scene.impasto_paint
        path = np.array(self.path, np.float64)
        pixels, pressure = path[:, :2], np.clip(path[:, 2], 0.0, 1.0)
        if self.tool.startswith('SCULPT'):
            strokes = embed(self.tool, self.field, self.camera, pixels, pressure, settings, 1.0, 0)
            points = np.concatenate([s["position"] for s in strokes])
            canvas_cache.add_sculpt_stroke(self.proxy, points, settings.sculpt_radius,
                                           settings.sculpt_strength, self.tool == 'SCULPT_OUT')
            self.report({'INFO'}, f"impasto: sculpted '{self.proxy.name}' "
                                  f"({len(canvas_cache.sculpt_strokes(self.proxy))} sculpt strokes)")
            return {'FINISHED'}
        if self.tool in SHAPING_TOOLS:
            strokes = embed('LEVEL_SET', self.field, self.camera, pixels, pressure, settings, 1.0, 0)
            path = np.concatenate([s["position"] for s in strokes])
            index = shape_position_key(self.layer, context.scene, context.evaluated_depsgraph_get(),
                                       path, self.tool, settings.shaping_radius,
                                       settings.shaping_distance)
            key = self.layer.impasto.configuration_keys[index]
            self.report({'INFO'}, f"impasto: {self.tool.lower()}ed position key '{key.name}' "
                                  f"of '{self.layer.name}'")
            return {'FINISHED'}
        stroke_settings = self.layer.impasto.stroke_settings
        seed = int(np.random.default_rng().integers(0, 2**31))
        strokes = embed(self.tool, self.field, self.camera, pixels, pressure, settings,
                        stroke_settings.width_px, seed)
        # Embedding works in world space; the layer stores its own local space.
        numbers = api.add_strokes(self.layer, [s["position"] for s in strokes],
                                  radius=[s["world_radius"] for s in strokes],
                                  pressure=[s["pressure"] for s in strokes], camera=self.camera,
                                  scene=context.scene)
        self.report({'INFO'}, f"impasto: {len(numbers)} stroke(s) added to '{self.layer.name}'")
        return {'FINISHED'}


class IMPASTO_OT_reproject_layer(bpy.types.Operator):
    """Move every point of the active stroke layer onto the proxy's surface (its zero level
    set): the gift-wrapped look that embedding in space avoids"""
    bl_idname = "impasto.reproject_layer"
    bl_label = "Project Layer onto Proxy"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return active_layer(context) is not None

    def execute(self, context):
        layer = active_layer(context)
        proxy = canvas_proxy(context, layer)
        if proxy is None:
            self.report({'ERROR'}, "impasto: pick the proxy mesh in the tool settings")
            return {'CANCELLED'}
        try:
            distance = canvas_cache.proxy_distance(proxy, context.evaluated_depsgraph_get())
        except ValueError as error:
            self.report({'ERROR'}, f"impasto: proxy '{proxy.name}': {error}")
            return {'CANCELLED'}
        mesh = layer.data
        local = np.empty(len(mesh.vertices) * 3, np.float64)
        mesh.vertices.foreach_get("co", local)
        matrix = np.array(layer.matrix_world, np.float64)
        world = local.reshape(-1, 3) @ matrix[:3, :3].T + matrix[:3, 3]
        closest, _ = distance.closest_points(world)
        inverse = np.linalg.inv(matrix)
        local = closest @ inverse[:3, :3].T + inverse[:3, 3]
        mesh.vertices.foreach_set("co", local.astype(np.float32).ravel())
        mesh.update()
        self.report({'INFO'}, f"impasto: {len(local)} points of '{layer.name}' projected onto "
                              f"'{proxy.name}'")
        return {'FINISHED'}
