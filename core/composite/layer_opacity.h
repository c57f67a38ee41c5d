#pragma once
// Layer opacity (thesis §4.4.1, Eq. 4.2). A layer's opacity applies to the layer as a whole,
// after compositing, so its overlapping strokes never show through each other. With the
// distinct opacities of the painting sorted, α_1 < ... < α_k, and α_0 = 0:
//   I = Σ_i (α_i - α_{i-1}) I({L_j : α_j >= α_i}),
// one composite ("pass") per distinct opacity, pass i holding the layers at least that opaque.
// A painting whose layers are all opaque is the single pass I({all layers}) with weight 1.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace impasto {

struct OpacityPasses {
  // α_i - α_{i-1} of pass i; passes run from the most inclusive (all visible strokes) to the
  // least (the most opaque layers only). Empty when no stroke is visible.
  std::vector<float> weights;
  // Per stroke: the number of passes it takes part in, passes [0, pass_count); 0 for a
  // stroke of opacity 0, which is not drawn at all.
  std::vector<uint16_t> stroke_pass_count;

  int pass_count() const { return int(weights.size()); }
  // True for the common case of one pass of weight 1: no pass machinery needed.
  bool single_opaque_pass() const { return weights.size() == 1 && weights[0] == 1.0f; }
  bool visible(int stroke) const { return stroke_pass_count[size_t(stroke)] > 0; }
};

// The passes of Eq. 4.2 for strokes with the given per-stroke layer opacities (each in
// [0, 1]; Strokes::opacity). Throws std::invalid_argument for an opacity outside [0, 1] or
// more than 65535 distinct opacities.
OpacityPasses layer_opacity_passes(const std::vector<float>& stroke_opacity);

}  // namespace impasto
