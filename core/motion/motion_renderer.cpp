#include "motion/motion_renderer.h"

#include "composite/splat_rasterizer.h"  // kEmptyDepth
#include "motion/traces.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace impasto {

namespace {
PixelRect checked_window(const Camera& camera, PixelRect window) {
  if (window.empty()) return {0, 0, camera.width(), camera.height()};
  if (window.x0 < 0 || window.y0 < 0 || window.x1() > camera.width() ||
      window.y1() > camera.height())
    throw std::invalid_argument("render window lies outside the camera frame");
  return window;
}

// The per-thread buffers of one ray.
struct RayWorkspace {
  std::vector<TaoHit> hits;
  std::vector<std::vector<TraceSegment>> segments;  // per object
  std::vector<TraceFragment> fragments;
  std::vector<CoverageFragment> emitted;
};
}  // namespace

MotionRenderer::MotionRenderer(const Camera& camera, std::vector<MotionObject> objects,
                               const MotionRenderSettings& settings, PixelRect window)
    : camera_(camera),
      objects_(std::move(objects)),
      settings_(settings),
      grid_(checked_window(camera, window), settings.tile_size) {
  rays_per_side_ = int(std::lround(std::sqrt(double(std::max(settings.rays_per_pixel, 0)))));
  if (settings.rays_per_pixel < 1 || rays_per_side_ * rays_per_side_ != settings.rays_per_pixel)
    throw std::invalid_argument("rays per pixel must be a positive square (1, 4, 9, ...)");
  if (!(settings.trace_time_step >= 0.0) || !std::isfinite(settings.trace_time_step))
    throw std::invalid_argument("trace time step must be a finite non-negative number");
  double smallest_spacing = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < objects_.size(); ++k) {
    if (!objects_[k].tao)
      throw std::invalid_argument("motion object " + std::to_string(k) + " has no TAO");
    for (const MotionEffect& e : objects_[k].effects) validate_motion_effect(e, *objects_[k].tao);
    const auto& t = objects_[k].tao->times();
    for (size_t i = 0; i + 1 < t.size(); ++i) smallest_spacing = std::min(smallest_spacing, t[i + 1] - t[i]);
  }
  time_step_ = settings.trace_time_step > 0.0 ? settings.trace_time_step
               : std::isfinite(smallest_spacing) ? smallest_spacing
                                                 : 1.0;
  needed_begin_ = std::numeric_limits<double>::infinity();
  needed_end_ = -needed_begin_;
  for (const MotionObject& o : objects_)
    for (const MotionEffect& e : o.effects) {
      const auto [begin, end] = effect_time_range(e);
      needed_begin_ = std::min(needed_begin_, begin);
      needed_end_ = std::max(needed_end_, end);
    }
  for (const MotionObject& o : objects_) {
    bool occluded = false;
    for (const MotionEffect& e : o.effects) occluded |= e.include_occluded;
    include_occluded_.push_back(occluded);
    const TimeAggregateObject& tao = *o.tao;
    if (needed_end_ < tao.time_begin() || needed_begin_ > tao.time_end())
      needed_intervals_.push_back({0, -1});  // nothing of this object is needed
    else
      needed_intervals_.push_back({tao.interval_at(std::max(needed_begin_, tao.time_begin())),
                                   tao.interval_at(std::min(needed_end_, tao.time_end()))});
  }
  const PixelRect& w = grid_.window();
  color_ = ImageRGBA(w.width, w.height, settings.background);
  depth_ = ImageFloat(w.width, w.height, kEmptyDepth);
}

MotionRenderer::~MotionRenderer() = default;

void MotionRenderer::prepare() {
  if (intersectors_.size() == objects_.size()) return;
  intersectors_.clear();
  for (const MotionObject& o : objects_) intersectors_.push_back(std::make_unique<TaoIntersector>(*o.tao));
}

size_t MotionRenderer::memory_bytes() const {
  size_t bytes = 0;
  for (const MotionObject& o : objects_) bytes += o.tao->memory_bytes();
  for (const auto& i : intersectors_) bytes += i->embree_bytes();
  return bytes;
}

namespace {
// The view ray through a full-frame pixel coordinate: its parameter is the view depth.
void camera_ray(const Camera& camera, const Vec2& pixel, Vec3& origin, Vec3& direction) {
  origin = camera.unproject(pixel, 0.0);
  direction = camera.unproject(pixel, 1.0) - origin;
}

struct NeededTimes {
  double begin, end;
  const std::vector<std::pair<int, int>>& intervals;
  const std::vector<bool>& include_occluded;  // per object: some effect reads hidden fragments
};

void collect_fragments(const Camera& camera, const std::vector<MotionObject>& objects,
                       const std::vector<std::unique_ptr<TaoIntersector>>& intersectors,
                       double time_step, const NeededTimes& needed, const Vec2& pixel,
                       RayWorkspace& w, Vec3& direction) {
  Vec3 origin;
  camera_ray(camera, pixel, origin, direction);
  w.fragments.clear();
  w.segments.resize(objects.size());
  for (size_t k = 0; k < objects.size(); ++k) {
    w.segments[k].clear();
    const auto [first_interval, last_interval] = needed.intervals[k];
    if (first_interval > last_interval) continue;
    w.hits.clear();
    intersectors[k]->intersect_all(origin, direction, camera.clip_start(), camera.clip_end(),
                                   w.hits, first_interval, last_interval);
    if (w.hits.empty()) continue;
    w.segments[k] = build_trace_segments(*objects[k].tao, w.hits);
    resample_trace_segments(*objects[k].tao, w.segments[k], origin, direction, time_step, int(k),
                            w.fragments, needed.begin, needed.end, /*evaluate=*/false);
  }
  if (w.fragments.empty()) return;
  mark_visible_fragments(w.fragments, time_step);
  // Surface properties only where an effect will read them.
  for (TraceFragment& f : w.fragments)
    if (f.visible || needed.include_occluded[size_t(f.object)])
      evaluate_fragment(*objects[size_t(f.object)].tao, w.segments[size_t(f.object)][size_t(f.segment)],
                        origin, direction, f);
}
}  // namespace

std::vector<TraceFragment> MotionRenderer::trace_fragments(const Vec2& pixel) const {
  if (intersectors_.size() != objects_.size())
    throw std::logic_error("MotionRenderer::prepare() must run first");
  RayWorkspace w;
  Vec3 direction;
  collect_fragments(camera_, objects_, intersectors_, time_step_,
                    {needed_begin_, needed_end_, needed_intervals_, include_occluded_}, pixel, w, direction);
  return w.fragments;
}

namespace {
// Runs every object's effect stack on the ray's fragments (grouped by object, in object order).
void run_effects(const std::vector<MotionObject>& objects, const std::vector<TraceFragment>& fragments,
                 const Vec3& direction, std::vector<CoverageFragment>& emitted) {
  const TraceFragment* run = fragments.data();
  const TraceFragment* const all_end = run + fragments.size();
  while (run != all_end) {
    const TraceFragment* run_end = run;
    while (run_end != all_end && run_end->object == run->object) ++run_end;
    const MotionObject& object = objects[size_t(run->object)];
    for (const MotionEffect& e : object.effects)
      run_motion_effect(e, *object.tao, object.shader, FragmentSpan(run, run_end), direction,
                        emitted);
    run = run_end;
  }
}
}  // namespace

std::vector<CoverageFragment> MotionRenderer::coverage_fragments(const Vec2& pixel) const {
  if (intersectors_.size() != objects_.size())
    throw std::logic_error("MotionRenderer::prepare() must run first");
  RayWorkspace w;
  Vec3 direction;
  collect_fragments(camera_, objects_, intersectors_, time_step_,
                    {needed_begin_, needed_end_, needed_intervals_, include_occluded_}, pixel, w,
                    direction);
  run_effects(objects_, w.fragments, direction, w.emitted);
  return w.emitted;
}

CoveragePixel MotionRenderer::render_pixel(int x, int y) const {
  if (intersectors_.size() != objects_.size())
    throw std::logic_error("MotionRenderer::prepare() must run first");
  thread_local RayWorkspace w;
  const int n = rays_per_side_;
  Vec4 sum(0.0);
  double depth = kEmptyDepth;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec2 pixel(x + (i + 0.5) / n, y + (j + 0.5) / n);
      Vec3 direction;
      collect_fragments(camera_, objects_, intersectors_, time_step_,
                        {needed_begin_, needed_end_, needed_intervals_, include_occluded_}, pixel,
                        w, direction);
      w.emitted.clear();
      run_effects(objects_, w.fragments, direction, w.emitted);
      const CoveragePixel p = composite_coverage(w.emitted, kEmptyDepth);
      sum += Vec4(p.rgba);
      depth = std::min(depth, p.depth);
    }
  const Vec4f rgba(sum / double(n * n));
  // The background shows through what the effects leave uncovered.
  return {rgba + (1.0f - rgba.a) * settings_.background, depth};
}

void MotionRenderer::render_tile(int index) {
  const PixelRect tile = grid_.tile(index);
  const PixelRect& w = grid_.window();
  for (int y = tile.y0; y < tile.y1(); ++y)
    for (int x = tile.x0; x < tile.x1(); ++x) {
      const CoveragePixel p = render_pixel(x, y);
      color_.at(x - w.x0, y - w.y0) = p.rgba;
      depth_.at(x - w.x0, y - w.y0) = float(p.depth);
    }
}

bool MotionRenderer::render(const std::function<bool(int, int)>& progress,
                            double progress_interval_s) {
  prepare();
  return render_tiles_reporting_progress(
      tile_count(), [&](int index) { render_tile(index); }, progress, progress_interval_s);
}

}  // namespace impasto
