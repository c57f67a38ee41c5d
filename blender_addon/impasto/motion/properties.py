"""Motion-effect settings stored in the .blend (Object.impasto_motion): an object's effect
stack and how its time aggregate object (TAO) is sampled; the scene-wide trace settings live in
Scene.impasto_motion. Times are in frames; an effect's range is relative to the frame being
rendered, so the effect travels with the animation."""
import bpy

EFFECT_KINDS = [
    ('INSTANT_RENDER', "Instant Render", "The object at one instant (Algorithm 3)"),
    ('MOTION_BLUR', "Motion Blur", "Luminance integrated over the range with a weight curve "
                                   "w(t) (Algorithm 4)"),
    ('SPEED_LINES', "Speed Lines", "Trails left by seed vertices (Algorithm 5)"),
    ('STROBOSCOPIC', "Stroboscopic", "Copies of the object at earlier instants, fading "
                                     "(Algorithm 7)"),
    ('PYTHON', "Python", "A Python function over each pixel's trace fragments that returns "
                         "colour and coverage (see the module docs)"),
]

# Default frame ranges (before, after the current frame) of a new effect of each kind.
DEFAULT_RANGES = {
    'INSTANT_RENDER': (-1.0, 1.0),
    'MOTION_BLUR': (-10.0, 0.0),
    'SPEED_LINES': (-20.0, 0.0),
    'STROBOSCOPIC': (-30.0, 0.0),
    'PYTHON': (-10.0, 0.0),
}


class IMPASTO_PG_motion_effect(bpy.types.PropertyGroup):
    """One effect of an object's stack (thesis §5.3.5, Algorithms 3-7)."""
    kind: bpy.props.EnumProperty(name="Kind", items=EFFECT_KINDS, default='INSTANT_RENDER')
    enabled: bpy.props.BoolProperty(name="Enabled", default=True,
                                    description="Render this effect")
    frame_begin: bpy.props.FloatProperty(
        name="From", default=-1.0, soft_min=-200.0, soft_max=200.0, step=100,
        description="Start of the effect's time range, in frames relative to the current frame")
    frame_end: bpy.props.FloatProperty(
        name="To", default=1.0, soft_min=-200.0, soft_max=200.0, step=100,
        description="End of the effect's time range, in frames relative to the current frame")
    opacity: bpy.props.FloatProperty(name="Opacity", default=1.0, min=0.0, max=1.0,
                                     subtype='FACTOR', description="Multiplies every coverage")
    include_occluded: bpy.props.BoolProperty(
        name="Include Occluded", default=False,
        description="Let the effect see surfaces hidden at their time (§5.3.4)")
    time_offset: bpy.props.FloatProperty(
        name="Time Offset", default=0.0, soft_min=-50.0, soft_max=50.0,
        description="Instant render: the instant shown, in frames relative to the current frame")
    time_shift: bpy.props.FloatProperty(
        name="Time Shift", default=0.0, soft_min=-5.0, soft_max=5.0,
        description="Algorithm 6: every fragment's time moves by -speed x this (frames per "
                    "unit of speed, speed in units per frame); negative: fast parts lag behind")
    # Motion blur: w(t), a curve over the range drawn in the panel (weights.py).
    weight_curve_node: bpy.props.StringProperty(
        name="Weight Curve Node", default="",
        description="Name of this effect's Float Curve node in the object's weight curve "
                    "node group")
    weight_scale: bpy.props.FloatProperty(
        name="Weight Scale", default=1.0, min=0.0, soft_max=4.0,
        description="w(t) = scale x curve / duration: a flat curve at 1 is a box shutter that "
                    "keeps the object's brightness")
    weight_samples: bpy.props.IntProperty(
        name="Curve Samples", default=64, min=2, max=1024,
        description="Samples of the weight curve passed to the renderer (linear in between)")
    # Speed lines.
    seed_group: bpy.props.StringProperty(
        name="Seed Vertices", default="",
        description="Vertex group whose vertices leave speed lines")
    line_width: bpy.props.FloatProperty(
        name="Line Width", default=0.05, min=1e-6, soft_max=1.0, subtype='DISTANCE',
        description="Distance from a seed (on the surface, at the first sample) within which its "
                    "trail covers a pixel")
    line_length: bpy.props.FloatProperty(
        name="Line Length", default=10.0, min=1e-6, soft_max=100.0,
        description="Duration of a trail, in frames")
    # Stroboscopic images.
    strobe_spacing: bpy.props.FloatProperty(
        name="Spacing", default=5.0, min=1e-3, soft_max=50.0,
        description="Frames between two stroboscopic images")
    strobe_length: bpy.props.FloatProperty(
        name="Gap", default=0.0, min=0.0, soft_max=50.0,
        description="Frames before the current frame without images")
    strobe_fade_time: bpy.props.FloatProperty(
        name="Fade Time", default=0.0, min=0.0, soft_max=100.0,
        description="Frames of age over which an image fades out (0: no fade)")
    angle_falloff: bpy.props.FloatProperty(
        name="Angle Falloff", default=0.0, min=0.0, max=1.0, subtype='FACTOR',
        description="Fade towards surfaces facing away from the motion")
    # Python effects.
    python_function: bpy.props.StringProperty(
        name="Function", default="",
        description="module.function (an importable module, or a text block name without .py) "
                    "called with each pixel's trace fragments")


class IMPASTO_PG_motion_object(bpy.types.PropertyGroup):
    """An object's motion-effect stack and the sampling of its TAO (§5.3.1)."""
    effects: bpy.props.CollectionProperty(type=IMPASTO_PG_motion_effect, name="Effects")
    active_effect_index: bpy.props.IntProperty(name="Active Effect", default=0, min=0)
    weight_curves: bpy.props.PointerProperty(
        type=bpy.types.NodeTree, name="Weight Curves",
        description="Node group holding the weight curves of this object's blur effects")
    sampling: bpy.props.EnumProperty(
        name="Sampling",
        items=[('UNIFORM', "Uniform", "A fixed number of evenly spaced samples"),
               ('ADAPTIVE', "Adaptive", "Samples removed where the motion is straight and "
                                        "added where it turns (Eq. 5.1)")],
        default='UNIFORM')
    sample_count: bpy.props.IntProperty(
        name="Samples", default=32, min=2, soft_max=500,
        description="Samples of the mesh over the effects' time range (uniform sampling)")
    initial_count: bpy.props.IntProperty(
        name="Initial Samples", default=16, min=2, soft_max=200,
        description="Uniform samples the adaptive sampling starts from")
    max_samples: bpy.props.IntProperty(
        name="Max Samples", default=200, min=2, soft_max=1000,
        description="Most samples the adaptive refinement may reach")
    coarsen_threshold: bpy.props.FloatProperty(
        name="Coarsen Below", default=0.01, min=0.0, soft_max=0.5, subtype='ANGLE',
        description="Samples whose vertex paths turn less than this are removed")
    refine_threshold: bpy.props.FloatProperty(
        name="Refine Above", default=0.1, min=1e-4, soft_max=1.0, subtype='ANGLE',
        description="Samples whose vertex paths turn more than this get new neighbours")
    adaptive_vertices: bpy.props.IntProperty(
        name="Test Vertices", default=64, min=0, soft_max=10000,
        description="Vertices (evenly spread over the mesh) whose paths decide the adaptive "
                    "sampling; 0: all")


class IMPASTO_PG_motion_render(bpy.types.PropertyGroup):
    """Scene-wide settings of the motion-effect renderer."""
    rays_per_pixel: bpy.props.EnumProperty(
        name="Motion Rays",
        items=[('1', "1", "One ray through each pixel centre"),
               ('4', "4", "2 x 2 stratified sub-pixel rays"),
               ('9', "9", "3 x 3 stratified sub-pixel rays"),
               ('16', "16", "4 x 4 stratified sub-pixel rays")],
        default='1',
        description="Stratified sub-pixel rays per pixel for the motion effects (spatial "
                    "anti-aliasing)")
    trace_time_step: bpy.props.FloatProperty(
        name="Trace Time Step", default=0.0, min=0.0, soft_max=5.0, precision=3,
        description="Frames between two trace fragments (§5.3.4); 0: the smallest mean "
                    "sample spacing of the objects")
    skip_hidden_back_faces: bpy.props.BoolProperty(
        name="Skip Hidden Back Faces", default=True,
        description="Leave out the back faces of closed meshes (a front face always hides "
                    "them) where no effect reads hidden surfaces or speed lines: about half "
                    "the work. Turn off for a mesh that passes through itself inside out")
