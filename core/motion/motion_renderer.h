#pragma once
// A frame of stylized motion (thesis §5.3): one view ray per pixel (or a stratified n x n set
// of sub-pixel rays), every TAO hit along it, traces, fragments, each object's effect stack,
// coverage compositing. Tiles render in parallel on TBB; render() reports progress and honours
// cancellation on the calling thread, like FrameRenderer.
#include "base/camera.h"
#include "base/image.h"
#include "base/tiles.h"
#include "motion/back_faces.h"
#include "motion/coverage_composite.h"
#include "motion/motion_effects.h"
#include "motion/motion_shading.h"
#include "motion/tao_intersector.h"
#include "motion/time_aggregate_object.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace impasto {

// An animated mesh and how it is drawn: its TAO, its surface shader and its effect stack
// (every effect contributes; an empty stack draws nothing).
struct MotionObject {
  std::shared_ptr<const TimeAggregateObject> tao;
  SurfaceShader shader;
  std::vector<MotionEffect> effects;
};

struct MotionRenderSettings {
  // Scene-wide trace resampling step dt (§5.3.4), time units; 0 = the smallest mean sample
  // spacing (time range / (N_t - 1)) of all TAOs, so that samples packed around an adaptive
  // kink do not shrink it.
  double trace_time_step = 0.0;
  int rays_per_pixel = 1;  // a square (1, 4, 9, ...): stratified sub-pixel rays, box filter
  int tile_size = 32;      // pixels
  Vec4f background{0.0f};  // premultiplied RGBA under the effects
  // Skip the TVEs that face away from the camera (motion/back_faces.h) for objects where that
  // cannot change a pixel: closed meshes (solid_orientation), lying beyond the
  // camera's near clip, whose effects read neither hidden fragments (include_occluded) nor
  // the connectivity of traces (speed lines). Off: every TVE is traced.
  bool skip_hidden_back_faces = true;
};

struct MotionPixelNeeds;  // what the effects need at one pixel (motion_renderer.cpp)

class MotionRenderer {
 public:
  // Tiles are rendered in blocks of kBlockWidth x kBlockHeight pixels, whose rays go through
  // the TAOs in packets of neighbouring rays: one ray per pixel of the block, or the sub-pixel
  // rays of a few of its pixels.
  static constexpr int kBlockWidth = 4, kBlockHeight = 4;
  static_assert(kBlockWidth * kBlockHeight == TaoIntersector::kPacketRays);

  // `window` is the part of the full frame to render; empty = the whole frame. Throws
  // std::invalid_argument on a missing TAO, an invalid effect (validate_motion_effect), a
  // non-square or non-positive ray count, a negative time step or a window outside the frame.
  MotionRenderer(const Camera& camera, std::vector<MotionObject> objects,
                 const MotionRenderSettings& settings, PixelRect window = {});
  ~MotionRenderer();

  // Builds the Embree scenes of the TAOs (done by render() when needed).
  void prepare();
  // Renders every tile on TBB's threads. progress(tiles_done, tile_count) is called on this
  // thread before any tile, every progress_interval_s seconds while tiles finish, and at the
  // end; returning false cancels (tiles not yet started are skipped). Returns false if
  // cancelled; an exception from `progress` is rethrown after the started tiles are done.
  bool render(const std::function<bool(int, int)>& progress = {},
              double progress_interval_s = 0.1);

  // The colour and depth of one pixel of the full frame (prepare() must have run): what
  // render() writes there. Thread-safe.
  CoveragePixel render_pixel(int x, int y) const;

  // The coverage fragments every effect emits along the ray through the full-frame pixel
  // coordinate `pixel`, before compositing (for a renderer that merges them with other kinds of
  // fragment, front to back). prepare() must have run. Thread-safe.
  std::vector<CoverageFragment> coverage_fragments(const Vec2& pixel) const;
  // The coverage fragments of every ray of the pixels [x0, x1) x [y0, y1) of the full frame
  // (at most a block), rays_per_side^2 stratified sub-pixel rays each as render() casts them,
  // traced in packets of neighbouring rays: emit(p, fragments) for each ray, p the pixel's
  // index in the block (row by row), each pixel's rays in row order (empty fragments where no
  // effect can emit). For renderers that merge them with other fragments. prepare() must have
  // run. Thread-safe.
  void trace_block(int x0, int y0, int x1, int y1, int rays_per_side,
                   const std::function<void(int, std::vector<CoverageFragment>&)>& emit) const;

  const ImageRGBA& combined() const { return color_; }  // window-sized, premultiplied
  const ImageFloat& depth() const { return depth_; }    // window-sized, 1e10 where empty
  const PixelRect& window() const { return grid_.window(); }
  int tile_count() const { return grid_.tile_count(); }
  double trace_time_step() const { return time_step_; }
  // Bytes of the TAOs' arrays plus their Embree scenes (after prepare()).
  size_t memory_bytes() const;

  // Trace fragments (all objects, visibility marked) along the ray through the full-frame
  // pixel coordinate `pixel`, in the time cells the effects read (prepare() must have run);
  // hidden fragments have surface properties only if an effect of their object reads them.
  // For tests and tools.
  std::vector<TraceFragment> trace_fragments(const Vec2& pixel) const;
  // The same for `count` (1 to kPacketRays) pixel coordinates traced as one packet of rays (as
  // neighbours, they share the traversal): *out[i] gets those of pixels[i].
  void trace_fragments(const Vec2* pixels, int count, std::vector<TraceFragment>* const* out) const;

 private:
  void render_tile(int index);
  // Renders the pixels [x0, x1) x [y0, y1) of the full frame (at most a block) into out (row
  // by row): trace_block, composited.
  void render_block(int x0, int y0, int x1, int y1, CoveragePixel* out) const;
  // The coverage fragments of the rays through `count` (1 to kPacketRays) full-frame pixel
  // coordinates, ray i for a pixel with the needs *needs[i], traced as one packet: *out[i].
  void packet_fragments(const Vec2* pixels, const MotionPixelNeeds* const* needs, int count,
                        std::vector<CoverageFragment>* const* out) const;

  Camera camera_;
  std::vector<MotionObject> objects_;
  MotionRenderSettings settings_;
  TileGrid grid_;
  double time_step_ = 0.0;
  // The times any effect reads (visibility needs every object's fragments there), and per
  // object the sample intervals that cover them.
  double needed_begin_ = 0.0, needed_end_ = 0.0;
  std::vector<std::pair<int, int>> needed_intervals_;
  std::vector<bool> include_occluded_;
  std::vector<std::pair<double, double>> effect_ranges_;  // per effect (flat): effect_time_range
  std::vector<unsigned> object_fields_;  // per object: the TraceField bits its effects read
  int rays_per_side_ = 1;
  std::vector<std::unique_ptr<TaoIntersector>> intersectors_;
  // Per object (built by prepare()): the TVEs that face away from the camera, the rays'
  // TaoRay::back_faces, or null where none is skipped
  // (MotionRenderSettings::skip_hidden_back_faces).
  std::vector<std::unique_ptr<BackFacingTves>> back_faces_;
  // Per effect of every object in order (built by prepare()): window-sized bytes, 1 where the
  // effect can emit (speed lines: near the screen paths of the triangles around its seeds), or
  // empty for an effect that may emit anywhere. Other pixels skip the effect and the times only
  // it reads.
  std::vector<std::vector<uint8_t>> effect_masks_;
  // Per effect likewise: one byte per triangle of its object, 1 where it can emit (speed lines:
  // triangles near a seed), or empty for all triangles.
  std::vector<std::vector<uint8_t>> effect_triangles_;
  ImageRGBA color_;
  ImageFloat depth_;
};

}  // namespace impasto
