#include "compositing_methods.h"

#include "composite/a_buffer.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <numeric>
#include <utility>

namespace impasto::bench {

namespace {

// Runs composite(fragments, count, scratch) -> Vec4f for every pixel of every tile in
// parallel, storing the results in `out`.
template <typename Scratch, typename Composite>
void composite_every_pixel(const FrameFragments& frame, ImageRGBA& out, Composite&& composite) {
  tbb::enumerable_thread_specific<Scratch> scratch;
  tbb::parallel_for(size_t(0), frame.tiles.size(), [&](size_t index) {
    const TileFragments& tile = frame.tiles[index];
    Scratch& local = scratch.local();
    const int width = tile.rect.width;
    for (int y = 0; y < tile.rect.height; ++y)
      for (int x = 0; x < width; ++x) {
        const size_t p = size_t(y) * size_t(width) + size_t(x);
        out.at(tile.rect.x0 + x, tile.rect.y0 + y) =
            composite(tile.fragments.data() + tile.first[p], size_t(tile.first[p + 1] - tile.first[p]), local);
      }
  });
}

// Sorts the fragments of a pixel by key(fragment) and composites them front to back.
struct SortScratch {
  std::vector<std::pair<float, uint32_t>> keys;
};
template <typename Key>
Vec4f sort_and_over(const MixedOrderFragment* fragments, size_t count, SortScratch& scratch,
                    Key&& key) {
  auto& keys = scratch.keys;
  keys.resize(count);
  for (size_t i = 0; i < count; ++i) keys[i] = {key(fragments[i]), uint32_t(i)};
  std::sort(keys.begin(), keys.end());
  Vec3f color(0.0f);
  float transmittance = 1.0f;
  for (const auto& k : keys) {
    const MixedOrderFragment& f = fragments[k.second];
    color += transmittance * f.color;
    transmittance *= 1.0f - f.alpha;
  }
  return Vec4f(color, 1.0f - transmittance);
}

}  // namespace

size_t FrameFragments::fragment_count() const {
  size_t total = 0;
  for (const TileFragments& tile : tiles) total += tile.fragments.size();
  return total;
}

size_t FrameFragments::max_fragments_per_pixel() const {
  size_t most = 0;
  for (const TileFragments& tile : tiles)
    for (size_t p = 0; p + 1 < tile.first.size(); ++p)
      most = std::max(most, size_t(tile.first[p + 1] - tile.first[p]));
  return most;
}

std::vector<uint32_t> splats_in_paint_order(const SplatList& splats) {
  std::vector<uint32_t> order(splats.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return splats[a].stroke_number < splats[b].stroke_number;
  });
  return order;
}

FrameFragments rasterize_frame(const SplatList& splats, const SplatShading& shading,
                               const PixelRect& frame, int tile_size) {
  const TileGrid grid(frame, tile_size);
  const std::vector<uint32_t> order = splats_in_paint_order(splats);
  const TileBins bins = bin_splats_to_tiles(splats, FrameVector<uint32_t>(order.begin(), order.end()), grid);
  FrameFragments result{frame, std::vector<TileFragments>(size_t(grid.tile_count()))};
  tbb::enumerable_thread_specific<TileABuffer> buffers;
  parallel_for_tiles(0, grid.tile_count(), [&](int index) {
    TileABuffer& buffer = buffers.local();
    TileFragments& tile = result.tiles[size_t(index)];
    tile.rect = grid.tile(index);
    buffer.fill(splats, bins.begin(index), bins.end(index), shading, tile.rect);
    tile.fragments.reserve(buffer.fragment_count());
    tile.first.assign(1, 0u);
    for (int y = 0; y < tile.rect.height; ++y)
      for (int x = 0; x < tile.rect.width; ++x) {
        const MixedOrderFragment* begin = buffer.pixel_begin(x, y);
        tile.fragments.insert(tile.fragments.end(), begin, begin + buffer.pixel_count(x, y));
        tile.first.push_back(uint32_t(tile.fragments.size()));
      }
  });
  return result;
}

void composite_sort_over(const FrameFragments& fragments, ImageRGBA& out) {
  composite_every_pixel<SortScratch>(fragments, out, [](const MixedOrderFragment* f, size_t n, SortScratch& s) {
    return sort_and_over(f, n, s, [](const MixedOrderFragment& g) { return g.depth; });
  });
}

void composite_depth_offset(const FrameFragments& fragments, double offset_per_stroke,
                            ImageRGBA& out) {
  composite_every_pixel<SortScratch>(fragments, out, [&](const MixedOrderFragment* f, size_t n, SortScratch& s) {
    return sort_and_over(f, n, s, [&](const MixedOrderFragment& g) {
      return float(double(g.depth) - offset_per_stroke * double(g.stroke_number));
    });
  });
}

void composite_mixed_order(const FrameFragments& fragments, const MixedOrderSettings& settings,
                           ImageRGBA& out) {
  composite_every_pixel<MixedOrderWorkspace>(fragments, out, [&](const MixedOrderFragment* f, size_t n, MixedOrderWorkspace& w) {
    return mixed_order_composite(f, n, settings, w).color;
  });
}

}  // namespace impasto::bench
