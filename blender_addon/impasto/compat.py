"""The differences between the Blenders impasto supports (Debian 12's 3.4, 4.5 LTS, 5.x), in
one place. Each function says which versions differ and how; everything else in the add-on,
its tests and its samples uses one API for all of them.

Checked against the real modules: Blender 3.4.1 (Debian), bpy 4.5.18 and bpy 5.3.1 (PyPI).
"""
import bpy

# The oldest Blender the add-on runs in (bl_info["blender"] says the same to Blender 3.x).
OLDEST_SUPPORTED = (3, 4, 0)


def unsupported_version_message(version=None):
    """Why this Blender cannot run impasto, or None when it can."""
    version = tuple(bpy.app.version if version is None else version)
    if version < OLDEST_SUPPORTED:
        return (f"impasto needs Blender {'.'.join(map(str, OLDEST_SUPPORTED))} or newer; this "
                f"is Blender {'.'.join(map(str, version))}")
    return None


def action_fcurves(id_data):
    """The F-curves of the action that animates `id_data` (empty when none does).

    Blender 4.4 made actions slotted: the F-curves of one ID live in the channel bag of its
    slot, in the action's layer and strip; Action.fcurves, the 3.x form, is gone in 5.0.
    """
    animation = id_data.animation_data
    if animation is None or animation.action is None:
        return []
    if hasattr(animation, "action_slot"):  # 4.4 and later
        from bpy_extras import anim_utils
        channelbag = anim_utils.action_get_channelbag_for_slot(animation.action,
                                                               animation.action_slot)
        return list(channelbag.fcurves) if channelbag is not None else []
    return list(animation.action.fcurves)


def material_node_tree(material):
    """The material's shader node tree, made if it has none.

    Before 5.0 a new material has no nodes until use_nodes is set; 5.0 gives every material a
    node tree and deprecates use_nodes.
    """
    if material.node_tree is None:
        material.use_nodes = True
    return material.node_tree


def uses_nodes(id_data):
    """Whether a material or world is shaded by its node tree (always, from 5.0 on, which
    deprecates use_nodes)."""
    if id_data.node_tree is None:
        return False
    return bpy.app.version >= (5, 0, 0) or id_data.use_nodes


def compositor_node_tree(scene):
    """The scene's compositing node tree with a Render Layers node, made if needed.

    Before 5.0 the tree belongs to the scene (Scene.use_nodes, Scene.node_tree, made with a
    Render Layers node); from 5.0 it is a node group that Scene.compositing_node_group names.
    """
    if hasattr(scene, "compositing_node_group"):  # 5.0 and later
        tree = scene.compositing_node_group
        if tree is None:
            tree = bpy.data.node_groups.new(f"{scene.name} Compositing", "CompositorNodeTree")
            scene.compositing_node_group = tree
    else:
        scene.use_nodes = True
        tree = scene.node_tree
    if not any(node.type == 'R_LAYERS' for node in tree.nodes):
        tree.nodes.new("CompositorNodeRLayers")
    return tree


def add_file_output(tree, directory, name, file_format='OPEN_EXR'):
    """A File Output node in compositing `tree` writing its one input as `file_format` into
    `directory`; returns (node, input socket, path it writes for `frame`: a function).

    5.0 replaced the node's base_path and file slots by a directory, a file name and items,
    and writes frame numbers only into animations: a still is `<name>.exr` there.
    """
    node = tree.nodes.new("CompositorNodeOutputFile")
    extension = {'OPEN_EXR': ".exr", 'PNG': ".png"}[file_format]
    if hasattr(node, "file_output_items"):  # 5.0 and later
        node.directory = directory
        node.file_name = ""
        node.format.media_type = 'IMAGE'
        node.format.file_format = file_format
        node.file_output_items.new('FLOAT', name)
        return node, node.inputs[0], lambda frame: f"{directory}/{name}{extension}"
    node.base_path = directory
    node.format.file_format = file_format
    node.file_slots[0].path = name
    return node, node.inputs[0], lambda frame: f"{directory}/{name}{frame:04d}{extension}"


def motion_blur_settings(scene):
    """The settings that hold the shutter's position (motion_blur_position) for Cycles.

    4.2 moved it from Cycles' own settings into RenderSettings, shared with EEVEE.
    """
    render = scene.render
    return render if hasattr(render, "motion_blur_position") else scene.cycles


def new_plain_world(name, color):
    """A new world of one uniform colour, as every engine renders it.

    Before 5.0 a new world has no nodes and renders World.color; from 5.0 it has a Background
    node (grey 0.05), which is set to the colour too.
    """
    world = bpy.data.worlds.new(name)
    world.color = color
    if uses_nodes(world):
        for node in world.node_tree.nodes:
            if node.type == 'BACKGROUND':
                node.inputs["Color"].default_value = (*color, 1.0)
                node.inputs["Strength"].default_value = 1.0
    return world


def set_pass_pixels(render_pass, pixels):
    """Writes float32 `pixels` ((H*W, channels), C-contiguous) into a RenderPass.

    foreach_set copies the buffer at once, in the Blenders that take a flat buffer for the
    pass's two-dimensional rect (4.5 and 5.3 do; 3.4.1 wants one item per pixel). Assigning to
    rect works everywhere but converts every value through Python, which takes seconds for a
    full frame in 4.5 and 5.3.
    """
    try:
        render_pass.rect.foreach_set(pixels.ravel())
    except TypeError:  # expected sequence size <pixels>, got <values>
        render_pass.rect = pixels
