#include "composite/mixed_order.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace impasto {

void validate_mixed_order_settings(const MixedOrderSettings& settings) {
  if (!std::isfinite(settings.paint_order_window) || !(settings.paint_order_window > 0.0))
    throw std::invalid_argument("paint order window d must be a positive finite depth, got " +
                                std::to_string(settings.paint_order_window));
  if (!(settings.paint_order_window_growth >= 0.0 && settings.paint_order_window_growth < 1.0))
    throw std::invalid_argument("paint order window growth b must lie in [0, 1), got " +
                                std::to_string(settings.paint_order_window_growth));
  if (!(settings.smoothing > 0.0 && settings.smoothing <= 1.0))
    throw std::invalid_argument("smoothing gamma must lie in (0, 1], got " +
                                std::to_string(settings.smoothing));
  if (!(settings.opaque_transmittance >= 0.0 && settings.opaque_transmittance < 1.0))
    throw std::invalid_argument("opaque transmittance epsilon must lie in [0, 1), got " +
                                std::to_string(settings.opaque_transmittance));
}

namespace {
// The bits of a float as an unsigned integer that sorts in the same order as the float.
uint32_t sortable_bits(float value) {
  uint32_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return (bits & 0x80000000u) ? ~bits : (bits | 0x80000000u);
}
// Sorts keys (high half: the order, low half: an index already increasing) in increasing
// order. Short lists by std::sort; long ones by a stable least-significant-digit radix sort
// of the high 32 bits in 8-bit digits, which skips the digits every key shares (the leading
// bits of depths in a narrow range) and needs no unpredictable comparisons.
void sort_keys_by_high_half(FrameVector<uint64_t>& keys, FrameVector<uint64_t>& scratch) {
  constexpr size_t kRadixFrom = 48;
  const size_t n = keys.size();
  if (n < kRadixFrom) {
    std::sort(keys.begin(), keys.end());
    return;
  }
  uint32_t count[4][256] = {};
  for (const uint64_t key : keys) {
    const uint32_t high = uint32_t(key >> 32);
    ++count[0][high & 0xff];
    ++count[1][(high >> 8) & 0xff];
    ++count[2][(high >> 16) & 0xff];
    ++count[3][high >> 24];
  }
  scratch.resize(n);
  for (int digit = 0; digit < 4; ++digit) {
    const int shift = 32 + 8 * digit;
    uint32_t* start = count[digit];
    if (start[(keys[0] >> shift) & 0xff] == n) continue;  // every key shares this digit
    uint32_t offset = 0;
    for (int b = 0; b < 256; ++b) {
      const uint32_t c = start[b];
      start[b] = offset;
      offset += c;
    }
    for (const uint64_t key : keys) scratch[start[(key >> shift) & 0xff]++] = key;
    keys.swap(scratch);
  }
}
}  // namespace

// The steps of §2.2.5 on one pixel, in the workspace's buffers. PaintOrderTree selects S:
// the paint-order composite (a binary tree over ranks) or the depth-only plain sum.
class MixedOrderSolver {
 public:
  MixedOrderSolver(const MixedOrderFragment* fragments, size_t count,
                   const MixedOrderSettings& settings, MixedOrderWorkspace& workspace)
      : fragments_(fragments), count_(count), settings_(settings), ws_(workspace) {}

  template <bool PaintOrderTree>
  MixedOrderPixel run(const Vec4f& background, float empty_depth,
                      FrameVector<DeepSample>* deep_samples) {
    validate_mixed_order_settings(settings_);
    if (count_ > size_t(UINT32_MAX))
      throw std::invalid_argument("more than 2^32 - 1 fragments in one pixel");
    sort_by_depth();
    limit_to_early_out_reach();
    if (PaintOrderTree) assign_ranks();
    integrate_replacement_colors<PaintOrderTree>();
    return composite_in_depth_order(background, empty_depth, deep_samples);
  }

 private:
  using Rgba = MixedOrderWorkspace::Rgba;
  static constexpr Rgba kNoFragment{{0.0, 0.0}, {0.0, 0.0}};

  static Rgba add(const Rgba& a, const Rgba& b) {
    return {a.red_green + b.red_green, a.blue_alpha + b.blue_alpha};
  }
  static Rgba subtract(const Rgba& a, const Rgba& b) {
    return {a.red_green - b.red_green, a.blue_alpha - b.blue_alpha};
  }
  // a + w b.
  static Rgba add_scaled(const Rgba& a, double w, const Rgba& b) {
    return {a.red_green + w * b.red_green, a.blue_alpha + w * b.blue_alpha};
  }
  using TreeNode = MixedOrderWorkspace::TreeNode;
  typedef int32_t Lanes __attribute__((vector_size(16)));
  using Breakpoint = MixedOrderWorkspace::Breakpoint;
  static constexpr TreeNode kEmptyLeaf{0.0f, 0.0f, 0.0f, 0.0f};  // no fragment
  // top ⊕ bottom = top + (1 - α_top) bottom (§2.2.1, premultiplied), all four lanes at once.
  // As top + bottom - α_top bottom: the latency from top is a broadcast, a product and a
  // difference (the sum runs beside them), which matters on the tree's path to the root.
  static TreeNode over(TreeNode top, TreeNode bottom) {
    const TreeNode alpha_top = __builtin_shuffle(top, Lanes{3, 3, 3, 3});
    return (top + bottom) - alpha_top * bottom;
  }
  static TreeNode tree_leaf(const MixedOrderFragment& f) {
    return TreeNode{f.color.x, f.color.y, f.color.z, f.alpha};
  }
  static Rgba to_rgba(TreeNode node) {
    return {Rgba::Pair{double(node[0]), double(node[1])}, Rgba::Pair{double(node[2]), double(node[3])}};
  }

  size_t input_index(size_t position) const { return size_t(ws_.depth_keys[position] & 0xffffffffu); }
  const MixedOrderFragment& at_depth(size_t position) const {
    return fragments_[input_index(position)];
  }

  // Depth order of the fragments with non-zero alpha (Property 3: the others have no effect on
  // S nor on the final composite), ties in input order.
  void sort_by_depth() {
    auto& keys = ws_.depth_keys;
    keys.clear();
    for (size_t i = 0; i < count_; ++i) {
      const MixedOrderFragment& f = fragments_[i];
      if (!std::isfinite(f.depth))
        throw std::invalid_argument("fragment depth is not a finite number");
      if (f.alpha > 0.0f) keys.push_back(uint64_t(sortable_bits(f.depth)) << 32 | uint64_t(i));
    }
    sort_keys_by_high_half(keys, ws_.sort_scratch);
    reach_ = keys.size();
    composited_ = reach_;
    origin_ = reach_ ? double(at_depth(0).depth) : 0.0;
    if (settings_.paint_order_window_growth > 0.0 && origin_ < 0.0)
      throw std::invalid_argument("a paint order window that grows with depth needs depths >= 0");
  }

  // The events of a fragment at depth z (relative to the nearest fragment, `origin_`), with
  // the window d(z) = d + b z: it is in the S window of the depths (enter, exit), the
  // solutions of z' + d(z') / 2 = z and z' - d(z') / 2 = z, and its box filter covers
  // z ± γ d(z) / 2. All four grow with z (b < 1, γ b < 2), so each sequence is in depth order.
  MixedOrderWorkspace::Events events_at(double z) const {
    const double growth = settings_.paint_order_window_growth;
    const double window_at_origin = settings_.paint_order_window + growth * origin_;
    const double half_box = settings_.smoothing * (window_at_origin + growth * z) / 2.0;
    return {(z - window_at_origin / 2.0) / (1.0 + growth / 2.0), z - half_box, z + half_box,
            (z + window_at_origin / 2.0) / (1.0 - growth / 2.0)};
  }

  // The early-out: the depth-order transmittance depends on the alphas alone. Once it falls
  // below ε at fragment k, fragments that enter the S window only after the box filter of
  // fragment k closes (and so after those of 1..k) cannot change the replacement colours of
  // 1..k, and all that lies behind fragment k is weighted by less than ε: leave them out of
  // the final composite (colour and alpha alike, so deep samples add up to the pixel), and
  // out of S those that enter it too late.
  void limit_to_early_out_reach() {
    const double epsilon = settings_.opaque_transmittance;
    if (epsilon <= 0.0 || reach_ == 0) return;
    double transmittance = 1.0;
    for (size_t k = 0; k < reach_; ++k) {
      transmittance *= 1.0 - double(at_depth(k).alpha);
      if (transmittance < epsilon) {
        const double last_close = events_at(relative_depth(k)).close;
        size_t end = k + 1;
        while (end < reach_ && events_at(relative_depth(end)).enter < last_close) ++end;
        reach_ = end;
        composited_ = k + 1;
        return;
      }
    }
  }

  double relative_depth(size_t position) const { return double(at_depth(position).depth) - origin_; }

  // Ranks 0..reach-1 of the kept fragments in paint order (stroke number, then input index),
  // stored per depth-order position. Input already in paint order needs no sort: the rank is
  // the count of kept fragments before it.
  void assign_ranks() {
    auto& rank = ws_.rank;
    auto& rank_by_input = ws_.rank_by_input;
    rank_by_input.assign(count_, 0);
    for (size_t p = 0; p < reach_; ++p) rank_by_input[input_index(p)] = 1;
    bool in_paint_order = true;
    for (size_t i = 1; i < count_ && in_paint_order; ++i)
      in_paint_order = fragments_[i - 1].stroke_number <= fragments_[i].stroke_number;
    if (in_paint_order) {
      uint32_t next = 0;
      for (size_t i = 0; i < count_; ++i)
        if (rank_by_input[i]) rank_by_input[i] = next++;
    } else {
      // (stroke number with its sign bit flipped) << 32 | input index sorts in paint order;
      // made in input order, so that sorting the stroke numbers alone keeps ties in it.
      auto& keys = ws_.paint_keys;
      keys.clear();
      for (size_t i = 0; i < count_; ++i)
        if (rank_by_input[i])
          keys.push_back(uint64_t(uint32_t(fragments_[i].stroke_number) ^ 0x80000000u) << 32 |
                         uint64_t(i));
      sort_keys_by_high_half(keys, ws_.sort_scratch);
      for (size_t r = 0; r < keys.size(); ++r)
        rank_by_input[size_t(keys[r] & 0xffffffffu)] = uint32_t(r);
    }
    rank.resize(reach_);
    for (size_t p = 0; p < reach_; ++p) rank[p] = rank_by_input[input_index(p)];
  }

  // Leaf `rank` of the paint tree set to `value`, and the path to the root recomputed: every
  // node holds the composite of its children in reverse order, the right child (later
  // strokes) on top. The new value climbs in a register and is stored on the way; only the
  // siblings are loaded (their addresses depend on the rank alone, so the loads issue ahead
  // of the chain), and the parity of the node picks top and bottom by masks, not branches.
  // Returns the new root, S.
  TreeNode set_leaf(size_t rank, TreeNode value) {
    typedef int32_t Mask __attribute__((vector_size(16)));
    TreeNode* tree = ws_.tree.data();
    size_t node = leaf_count_ + rank;
    tree[node] = value;
    for (; node > 1; node >>= 1) {
      const TreeNode sibling = tree[node ^ 1];
      const Mask is_right = Mask{} - Mask{1, 1, 1, 1} * int32_t(node & 1);  // all ones: on top
      const Mask mine = Mask(value), theirs = Mask(sibling);
      const TreeNode top = TreeNode((mine & is_right) | (theirs & ~is_right));
      const TreeNode bottom = TreeNode((theirs & is_right) | (mine & ~is_right));
      value = over(top, bottom);
      tree[node >> 1] = value;
    }
    return value;
  }

  // γd(z_i) (c'_i, α'_i) of §2.2.5 for every composited fragment (the factor cancels in
  // c'_i / α'_i). A sweep over the events where fragment i enters and leaves the S window
  // (z_i ± d/2 for a constant window): between two consecutive events S is constant, so the
  // integral of S from the first event grows by S × length; an O(log n) tree update per
  // event. Then fragment i's box integral is that integral where its box filter closes
  // (z_i + γd/2) minus where it opens (z_i - γd/2), each found from the breakpoint before.
  template <bool PaintOrderTree>
  void integrate_replacement_colors() {
    const size_t n = reach_;
    if (n == 0) return;
    if (PaintOrderTree) {
      leaf_count_ = 1;
      while (leaf_count_ < n) leaf_count_ *= 2;
      // Nodes not yet used hold no fragment; the sweep leaves the whole tree empty again for
      // the next pixel.
      if (ws_.tree.size() < 2 * leaf_count_) ws_.tree.resize(2 * leaf_count_, kEmptyLeaf);
    }
    // The four event positions of every fragment, in depth order, relative to the nearest
    // fragment (in double: full precision), and for the plain sum its (c_i, α_i).
    auto& events = ws_.events;
    auto& fragment_rgba = ws_.fragment_rgba;
    auto& box_integrals = ws_.box_integrals;
    events.resize(n + 1);
    box_integrals.resize(n);
    for (size_t p = 0; p < n; ++p) events[p] = events_at(double(at_depth(p).depth) - origin_);
    if (!PaintOrderTree) {
      fragment_rgba.resize(n);
      for (size_t p = 0; p < n; ++p) {
        const MixedOrderFragment& f = at_depth(p);
        fragment_rgba[p] = Rgba{Rgba::Pair{double(f.color.x), double(f.color.y)},
                                Rgba::Pair{double(f.color.z), double(f.alpha)}};
      }
    }
    constexpr double kBeyond = std::numeric_limits<double>::infinity();
    // A sentinel after the last fragment, whose events never come.
    events[n] = {kBeyond, kBeyond, kBeyond, kBeyond};
    // The leaves in depth order, so that an entering fragment's value is one load away.
    auto& leaves = ws_.leaves;
    if (PaintOrderTree) {
      leaves.resize(n);
      for (size_t p = 0; p < n; ++p) leaves[p] = tree_leaf(at_depth(p));
    }
    // First sweep: the events where S changes, fragments entering (z_i - d/2) and leaving
    // (z_i + d/2) the S window, two sorted sequences merged without branches (the next event
    // is the smaller head, an enter on a tie: a fragment enters before it leaves). Event k
    // records breakpoint k + 1: its position, the integral of S from the first event up to
    // it, and S on the piece that follows. The sweep stops past the last box filter's close
    // (the composited fragments' boxes need nothing beyond), before most of the leaving.
    const size_t composited = composited_;
    const double last_close = events[composited - 1].close;
    auto& breaks = ws_.breakpoints;
    // Breakpoint 0 holds S = 0 before the first event, from the first box opening (with a
    // growing window a box may open before its fragment enters, ahead of every event).
    auto& positions = ws_.break_positions;
    breaks.resize(2 * n + 2);
    positions.resize(2 * n + 2);
    positions[0] = std::min(events[0].enter, events[0].open);
    breaks[0] = {kNoFragment, kNoFragment};
    size_t entered = 0, exited = 0, recorded = 1;
    Rgba s = kNoFragment;         // S on the current piece
    Rgba integral = kNoFragment;  // ∫ S from the first event to `position`
    double position = events[0].enter;
    for (; recorded <= 2 * n; ++recorded) {
      const double enter = events[entered].enter, exit = events[exited].exit;
      const bool enters = enter <= exit;
      const double next = enters ? enter : exit;
      if (next > last_close) break;
      const size_t p = enters ? entered : exited;
      entered += enters;
      exited += !enters;
      integral = add_scaled(integral, next - position, s);
      position = next;
      if (PaintOrderTree) {
        typedef int32_t Mask __attribute__((vector_size(16)));
        const Mask keep = Mask{} - Mask{1, 1, 1, 1} * int32_t(enters);
        s = to_rgba(set_leaf(ws_.rank[p], TreeNode(Mask(leaves[p]) & keep)));
      } else {
        const double sign = enters ? 1.0 : -1.0;
        s = add_scaled(s, sign, fragment_rgba[p]);
      }
      positions[recorded] = position;
      breaks[recorded] = {integral, s};
    }
    positions[recorded] = kBeyond;
    // The fragments still in the window leave the tree at once: it is empty for the next pixel.
    if (PaintOrderTree && exited < entered)
      std::fill(ws_.tree.begin(), ws_.tree.begin() + ptrdiff_t(2 * leaf_count_), kEmptyLeaf);
    // Second sweep: ∫ S up to where each composited fragment's box filter opens and closes
    // (two more sorted sequences), from the breakpoint at or before it: I(z) = I_k + (z - z_k)
    // S_k; none opens before breakpoint 0 nor closes after the last. The breakpoint is found
    // by walking forward over the positions, kept apart from the rest (a short walk, often
    // none, whose branch costs less than a branch-free merge step per breakpoint).
    const auto integrals_at = [&](double MixedOrderWorkspace::Events::*end, Rgba* out) {
      size_t k = 0;
      for (size_t p = 0; p < composited; ++p) {
        const double z = events[p].*end;
        while (positions[k + 1] <= z) ++k;
        const Breakpoint& b = breaks[k];
        out[p] = add_scaled(b.integral, z - positions[k], b.s);
      }
    };
    auto& close_integrals = ws_.close_integrals;
    close_integrals.resize(composited);
    integrals_at(&MixedOrderWorkspace::Events::open, box_integrals.data());
    integrals_at(&MixedOrderWorkspace::Events::close, close_integrals.data());
    for (size_t p = 0; p < composited; ++p)
      box_integrals[p] = subtract(close_integrals[p], box_integrals[p]);
  }

  // C = (c''_1, α_1) ⊕ ... ⊕ (c''_n, α_n) in depth order, c''_i = c'_i α_i / α'_i, over the
  // background; the Depth pass where the alpha reaches kMixedOrderVisibleAlpha.
  MixedOrderPixel composite_in_depth_order(const Vec4f& background, float empty_depth,
                                           FrameVector<DeepSample>* deep_samples) const {
    Rgba::Pair red_green{0.0, 0.0};
    double blue = 0.0;
    double transmittance = 1.0;
    MixedOrderPixel pixel;
    pixel.depth = empty_depth;
    constexpr double kVisibleTransmittance = 1.0 - double(kMixedOrderVisibleAlpha);
    for (size_t p = 0; p < composited_; ++p) {
      const MixedOrderFragment& f = at_depth(p);
      const Rgba& integral = ws_.box_integrals[p];  // γd (c'_i, α'_i)
      // α'_i >= α_i > 0 in exact arithmetic (fragment i is in the S window over its own box).
      const double scale = integral.blue_alpha[1] > 0.0 ? double(f.alpha) / integral.blue_alpha[1] : 0.0;
      const double weight = transmittance * scale;
      red_green += weight * integral.red_green;
      blue += weight * integral.blue_alpha[0];
      if (deep_samples)
        deep_samples->push_back({Vec3f(float(scale * integral.red_green[0]),
                                       float(scale * integral.red_green[1]),
                                       float(scale * integral.blue_alpha[0])),
                                 f.alpha, f.depth});
      const double before = transmittance;
      transmittance *= 1.0 - double(f.alpha);
      if (before > kVisibleTransmittance && transmittance <= kVisibleTransmittance)
        pixel.depth = f.depth;
    }
    const double color[3] = {red_green[0], red_green[1], blue};
    // In double: 1 - T in float would lose the alpha of nearly transparent pixels.
    const double t = transmittance;
    pixel.color = Vec4f(float(color[0] + t * background.x), float(color[1] + t * background.y),
                        float(color[2] + t * background.z),
                        float((1.0 - t) + t * background.w));
    return pixel;
  }

  const MixedOrderFragment* fragments_;
  size_t count_;
  const MixedOrderSettings& settings_;
  MixedOrderWorkspace& ws_;
  size_t reach_ = 0;       // depth-order positions [0, reach) take part in S
  size_t composited_ = 0;  // and [0, composited) <= reach in the final composite
  double origin_ = 0.0;    // depth of the nearest fragment
  size_t leaf_count_ = 1;  // leaves of the paint tree, a power of two >= reach
};

MixedOrderPixel mixed_order_composite(const MixedOrderFragment* fragments, size_t count,
                                      const MixedOrderSettings& settings,
                                      MixedOrderWorkspace& workspace, const Vec4f& background,
                                      float empty_depth, FrameVector<DeepSample>* deep_samples) {
  return MixedOrderSolver(fragments, count, settings, workspace)
      .run<true>(background, empty_depth, deep_samples);
}

MixedOrderPixel depth_only_composite(const MixedOrderFragment* fragments, size_t count,
                                     const MixedOrderSettings& settings,
                                     MixedOrderWorkspace& workspace, const Vec4f& background,
                                     float empty_depth, FrameVector<DeepSample>* deep_samples) {
  return MixedOrderSolver(fragments, count, settings, workspace)
      .run<false>(background, empty_depth, deep_samples);
}

}  // namespace impasto
