#pragma once
// One frame of a painting: stamping, ordering, binning, then tiles composited in parallel.
// render() keeps the calling thread free to report progress and to cancel (Blender's
// update_progress / test_break must run on the render thread) while TBB renders the tiles.
#include "base/camera.h"
#include "base/image.h"
#include "base/tiles.h"
#include "composite/deep_image.h"
#include "composite/layer_opacity.h"
#include "composite/splat_rasterizer.h"
#include "stroke/brush.h"
#include "stroke/canvas_texture.h"
#include "stroke/stamping.h"
#include "stroke/strokes.h"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace impasto {

// DepthOffset: splats sorted by offset depth (Eq. 2.3) and composited front to back (per
// pixel from tile A-buffers when layers with opacity below 1 need the passes of Eq. 4.2).
// MixedOrder: per-pixel mixed-order compositing (§2.2.5) from tile A-buffers.
// DepthOnly: its depth-only variant (S a plain sum, stroke order ignored).
enum class CompositeMethod { DepthOffset, MixedOrder, DepthOnly };

// Parses "DEPTH_OFFSET", "MIXED_ORDER" or "DEPTH_ONLY"; throws std::invalid_argument naming
// the value otherwise.
CompositeMethod parse_composite_method(const std::string& name);

struct RenderSettings {
  CompositeMethod method = CompositeMethod::DepthOffset;
  double depth_offset_per_stroke = 1e-5;  // c of Eq. 2.3, scene units per stroke number
  double paint_order_window = 0.05;       // d of §2.2.5, scene units, > 0 (mixed order)
  double paint_order_window_growth = 0.0; // b of d(z) = d + b z, in [0, 1) (mixed order)
  double smoothing = 0.5;                 // γ of §2.2.5, in (0, 1] (mixed order)
  // Bytes that the tile A-buffers of all threads may hold together (mixed order and depth
  // only): a tile whose fragments might not fit its share is split into smaller parts, down
  // to single pixels composited in depth slices (composite/depth_slices.h).
  size_t fragment_memory_budget = size_t(2) << 30;
  int tile_size = 64;                     // pixels
  Vec4f background{0.0f};                 // premultiplied RGBA under the painting
  // Keep every pixel's deep samples for deep_image() (MixedOrder and DepthOnly, layers of
  // opacity 1 or 0 only; prepare() throws std::invalid_argument otherwise).
  bool deep_samples = false;
  CanvasFadeRanges canvas_fades;
};

struct TileABufferWorkspaces;

class FrameRenderer {
 public:
  // `window` is the part of the full frame to render (a border render); an empty window
  // renders the whole frame. Throws std::invalid_argument when the window leaves the frame,
  // there are no brushes, or the settings are out of range.
  FrameRenderer(const Camera& camera, Strokes strokes, std::vector<Brush> brushes,
                std::optional<CanvasTexture> canvas_texture, const RenderSettings& settings,
                PixelRect window = {});
  ~FrameRenderer();
  FrameRenderer(FrameRenderer&&) noexcept;

  // Validates the strokes (std::invalid_argument naming the first bad one), stamps them,
  // orders the splats and bins them into tiles.
  void prepare();

  int tile_count() const { return grid_.tile_count(); }
  // Renders tiles [first, first + count) in parallel. Requires prepare().
  void render_tiles(int first, int count);
  // prepare() and every tile, all tiles in one parallel loop on TBB's threads. Meanwhile
  // `progress(tiles_done, tile_count)` is called on the calling thread: once before any tile
  // starts, then every `progress_interval_s` seconds when more tiles are done, and at the end
  // (tiles_done strictly increases after the first call). Returning false cancels: tiles not
  // yet started are skipped. Returns false if cancelled. An exception thrown by `progress`
  // cancels the render and is rethrown once the started tiles are done.
  bool render(const std::function<bool(int, int)>& progress = {},
              double progress_interval_s = 0.1);

  const ImageRGBA& combined() const { return color_; }  // window-sized, premultiplied
  const ImageFloat& depth() const { return depth_; }    // window-sized, kEmptyDepth if empty
  const PixelRect& window() const { return grid_.window(); }
  size_t splat_count() const { return stamped_.splats.size(); }
  int stroke_count() const { return strokes_.stroke_count(); }
  const StampedStrokes& stamped() const { return stamped_; }
  // The deep samples of the window (settings.deep_samples), gathered from the tiles rendered.
  DeepImage deep_image() const;

 private:
  SplatShading tile_shading() const;
  void render_tile(int index, const SplatShading& shading);
  size_t tile_fragment_bytes() const;
  bool composites_from_a_buffer() const;

  Camera camera_;
  Strokes strokes_;
  std::vector<Brush> brushes_;
  std::optional<CanvasTexture> canvas_texture_;
  RenderSettings settings_;
  TileGrid grid_;
  bool prepared_ = false;
  StampedStrokes stamped_;
  OpacityPasses opacity_passes_;
  std::vector<DeepTileSamples> deep_tiles_;  // per tile, with settings.deep_samples
  TileBins tile_bins_;
  ImageRGBA color_;
  ImageFloat depth_;
  std::unique_ptr<TileABufferWorkspaces> a_buffer_workspaces_;  // one per thread
};

}  // namespace impasto
