#include "motion/motion_effects.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace impasto {

MotionEffectKind parse_motion_effect_kind(const std::string& name) {
  if (name == "INSTANT_RENDER") return MotionEffectKind::InstantRender;
  if (name == "MOTION_BLUR") return MotionEffectKind::MotionBlur;
  if (name == "SPEED_LINES") return MotionEffectKind::SpeedLines;
  if (name == "STROBOSCOPIC") return MotionEffectKind::Stroboscopic;
  throw std::invalid_argument("unknown motion effect '" + name +
                              "' (expected INSTANT_RENDER, MOTION_BLUR, SPEED_LINES or "
                              "STROBOSCOPIC)");
}

void validate_motion_effect(const MotionEffect& e, const TimeAggregateObject& tao) {
  if (std::isnan(e.time_begin) || std::isnan(e.time_end) || !(e.time_end > e.time_begin))
    throw std::invalid_argument("motion effect time range must have positive length");
  if (!std::isfinite(e.time) || !std::isfinite(e.time_shift))
    throw std::invalid_argument("motion effect time and time shift must be finite");
  if (!(e.opacity >= 0.0f && e.opacity <= 1.0f))
    throw std::invalid_argument("motion effect opacity must lie in [0, 1]");
  switch (e.kind) {
    case MotionEffectKind::InstantRender:
      break;
    case MotionEffectKind::MotionBlur:
      if (!std::isfinite(e.time_begin) || !std::isfinite(e.time_end))
        throw std::invalid_argument("motion blur needs a finite time range for its weights");
      if (e.weights.size() < 2)
        throw std::invalid_argument("motion blur needs at least 2 weight samples");
      for (double w : e.weights)
        if (!std::isfinite(w) || w < 0.0)
          throw std::invalid_argument("motion blur weights must be finite and non-negative");
      break;
    case MotionEffectKind::SpeedLines:
      if (e.seed_vertices.empty()) throw std::invalid_argument("speed lines need seed vertices");
      for (int v : e.seed_vertices)
        if (v < 0 || v >= tao.vertex_count())
          throw std::invalid_argument("speed line seed vertex " + std::to_string(v) +
                                      " is out of range");
      if (!(e.line_width > 0.0) || !(e.line_length > 0.0) || !std::isfinite(e.line_width) ||
          !std::isfinite(e.line_length))
        throw std::invalid_argument("speed line width and length must be positive");
      break;
    case MotionEffectKind::Stroboscopic:
      if (!(e.strobe_spacing > 0.0) || !std::isfinite(e.strobe_spacing))
        throw std::invalid_argument("stroboscopic spacing must be positive");
      if (!std::isfinite(e.strobe_length) || !std::isfinite(e.strobe_fade_time))
        throw std::invalid_argument("stroboscopic length and fade time must be finite");
      if (!(e.angle_falloff >= 0.0 && e.angle_falloff <= 1.0))
        throw std::invalid_argument("stroboscopic angle falloff must lie in [0, 1]");
      break;
  }
}

std::pair<double, double> effect_time_range(const MotionEffect& e) {
  const double inf = std::numeric_limits<double>::infinity();
  if (e.time_shift != 0.0) return {-inf, inf};
  switch (e.kind) {
    case MotionEffectKind::InstantRender:
      return {e.time, e.time};
    case MotionEffectKind::MotionBlur:
      return {e.time_begin, e.time_end};
    case MotionEffectKind::SpeedLines:
      return {std::max(e.time_begin, e.time - e.line_length), e.time_end};
    case MotionEffectKind::Stroboscopic:
      return {e.time_begin, std::min(e.time_end, e.time - e.strobe_length)};
  }
  return {-inf, inf};
}

unsigned effect_trace_fields(const MotionEffect& e) {
  unsigned fields = e.time_shift != 0.0 ? kTraceMotion | kTraceCenter : 0u;
  if (e.kind == MotionEffectKind::SpeedLines) fields |= kTraceReference | kTraceCenter;
  if (e.kind == MotionEffectKind::Stroboscopic) fields |= kTraceMotion;
  return fields;
}

double blur_weight(const MotionEffect& e, double time) {
  if (!(time >= e.time_begin && time <= e.time_end) || e.weights.size() < 2) return 0.0;
  const double x = (time - e.time_begin) / (e.time_end - e.time_begin) * double(e.weights.size() - 1);
  const size_t i = std::min(size_t(x), e.weights.size() - 2);
  const double f = x - double(i);
  return (1 - f) * e.weights[i] + f * e.weights[i + 1];
}

double blur_weight_integral(const MotionEffect& e, double a, double b) {
  a = std::max(a, e.time_begin), b = std::min(b, e.time_end);
  if (!(b > a) || e.weights.size() < 2) return 0.0;
  // Trapezoids between the curve's knots, which are the only places its slope changes.
  const double knot_step = (e.time_end - e.time_begin) / double(e.weights.size() - 1);
  double sum = 0.0, t = a, weight_t = blur_weight(e, a);
  while (t < b) {
    const double next_knot = e.time_begin + (std::floor((t - e.time_begin) / knot_step) + 1.0) * knot_step;
    const double u = std::min(b, next_knot > t ? next_knot : t + knot_step);
    const double weight_u = blur_weight(e, u);
    sum += 0.5 * (weight_t + weight_u) * (u - t);
    t = u, weight_t = weight_u;
  }
  return sum;
}

namespace {

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double length2 = glm::dot(d, d);
  const double x = length2 > 0.0 ? std::clamp(glm::dot(p - a, d) / length2, 0.0, 1.0) : 0.0;
  return glm::length(a + x * d - p);
}

void emit(std::vector<CoverageFragment>& out, const Vec3& color, double coverage, double depth) {
  if (!(coverage > 0.0)) return;
  out.push_back({Vec3f(color), float(std::min(coverage, 1.0)), depth});
}

// Algorithm 6: times move by -|v_motion| * magnitude. Each end point moves by its own motion
// vector, so that neighbouring fragments, which share end points, stay joined.
TraceFragment time_shifted(TraceFragment f, double magnitude) {
  f.left.time -= glm::length(f.left.motion) * magnitude;
  f.right.time -= glm::length(f.right.motion) * magnitude;
  f.center.time -= glm::length(f.center.motion) * magnitude;
  if (f.right.time < f.left.time) std::swap(f.left, f.right);
  return f;
}

// Algorithm 5: a seed vertex whose reference position lies within line_width of a fragment's
// path over the reference surface has passed under this pixel. The trace passes the seed over
// several fragments; each seed emits once per trace component, from the fragment that passes
// it closest, so that the coverage does not depend on the resampling step. Neither the choice
// nor the order of the emitted fragments depends on the order of the fragments (which follows
// the mesh's triangle order): of equally close fragments (two neighbours whose shared end point
// is nearest to the seed) the earlier in time emits, and the lines are emitted by seed, then
// time (equal depths composite in emission order).
void run_speed_lines(const MotionEffect& e, const TimeAggregateObject& tao,
                     const SurfaceShader& shader, FragmentSpan fragments,
                     const Vec3& view_direction, std::vector<CoverageFragment>& out) {
  struct Closest {
    int seed, component;
    double distance;
    size_t fragment;
  };
  // Fragments in an order of their own: by center time, then depth.
  const auto earlier = [](const TraceFragment& a, const TraceFragment& b) {
    if (a.center.time != b.center.time) return a.center.time < b.center.time;
    return a.center.depth < b.center.depth;
  };
  thread_local std::vector<Closest> closest;
  closest.clear();
  for (size_t k = 0; k < fragments.size(); ++k) {
    const TraceFragment& f = fragments.first[k];
    if (!f.visible && !e.include_occluded) continue;
    if (!(f.center.time >= e.time_begin && f.center.time <= e.time_end)) continue;
    if (!(e.time - f.center.time < e.line_length)) continue;
    // The fragment's path over the reference surface, padded by the width: seeds outside
    // this box are too far.
    const Vec3 lo = glm::min(f.left.reference, f.right.reference) - Vec3(e.line_width);
    const Vec3 hi = glm::max(f.left.reference, f.right.reference) + Vec3(e.line_width);
    for (int v : e.seed_vertices) {
      const Vec3& seed = tao.reference_position(v);
      if (glm::any(glm::lessThan(seed, lo)) || glm::any(glm::greaterThan(seed, hi))) continue;
      const double d = distance_to_segment(seed, f.left.reference, f.right.reference);
      if (!(d < e.line_width)) continue;
      auto it = std::find_if(closest.begin(), closest.end(), [&](const Closest& c) {
        return c.seed == v && c.component == f.component;
      });
      if (it == closest.end()) closest.push_back({v, f.component, d, k});
      else if (d < it->distance || (d == it->distance && earlier(f, fragments.first[it->fragment])))
        *it = {v, f.component, d, k};
    }
  }
  std::sort(closest.begin(), closest.end(), [&](const Closest& a, const Closest& b) {
    if (a.seed != b.seed) return a.seed < b.seed;
    const TraceFragment &fa = fragments.first[a.fragment], &fb = fragments.first[b.fragment];
    if (earlier(fa, fb) || earlier(fb, fa)) return earlier(fa, fb);
    return a.distance < b.distance;
  });
  for (const Closest& c : closest) {
    const TraceFragment& f = fragments.first[c.fragment];
    const double x = c.distance / e.line_width;
    const double age = e.time - f.center.time;
    const double age_falloff = std::clamp(1.0 - age / e.line_length, 0.0, 1.0);
    emit(out, shade(shader, f.center, view_direction),
         e.opacity * (1.0 - x * x) * age_falloff, f.center.depth);
  }
}

}  // namespace

void run_motion_effect(const MotionEffect& e, const TimeAggregateObject& tao,
                       const SurfaceShader& shader, FragmentSpan fragments,
                       const Vec3& view_direction, std::vector<CoverageFragment>& out) {
  if (e.kind == MotionEffectKind::SpeedLines) {
    run_speed_lines(e, tao, shader, fragments, view_direction, out);
    return;
  }
  TraceFragment shifted;
  for (const TraceFragment& original : fragments) {
    if (!original.visible && !e.include_occluded) continue;
    if (e.time_shift != 0.0) shifted = time_shifted(original, e.time_shift);
    const TraceFragment& f = e.time_shift != 0.0 ? shifted : original;
    switch (e.kind) {
      case MotionEffectKind::InstantRender: {
        // Algorithm 3; the TAO's last instant belongs to the fragment that ends there.
        const bool inside = (f.left.time <= e.time && e.time < f.right.time) ||
                            (e.time == f.right.time && e.time >= tao.time_end());
        if (!inside) break;
        const TracePoint p = interpolate(f, e.time);
        emit(out, shade(shader, p, view_direction), e.opacity, p.depth);
        break;
      }
      case MotionEffectKind::MotionBlur: {
        // Algorithm 4, with coverage = the integral of w over the clipped fragment (equal to
        // dt * w(center) for a flat curve, and exact for any piecewise-linear one).
        const double a = std::max(f.left.time, e.time_begin), b = std::min(f.right.time, e.time_end);
        if (!(b > a)) break;
        const double coverage = blur_weight_integral(e, a, b);
        if (!(coverage > 0.0)) break;
        const TracePoint p = interpolate(f, 0.5 * (a + b));
        emit(out, shade(shader, p, view_direction), e.opacity * coverage, p.depth);
        break;
      }
      case MotionEffectKind::SpeedLines:
        break;  // below: it compares fragments with each other
      case MotionEffectKind::Stroboscopic: {
        // Algorithm 7: images at the multiples of the spacing inside [left, right).
        if (!(f.left.time < e.time - e.strobe_length)) break;
        for (double k = std::floor(f.left.time / e.strobe_spacing);; k += 1.0) {
          const double instant = k * e.strobe_spacing;
          if (!(instant < f.right.time)) break;
          if (instant < f.left.time || instant < e.time_begin || instant > e.time_end) continue;
          const TracePoint p = interpolate(f, instant);
          const double age = e.time - instant;
          const double fade =
              e.strobe_fade_time > 0.0 ? std::clamp(1.0 - age / e.strobe_fade_time, 0.0, 1.0) : 1.0;
          const double speed = glm::length(p.motion);
          const double cosine = speed > 0.0 ? glm::dot(p.motion / speed, p.normal) : 1.0;
          const double angle = 1.0 - e.angle_falloff * 0.5 * (1.0 - cosine);
          emit(out, shade(shader, p, view_direction), e.opacity * fade * angle, p.depth);
        }
        break;
      }
    }
  }
}

}  // namespace impasto
