// scripts/bench stamping_properties: the figures behind §2.1's claims, measured on the core
// (the tests assert the same properties; this prints the numbers for reports).
//   orbitN_*      a straight stroke seen by a camera orbiting 60 degrees in N steps: how many
//                 times the splat count changes, and the largest change of any pixel between
//                 two consecutive frames (end-point coherence: it halves as N doubles)
//   tilt_*        a stroke tilted in depth: largest relative error of a splat's radius
//                 against world_radius x pixels_per_unit(depth)
//   similarity_*  largest error of the canvas-texture fit on exactly similar point sets
#include "base/hash_rng.h"
#include "render/frame_renderer.h"
#include "stroke/canvas_texture.h"
#include "stroke/stamping.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>

using namespace impasto;

namespace {

Camera camera_at(double distance, int width, int height) {
  BlenderCameraParams p;
  p.world_from_camera[3] = Vec4(0.0, 0.0, distance, 1.0);
  p.resolution_x = width;
  p.resolution_y = height;
  return Camera::from_blender(p);
}

Strokes one_stroke(const std::vector<Vec3>& points, float world_radius) {
  Strokes s;
  s.stroke_start = {0, int32_t(points.size())};
  for (const Vec3& p : points) {
    s.position.push_back(Vec3f(p));
    s.world_radius.push_back(world_radius);
    s.pressure.push_back(1.0f);
    s.reference_screen.push_back(Vec2f(0.0f));
  }
  s.color = {Vec3f(0.9f, 0.3f, 0.1f)};
  s.width_px = {12.0f};
  s.spacing = {0.3f};
  s.flow = {0.6f};
  s.stroke_number = {1};
  s.seed = {7};
  s.brush = {0};
  s.pressure_width = s.pressure_flow = {0.0f};
  s.jitter_rotation = s.jitter_flow = s.jitter_width = {0.0f};
  s.opacity = {1.0f};
  return s;
}

}  // namespace

int main() {
  // End-point coherence. Under a pure dolly a stroke's projected length and width scale
  // together, so its splat count stays put; an orbit foreshortens the stroke (its length
  // shrinks, its width does not), which makes splats appear and vanish at its end. The
  // largest pixel change per step must shrink with the step (continuity), not stay at the
  // alpha of a popping splat.
  const Strokes straight = one_stroke({Vec3(-0.5, 0.0, 0.0), Vec3(0.5, 0.0, 0.0)}, 0.02f);
  for (const int steps : {200, 400, 800}) {
    size_t previous_splats = 0;
    int count_changes = 0;
    double max_change = 0.0;
    ImageRGBA previous;
    for (int i = 0; i <= steps; ++i) {
      // Orbit about the y axis from 0 to 60 degrees at distance 4.
      const double angle = (M_PI / 3.0) * i / steps;
      BlenderCameraParams p;
      p.world_from_camera = Mat4(glm::rotate(glm::dmat4(1.0), angle, Vec3(0.0, 1.0, 0.0)));
      p.world_from_camera[3] = Vec4(4.0 * std::sin(angle), 0.0, 4.0 * std::cos(angle), 1.0);
      p.resolution_x = 320;
      p.resolution_y = 240;
      FrameRenderer renderer(Camera::from_blender(p), straight, {Brush::soft_round()}, std::nullopt,
                             RenderSettings{});
      renderer.render();
      const ImageRGBA& image = renderer.combined();
      if (i > 0) {
        if (renderer.splat_count() != previous_splats) ++count_changes;
        for (size_t k = 0; k < image.pixel_count(); ++k)
          for (int c = 0; c < 4; ++c)
            max_change = std::max(max_change, double(std::abs(image.data()[k][c] - previous.data()[k][c])));
      }
      previous_splats = renderer.splat_count();
      previous = image;
    }
    std::printf("orbit%d_splat_count_changes: %d\n", steps, count_changes);
    std::printf("orbit%d_max_pixel_change_per_step: %.5f\n", steps, max_change);
  }

  // Width follows depth.
  const Camera camera = camera_at(4.0, 640, 480);
  const Strokes tilted = one_stroke({Vec3(-1.0, 0.0, -2.0), Vec3(1.0, 0.0, 1.5)}, 0.03f);
  const StampedStrokes stamped = stamp_strokes(tilted, camera, StampingSettings{});
  double max_relative = 0.0;
  float smallest = 1e30f, largest = 0.0f;
  for (const Splat& s : stamped.splats) {
    const double expected = 0.03 * camera.pixels_per_unit(s.depth);
    max_relative = std::max(max_relative, std::abs(s.radius - expected) / expected);
    smallest = std::min(smallest, s.radius);
    largest = std::max(largest, s.radius);
  }
  std::printf("tilt_splats: %zu\n", stamped.splats.size());
  std::printf("tilt_radius_px_range: %.3f..%.3f\n", smallest, largest);
  std::printf("tilt_max_relative_radius_error: %.2e\n", max_relative);

  // Canvas texture similarity recovery.
  const HashRng rng(3, 3);
  double max_error = 0.0;
  uint64_t n = 0;
  // One draw per statement: the arguments of a call are evaluated in no fixed order.
  const auto uniform = [&] { return rng.uniform(n++); };
  const auto symmetric = [&] { return rng.symmetric(n++); };
  for (int trial = 0; trial < 1000; ++trial) {
    const double scale = 0.2 + 3.0 * uniform();
    const std::complex<double> z = std::polar(scale, 6.283 * uniform());
    const double shift_x = 100.0 * symmetric();
    const Vec2 shift(shift_x, 100.0 * symmetric());
    std::vector<Vec2> current(8), reference(8);
    for (int i = 0; i < 8; ++i) {
      const double x = 500.0 * uniform();
      current[i] = Vec2(x, 500.0 * uniform());
      const std::complex<double> q = z * std::complex<double>(current[i].x, current[i].y);
      reference[i] = Vec2(q.real(), q.imag()) + shift;
    }
    const Similarity2D fit = fit_similarity(current.data(), reference.data(), 8);
    for (int i = 0; i < 8; ++i)
      max_error = std::max(max_error, glm::length(fit.apply(current[i]) - reference[i]));
  }
  std::printf("similarity_trials: 1000\n");
  std::printf("similarity_max_error_px: %.2e\n", max_error);
  return 0;
}
