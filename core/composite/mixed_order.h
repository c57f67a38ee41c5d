#pragma once
// Mixed-order compositing of the fragments of one pixel (thesis §2.2.5). Fragments closer
// than the paint-order window d are composited in paint order, fragments farther apart in
// depth order, with a smooth transition in between:
//   S(z)          = paint-order composite of the fragments with depth in (z - d/2, z + d/2),
//                   later strokes on top, (0, 0) where there are none;
//   (c'_i, α'_i)  = 1/(γd) ∫_{z_i - γd/2}^{z_i + γd/2} S(z) dz   (box filter of width γd);
//   c''_i         = c'_i α_i / α'_i;
//   C             = (c''_1, α_1) ⊕ ... ⊕ (c''_n, α_n)   in depth order, nearest first.
// C satisfies Properties 1-4 of §2.2.2: same-depth adjacent strokes merge, fragments more
// than d apart composite in depth order, zero-alpha fragments have no effect, and C is
// continuous in colours, alphas and depths. The window may grow with depth, d(z) = d + b z
// (b < 1, the Lipschitz condition of line 502): S(z) then holds the fragments within
// d(z) / 2 of z and the box filter of fragment i is γ d(z_i) wide.
//
// The depth-only variant (end of §2.3.3) replaces S by the plain sum of (c_i, α_i) over the
// same window: a temporally coherent depth order that ignores the paint order (Properties 2-4).
#include "base/frame_memory.h"
#include "base/vec.h"

#include <cstddef>
#include <cstdint>

namespace impasto {

// One fragment of a pixel.
struct MixedOrderFragment {
  Vec3f color;            // premultiplied linear RGB, each component in [0, alpha]
  float alpha;            // opacity in [0, 1]
  float depth;            // view-axis depth, scene units, larger is farther from the viewer
  int32_t stroke_number;  // s, paint order: larger numbers were painted later (on top)
};

struct MixedOrderSettings {
  // d: fragments closer than this composite in paint order, farther apart in depth order.
  // Scene units, > 0 and finite.
  double paint_order_window = 0.05;
  // b of a window that grows with depth, d(z) = d + b z (the variable window of §2.2.5, line
  // 502: |d(z1) - d(z2)| <= |z1 - z2| holds for b <= 1, which keeps C continuous). With
  // perspective, a surface farther away packs a larger depth range into a pixel; b keeps the
  // paint-order tolerance in proportion. In [0, 1); 0 is the constant window of the thesis.
  double paint_order_window_growth = 0.0;
  // γ in (0, 1]: width of the box filter that smooths S, as a fraction of d(z_i).
  double smoothing = 0.5;
  // ε of the early-out: once the depth-order transmittance Π(1 - α_j) over the nearest k
  // fragments falls below ε, only fragments whose S windows overlap the box filters of
  // fragments 1..k take part in S (the others cannot reach those replacement colours), and
  // only fragments 1..k in the final composite and the deep samples (everything behind
  // fragment k is weighted by less than ε), so every channel of the result is within ε of
  // the exact C. 0 computes C exactly. In [0, 1).
  double opaque_transmittance = 1.0 / 1024.0;
};

// Throws std::invalid_argument unless d > 0 is finite, b is in [0, 1), γ is in (0, 1] and ε
// is in [0, 1).
void validate_mixed_order_settings(const MixedOrderSettings& settings);

// The composite of one pixel: premultiplied RGBA, and the depth of the depth-order fragment
// that lifts the alpha of the final composite to kMixedOrderVisibleAlpha (`empty_depth` when it
// never gets there), the Depth pass of composite_tile_front_to_back.
struct MixedOrderPixel {
  Vec4f color{0.0f};
  float depth = 0.0f;
};

// One sample of a deep image: a fragment with its replacement colour, premultiplied. The
// samples of a pixel in depth order, composited front to back with the over operator, give
// exactly the pixel's mixed-order colour (without the background).
struct DeepSample {
  Vec3f color;  // c''_i = c'_i α_i / α'_i
  float alpha;  // α_i
  float depth;  // z_i
};
constexpr float kMixedOrderVisibleAlpha = 1.0f / 255.0f;

// Scratch buffers of mixed_order_composite and depth_only_composite, kept between calls so
// that a pixel costs no allocation once the buffers have grown to the largest pixel seen.
// One per thread.
class MixedOrderWorkspace {
 public:
  MixedOrderWorkspace() = default;

 private:
  friend class MixedOrderSolver;
  // Premultiplied (r, g, b, α) in double, as two SSE-sized vectors: S, its running integral
  // and the box integrals, whose differences and ratios c' / α' need the precision.
  struct Rgba {
    typedef double Pair __attribute__((vector_size(16)));
    Pair red_green;
    Pair blue_alpha;
  };
  FrameVector<uint64_t> depth_keys;       // depth bits << 32 | input index, sorted: depth order
  FrameVector<uint64_t> sort_scratch;     // the radix sort's second buffer
  FrameVector<uint64_t> paint_keys;       // stroke number << 32 | input index, sorted
  FrameVector<uint32_t> rank_by_input;    // per input index: rank in paint order
  FrameVector<uint32_t> rank;             // per depth-order position: leaf of the paint tree
  // Per depth-order position: where the fragment enters the S window, its box filter opens
  // and closes, and it leaves the window (depths relative to the nearest fragment).
  struct Events {
    double enter, open, close, exit;
  };
  FrameVector<Events> events;
  FrameVector<Rgba> fragment_rgba;        // depth only, per depth-order position: (c_i, α_i)
  // A node of the paint tree: premultiplied (r, g, b, α) in single precision, one SSE vector.
  // The fragments' own values are floats, and in this form a composite, c1 + c2 - α1 c2,
  // loses nothing however transparent the paint (the difference only removes a part of c2
  // no larger than c2 itself: the error stays within a float's of the result's terms).
  typedef float TreeNode __attribute__((vector_size(16)));
  FrameVector<TreeNode> tree;             // binary tree over ranks, root at 1
  FrameVector<Rgba> box_integrals;        // per depth-order position: γd(z_i) (c'_i, α'_i)
  FrameVector<TreeNode> leaves;           // per depth-order position: (c_i, α_i) as a leaf
  // Where S changes: ∫ S from the first event to the breakpoint, and S after it.
  struct Breakpoint {
    Rgba integral;
    Rgba s;
  };
  FrameVector<Breakpoint> breakpoints;
  FrameVector<double> break_positions;    // per breakpoint: its depth
  FrameVector<Rgba> close_integrals;      // per depth-order position: ∫ S to its box's close
};

// C(f_1, ..., f_n) of §2.2.5 for `count` fragments of one pixel, in any order: the paint order
// is the stroke number, equal stroke numbers in the order of the array (earlier first). When
// the array is already in paint order (stroke numbers non-decreasing, as when an A-buffer is
// filled stroke by stroke) the array index is the rank and no second sort is needed.
// O(n log n) time (the binary tree over ranks and the event sweep of §2.2.5, integrals kept as
// differences and recovered by a prefix sum), O(n) memory in `workspace`. `background` is the
// premultiplied RGBA composited under the result; `empty_depth` the Depth value of a pixel
// that never becomes visible. A growing window (b > 0) needs depths >= 0. With `deep_samples`, the pixel's fragments that took part are
// appended to it in depth order as deep samples (c''_i, α_i, z_i). Throws std::invalid_argument on invalid settings, a depth that
// is NaN or infinite, or more than 2^32 - 1 fragments.
MixedOrderPixel mixed_order_composite(const MixedOrderFragment* fragments, size_t count,
                                      const MixedOrderSettings& settings,
                                      MixedOrderWorkspace& workspace,
                                      const Vec4f& background = Vec4f(0.0f),
                                      float empty_depth = 1e10f,
                                      FrameVector<DeepSample>* deep_samples = nullptr);

// The depth-only variant: S(z) = Σ_{z - d/2 < z_i < z + d/2} (c_i, α_i), the rest as above,
// stroke numbers ignored. O(n) after the depth sort (a sliding-window sum instead of the tree).
MixedOrderPixel depth_only_composite(const MixedOrderFragment* fragments, size_t count,
                                     const MixedOrderSettings& settings,
                                     MixedOrderWorkspace& workspace,
                                     const Vec4f& background = Vec4f(0.0f),
                                     float empty_depth = 1e10f,
                                     FrameVector<DeepSample>* deep_samples = nullptr);

}  // namespace impasto
