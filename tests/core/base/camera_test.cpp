#include "base/camera.h"

#include <gtest/gtest.h>

namespace impasto {
namespace {

BlenderCameraParams default_params() {
  BlenderCameraParams p;
  p.world_from_camera[3] = Vec4(0.0, 0.0, 10.0, 1.0);
  p.resolution_x = 640;
  p.resolution_y = 480;
  return p;
}

TEST(Camera, CentreOfViewProjectsToFrameCentre) {
  const Camera camera = Camera::from_blender(default_params());
  const ScreenPoint s = camera.project(Vec3(0.0));
  EXPECT_NEAR(s.pixel.x, 320.0, 1e-9);
  EXPECT_NEAR(s.pixel.y, 240.0, 1e-9);
  EXPECT_NEAR(s.depth, 10.0, 1e-12);
}

}  // namespace
}  // namespace impasto
