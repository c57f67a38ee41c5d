#pragma once
// Motion effect programs (thesis §5.3.5, §5.4.1, Algorithms 3–7) over the trace fragments of
// one object along one pixel ray, and the coverage fragments they emit for compositing.
#include "base/vec.h"
#include "motion/motion_shading.h"
#include "motion/time_aggregate_object.h"
#include "motion/traces.h"

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace impasto {

// A fragment emitted by an effect program: lit colour, coverage in [0, 1] and depth.
struct CoverageFragment {
  Vec3f color{0.0f};
  float coverage = 0.0f;
  double depth = 0.0;
};

enum class MotionEffectKind { InstantRender, MotionBlur, SpeedLines, Stroboscopic };

// Parses "INSTANT_RENDER", "MOTION_BLUR", "SPEED_LINES" or "STROBOSCOPIC"; throws
// std::invalid_argument naming the value otherwise.
MotionEffectKind parse_motion_effect_kind(const std::string& name);

// One effect of an object's stack. Every effect reads only the fragments whose time lies in
// its own range [time_begin, time_end] (§5.2.1: no scene-wide shutter), and by default only
// the visible ones (include_occluded lets it see hidden surfaces too).
struct MotionEffect {
  MotionEffectKind kind = MotionEffectKind::InstantRender;
  double time_begin = -std::numeric_limits<double>::infinity();
  double time_end = std::numeric_limits<double>::infinity();
  bool include_occluded = false;
  float opacity = 1.0f;  // multiplies every emitted coverage
  // Instant render: the instant shown. Speed lines and stroboscopic images: the "current
  // time" of the frame.
  double time = 0.0;
  // Algorithm 6 (time shift), applied to the fragments before the program runs: every time of
  // a fragment moves by -|motion| * time_shift (each end point by its own motion vector), so a
  // negative magnitude shows fast parts where they were earlier: they lag behind (Fig. 5.9 b).
  // Units: time per speed. Speed lines ignore it.
  double time_shift = 0.0;
  // Motion blur: w(t) sampled at `weights.size()` (>= 2) evenly spaced times over the finite
  // range [time_begin, time_end], linear in between, 0 outside. Not normalised: a flat curve of
  // height 1 / (time_end - time_begin) is a box-filter shutter. Algorithm 4 with coverage =
  // the integral of w over the fragment clipped to the range (delta_t * w(center) of the text
  // for a flat curve, exact for any piecewise-linear one), colour SHADE at the clipped center.
  std::vector<double> weights;
  // Speed lines (Algorithm 5): seed vertices, the distance below which a seed's trail covers
  // the pixel (reference-configuration units) and the trail's duration (time units). A
  // fragment whose center time t satisfies time - t < line_length and whose path over the
  // reference surface passes within line_width of a seed emits colour SHADE(center) with
  // coverage (1 - (distance / line_width)^2) * clamp(1 - (time - t) / line_length, 0, 1),
  // once per seed and trace component (the closest fragment). As in the text, future times
  // also qualify: time_end = time keeps the lines behind the object.
  std::vector<int> seed_vertices;
  double line_width = 0.05;
  double line_length = 1.0;
  // Stroboscopic images (Algorithm 7): an image at every multiple of `strobe_spacing` earlier
  // than time - strobe_length, fading linearly to 0 over strobe_fade_time of age (<= 0: no
  // fade), and towards trailing surfaces by angle_falloff in [0, 1] (1: a surface whose normal
  // points against the motion vanishes).
  double strobe_spacing = 0.1;
  double strobe_length = 0.0;
  double strobe_fade_time = 0.0;
  double angle_falloff = 0.0;
};

// Throws std::invalid_argument naming the problem: an empty or non-finite time range where one
// is needed, fewer than 2 or non-finite weights, a seed vertex out of range, non-positive line
// width, length or strobe spacing, opacity or angle falloff outside [0, 1].
void validate_motion_effect(const MotionEffect& effect, const TimeAggregateObject& tao);

// Runs `effect` on `fragments` (one object, one ray) and appends what it emits to `out`.
// Instant render (Algorithm 3): the fragment with left.time <= time < right.time (or ending at
// the TAO's last time) emits SHADE(INTERPOLATE(time)) with coverage 1 (times opacity).
// view_direction: the ray direction (eye to scene), for shading.
void run_motion_effect(const MotionEffect& effect, const TimeAggregateObject& tao,
                       const SurfaceShader& shader, FragmentSpan fragments,
                       const Vec3& view_direction, std::vector<CoverageFragment>& out);

// The times [first, second] whose fragments `effect` may read: the instant of an instant render,
// the range of a blur, the trail of speed lines, the past of stroboscopic images; everything
// (-inf, inf) when it shifts time (Algorithm 6 can move any fragment onto the instant).
std::pair<double, double> effect_time_range(const MotionEffect& effect);

// The optional trace point properties (TraceField bits) run_motion_effect reads for `effect`,
// beyond times, depths, positions, normals and uvs: time shift reads the motion at the end
// points and the center, speed lines the reference positions and the center, stroboscopic
// images the motion.
unsigned effect_trace_fields(const MotionEffect& effect);

// The weight curve of a motion blur effect at `time` (0 outside its range).
double blur_weight(const MotionEffect& effect, double time);
// Integral of the weight curve over [a, b] (exact for the piecewise-linear curve).
double blur_weight_integral(const MotionEffect& effect, double a, double b);

}  // namespace impasto
