"""The motion-effect stack: operators (add, remove, move, undo), the weight curve, the panel,
save / reload and link."""
import bpy
import numpy as np
import pytest

from impasto.motion import export as motion_export
from impasto.motion import ui as motion_ui
from impasto.motion import weights
from helpers import add_camera
from motion_helpers import add_square


def stack_summary(obj):
    return [(e.kind, e.frame_begin, e.frame_end, e.weight_curve_node) for e in obj.impasto_motion.effects]


def active_square(scene):
    square = add_square(scene)
    bpy.context.view_layer.objects.active = square
    return square


def test_add_remove_move_operators_and_undo(scene):
    square = active_square(scene)
    assert not motion_export.has_motion_effects(square)  # no stack: a proxy, not rendered
    bpy.ops.ed.undo_push(message="square")
    assert bpy.ops.impasto.motion_effect_add(kind='INSTANT_RENDER') == {'FINISHED'}
    assert bpy.ops.impasto.motion_effect_add(kind='MOTION_BLUR') == {'FINISHED'}
    assert bpy.ops.impasto.motion_effect_add(kind='SPEED_LINES') == {'FINISHED'}
    stack = square.impasto_motion
    assert [e.kind for e in stack.effects] == ['INSTANT_RENDER', 'MOTION_BLUR', 'SPEED_LINES']
    assert stack.active_effect_index == 2
    blur = stack.effects[1]
    assert (blur.frame_begin, blur.frame_end) == (-10.0, 0.0)
    assert stack.weight_curves.nodes.get(blur.weight_curve_node) is not None
    assert motion_export.has_motion_effects(square)

    stack.active_effect_index = 1
    assert bpy.ops.impasto.motion_effect_move(direction='UP') == {'FINISHED'}
    assert [e.kind for e in stack.effects] == ['MOTION_BLUR', 'INSTANT_RENDER', 'SPEED_LINES']
    assert stack.active_effect_index == 0
    assert bpy.ops.impasto.motion_effect_move(direction='UP') == {'CANCELLED'}
    bpy.ops.ed.undo_push(message="three effects")
    node_name = stack.effects[0].weight_curve_node
    assert bpy.ops.impasto.motion_effect_remove() == {'FINISHED'}
    assert [e.kind for e in stack.effects] == ['INSTANT_RENDER', 'SPEED_LINES']
    assert stack.weight_curves.nodes.get(node_name) is None
    bpy.ops.ed.undo_push(message="removed")
    bpy.ops.ed.undo()
    square = bpy.data.objects["Square"]
    assert [e.kind for e in square.impasto_motion.effects] == \
        ['MOTION_BLUR', 'INSTANT_RENDER', 'SPEED_LINES']
    assert square.impasto_motion.weight_curves.nodes.get(node_name) is not None
    bpy.ops.ed.undo()
    assert len(bpy.data.objects["Square"].impasto_motion.effects) == 0


def test_weight_curve_is_sampled_into_weights(scene):
    square = active_square(scene)
    bpy.ops.impasto.motion_effect_add(kind='MOTION_BLUR')
    blur = square.impasto_motion.effects[0]
    blur.weight_samples = 5
    np.testing.assert_allclose(weights.sampled_weights(square, blur, 10.0), np.full(5, 0.1))
    weights.set_weight_curve(square, blur, [(0.0, 0.0), (1.0, 2.0)])
    blur.weight_scale = 0.5
    np.testing.assert_allclose(weights.sampled_weights(square, blur, 10.0),
                               0.5 * np.linspace(0.0, 2.0, 5) / 10.0, atol=1e-3)


def test_stack_and_curves_survive_save_reload_and_link(scene, tmp_path):
    square = active_square(scene)
    square.vertex_groups.new(name="Seeds").add([0, 2], 1.0, 'REPLACE')
    bpy.ops.impasto.motion_effect_add(kind='MOTION_BLUR')
    bpy.ops.impasto.motion_effect_add(kind='SPEED_LINES')
    stack = square.impasto_motion
    weights.set_weight_curve(square, stack.effects[0], [(0.0, 0.2), (0.5, 1.0), (1.0, 0.4)])
    stack.effects[1].seed_group = "Seeds"
    stack.effects[1].line_width = 0.3
    stack.sampling = 'ADAPTIVE'
    before = stack_summary(square)
    expected = weights.sampled_weights(square, stack.effects[0], 10.0)
    path = str(tmp_path / "motion.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    for how in ("open", "link"):
        bpy.ops.wm.read_homefile(use_empty=True)
        if how == "open":
            bpy.ops.wm.open_mainfile(filepath=path)
            obj = bpy.data.objects["Square"]
        else:
            with bpy.data.libraries.load(path, link=True) as (source, target):
                target.objects = ["Square"]
            obj = target.objects[0]
            bpy.context.scene.collection.objects.link(obj)
        assert stack_summary(obj) == before
        assert obj.impasto_motion.sampling == 'ADAPTIVE'
        assert obj.impasto_motion.effects[1].seed_group == "Seeds"
        assert obj.impasto_motion.effects[1].line_width == pytest.approx(0.3)
        np.testing.assert_allclose(
            weights.sampled_weights(obj, obj.impasto_motion.effects[0], 10.0), expected)
        assert motion_export.seed_vertices(obj, obj.impasto_motion.effects[1], 1) == [0, 2]


def test_panel_shows_for_meshes_with_the_impasto_engine(scene):
    square = active_square(scene)

    class Context:
        engine = 'IMPASTO'
        object = square

    assert motion_ui.IMPASTO_PT_motion_effects.poll(Context)
    Context.engine = 'CYCLES'
    assert not motion_ui.IMPASTO_PT_motion_effects.poll(Context)
    assert hasattr(bpy.types, "IMPASTO_PT_motion_effects")
    assert hasattr(bpy.types, "IMPASTO_PT_motion_render")


def test_missing_seed_group_is_a_clear_error(scene):
    add_camera(scene)
    square = active_square(scene)
    bpy.ops.impasto.motion_effect_add(kind='SPEED_LINES')
    with pytest.raises(motion_export.MotionExportError, match="'Square': effect 1 .speed lines. "
                                                               "needs a vertex group"):
        motion_export.core_effects(square, 1.0)


class RecordingLayout:
    """A stand-in for UILayout that checks every property the panel draws exists."""

    def __init__(self, drawn):
        self.drawn = drawn

    def prop(self, data, name, **kwargs):
        assert hasattr(data, name), name
        self.drawn.append(name)

    def prop_search(self, data, name, search_data, search_name, **kwargs):
        assert hasattr(data, name) and hasattr(search_data, search_name)
        self.drawn.append(name)

    def template_curve_mapping(self, data, name, **kwargs):
        assert getattr(data, name) is not None
        self.drawn.append("curve")

    def template_list(self, list_type, list_id, data, name, active_data, active_name, **kwargs):
        assert hasattr(data, name) and hasattr(active_data, active_name)
        assert hasattr(bpy.types, list_type)

    def operator(self, idname, **kwargs):
        module, name = idname.split(".")
        assert hasattr(getattr(bpy.ops, module), name), idname
        return type("Properties", (), {})()

    def operator_menu_enum(self, idname, property, **kwargs):
        self.operator(idname)

    def __getattr__(self, name):  # row(), column(), label(), separator(), flags...
        if name in ("row", "column", "box", "split"):
            return lambda *args, **kwargs: self
        return lambda *args, **kwargs: None


@pytest.mark.parametrize("kind", ('INSTANT_RENDER', 'MOTION_BLUR', 'SPEED_LINES', 'STROBOSCOPIC',
                                  'PYTHON'))
def test_panels_draw_every_kind(scene, kind):
    square = active_square(scene)
    bpy.ops.impasto.motion_effect_add(kind=kind)
    drawn = []

    class Context:
        object = square
        engine = 'IMPASTO'

    panel = type("Panel", (), {"layout": RecordingLayout(drawn)})()
    motion_ui.IMPASTO_PT_motion_effects.draw(panel, Context)
    assert "frame_begin" in drawn and "sampling" in drawn
    assert ("curve" in drawn) == (kind == 'MOTION_BLUR')
    Context.scene = scene
    motion_ui.IMPASTO_PT_motion_render.draw(panel, Context)
    assert "rays_per_pixel" in drawn
