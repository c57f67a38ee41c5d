#include "base/camera.h"

#include "../test_util.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace impasto {
namespace {

BlenderCameraParams default_params() {
  BlenderCameraParams p;
  p.world_from_camera[3] = Vec4(0.0, 0.0, 10.0, 1.0);
  p.resolution_x = 640;
  p.resolution_y = 480;
  return p;
}

// A camera at a random place and orientation, looking at the origin's neighbourhood.
BlenderCameraParams random_params(std::mt19937& rng, bool perspective) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BlenderCameraParams p;
  p.world_from_camera = test::random_rotation(rng);
  p.world_from_camera[3] = Vec4(3.0 * u(rng), 3.0 * u(rng), 3.0 * u(rng), 1.0);
  p.perspective = perspective;
  p.lens_mm = 35.0 + 20.0 * u(rng);
  p.ortho_scale = 5.0 + 2.0 * u(rng);
  p.shift_x = 0.2 * u(rng);
  p.shift_y = 0.2 * u(rng);
  p.clip_start = 0.05;
  p.clip_end = 500.0;
  p.resolution_x = 320 + int(100 * u(rng));
  p.resolution_y = 240 + int(100 * u(rng));
  p.pixel_aspect_x = 1.0 + 0.3 * std::abs(u(rng));
  return p;
}

// A world point at `depth` in front of the camera, at plane offsets (a, b) times the depth.
Vec3 point_in_view(const BlenderCameraParams& p, double a, double b, double depth) {
  const Vec3 camera_point(a * depth, b * depth, -depth);
  return Vec3(p.world_from_camera * Vec4(camera_point, 1.0));
}

TEST(Camera, CentreOfViewProjectsToFrameCentre) {
  const Camera camera = Camera::from_blender(default_params());
  const ScreenPoint s = camera.project(Vec3(0.0));
  EXPECT_NEAR(s.pixel.x, 320.0, 1e-9);
  EXPECT_NEAR(s.pixel.y, 240.0, 1e-9);
  EXPECT_NEAR(s.depth, 10.0, 1e-12);
}

TEST(Camera, ProjectUnprojectRoundTrip) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.6, 0.6), d(0.2, 50.0);
  for (const bool perspective : {true, false}) {
    for (int c = 0; c < 10; ++c) {
      const BlenderCameraParams p = random_params(rng, perspective);
      const Camera camera = Camera::from_blender(p);
      for (int i = 0; i < 50; ++i) {
        const Vec3 world = point_in_view(p, u(rng), u(rng), d(rng));
        const ScreenPoint s = camera.project(world);
        const Vec3 back = camera.unproject(s.pixel, s.depth);
        EXPECT_LT(glm::length(back - world), 1e-9 * (1.0 + glm::length(world)))
            << "perspective=" << perspective;
        // And the other way round: pixel and depth survive unproject -> project.
        const Vec2 pixel(p.resolution_x * (u(rng) + 0.5), p.resolution_y * (u(rng) + 0.5));
        const double depth = d(rng);
        const ScreenPoint again = camera.project(camera.unproject(pixel, depth));
        EXPECT_NEAR(again.pixel.x, pixel.x, 1e-8);
        EXPECT_NEAR(again.pixel.y, pixel.y, 1e-8);
        EXPECT_NEAR(again.depth, depth, 1e-9 * depth);
      }
    }
  }
}

// Blender's view plane (BKE_camera_params_compute_viewplane), written out again here from the
// Blender source, to build the OpenGL matrix a viewport would have for the same frame.
struct ViewPlane {
  double xmin, xmax, ymin, ymax;
};
ViewPlane blender_view_plane(const BlenderCameraParams& p) {
  const double winx = p.resolution_x, winy = p.resolution_y;
  const double ycor = p.pixel_aspect_y / p.pixel_aspect_x;
  double pixsize = p.perspective ? (p.sensor_fit == SensorFit::Vertical ? p.sensor_height_mm
                                                                         : p.sensor_width_mm) *
                                       p.clip_start / p.lens_mm
                                 : p.ortho_scale;
  SensorFit fit = p.sensor_fit;
  if (fit == SensorFit::Auto)
    fit = p.pixel_aspect_x * winx >= p.pixel_aspect_y * winy ? SensorFit::Horizontal
                                                             : SensorFit::Vertical;
  const double viewfac = fit == SensorFit::Horizontal ? winx : ycor * winy;
  pixsize /= viewfac;
  const double dx = p.shift_x * viewfac, dy = p.shift_y * viewfac;
  return {(-0.5 * winx + dx) * pixsize, (0.5 * winx + dx) * pixsize,
          (-0.5 * ycor * winy + dy) * pixsize, (0.5 * ycor * winy + dy) * pixsize};
}

TEST(Camera, FromMatricesMatchesFromBlender) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.6, 0.6), d(0.5, 40.0);
  for (const bool perspective : {true, false}) {
    for (const SensorFit fit : {SensorFit::Auto, SensorFit::Horizontal, SensorFit::Vertical}) {
      BlenderCameraParams p = random_params(rng, perspective);
      p.sensor_fit = fit;
      const ViewPlane v = blender_view_plane(p);
      const Mat4 projection =
          perspective ? glm::frustum(v.xmin, v.xmax, v.ymin, v.ymax, p.clip_start, p.clip_end)
                      : glm::ortho(v.xmin, v.xmax, v.ymin, v.ymax, p.clip_start, p.clip_end);
      const Camera render = Camera::from_blender(p);
      const Camera viewport = Camera::from_matrices(glm::inverse(p.world_from_camera), projection,
                                                    p.resolution_x, p.resolution_y);
      EXPECT_EQ(viewport.perspective(), perspective);
      EXPECT_NEAR(viewport.clip_start(), p.clip_start, 1e-9);
      EXPECT_NEAR(viewport.clip_end(), p.clip_end, 1e-6 * p.clip_end);
      for (int i = 0; i < 30; ++i) {
        const Vec3 world = point_in_view(p, u(rng), u(rng), d(rng));
        const ScreenPoint a = render.project(world), b = viewport.project(world);
        EXPECT_NEAR(a.pixel.x, b.pixel.x, 1e-9) << "perspective=" << perspective;
        EXPECT_NEAR(a.pixel.y, b.pixel.y, 1e-9) << "perspective=" << perspective;
        EXPECT_NEAR(a.depth, b.depth, 1e-9);
        EXPECT_NEAR(render.pixels_per_unit(a.depth), viewport.pixels_per_unit(b.depth),
                    1e-9 * render.pixels_per_unit(a.depth));
      }
    }
  }
}

TEST(Camera, FieldOfViewEdgesLandOnFrameEdges) {
  // 50 mm lens on a 36 mm sensor: tan(half angle) = 18 / 50 across the fitted dimension.
  BlenderCameraParams p = default_params();
  const double depth = 10.0, edge = depth * 18.0 / 50.0;
  const Camera landscape = Camera::from_blender(p);
  EXPECT_NEAR(landscape.project(Vec3(edge, 0.0, 0.0)).pixel.x, 640.0, 1e-9);
  EXPECT_NEAR(landscape.project(Vec3(-edge, 0.0, 0.0)).pixel.x, 0.0, 1e-9);
  EXPECT_NEAR(landscape.project(Vec3(0.0, edge, 0.0)).pixel.y, 240.0 + 320.0, 1e-9);
  // Orthographic: ortho_scale spans the fitted dimension.
  p.perspective = false;
  p.ortho_scale = 8.0;
  const Camera ortho = Camera::from_blender(p);
  EXPECT_NEAR(ortho.project(Vec3(4.0, 0.0, 0.0)).pixel.x, 640.0, 1e-9);
  EXPECT_NEAR(ortho.project(Vec3(0.0, -3.0, 0.0)).pixel.y, 0.0, 1e-9);
  EXPECT_NEAR(ortho.pixels_per_unit(1.0), 80.0, 1e-12);
  EXPECT_NEAR(ortho.pixels_per_unit(50.0), 80.0, 1e-12);
}

TEST(Camera, SensorFitAutoUsesVerticalFitForPortrait) {
  BlenderCameraParams p = default_params();
  p.resolution_x = 480;
  p.resolution_y = 640;
  const double edge = 10.0 * 18.0 / 50.0;  // the sensor width now spans the frame's height
  const Camera portrait = Camera::from_blender(p);
  EXPECT_NEAR(portrait.project(Vec3(0.0, edge, 0.0)).pixel.y, 640.0, 1e-9);
  EXPECT_NEAR(portrait.project(Vec3(0.0, -edge, 0.0)).pixel.y, 0.0, 1e-9);
  EXPECT_NEAR(portrait.project(Vec3(edge, 0.0, 0.0)).pixel.x, 240.0 + 320.0, 1e-9);
  // HORIZONTAL forces the width to span the sensor even in portrait.
  p.sensor_fit = SensorFit::Horizontal;
  const Camera horizontal = Camera::from_blender(p);
  EXPECT_NEAR(horizontal.project(Vec3(edge, 0.0, 0.0)).pixel.x, 480.0, 1e-9);
  // VERTICAL uses the sensor height across the frame's height.
  p.sensor_fit = SensorFit::Vertical;
  p.sensor_height_mm = 24.0;
  const Camera vertical = Camera::from_blender(p);
  EXPECT_NEAR(vertical.project(Vec3(0.0, 10.0 * 12.0 / 50.0, 0.0)).pixel.y, 640.0, 1e-9);
  // AUTO on a landscape frame is the horizontal fit.
  BlenderCameraParams q = default_params();
  const Camera auto_landscape = Camera::from_blender(q);
  q.sensor_fit = SensorFit::Horizontal;
  const Camera forced = Camera::from_blender(q);
  const Vec3 w(1.3, -0.7, 2.0);
  EXPECT_NEAR(auto_landscape.project(w).pixel.x, forced.project(w).pixel.x, 1e-12);
  EXPECT_NEAR(auto_landscape.project(w).pixel.y, forced.project(w).pixel.y, 1e-12);
}

TEST(Camera, ShiftMovesImageByFittedDimension) {
  for (const bool perspective : {true, false}) {
    for (const bool portrait : {false, true}) {
      BlenderCameraParams p = default_params();
      p.perspective = perspective;
      if (portrait) std::swap(p.resolution_x, p.resolution_y);
      const double fitted = std::max(p.resolution_x, p.resolution_y);  // AUTO fit
      const Camera plain = Camera::from_blender(p);
      p.shift_x = 0.25;
      p.shift_y = -0.1;
      const Camera shifted = Camera::from_blender(p);
      for (const Vec3& w : {Vec3(0.0), Vec3(1.0, 2.0, -3.0), Vec3(-2.0, 0.5, 4.0)}) {
        const Vec2 a = plain.project(w).pixel, b = shifted.project(w).pixel;
        // Shifting the lens right moves the image left by shift x the fitted dimension.
        EXPECT_NEAR(b.x - a.x, -0.25 * fitted, 1e-9) << perspective << portrait;
        EXPECT_NEAR(b.y - a.y, 0.1 * fitted, 1e-9) << perspective << portrait;
      }
    }
  }
}

TEST(Camera, PixelAspectStretchesPixels) {
  for (const bool perspective : {true, false}) {
    BlenderCameraParams p = default_params();
    p.perspective = perspective;
    p.pixel_aspect_x = 2.0;  // each pixel twice as wide as tall
    const Camera camera = Camera::from_blender(p);
    const Vec2 centre = camera.project(Vec3(0.0)).pixel;
    const Vec2 right = camera.project(Vec3(0.1, 0.0, 0.0)).pixel;
    const Vec2 up = camera.project(Vec3(0.0, 0.1, 0.0)).pixel;
    EXPECT_NEAR(centre.x, 320.0, 1e-9);
    EXPECT_NEAR(centre.y, 240.0, 1e-9);
    EXPECT_NEAR(up.y - centre.y, 2.0 * (right.x - centre.x), 1e-9);
    EXPECT_NEAR(up.x - centre.x, 0.0, 1e-12);
    // 2 x 640 > 480: still a horizontal fit, the width still spans the sensor.
    if (perspective) {
      EXPECT_NEAR(camera.project(Vec3(3.6, 0.0, 0.0)).pixel.x, 640.0, 1e-9);
    }
  }
  // A tall pixel aspect makes AUTO switch to the vertical fit: 640 x 1 < 480 x 2.
  BlenderCameraParams p = default_params();
  p.pixel_aspect_y = 2.0;
  const Camera tall = Camera::from_blender(p);
  // The sensor width spans ycor x height = 960 "square" units, i.e. the 480 rows.
  EXPECT_NEAR(tall.project(Vec3(0.0, 3.6, 0.0)).pixel.y, 480.0, 1e-9);
}

TEST(Camera, PixelsPerUnitIsScreenSizeOfWorldLength) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5), d(0.3, 60.0);
  for (const bool perspective : {true, false}) {
    for (int c = 0; c < 5; ++c) {
      BlenderCameraParams p = random_params(rng, perspective);
      p.pixel_aspect_x = 1.0;  // square pixels: the same scale along both axes
      const Camera camera = Camera::from_blender(p);
      const Vec3 x_axis(p.world_from_camera[0]), y_axis(p.world_from_camera[1]);
      for (int i = 0; i < 20; ++i) {
        const double depth = d(rng), small = 1e-4 * depth;
        const Vec3 w = point_in_view(p, u(rng), u(rng), depth);
        const ScreenPoint s = camera.project(w);
        const double ppu = camera.pixels_per_unit(s.depth);
        const double along_x = glm::length(camera.project(w + small * x_axis).pixel - s.pixel);
        const double along_y = glm::length(camera.project(w + small * y_axis).pixel - s.pixel);
        EXPECT_NEAR(along_x / small, ppu, 1e-6 * ppu);
        EXPECT_NEAR(along_y / small, ppu, 1e-6 * ppu);
      }
    }
  }
}

TEST(Camera, WorldToCameraViewNormalisesToFrame) {
  const Camera camera = Camera::from_blender(default_params());
  const Vec3 centre = camera.world_to_camera_view(Vec3(0.0));
  EXPECT_NEAR(centre.x, 0.5, 1e-12);
  EXPECT_NEAR(centre.y, 0.5, 1e-12);
  EXPECT_NEAR(centre.z, 10.0, 1e-12);
  const Vec3 corner = camera.world_to_camera_view(Vec3(3.6, 2.7, 0.0));
  EXPECT_NEAR(corner.x, 1.0, 1e-9);
  EXPECT_NEAR(corner.y, 1.0, 1e-9);
  // Behind the camera the depth is negative.
  EXPECT_LT(camera.world_to_camera_view(Vec3(0.0, 0.0, 20.0)).z, 0.0);
}

TEST(Camera, ViewDirectionPointsFromEyeOrAlongAxis) {
  std::mt19937 rng(5);
  const BlenderCameraParams p = random_params(rng, true);
  const Camera camera = Camera::from_blender(p);
  const Vec3 eye(p.world_from_camera[3]);
  const Vec3 w = point_in_view(p, 0.2, -0.1, 4.0);
  const Vec3 dir = camera.view_direction(w);
  EXPECT_NEAR(glm::length(dir), 1.0, 1e-12);
  EXPECT_LT(glm::length(dir - glm::normalize(w - eye)), 1e-12);
  BlenderCameraParams q = p;
  q.perspective = false;
  const Camera ortho = Camera::from_blender(q);
  EXPECT_LT(glm::length(ortho.view_direction(w) + Vec3(q.world_from_camera[2])), 1e-12);
}

TEST(Camera, EveryViewRayComesFromTheCentreOfProjection) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const bool perspective : {true, false})
    for (int c = 0; c < 5; ++c) {
      const BlenderCameraParams p = random_params(rng, perspective);
      const Camera camera = Camera::from_blender(p);
      const Vec4 centre = camera.center_of_projection();
      EXPECT_EQ(centre.w, perspective ? 1.0 : 0.0);
      for (int i = 0; i < 20; ++i) {
        const Vec2 pixel(p.resolution_x * u(rng), p.resolution_y * u(rng));
        const Vec3 near = camera.unproject(pixel, 0.5);
        const Vec3 along = camera.unproject(pixel, 3.0) - near;
        // From the eye through the ray's points; orthographic: along the axis, away from the
        // point at infinity behind the camera.
        const Vec3 from = perspective ? near - Vec3(centre) : -Vec3(centre);
        EXPECT_LT(glm::length(glm::cross(from, along)), 1e-9 * glm::length(from) * glm::length(along));
        EXPECT_GT(glm::dot(from, along), 0.0);
      }
    }
}

TEST(Camera, InvalidParametersThrow) {
  const auto throws = [](auto edit) {
    BlenderCameraParams p = default_params();
    edit(p);
    EXPECT_THROW(Camera::from_blender(p), std::invalid_argument);
  };
  throws([](BlenderCameraParams& p) { p.resolution_x = 0; });
  throws([](BlenderCameraParams& p) { p.resolution_y = -4; });
  throws([](BlenderCameraParams& p) { p.lens_mm = 0.0; });
  throws([](BlenderCameraParams& p) { p.lens_mm = std::nan(""); });
  throws([](BlenderCameraParams& p) { p.sensor_width_mm = -1.0; });
  throws([](BlenderCameraParams& p) { p.sensor_height_mm = 0.0; });
  throws([](BlenderCameraParams& p) { p.clip_start = 5.0, p.clip_end = 5.0; });
  throws([](BlenderCameraParams& p) { p.clip_start = 0.0; });
  throws([](BlenderCameraParams& p) { p.pixel_aspect_x = 0.0; });
  throws([](BlenderCameraParams& p) { p.pixel_aspect_y = -1.0; });
  throws([](BlenderCameraParams& p) { p.perspective = false, p.ortho_scale = 0.0; });
  EXPECT_THROW(Camera::from_matrices(Mat4(1.0), Mat4(1.0), 0, 10), std::invalid_argument);
  EXPECT_THROW(Camera::from_matrices(Mat4(1.0), Mat4(1.0), 10, -1), std::invalid_argument);
  try {
    parse_sensor_fit("DIAGONAL");
    FAIL() << "parse_sensor_fit accepted DIAGONAL";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("DIAGONAL"), std::string::npos) << e.what();
  }
  EXPECT_EQ(parse_sensor_fit("AUTO"), SensorFit::Auto);
  EXPECT_EQ(parse_sensor_fit("HORIZONTAL"), SensorFit::Horizontal);
  EXPECT_EQ(parse_sensor_fit("VERTICAL"), SensorFit::Vertical);
}

}  // namespace
}  // namespace impasto
