"""One frame of a layer's animation, in the order of DESIGN.md: configuration-space keys in
the rest pose, then skinning to the proxy's pose (the layer's matrix_world follows in
strokes/export.py)."""
from . import configuration, skinning


class FrameAnimation:
    """The animation state of one depsgraph evaluation: proxy poses and the configuration
    point, each read once and shared by all layers."""

    def __init__(self, depsgraph):
        self.depsgraph = depsgraph
        self.poses = skinning.FramePoses(depsgraph)
        self.configuration = configuration.FrameConfiguration(depsgraph.scene, depsgraph)

    def layer_opacity(self, layer):
        """The layer's opacity this frame (keyed, else its Opacity setting)."""
        return configuration.keyed_opacity(layer, self.configuration)

    def posed_local_points(self, layer, arrays):
        """Layer-local positions this frame from layer_mesh.read_strokes arrays of `layer`
        (evaluated): keyed rest positions, skinned to the proxy's pose."""
        rest = configuration.keyed_rest_positions(layer, layer.data, arrays["position"],
                                                  arrays["point_order"], self.configuration)
        return skinning.skin_layer_points(layer, rest, arrays["point_order"], self.poses)
