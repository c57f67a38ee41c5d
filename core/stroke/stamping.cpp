#include "stroke/stamping.h"

#include "base/hash_rng.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace impasto {

namespace {

// A stroke point as seen from the camera.
struct ViewPoint {
  Vec2 screen;
  double depth;
  double radius_px;  // projected world radius, pressure already applied to the width
  double pressure;
};

// The per-stroke values stamping needs, gathered once.
struct StrokeStyle {
  Vec3f color;
  float flow;
  float spacing;
  float pressure_width, pressure_flow;
  int32_t stroke, stroke_number, brush;
};

double width_factor(const StrokeStyle& style, double pressure) {
  return 1.0 - style.pressure_width + style.pressure_width * pressure;
}
double flow_factor(const StrokeStyle& style, double pressure) {
  return 1.0 - style.pressure_flow + style.pressure_flow * pressure;
}

ViewPoint view_point(const Camera& camera, const StrokeStyle& style, const Vec3& world,
                     double world_radius, double pressure) {
  const ScreenPoint s = camera.project(world);
  return {s.pixel, s.depth,
          world_radius * camera.pixels_per_unit(s.depth) * width_factor(style, pressure),
          pressure};
}

// Cuts the stroke into runs of points in front of the near plane: a segment crossing the
// plane ends (or starts) at its crossing point, with radius and pressure interpolated.
std::vector<std::vector<ViewPoint>> visible_runs(const Strokes& strokes, int k,
                                                 const Camera& camera, const StrokeStyle& style) {
  std::vector<std::vector<ViewPoint>> runs;
  const double near = camera.clip_start();
  const int first = strokes.stroke_start[k], last = strokes.stroke_start[k + 1];
  const Mat4& camera_from_world = camera.camera_from_world();
  auto depth_of = [&](int i) {
    return -(camera_from_world * Vec4(Vec3(strokes.position[i]), 1.0)).z;
  };
  auto crossing = [&](int i, int j, double di, double dj) {
    const double t = (near - di) / (dj - di);
    const Vec3 w = glm::mix(Vec3(strokes.position[i]), Vec3(strokes.position[j]), t);
    const double r = strokes.world_radius[i] + t * (strokes.world_radius[j] - strokes.world_radius[i]);
    const double p = strokes.pressure[i] + t * (strokes.pressure[j] - strokes.pressure[i]);
    // Nudge onto the visible side so the projection stays finite.
    ViewPoint v = view_point(camera, style, w, r, p);
    v.depth = std::max(v.depth, near);
    return v;
  };
  std::vector<ViewPoint> run;
  double previous_depth = 0.0;
  for (int i = first; i < last; ++i) {
    const double depth = depth_of(i);
    const bool visible = depth >= near;
    if (i > first) {
      const bool previous_visible = previous_depth >= near;
      if (visible && !previous_visible) run.push_back(crossing(i - 1, i, previous_depth, depth));
      if (!visible && previous_visible) {
        run.push_back(crossing(i - 1, i, previous_depth, depth));
        runs.push_back(std::move(run));
        run.clear();
      }
    }
    if (visible)
      run.push_back(view_point(camera, style, Vec3(strokes.position[i]),
                               strokes.world_radius[i], strokes.pressure[i]));
    previous_depth = depth;
  }
  if (!run.empty()) runs.push_back(std::move(run));
  return runs;
}

Splat make_splat(const StrokeStyle& style, const Vec2& center, double radius, double depth,
                 double rotation, double alpha) {
  Splat s;
  s.center = Vec2f(center);
  s.radius = float(radius);
  s.depth = float(depth);
  s.axis = rotation_axis(rotation);
  s.alpha = float(std::clamp(alpha, 0.0, 1.0));
  s.color = style.color;
  s.stroke = style.stroke;
  s.stroke_number = style.stroke_number;
  s.brush = style.brush;
  return s;
}

double screen_angle(const Vec2& from, const Vec2& to) {
  const Vec2 d = to - from;
  return (d.x == 0.0 && d.y == 0.0) ? 0.0 : std::atan2(d.y, d.x);
}

// Algorithm 2 on one visible run, with end-point coherence: splats every sigma x (current
// width) along the projected polyline, a last splat exactly at P_N, and the splat before it
// faded by its distance to P_N relative to its own step (0 when they coincide, 1 when the next
// step would have landed on P_N), so the stroke end changes continuously with its length.
void stamp_run_in_screen_space(const std::vector<ViewPoint>& run, const StrokeStyle& style,
                               bool perspective, float min_step_px, SplatList& out) {
  double t_next = 0.0, t_end = 0.0;
  double last_t = 0.0, last_step = 0.0;
  long last_index = -1;
  double rotation = 0.0;
  for (size_t i = 0; i + 1 < run.size(); ++i) {
    const ViewPoint &a = run[i], &b = run[i + 1];
    const double length = glm::length(b.screen - a.screen);
    if (!(length > 0.0)) continue;
    const double t_begin = t_end;
    t_end += length;
    rotation = screen_angle(a.screen, b.screen);
    while (t_next < t_end) {
      // Fraction of the way from a to b; Algorithm 2's gamma is 1 - f.
      const double f = (t_next - t_begin) / length;
      const double radius = (1.0 - f) * a.radius_px + f * b.radius_px;
      // Depth is interpolated perspective-correctly: 1 / depth is linear in screen space.
      const double depth = perspective ? 1.0 / ((1.0 - f) / a.depth + f / b.depth)
                                       : (1.0 - f) * a.depth + f * b.depth;
      const double pressure = (1.0 - f) * a.pressure + f * b.pressure;
      out.push_back(make_splat(style, glm::mix(a.screen, b.screen, f), radius, depth, rotation,
                               style.flow * flow_factor(style, pressure)));
      last_index = long(out.size()) - 1;
      last_t = t_next;
      last_step = std::max(double(style.spacing) * 2.0 * radius, double(min_step_px));
      t_next += last_step;
    }
  }
  if (last_index >= 0) out[last_index].alpha *= float(std::clamp((t_end - last_t) / last_step, 0.0, 1.0));
  const ViewPoint& end = run.back();
  out.push_back(make_splat(style, end.screen, end.radius_px, end.depth, rotation,
                           style.flow * flow_factor(style, end.pressure)));
}

// Jittered strokes (§2.1.4): splats are placed along the stroke in 3D (every sigma x world
// width), so each keeps its jittered rotation, width and flow as the view changes. The same
// end-point rule applies, measured in world units.
void stamp_stroke_fixed_in_3d(const Strokes& strokes, int k, const Camera& camera,
                              const StrokeStyle& style, SplatList& out) {
  const int first = strokes.stroke_start[k], last = strokes.stroke_start[k + 1];
  const HashRng rng(strokes.seed[k], 0x5354524f4b45ull);  // "STROKE"
  const double jitter_rotation = strokes.jitter_rotation[k];
  const double jitter_width = strokes.jitter_width[k], jitter_flow = strokes.jitter_flow[k];
  double total_length = 0.0;
  for (int i = first; i + 1 < last; ++i)
    total_length += glm::length(Vec3(strokes.position[i + 1]) - Vec3(strokes.position[i]));
  // At most 10000 splats per stroke, whatever its radii.
  const double min_step = total_length * 1e-4;

  struct Placed {
    Vec3 world;
    Vec3 tangent;
    double radius;
    double pressure;
    double alpha_factor;
  };
  std::vector<Placed> placed;
  double t_next = 0.0, t_end = 0.0, last_t = 0.0, last_step = 0.0;
  Vec3 tangent(0.0);
  for (int i = first; i + 1 < last; ++i) {
    const Vec3 a(strokes.position[i]), b(strokes.position[i + 1]);
    const double length = glm::length(b - a);
    if (!(length > 0.0)) continue;
    const double t_begin = t_end;
    t_end += length;
    tangent = (b - a) / length;
    while (t_next < t_end) {
      const double f = (t_next - t_begin) / length;
      const double pressure = (1.0 - f) * strokes.pressure[i] + f * strokes.pressure[i + 1];
      const double radius = ((1.0 - f) * strokes.world_radius[i] + f * strokes.world_radius[i + 1]) *
                            width_factor(style, pressure);
      placed.push_back({glm::mix(a, b, f), tangent, radius, pressure, 1.0});
      last_t = t_next;
      last_step = std::max(double(style.spacing) * 2.0 * radius, min_step);
      if (!(last_step > 0.0)) last_step = total_length;
      t_next += last_step;
    }
  }
  if (!placed.empty()) placed.back().alpha_factor = std::clamp((t_end - last_t) / last_step, 0.0, 1.0);
  const int end = last - 1;
  placed.push_back({Vec3(strokes.position[end]), tangent,
                    strokes.world_radius[end] * width_factor(style, strokes.pressure[end]),
                    strokes.pressure[end], 1.0});

  for (size_t j = 0; j < placed.size(); ++j) {
    const Placed& p = placed[j];
    const ScreenPoint s = camera.project(p.world);
    if (s.depth < camera.clip_start() || s.depth > camera.clip_end()) continue;
    const double rotation_offset = jitter_rotation * rng.symmetric(3 * j);
    const double width_scale = 1.0 + jitter_width * rng.symmetric(3 * j + 1);
    const double flow_scale = 1.0 - jitter_flow * rng.uniform(3 * j + 2);
    const Vec2 ahead = camera.project(p.world + p.tangent * std::max(p.radius, 1e-9)).pixel;
    out.push_back(make_splat(style, s.pixel,
                             p.radius * camera.pixels_per_unit(s.depth) * width_scale, s.depth,
                             screen_angle(s.pixel, ahead) + rotation_offset,
                             style.flow * flow_factor(style, p.pressure) * flow_scale *
                                 p.alpha_factor));
  }
}

// §2.1.5: the similarity from the stroke's current screen points to its reference points,
// faded as its dominant direction p_N - p_1 lines up with the view direction.
CanvasTextureMapping canvas_mapping_of(const Strokes& strokes, int k, const Camera& camera,
                                       const CanvasFadeRanges& fades) {
  const int first = strokes.stroke_start[k], last = strokes.stroke_start[k + 1];
  std::vector<Vec2> current, reference;
  double projected_width_sum = 0.0;
  for (int i = first; i < last; ++i) {
    const ScreenPoint s = camera.project(Vec3(strokes.position[i]));
    if (s.depth < camera.clip_start()) continue;
    current.push_back(s.pixel);
    reference.push_back(Vec2(strokes.reference_screen[i]));
    projected_width_sum += 2.0 * strokes.world_radius[i] * camera.pixels_per_unit(s.depth);
  }
  const Similarity2D fitted = fit_similarity(current.data(), reference.data(), int(current.size()));
  const Vec3 p_first(strokes.position[first]), p_last(strokes.position[last - 1]);
  const Vec3 dominant = p_last - p_first;
  double delta = 0.0;
  if (glm::length(dominant) > 0.0)
    delta = std::abs(glm::dot(glm::normalize(dominant),
                              camera.view_direction(0.5 * (p_first + p_last))));
  // s: reference pixels per current pixel that keep the texture at its paint-time size
  // relative to the brush, rho / (mean projected width).
  const double mean_width = current.empty() ? 0.0 : projected_width_sum / double(current.size());
  const double width_scale = mean_width > 0.0 ? strokes.width_px[k] / mean_width : 1.0;
  return fade_canvas_mapping(fitted, delta, width_scale, fades);
}

}  // namespace

StampedStrokes stamp_strokes(const Strokes& strokes, const Camera& camera,
                             const StampingSettings& settings) {
  const int stroke_count = strokes.stroke_count();
  constexpr int kStrokesPerChunk = 64;
  const int chunk_count = (stroke_count + kStrokesPerChunk - 1) / kStrokesPerChunk;
  std::vector<SplatList> chunks(size_t(std::max(chunk_count, 0)));
  StampedStrokes result;
  if (settings.canvas_texture) result.canvas_mapping.resize(size_t(stroke_count));

  tbb::parallel_for(0, chunk_count, [&](int chunk) {
    SplatList& out = chunks[chunk];
    const int end = std::min(stroke_count, (chunk + 1) * kStrokesPerChunk);
    for (int k = chunk * kStrokesPerChunk; k < end; ++k) {
      const StrokeStyle style{strokes.color[k],          strokes.flow[k],
                              strokes.spacing[k],        strokes.pressure_width[k],
                              strokes.pressure_flow[k],  k,
                              strokes.stroke_number[k],  strokes.brush[k]};
      if (strokes.jittered(k)) {
        stamp_stroke_fixed_in_3d(strokes, k, camera, style, out);
      } else {
        const size_t before = out.size();
        for (const auto& run : visible_runs(strokes, k, camera, style))
          stamp_run_in_screen_space(run, style, camera.perspective(), settings.min_step_px, out);
        // Far clipping, per splat.
        out.erase(std::remove_if(out.begin() + long(before), out.end(),
                                 [&](const Splat& s) { return s.depth > camera.clip_end(); }),
                  out.end());
      }
      if (settings.canvas_texture)
        result.canvas_mapping[k] = canvas_mapping_of(strokes, k, camera, settings.canvas_fades);
    }
  });

  size_t total = 0;
  for (const auto& c : chunks) total += c.size();
  result.splats.reserve(total);
  for (const auto& c : chunks) result.splats.insert(result.splats.end(), c.begin(), c.end());
  return result;
}

}  // namespace impasto
