#include "render/frame_renderer.h"

#include "composite/a_buffer.h"
#include "composite/depth_offset.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace impasto {

CompositeMethod parse_composite_method(const std::string& name) {
  if (name == "DEPTH_OFFSET") return CompositeMethod::DepthOffset;
  if (name == "MIXED_ORDER") return CompositeMethod::MixedOrder;
  if (name == "DEPTH_ONLY") return CompositeMethod::DepthOnly;
  throw std::invalid_argument("unknown compositing method '" + name +
                              "' (expected DEPTH_OFFSET, MIXED_ORDER or DEPTH_ONLY)");
}

struct TileABufferWorkspaces {
  tbb::enumerable_thread_specific<TileABufferWorkspace> per_thread;
};

namespace {
MixedOrderSettings mixed_order_settings(const RenderSettings& settings) {
  MixedOrderSettings s;
  s.paint_order_window = settings.paint_order_window;
  s.paint_order_window_growth = settings.paint_order_window_growth;
  s.smoothing = settings.smoothing;
  // The early-out at the transmittance where the front-to-back compositor stops.
  s.opaque_transmittance = kOpaqueTransmittance;
  return s;
}

// Splat indices in paint order: stroke number, then stamping order.
FrameVector<uint32_t> paint_order(const SplatList& splats) {
  FrameVector<uint64_t> keys(splats.size());
  for (size_t i = 0; i < splats.size(); ++i)
    keys[i] = uint64_t(uint32_t(splats[i].stroke_number) ^ 0x80000000u) << 32 | uint64_t(i);
  tbb::parallel_sort(keys.begin(), keys.end());
  FrameVector<uint32_t> order(splats.size());
  for (size_t i = 0; i < keys.size(); ++i) order[i] = uint32_t(keys[i] & 0xffffffffu);
  return order;
}

PixelRect checked_window(const Camera& camera, PixelRect window) {
  if (window.empty()) return {0, 0, camera.width(), camera.height()};
  if (window.x0 < 0 || window.y0 < 0 || window.x1() > camera.width() ||
      window.y1() > camera.height())
    throw std::invalid_argument("render window lies outside the camera frame");
  return window;
}
}  // namespace

FrameRenderer::FrameRenderer(const Camera& camera, Strokes strokes, std::vector<Brush> brushes,
                             std::optional<CanvasTexture> canvas_texture,
                             const RenderSettings& settings, PixelRect window)
    : camera_(camera),
      strokes_(std::move(strokes)),
      brushes_(std::move(brushes)),
      canvas_texture_(std::move(canvas_texture)),
      settings_(settings),
      grid_(checked_window(camera, window), settings.tile_size) {
  if (brushes_.empty()) throw std::invalid_argument("at least one brush is needed");
  if (!std::isfinite(settings.depth_offset_per_stroke) || settings.depth_offset_per_stroke < 0.0)
    throw std::invalid_argument("depth offset per stroke must be a non-negative number");
  validate_mixed_order_settings(mixed_order_settings(settings));
  if (settings.fragment_memory_budget == 0)
    throw std::invalid_argument("fragment memory budget must be positive");
  a_buffer_workspaces_ = std::make_unique<TileABufferWorkspaces>();
  const PixelRect& w = grid_.window();
  color_ = ImageRGBA(w.width, w.height, settings.background);
  depth_ = ImageFloat(w.width, w.height, kEmptyDepth);
}

void FrameRenderer::prepare() {
  validate_strokes(strokes_, int(brushes_.size()));
  StampingSettings stamping;
  stamping.canvas_texture = canvas_texture_.has_value();
  stamping.canvas_fades = settings_.canvas_fades;
  stamped_ = stamp_strokes(strokes_, camera_, stamping);
  opacity_passes_ = layer_opacity_passes(strokes_.opacity);
  if (settings_.deep_samples) {
    if (settings_.method == CompositeMethod::DepthOffset || !opacity_passes_.single_opaque_pass())
      throw std::invalid_argument(
          "deep output needs the Mixed Order or Depth Only method and layers that are opaque "
          "(opacity 1 or 0)");
    deep_tiles_.assign(size_t(grid_.tile_count()), DeepTileSamples{});
  }
  // Depth offset composites the tile's splats in offset-depth order; the A-buffer methods
  // fill every pixel in paint order, so a fragment's index in its pixel is its paint rank.
  FrameVector<uint32_t> order =
      settings_.method == CompositeMethod::DepthOffset
          ? depth_offset_order(stamped_.splats, settings_.depth_offset_per_stroke)
          : paint_order(stamped_.splats);
  // Splats of layers with opacity 0 are not drawn.
  order.erase(std::remove_if(order.begin(), order.end(),
                             [&](uint32_t i) { return !opacity_passes_.visible(stamped_.splats[i].stroke); }),
              order.end());
  tile_bins_ = bin_splats_to_tiles(stamped_.splats, order, grid_);
  prepared_ = true;
}

void FrameRenderer::render_tiles(int first, int count) {
  if (!prepared_) throw std::logic_error("FrameRenderer::prepare() must run before tiles");
  if (first < 0 || count < 0 || first + count > tile_count())
    throw std::out_of_range("tile range outside the frame's tiles");
  const SplatShading shading = tile_shading();
  parallel_for_tiles(first, count, [&](int index) { render_tile(index, shading); });
}

SplatShading FrameRenderer::tile_shading() const {
  SplatShading shading;
  shading.brushes = &brushes_;
  if (canvas_texture_) {
    shading.canvas = &*canvas_texture_;
    shading.canvas_mapping = &stamped_.canvas_mapping;
  }
  return shading;
}

FrameRenderer::~FrameRenderer() = default;
FrameRenderer::FrameRenderer(FrameRenderer&&) noexcept = default;

size_t FrameRenderer::tile_fragment_bytes() const {
  // Every thread may hold one tile's A-buffer at a time.
  const size_t threads = size_t(std::max(1, tbb::this_task_arena::max_concurrency()));
  return std::max<size_t>(1, settings_.fragment_memory_budget / threads);
}

bool FrameRenderer::composites_from_a_buffer() const {
  return settings_.method != CompositeMethod::DepthOffset ||
         !opacity_passes_.single_opaque_pass();
}

void FrameRenderer::render_tile(int index, const SplatShading& shading) {
  if (!composites_from_a_buffer()) {
    composite_tile_front_to_back(stamped_.splats, tile_bins_.begin(index),
                                 tile_bins_.end(index), shading, grid_.tile(index),
                                 grid_.window(), settings_.background, color_, depth_);
    return;
  }
  PixelCompositing compositing;
  compositing.method = settings_.method == CompositeMethod::MixedOrder ? ABufferComposite::MixedOrder
                       : settings_.method == CompositeMethod::DepthOnly ? ABufferComposite::DepthOnly
                                                                        : ABufferComposite::DepthOffset;
  compositing.mixed_order = mixed_order_settings(settings_);
  compositing.depth_offset_per_stroke = settings_.depth_offset_per_stroke;
  compositing.opacity_passes = &opacity_passes_;
  DeepTileSamples* deep = settings_.deep_samples ? &deep_tiles_[size_t(index)] : nullptr;
  if (deep) deep->pixel.clear(), deep->samples.clear();  // a tile rendered again replaces its samples
  composite_tile_a_buffer(stamped_.splats, tile_bins_.begin(index), tile_bins_.end(index),
                          shading, grid_.tile(index), grid_.window(), settings_.background,
                          compositing, tile_fragment_bytes(),
                          a_buffer_workspaces_->per_thread.local(), color_, depth_, deep);
}

DeepImage FrameRenderer::deep_image() const {
  if (!settings_.deep_samples)
    throw std::logic_error("deep samples were not asked for (RenderSettings::deep_samples)");
  return DeepImage(grid_.window().width, grid_.window().height, deep_tiles_);
}

bool FrameRenderer::render(const std::function<bool(int, int)>& progress,
                           double progress_interval_s) {
  prepare();
  const SplatShading shading = tile_shading();
  return render_tiles_reporting_progress(
      tile_count(), [&](int index) { render_tile(index, shading); }, progress,
      progress_interval_s);
}

}  // namespace impasto
