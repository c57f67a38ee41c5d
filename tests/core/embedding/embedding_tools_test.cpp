#include "embedding/embedding_tools.h"

#include "../canvas/test_meshes.h"
#include "../test_util.h"
#include "stroke_turning.h"
#include "canvas/proxy_distance.h"
#include "embedding/analytic_fields.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace impasto {
namespace {

constexpr double kPi = 3.14159265358979323846;

Camera front_camera(bool perspective = true) {
  BlenderCameraParams p = test::camera_params_at(Vec3(0, 0, 5), 320, 240, perspective);
  p.ortho_scale = 4.0;
  return Camera::from_blender(p);
}

// n pixels along a gently curved line from a to b.
PaintedStroke painted_line(const Vec2& a, const Vec2& b, int n, double bow_px = 6.0) {
  PaintedStroke s;
  const Vec2 normal = glm::normalize(Vec2(-(b - a).y, (b - a).x));
  for (int i = 0; i < n; ++i) {
    const double f = n > 1 ? double(i) / (n - 1) : 0.0;
    s.pixel.push_back(a + f * (b - a) + bow_px * std::sin(kPi * f) * normal);
    s.pressure.push_back(0.5 + 0.5 * f);
  }
  s.width_px = 8.0;
  return s;
}

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Every point finite, on its painted pixel to 1e-3 px, with the radius of the painted width.
void expect_projects_back(const Camera& camera, const EmbeddingResult& result, double width_px) {
  for (const EmbeddedStroke& s : result.strokes) {
    ASSERT_EQ(s.position.size(), s.reference_screen.size());
    ASSERT_EQ(s.position.size(), s.world_radius.size());
    ASSERT_EQ(s.position.size(), s.pressure.size());
    for (size_t i = 0; i < s.position.size(); ++i) {
      ASSERT_TRUE(finite(s.position[i])) << "point " << i;
      const ScreenPoint p = camera.project(s.position[i]);
      EXPECT_LT(glm::length(p.pixel - s.reference_screen[i]), 1e-3) << "point " << i;
      EXPECT_NEAR(s.world_radius[i] * camera.pixels_per_unit(p.depth), 0.5 * width_px, 1e-9 * width_px);
      EXPECT_GT(p.depth, 0.0);
    }
  }
}

TEST(LevelSetTool, PointsInsideTheSilhouetteLieOnTheLevel) {
  const SphereField sphere(Vec3(0.0), 1.0);
  for (bool perspective : {true, false})
    for (double level : {0.0, 0.25}) {
      const Camera camera = front_camera(perspective);
      LevelSetTool tool;
      tool.level = level;
      const PaintedStroke stroke = painted_line({120, 100}, {205, 135}, 60);
      const EmbeddingResult result = embed_level_set(sphere, camera, stroke, tool);
      SCOPED_TRACE(std::string(perspective ? "perspective" : "orthographic") + " level " + std::to_string(level));
      ASSERT_EQ(result.strokes.size(), 1u);
      expect_projects_back(camera, result, stroke.width_px);
      for (const Vec3& p : result.strokes[0].position)
        EXPECT_LE(std::abs(sphere.value(p) - level), 1e-3 * sphere.radius());
    }
}

// Short dabs with the hand's jitter (a quarter pixel), as the painted head's skin is painted,
// on a mesh proxy: every point inside the silhouette stays on its level. (Solved with the
// angle term, the jitter pulled whole dabs off the level by up to 1e-2 of the proxy's size.)
TEST(LevelSetTool, JitteredDabsInsideTheSilhouetteStayOnTheLevel) {
  const ProxySignedDistance proxy(test::geodesic_sphere(16, 1.0, 0.05).mesh());
  const Camera camera = front_camera();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> jitter(0.0, 0.25);
  for (int dab = 0; dab < 40; ++dab) {
    PaintedStroke stroke;
    const Vec2 start(120.0 + 80.0 * u(rng), 80.0 + 80.0 * u(rng));
    const double angle = 6.283185307179586 * u(rng), length = 15.0 + 25.0 * u(rng);
    const int n = 6 + dab % 5;
    for (int i = 0; i < n; ++i) {
      const double f = double(i) / (n - 1);
      stroke.pixel.push_back(start + f * length * Vec2(std::cos(angle), std::sin(angle)) +
                             Vec2(jitter(rng), jitter(rng)));
    }
    for (double level : {0.0, 0.012}) {
      LevelSetTool tool;
      tool.level = level;
      const EmbeddingResult result = embed_level_set(proxy, camera, stroke, tool);
      expect_projects_back(camera, result, stroke.width_px);
      for (const EmbeddedStroke& s : result.strokes)
        for (const Vec3& p : s.position) EXPECT_LE(std::abs(proxy.value(p) - level), 1e-3) << "dab " << dab;
    }
  }
}

TEST(LevelSetTool, EveryPointProjectsBackFromRandomCameras) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const TorusField torus(Vec3(0.0), 1.2, 0.45);
  for (int trial = 0; trial < 12; ++trial) {
    BlenderCameraParams params = test::camera_params_at(Vec3(0.0), 320, 240, trial % 2 == 0);
    Mat4 rotation = test::random_rotation(rng);
    rotation[3] = Vec4(5.0 * Vec3(rotation[2]), 1.0);  // 5 units out along +z: looks at the origin
    params.world_from_camera = rotation;
    const Camera camera = Camera::from_blender(params);
    const PaintedStroke stroke = painted_line({60 + 60 * u(rng), 60 + 120 * u(rng)},
                                              {200 + 80 * u(rng), 60 + 120 * u(rng)}, 40, 20 * (u(rng) - 0.5));
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_projects_back(camera, embed_level_set(torus, camera, stroke, {}), stroke.width_px);
    expect_projects_back(camera, embed_hair(torus, camera, stroke, {}), stroke.width_px);
    expect_projects_back(camera, embed_feather(torus, camera, stroke, {}), stroke.width_px);
  }
}

TEST(LevelSetTool, StrokeLeavingTheSilhouetteHasNoCorner) {
  const SphereField sphere(Vec3(0.0), 1.0);
  const Camera camera = front_camera();
  // From the sphere's centre out past its silhouette (about 90 px from the centre) by 60 px.
  const PaintedStroke stroke = painted_line({160, 120}, {310, 125}, 80, 0.0);
  const EmbeddingResult result = embed_level_set(sphere, camera, stroke, {});
  ASSERT_EQ(result.strokes.size(), 1u);
  expect_projects_back(camera, result, stroke.width_px);
  const std::vector<Vec3>& p = result.strokes[0].position;
  EXPECT_LT(test::largest_turn(p), 15.0 * kPi / 180.0);
  // Without the angle term the points off the silhouette jump to their closest approach,
  // roughly perpendicular to the surface: the angle term is what removes that corner.
  LevelSetTool level_only;
  level_only.angle_weight = 0.0;
  const EmbeddingResult bare = embed_level_set(sphere, camera, stroke, level_only);
  EXPECT_GT(test::largest_turn(bare.strokes[0].position), test::largest_turn(p));
}

// The same on a faceted proxy (the solve samples the field only where the points move to,
// from a model of f along each ray; a mesh's f curves sharply near its edges): strokes out of
// the silhouette in several directions, some wavy, have no corner, their points inside the
// silhouette stay on the level, and each point is queried at most a few times in the solve.
TEST(LevelSetTool, StrokesLeavingAMeshSilhouetteHaveNoCorner) {
  const ProxySignedDistance proxy(test::geodesic_sphere(24, 1.0, 0.0).mesh());
  const Camera camera = front_camera();
  const Vec2 centre = camera.project(Vec3(0.0)).pixel;
  for (int k = 0; k < 6; ++k) {
    const double angle = 1.1 * k;
    const Vec2 direction(std::cos(angle), std::sin(angle));
    // From 30 px off the centre to 40 px past the outline (about 90 px from the centre).
    const PaintedStroke stroke = painted_line(centre + 30.0 * direction, centre + 130.0 * direction,
                                              100, k % 2 == 0 ? 0.0 : 8.0);
    SCOPED_TRACE("stroke " + std::to_string(k));
    const EmbeddingResult result = embed_level_set(proxy, camera, stroke, {});
    ASSERT_EQ(result.strokes.size(), 1u);
    expect_projects_back(camera, result, stroke.width_px);
    const EmbeddedStroke& s = result.strokes[0];
    EXPECT_LT(test::largest_turn(s.position), 15.0 * kPi / 180.0);
    for (size_t i = 0; i < s.position.size(); ++i) {
      if (glm::length(s.reference_screen[i] - centre) < 80.0) {
        EXPECT_LE(std::abs(proxy.value(s.position[i])), 1e-3) << "point " << i;
      }
    }
    EXPECT_LE(result.stats.solve_queries, 8 * long(s.position.size()));
  }
}

TEST(LevelSetTool, RefinementInsertsPointsOnSteepParts) {
  const SphereField sphere(Vec3(0.0), 1.0);
  const Camera camera = front_camera();
  // Ten points across the whole sphere: the 3D spacing near the silhouette is much larger.
  const PaintedStroke stroke = painted_line({75, 120}, {245, 120}, 10, 0.0);
  const EmbeddingResult result = embed_level_set(sphere, camera, stroke, {});
  ASSERT_EQ(result.strokes.size(), 1u);
  const EmbeddedStroke& s = result.strokes[0];
  EXPECT_GT(s.position.size(), stroke.pixel.size());
  expect_projects_back(camera, result, stroke.width_px);
  // Roughly uniform: no segment longer than twice the shortest (with the 2 px floor and the
  // solve's small displacements allowed for).
  double shortest = INFINITY, longest = 0.0;
  for (size_t i = 0; i + 1 < s.position.size(); ++i) {
    const double l = glm::length(s.position[i + 1] - s.position[i]);
    shortest = std::min(shortest, l), longest = std::max(longest, l);
  }
  const double floor = 2.0 / camera.pixels_per_unit(4.0);
  EXPECT_LE(longest, 2.2 * std::max(shortest, floor));
  // The painted points are kept, in order.
  size_t k = 0;
  for (const Vec2& px : s.reference_screen)
    if (k < stroke.pixel.size() && glm::length(px - stroke.pixel[k]) < 1e-12) ++k;
  EXPECT_EQ(k, stroke.pixel.size());
}

TEST(LevelSetTool, RefinedPointsLieOnThePaintedCurve) {
  const SphereField sphere(Vec3(0.0), 1.0);
  const Camera camera = front_camera();
  const PaintedStroke stroke = painted_line({72, 110}, {248, 130}, 12, 15.0);
  const EmbeddingResult result = embed_level_set(sphere, camera, stroke, {});
  ASSERT_EQ(result.strokes.size(), 1u);
  EXPECT_GT(result.strokes[0].position.size(), stroke.pixel.size());
  // Distance from each output point's 2D position to the painted polyline.
  for (const Vec2& q : result.strokes[0].reference_screen) {
    double nearest = INFINITY;
    for (size_t i = 0; i + 1 < stroke.pixel.size(); ++i) {
      const Vec2 a = stroke.pixel[i], d = stroke.pixel[i + 1] - a;
      const double f = std::clamp(glm::dot(q - a, d) / glm::dot(d, d), 0.0, 1.0);
      nearest = std::min(nearest, glm::length(a + f * d - q));
    }
    EXPECT_LT(nearest, 0.5);
  }
  // The 4-point rule has the classical weights for points evenly spaced in chord length.
  const Vec2 a(0, 0), b(1, 0), c(1.5, std::sqrt(0.75)), d(1.5, 1.0 + std::sqrt(0.75));
  const Vec2 classical = (9.0 * (b + c) - a - d) / 16.0;
  EXPECT_LT(glm::length(four_point_midpoint(a, b, c, d) - classical), 1e-12);
  const Vec2 e(0, 0), f(1, 0), g(2, 0), h(3, 0);
  EXPECT_LT(glm::length(four_point_midpoint(e, f, g, h) - Vec2(1.5, 0)), 1e-12);
}

TEST(LevelSetTool, StrokeCrossingAnInnerSilhouetteIsCut) {
  // A small sphere in front of a large one; the stroke runs from the small one onto the large.
  const SphereField front(Vec3(-0.6, 0.0, 2.0), 0.5), back(Vec3(0.4, 0.0, -2.0), 1.6);
  const SphereUnionField field({front, back});
  const Camera camera = front_camera();
  const Vec2 start = camera.project(front.center()).pixel;
  const Vec2 end = camera.project(back.center() + Vec3(0.8, 0.0, 0.0)).pixel;
  const PaintedStroke stroke = painted_line(start, end, 40, 0.0);
  const EmbeddingResult result = embed_level_set(field, camera, stroke, {});
  ASSERT_EQ(result.strokes.size(), 2u);
  expect_projects_back(camera, result, stroke.width_px);
  for (const Vec3& p : result.strokes[0].position) EXPECT_LE(std::abs(front.value(p)), 1e-3);
  for (const Vec3& p : result.strokes[1].position) EXPECT_LE(std::abs(back.value(p)), 1e-3);
  // The cut is where the stroke crosses the small sphere's outline on screen.
  const Vec2 a = result.strokes[0].reference_screen.back(), b = result.strokes[1].reference_screen.front();
  EXPECT_LT(glm::length(a - b), 0.01);
}

TEST(LevelSetTool, RandomOffsetsAreDeterministicAndBounded) {
  const SphereField sphere(Vec3(0.0), 1.0);
  const Camera camera = front_camera();
  const PaintedStroke stroke = painted_line({120, 100}, {205, 135}, 50);
  for (LevelOffsetMode mode : {LevelOffsetMode::PerStroke, LevelOffsetMode::PerPoint}) {
    LevelSetTool tool;
    tool.level = 0.1;
    tool.offset_mode = mode;
    tool.offset_amplitude = 0.05;
    tool.seed = 42;
    const EmbeddingResult a = embed_level_set(sphere, camera, stroke, tool);
    const EmbeddingResult b = embed_level_set(sphere, camera, stroke, tool);
    tool.seed = 43;
    const EmbeddingResult c = embed_level_set(sphere, camera, stroke, tool);
    ASSERT_EQ(a.strokes[0].position.size(), b.strokes[0].position.size());
    bool differs = false;
    for (size_t i = 0; i < a.strokes[0].position.size(); ++i) {
      EXPECT_EQ(a.strokes[0].position[i], b.strokes[0].position[i]);
      EXPECT_LE(std::abs(sphere.value(a.strokes[0].position[i]) - 0.1), 0.05 + 1e-3);
      if (i < c.strokes[0].position.size())
        differs |= glm::length(a.strokes[0].position[i] - c.strokes[0].position[i]) > 1e-6;
    }
    EXPECT_TRUE(differs);
    // Per stroke: one level for every point; per point: levels that differ along the stroke.
    double lowest = INFINITY, highest = -INFINITY;
    for (const Vec3& p : a.strokes[0].position)
      lowest = std::min(lowest, sphere.value(p)), highest = std::max(highest, sphere.value(p));
    if (mode == LevelOffsetMode::PerStroke) {
      EXPECT_LT(highest - lowest, 2e-3);
      EXPECT_GT(std::abs(lowest - 0.1), 1e-3);  // the offset is not zero
    } else {
      EXPECT_GT(highest - lowest, 0.02);
    }
  }
}

TEST(CrossLevelTools, HairAndFeatherEndOnTheirLevels) {
  const SphereField sphere(Vec3(0.0), 1.0);
  for (bool perspective : {true, false}) {
    const Camera camera = front_camera(perspective);
    CrossLevelTool tool;
    tool.level_start = 0.0;
    tool.level_end = 0.3;
    const PaintedStroke stroke = painted_line({175, 130}, {225, 165}, 30, 4.0);
    for (bool feather : {false, true}) {
      SCOPED_TRACE(std::string(feather ? "feather" : "hair") + (perspective ? " perspective" : " orthographic"));
      const EmbeddingResult result = feather ? embed_feather(sphere, camera, stroke, tool)
                                             : embed_hair(sphere, camera, stroke, tool);
      ASSERT_EQ(result.strokes.size(), 1u);
      expect_projects_back(camera, result, stroke.width_px);
      const std::vector<Vec3>& p = result.strokes[0].position;
      EXPECT_LE(std::abs(sphere.value(p.front()) - 0.0), 1e-3);
      EXPECT_LE(std::abs(sphere.value(p.back()) - 0.3), 1e-3);
      EXPECT_LT(test::largest_turn(p), 30.0 * kPi / 180.0);
    }
    // Without pinning, the soft end constraint (w_level = 1) keeps the ends near the levels.
    tool.pin_reached_ends = false;
    const EmbeddingResult soft = embed_hair(sphere, camera, stroke, tool);
    EXPECT_LE(std::abs(sphere.value(soft.strokes[0].position.front())), 0.05);
  }
}

TEST(CrossLevelTools, HairLeavesTheSurfaceSteeperThanFeather) {
  // Painted sideways across the sphere's right half, seen from the front: the hair's prepended
  // point pulls its first segment towards the normal, the feather's towards the tangent plane.
  const SphereField sphere(Vec3(0.0), 1.0);
  const Camera camera = front_camera();
  CrossLevelTool tool;
  tool.level_end = 0.4;
  const PaintedStroke stroke = painted_line({200, 120}, {260, 120}, 25, 0.0);
  const auto first_angle_to_normal = [&](const EmbeddingResult& r) {
    const std::vector<Vec3>& p = r.strokes[0].position;
    const Vec3 normal = sphere.sample(p[0]).gradient;
    return std::acos(glm::dot(glm::normalize(p[1] - p[0]), normal));
  };
  EXPECT_LT(first_angle_to_normal(embed_hair(sphere, camera, stroke, tool)),
            first_angle_to_normal(embed_feather(sphere, camera, stroke, tool)));
}

TEST(EmbeddingInput, StrokeEntirelyOffTheSilhouetteTakesOneDepth) {
  const SphereField sphere(Vec3(0.0), 1.0);
  const Camera camera = front_camera();
  const PaintedStroke stroke = painted_line({10, 10}, {60, 30}, 20);
  const EmbeddingResult result = embed_level_set(sphere, camera, stroke, {});
  ASSERT_EQ(result.strokes.size(), 1u);
  expect_projects_back(camera, result, stroke.width_px);
  // Near the depth of the sphere's centre: where these rays come closest to it.
  for (double t : result.strokes[0].ray_parameter) EXPECT_NEAR(t, 5.0, 0.6);
  for (const EmbeddingResult& r : {embed_hair(sphere, camera, stroke, {}), embed_feather(sphere, camera, stroke, {})})
    expect_projects_back(camera, r, stroke.width_px);
}

TEST(EmbeddingInput, CameraInsideTheProxyPaintsOnItsInside) {
  const SphereField sphere(Vec3(0.0), 3.0);
  const Camera camera = test::camera_at(Vec3(0.0, 0.0, 1.0), 320, 240);
  const PaintedStroke stroke = painted_line({40, 40}, {280, 200}, 50);
  const EmbeddingResult result = embed_level_set(sphere, camera, stroke, {});
  expect_projects_back(camera, result, stroke.width_px);
  for (const EmbeddedStroke& s : result.strokes)
    for (const Vec3& p : s.position) EXPECT_LE(std::abs(sphere.value(p)), 3e-3);
  expect_projects_back(camera, embed_hair(sphere, camera, stroke, {}), stroke.width_px);
}

TEST(EmbeddingInput, SinglePointAndZeroLengthStrokes) {
  const SphereField sphere(Vec3(0.0), 1.0);
  const Camera camera = front_camera();
  PaintedStroke single;
  single.pixel = {{170.0, 125.0}};
  PaintedStroke zero_length;
  zero_length.pixel.assign(5, Vec2(150.0, 110.0));
  for (const PaintedStroke& stroke : {single, zero_length}) {
    for (const EmbeddingResult& r : {embed_level_set(sphere, camera, stroke, {}),
                                     embed_hair(sphere, camera, stroke, {}),
                                     embed_feather(sphere, camera, stroke, {})}) {
      ASSERT_EQ(r.strokes.size(), 1u);
      ASSERT_EQ(r.strokes[0].position.size(), 1u);
      expect_projects_back(camera, r, stroke.width_px);
      EXPECT_LE(std::abs(sphere.value(r.strokes[0].position[0])), 1e-3);
    }
  }
}

TEST(EmbeddingInput, BadValuesAreRejectedWithAClearError) {
  const SphereField sphere(Vec3(0.0), 1.0);
  const Camera camera = front_camera();
  PaintedStroke nan = painted_line({100, 100}, {200, 120}, 5);
  nan.pixel[2].x = NAN;
  PaintedStroke empty;
  PaintedStroke bad_pressure = painted_line({100, 100}, {200, 120}, 5);
  bad_pressure.pressure[1] = 1.5;
  PaintedStroke bad_width = painted_line({100, 100}, {200, 120}, 5);
  bad_width.width_px = 0.0;
  for (const PaintedStroke& s : {nan, empty, bad_pressure, bad_width}) {
    EXPECT_THROW(embed_level_set(sphere, camera, s, {}), std::invalid_argument);
    EXPECT_THROW(embed_hair(sphere, camera, s, {}), std::invalid_argument);
    EXPECT_THROW(embed_feather(sphere, camera, s, {}), std::invalid_argument);
  }
  try {
    embed_level_set(sphere, camera, nan, {});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("point 2"), std::string::npos) << e.what();
  }
  LevelSetTool bad_level;
  bad_level.level = INFINITY;
  EXPECT_THROW(embed_level_set(sphere, camera, painted_line({100, 100}, {200, 120}, 5), bad_level),
               std::invalid_argument);
  LevelSetTool bad_stop;
  bad_stop.off_silhouette_relative_decrease = -1e-5;
  EXPECT_THROW(embed_level_set(sphere, camera, painted_line({100, 100}, {200, 120}, 5), bad_stop),
               std::invalid_argument);
}

}  // namespace
}  // namespace impasto
