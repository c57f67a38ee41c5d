#include "composite/a_buffer.h"

#include "composite/depth_slices.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>

namespace impasto {

void TileABuffer::fill(const SplatList& splats, const uint32_t* splats_begin,
                       const uint32_t* splats_end, const SplatShading& shading,
                       const PixelRect& rect, const uint16_t* stroke_pass_count) {
  rect_ = rect;
  arrivals_.clear();
  arrival_pixels_.clear();
  // Room for the bound at once: the buffers never grow past it by doubling.
  const size_t bound = fragment_bound(splats, splats_begin, splats_end, rect);
  arrivals_.reserve(bound);
  arrival_pixels_.reserve(bound);
  // Rasterisation keeps only the splat and the alpha of each fragment (8 bytes, not a whole
  // fragment): the rest comes from the splat when the fragments are grouped by pixel.
  for (const uint32_t* index = splats_begin; index != splats_end; ++index) {
    rasterize_splat(splats[*index], shading, rect, [&](int x, int y, float alpha) {
      arrivals_.push_back({*index, alpha});
      arrival_pixels_.push_back(uint32_t(pixel(x - rect.x0, y - rect.y0)));
    });
  }
  // A stable counting sort by pixel: count, prefix-sum into start offsets, scatter (each
  // pixel's offset then points at its end), and shift the offsets back to the starts.
  const size_t pixels = size_t(rect.width) * size_t(rect.height);
  first_.assign(pixels + 1, 0);
  for (const uint32_t p : arrival_pixels_) ++first_[p + 1];
  for (size_t p = 1; p <= pixels; ++p) first_[p] += first_[p - 1];
  fragments_.resize(arrivals_.size());
  pass_counts_.resize(stroke_pass_count ? arrivals_.size() : 0);
  for (size_t k = 0; k < arrivals_.size(); ++k) {
    const size_t slot = first_[arrival_pixels_[k]]++;
    const Arrival arrival = arrivals_[k];
    const Splat& splat = splats[arrival.splat];
    fragments_[slot] = {splat.color * arrival.alpha, arrival.alpha, splat.depth, splat.stroke_number};
    if (stroke_pass_count) pass_counts_[slot] = stroke_pass_count[splat.stroke];
  }
  for (size_t p = pixels; p > 0; --p) first_[p] = first_[p - 1];
  first_[0] = 0;
}

size_t fragment_bound(const SplatList& splats, const uint32_t* splats_begin,
                      const uint32_t* splats_end, const PixelRect& rect) {
  size_t bound = 0;
  for (const uint32_t* index = splats_begin; index != splats_end; ++index) {
    const SplatBounds b = splat_bounds(splats[*index]);
    const int width = std::min(b.x1, rect.x1()) - std::max(b.x0, rect.x0);
    const int height = std::min(b.y1, rect.y1()) - std::max(b.y0, rect.y0);
    if (width > 0 && height > 0) bound += size_t(width) * size_t(height);
  }
  return bound;
}

namespace {

uint32_t sortable_bits(float value) {
  uint32_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return (bits & 0x80000000u) ? ~bits : (bits | 0x80000000u);
}

// The over operator front to back, one deep sample at a time, with the Depth pass of
// mixed_order_composite (the depth at which the alpha reaches kMixedOrderVisibleAlpha).
struct FrontToBack {
  Vec3f rgb{0.0f};
  float transmittance = 1.0f;
  float depth = kEmptyDepth;
  void add(const DeepSample& s) {
    rgb += transmittance * s.color;
    const float before = transmittance;
    transmittance *= 1.0f - s.alpha;
    if (before > 1.0f - kMixedOrderVisibleAlpha && transmittance <= 1.0f - kMixedOrderVisibleAlpha)
      depth = s.depth;
  }
  Vec4f color() const { return Vec4f(rgb, 1.0f - transmittance); }
};

float offset_depth(float depth, int32_t stroke_number, double offset_per_stroke) {
  return float(double(depth) - offset_per_stroke * double(stroke_number));
}

// The depth offset method on one pixel's fragments: sorted by offset depth z - c s (Eq. 2.3),
// ties in array order, and composited front to back until the transmittance falls below
// kOpaqueTransmittance, as composite_tile_front_to_back does with whole splats. With
// `samples`, the composited fragments are appended to it in that order.
MixedOrderPixel depth_offset_composite(const MixedOrderFragment* fragments, size_t count,
                                       double offset_per_stroke, FrameVector<uint64_t>& keys,
                                       const Vec4f& background,
                                       FrameVector<DeepSample>* samples) {
  keys.clear();
  for (size_t i = 0; i < count; ++i) {
    const float key =
        offset_depth(fragments[i].depth, fragments[i].stroke_number, offset_per_stroke);
    keys.push_back(uint64_t(sortable_bits(key)) << 32 | uint64_t(i));
  }
  std::sort(keys.begin(), keys.end());
  FrontToBack composite;
  for (const uint64_t key : keys) {
    const MixedOrderFragment& f = fragments[key & 0xffffffffu];
    const DeepSample sample{f.color, f.alpha, f.depth};
    if (samples) samples->push_back(sample);
    composite.add(sample);
    if (composite.transmittance < kOpaqueTransmittance) break;
  }
  const float t = composite.transmittance;
  return {Vec4f(composite.rgb + t * Vec3f(background), (1.0f - t) + t * background.w),
          composite.depth};
}

MixedOrderPixel composite_pixel(const MixedOrderFragment* fragments, size_t count,
                                const PixelCompositing& compositing,
                                TileABufferWorkspace& workspace, const Vec4f& background,
                                FrameVector<DeepSample>* deep_samples = nullptr) {
  switch (compositing.method) {
    case ABufferComposite::MixedOrder:
      return mixed_order_composite(fragments, count, compositing.mixed_order, workspace.pixel,
                                   background, kEmptyDepth, deep_samples);
    case ABufferComposite::DepthOnly:
      return depth_only_composite(fragments, count, compositing.mixed_order, workspace.pixel,
                                  background, kEmptyDepth, deep_samples);
    case ABufferComposite::DepthOffset:
      break;
  }
  return depth_offset_composite(fragments, count, compositing.depth_offset_per_stroke,
                                workspace.offset_keys, background, deep_samples);
}

// Eq. 4.2 on one pixel: pass i composites the fragments of the strokes in more than i passes
// (fragments keep their order, so paint ranks stay array indices), the passes add up with
// their weights, and the background goes under the sum.
MixedOrderPixel composite_pixel_in_passes(const MixedOrderFragment* fragments,
                                          const uint16_t* pass_counts, size_t count,
                                          const PixelCompositing& compositing,
                                          TileABufferWorkspace& workspace,
                                          const Vec4f& background) {
  const OpacityPasses& passes = *compositing.opacity_passes;
  MixedOrderPixel sum;
  sum.depth = kEmptyDepth;
  auto& selected = workspace.pass_fragments;
  for (int pass = 0; pass < passes.pass_count(); ++pass) {
    selected.clear();
    for (size_t i = 0; i < count; ++i)
      if (pass_counts[i] > pass) selected.push_back(fragments[i]);
    if (selected.empty()) break;  // later passes hold fewer strokes still
    const MixedOrderPixel composite =
        composite_pixel(selected.data(), selected.size(), compositing, workspace, Vec4f(0.0f));
    sum.color += passes.weights[size_t(pass)] * composite.color;
    if (pass == 0) sum.depth = composite.depth;
  }
  sum.color += (1.0f - sum.color.w) * background;
  return sum;
}

// One pixel (`pixel` is a 1 x 1 rect) whose fragments exceed the budget even alone: for each
// opacity pass, its splats sorted by compositing depth (the depth, or the offset depth for
// DepthOffset; a splat's fragments share it) are cut into depth slices (depth_slices.h), and
// each slice's A-buffer holds only the splats its replacement colours read. The slices'
// samples composite front to back, which is the whole pixel's composite.
MixedOrderPixel composite_pixel_in_depth_slices(
    const SplatList& splats, const uint32_t* splats_begin, const uint32_t* splats_end,
    const SplatShading& shading, const PixelRect& pixel, const PixelCompositing& compositing,
    size_t max_fragment_bytes, TileABufferWorkspace& workspace, const Vec4f& background,
    FrameVector<DeepSample>* deep_samples) {
  const OpacityPasses* passes = compositing.opacity_passes;
  const bool in_passes = passes && !passes->single_opaque_pass();
  const bool by_offset = compositing.method == ABufferComposite::DepthOffset;
  const std::optional<MixedOrderSettings> window =
      by_offset ? std::nullopt : std::optional<MixedOrderSettings>(compositing.mixed_order);
  const size_t max_fragments =
      std::max<size_t>(1, max_fragment_bytes / TileABuffer::kBytesPerFragment);
  // Slices behind this transmittance cannot change the pixel by more than the method's own
  // early-out allows (none for an exact mixed order, ε = 0).
  const float stop_transmittance =
      by_offset ? kOpaqueTransmittance : float(compositing.mixed_order.opaque_transmittance);
  // The splats that can reach the pixel, in paint order, with their compositing depths.
  std::vector<uint32_t> reaching;
  std::vector<float> keys;
  for (const uint32_t* index = splats_begin; index != splats_end; ++index) {
    const Splat& splat = splats[*index];
    const SplatBounds b = splat_bounds(splat);
    if (b.x0 > pixel.x0 || b.x1 <= pixel.x0 || b.y0 > pixel.y0 || b.y1 <= pixel.y0) continue;
    const float key = by_offset ? offset_depth(splat.depth, splat.stroke_number,
                                               compositing.depth_offset_per_stroke)
                                : splat.depth;
    if (!std::isfinite(key)) throw std::invalid_argument("a fragment depth is NaN or infinite");
    reaching.push_back(*index);
    keys.push_back(key);
  }
  MixedOrderPixel sum;
  sum.depth = kEmptyDepth;
  std::vector<uint32_t> read;
  std::vector<float> sorted;
  FrameVector<DeepSample> samples;
  const int pass_count = in_passes ? passes->pass_count() : 1;
  for (int pass = 0; pass < pass_count; ++pass) {
    const auto in_pass = [&](uint32_t splat) {
      return !in_passes || passes->stroke_pass_count[size_t(splats[splat].stroke)] > pass;
    };
    sorted.clear();
    for (size_t k = 0; k < reaching.size(); ++k)
      if (in_pass(reaching[k])) sorted.push_back(keys[k]);
    std::sort(sorted.begin(), sorted.end());
    FrontToBack composite;
    for (const DepthSlice& slice : plan_depth_slices(sorted, max_fragments, window)) {
      read.clear();
      for (size_t k = 0; k < reaching.size(); ++k)
        if (keys[k] >= slice.read_begin && keys[k] < slice.read_end && in_pass(reaching[k]))
          read.push_back(reaching[k]);
      workspace.buffer.fill(splats, read.data(), read.data() + read.size(), shading, pixel);
      samples.clear();
      composite_pixel(workspace.buffer.pixel_begin(0, 0), workspace.buffer.pixel_count(0, 0),
                      compositing, workspace, Vec4f(0.0f), &samples);
      // A depth-offset slice reads only its own fragments; a mixed-order one also reads its
      // neighbours' margins, whose samples belong to those neighbours.
      for (const DeepSample& s : samples) {
        if (!by_offset && !(s.depth >= slice.begin && s.depth < slice.end)) continue;
        composite.add(s);
        if (deep_samples) deep_samples->push_back(s);
        if (composite.transmittance < stop_transmittance) break;
      }
      if (composite.transmittance < stop_transmittance) break;
    }
    sum.color += (in_passes ? passes->weights[size_t(pass)] : 1.0f) * composite.color();
    if (pass == 0) sum.depth = composite.depth;
  }
  sum.color += (1.0f - sum.color.w) * background;
  return sum;
}

}  // namespace

void composite_tile_a_buffer(const SplatList& splats, const uint32_t* splats_begin,
                             const uint32_t* splats_end, const SplatShading& shading,
                             const PixelRect& rect, const PixelRect& window,
                             const Vec4f& background, const PixelCompositing& compositing,
                             size_t max_fragment_bytes, TileABufferWorkspace& workspace,
                             ImageRGBA& color, ImageFloat& depth,
                             DeepTileSamples* deep_samples) {
  const OpacityPasses* passes = compositing.opacity_passes;
  const bool in_passes = passes && !passes->single_opaque_pass();
  if (deep_samples && (in_passes || compositing.method == ABufferComposite::DepthOffset))
    throw std::invalid_argument(
        "deep output needs the Mixed Order or Depth Only method and layers that are opaque "
        "(opacity 1 or 0): depth offset and translucent layers composite in ways deep "
        "samples cannot hold");
  // The memory budget: halve the longer side while the fragments might not fit (a part is
  // composited like a tile of its own); a single pixel over it is composited in depth slices.
  const bool over_budget =
      fragment_bound(splats, splats_begin, splats_end, rect) * TileABuffer::kBytesPerFragment >
      max_fragment_bytes;
  // Pixel (x, y) of the rect (rect-relative) gets its composite and deep samples' pixel index.
  const auto store = [&](int x, int y, const MixedOrderPixel& pixel) {
    const int wx = rect.x0 + x - window.x0, wy = rect.y0 + y - window.y0;
    if (deep_samples)
      deep_samples->pixel.resize(deep_samples->samples.size(),
                                 uint32_t(size_t(wy) * size_t(window.width) + size_t(wx)));
    color.at(wx, wy) = pixel.color;
    depth.at(wx, wy) = pixel.depth;
  };
  if (over_budget && rect.width * rect.height == 1) {
    store(0, 0, composite_pixel_in_depth_slices(
                    splats, splats_begin, splats_end, shading, rect, compositing,
                    max_fragment_bytes, workspace, background,
                    deep_samples ? &deep_samples->samples : nullptr));
    return;
  }
  if (over_budget) {
    PixelRect first = rect, second = rect;
    if (rect.width >= rect.height) {
      first.width = rect.width / 2;
      second.x0 = rect.x0 + first.width;
      second.width = rect.width - first.width;
    } else {
      first.height = rect.height / 2;
      second.y0 = rect.y0 + first.height;
      second.height = rect.height - first.height;
    }
    for (const PixelRect& part : {first, second})
      composite_tile_a_buffer(splats, splats_begin, splats_end, shading, part, window,
                              background, compositing, max_fragment_bytes, workspace, color,
                              depth, deep_samples);
    return;
  }
  TileABuffer& buffer = workspace.buffer;
  buffer.fill(splats, splats_begin, splats_end, shading, rect,
              in_passes ? passes->stroke_pass_count.data() : nullptr);
  for (int y = 0; y < rect.height; ++y)
    for (int x = 0; x < rect.width; ++x) {
      const MixedOrderFragment* fragments = buffer.pixel_begin(x, y);
      const size_t count = buffer.pixel_count(x, y);
      const MixedOrderPixel pixel =
          in_passes ? composite_pixel_in_passes(fragments, buffer.pixel_pass_counts(x, y), count,
                                                compositing, workspace, background)
                    : composite_pixel(fragments, count, compositing, workspace, background,
                                      deep_samples ? &deep_samples->samples : nullptr);
      store(x, y, pixel);
    }
}

}  // namespace impasto
