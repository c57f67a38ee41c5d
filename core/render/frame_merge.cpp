#include "render/frame_merge.h"

#include "composite/splat_rasterizer.h"  // kEmptyDepth

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace impasto {

CoveragePixel merge_pixel_fragments(const DeepSample* stroke_samples, size_t stroke_count,
                                    std::vector<CoverageFragment>& motion_fragments,
                                    double empty_depth) {
  std::stable_sort(motion_fragments.begin(), motion_fragments.end(),
                   [](const CoverageFragment& a, const CoverageFragment& b) {
                     return a.depth < b.depth;
                   });
  CoveragePixel pixel{Vec4f(0.0f), empty_depth};
  Vec3 color(0.0);
  double alpha = 0.0;
  bool covered = false;
  size_t s = 0, m = 0;
  const size_t motion_count = motion_fragments.size();
  while ((s < stroke_count || m < motion_count) && alpha < 1.0) {
    // The nearer of the two next fragments; a stroke sample first at equal depth.
    const bool take_stroke =
        s < stroke_count &&
        (m == motion_count || double(stroke_samples[s].depth) <= motion_fragments[m].depth);
    double added = 0.0, depth = 0.0;
    if (take_stroke) {
      const DeepSample& sample = stroke_samples[s++];
      const double transmittance = 1.0 - alpha;  // over: what is in front lets this through
      color += transmittance * Vec3(sample.color);
      added = transmittance * double(sample.alpha);
      depth = sample.depth;
    } else {
      const CoverageFragment& f = motion_fragments[m++];
      if (!(f.coverage > 0.0f)) continue;
      added = std::min(double(f.coverage), 1.0 - alpha);  // §5.3.6: clamped additive coverage
      color += added * Vec3(f.color);
      depth = f.depth;
    }
    if (added > 0.0 && !covered) {
      pixel.depth = depth;
      covered = true;
    }
    alpha += added;
  }
  pixel.rgba = Vec4f(Vec3f(color), float(std::min(alpha, 1.0)));
  return pixel;
}

DeepImage flat_deep_image(const ImageRGBA& premultiplied, const ImageFloat& depth) {
  if (premultiplied.width() != depth.width() || premultiplied.height() != depth.height())
    throw std::invalid_argument("the colour and depth images of a painting differ in size");
  std::vector<DeepTileSamples> tiles(1);
  for (int y = 0; y < premultiplied.height(); ++y)
    for (int x = 0; x < premultiplied.width(); ++x) {
      const Vec4f& c = premultiplied.at(x, y);
      if (!(c.a > 0.0f)) continue;
      tiles[0].pixel.push_back(uint32_t(size_t(y) * size_t(premultiplied.width()) + size_t(x)));
      tiles[0].samples.push_back(DeepSample{Vec3f(c), c.a, depth.at(x, y)});
    }
  return DeepImage(premultiplied.width(), premultiplied.height(), tiles);
}

MergedFrameRenderer::MergedFrameRenderer(MotionRenderer& motion, DeepImage strokes,
                                         const FrameMergeSettings& settings)
    : motion_(motion),
      strokes_(std::move(strokes)),
      settings_(settings),
      grid_(motion.window(), settings.tile_size) {
  rays_per_side_ = int(std::lround(std::sqrt(double(std::max(settings.rays_per_pixel, 0)))));
  if (settings.rays_per_pixel < 1 || rays_per_side_ * rays_per_side_ != settings.rays_per_pixel)
    throw std::invalid_argument("rays per pixel must be a positive square (1, 4, 9, ...)");
  const PixelRect& w = grid_.window();
  const bool no_painting = strokes_.width() == 0 && strokes_.height() == 0;
  if (!no_painting && (strokes_.width() != w.width || strokes_.height() != w.height))
    throw std::invalid_argument("the painting's deep image is not the size of the render window");
  color_ = ImageRGBA(w.width, w.height, settings.background);
  depth_ = ImageFloat(w.width, w.height, kEmptyDepth);
}

void MergedFrameRenderer::add_coverage_fragment(int x, int y, const CoverageFragment& fragment) {
  const PixelRect& w = grid_.window();
  if (x < w.x0 || y < w.y0 || x >= w.x1() || y >= w.y1())
    throw std::invalid_argument("fragment pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                                ") lies outside the render window");
  if (!std::isfinite(fragment.coverage) || !std::isfinite(fragment.depth) ||
      !std::isfinite(fragment.color.r) || !std::isfinite(fragment.color.g) ||
      !std::isfinite(fragment.color.b))
    throw std::invalid_argument("fragment colour, coverage or depth is not finite");
  if (added_.empty()) added_.resize(size_t(w.width) * size_t(w.height));
  added_[size_t(y - w.y0) * size_t(w.width) + size_t(x - w.x0)].push_back(fragment);
}

RectTraceFragments rect_trace_fragments(const MotionRenderer& motion, const PixelRect& rect) {
  const size_t pixels = size_t(std::max(rect.width, 0)) * size_t(std::max(rect.height, 0));
  std::vector<std::vector<TraceFragment>> per_pixel(pixels);
  // One "tile" per row of the rectangle, traced in packets of neighbouring pixels.
  parallel_for_tiles(0, std::max(rect.height, 0), [&](int row) {
    constexpr int kPacket = TaoIntersector::kPacketRays;
    for (int first = 0; first < rect.width; first += kPacket) {
      const int count = std::min(kPacket, rect.width - first);
      Vec2 pixels[kPacket];
      std::vector<TraceFragment>* out[kPacket];
      for (int i = 0; i < count; ++i) {
        pixels[i] = Vec2(rect.x0 + first + i + 0.5, rect.y0 + row + 0.5);
        out[i] = &per_pixel[size_t(row) * size_t(rect.width) + size_t(first + i)];
      }
      motion.trace_fragments(pixels, count, out);
    }
  });
  RectTraceFragments out;
  for (size_t p = 0; p < pixels; ++p)
    for (const TraceFragment& f : per_pixel[p]) {
      out.pixel_x.push_back(rect.x0 + int(p % size_t(rect.width)));
      out.pixel_y.push_back(rect.y0 + int(p / size_t(rect.width)));
      out.fragments.push_back(f);
    }
  return out;
}

void MergedFrameRenderer::render_tile(int index) {
  const PixelRect tile = grid_.tile(index);
  const PixelRect& w = grid_.window();
  const bool painted = strokes_.width() > 0;
  const int n = rays_per_side_;
  constexpr int kBlockWidth = MotionRenderer::kBlockWidth;
  constexpr int kBlockHeight = MotionRenderer::kBlockHeight;
  // The motion renderer's blocks, whose rays it traces in packets of neighbouring rays.
  for (int y0 = tile.y0; y0 < tile.y1(); y0 += kBlockHeight)
    for (int x0 = tile.x0; x0 < tile.x1(); x0 += kBlockWidth) {
      const int x1 = std::min(x0 + kBlockWidth, tile.x1());
      const int y1 = std::min(y0 + kBlockHeight, tile.y1());
      const int block_width = x1 - x0, pixels = block_width * (y1 - y0);
      Vec4 sum[kBlockWidth * kBlockHeight];
      double depth[kBlockWidth * kBlockHeight];
      std::fill(sum, sum + pixels, Vec4(0.0));
      std::fill(depth, depth + pixels, kEmptyDepth);
      motion_.trace_block(x0, y0, x1, y1, n, [&](int p, std::vector<CoverageFragment>& fragments) {
        const int wx = x0 + p % block_width - w.x0, wy = y0 + p / block_width - w.y0;
        if (!added_.empty()) {
          const auto& added = added_[size_t(wy) * size_t(w.width) + size_t(wx)];
          fragments.insert(fragments.end(), added.begin(), added.end());
        }
        const DeepSample* samples = painted ? strokes_.samples(wx, wy) : nullptr;
        const size_t sample_count = painted ? strokes_.sample_count(wx, wy) : 0;
        const CoveragePixel c = merge_pixel_fragments(samples, sample_count, fragments, kEmptyDepth);
        sum[p] += Vec4(c.rgba);
        depth[p] = std::min(depth[p], c.depth);
      });
      for (int p = 0; p < pixels; ++p) {
        const int wx = x0 + p % block_width - w.x0, wy = y0 + p / block_width - w.y0;
        const Vec4f rgba(sum[p] / double(n * n));
        color_.at(wx, wy) = rgba + (1.0f - rgba.a) * settings_.background;
        depth_.at(wx, wy) = float(depth[p]);
      }
    }
}

bool MergedFrameRenderer::render(const std::function<bool(int, int)>& progress,
                                 double progress_interval_s) {
  motion_.prepare();
  return render_tiles_reporting_progress(
      tile_count(), [&](int index) { render_tile(index); }, progress, progress_interval_s);
}

}  // namespace impasto
