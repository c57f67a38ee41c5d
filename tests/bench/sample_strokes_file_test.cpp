// The sample strokes file (sample_strokes_file.h): what is written reads back bit-exact, and
// a file cut short anywhere, padded, or holding inconsistent arrays is refused with an error
// that names the file.
#include "sample_strokes_file.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace impasto::bench {
namespace {

// Two strokes whose every field differs from the defaults and between strokes; a square and
// a non-square brush; a canvas texture; settings and two views away from the defaults.
SamplePainting small_painting() {
  SamplePainting p;
  Strokes& s = p.strokes;
  s.position = {Vec3f(0.1f, -0.2f, 0.3f), Vec3f(0.4f, 0.5f, -0.6f), Vec3f(1e-7f, 2.5f, -3.25f)};
  s.world_radius = {0.01f, 0.02f, 0.03f};
  s.pressure = {0.25f, 0.5f, 1.0f};
  s.reference_screen = {Vec2f(1.5f, 2.5f), Vec2f(-3.0f, 4.0f), Vec2f(959.5f, 719.5f)};
  s.stroke_start = {0, 2, 3};
  s.color = {Vec3f(0.9f, 0.1f, 0.2f), Vec3f(0.3f, 0.4f, 0.5f)};
  s.width_px = {8.0f, 12.5f};
  s.spacing = {0.12f, 0.25f};
  s.flow = {0.6f, 0.85f};
  s.stroke_number = {7, -3};
  s.seed = {4000000000u, 17u};
  s.brush = {1, 0};
  s.pressure_width = {0.6f, 0.0f};
  s.pressure_flow = {0.3f, 1.0f};
  s.jitter_rotation = {0.4f, 0.0f};
  s.jitter_flow = {0.2f, 0.1f};
  s.jitter_width = {0.15f, 0.05f};
  s.opacity = {1.0f, 0.5f};
  p.brush_alphas.push_back(Brush::soft_round(8).level(0));
  ImageFloat wide(5, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) wide.at(x, y) = float(x + 5 * y) / 15.0f;
  p.brush_alphas.push_back(wide);
  ImageFloat canvas(4, 2);
  for (int i = 0; i < 8; ++i) canvas.data()[i] = float(i) / 8.0f;
  p.canvas_alpha = canvas;
  p.canvas_tile_px = 96.0;
  p.settings.method = CompositeMethod::MixedOrder;
  p.settings.depth_offset_per_stroke = 2e-5;
  p.settings.paint_order_window = 0.03;
  p.settings.paint_order_window_growth = 0.01;
  p.settings.smoothing = 0.7;
  p.settings.fragment_memory_budget = size_t(3) << 28;
  p.settings.tile_size = 48;
  p.settings.background = Vec4f(0.3f, 0.26f, 0.19f, 1.0f);
  SampleView front{"front", {}};
  front.params.world_from_camera[3] = Vec4(0.0, -7.0, 0.3, 1.0);
  front.params.world_from_camera[1][2] = 0.25;  // an entry off the diagonal: row/column order
  front.params.lens_mm = 65.0;
  front.params.resolution_x = 960;
  front.params.resolution_y = 720;
  SampleView side{"three_quarter", {}};
  side.params.perspective = false;
  side.params.ortho_scale = 3.5;
  side.params.sensor_fit = SensorFit::Vertical;
  side.params.shift_x = 0.1;
  side.params.shift_y = -0.05;
  side.params.clip_start = 0.01;
  side.params.clip_end = 50.0;
  side.params.resolution_x = 320;
  side.params.resolution_y = 240;
  side.params.pixel_aspect_x = 1.25;
  p.views = {front, side};
  return p;
}

std::string temporary_path(const std::string& name) {
  return ::testing::TempDir() + "sample_strokes_file_test_" + name + ".bin";
}

std::vector<char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_bytes(const std::string& path, const std::vector<char>& bytes, size_t count) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), std::streamsize(count));
}

// The message of the std::runtime_error that reading `path` throws ("" if none).
std::string read_error(const std::string& path) {
  try {
    read_sample_painting(path);
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "";
}

template <typename T>
void expect_images_equal(const Image<T>& a, const Image<T>& b) {
  ASSERT_EQ(a.width(), b.width());
  ASSERT_EQ(a.height(), b.height());
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) EXPECT_EQ(a.at(x, y), b.at(x, y)) << x << ", " << y;
}

TEST(SampleStrokesFile, RoundTripIsBitExact) {
  const SamplePainting written = small_painting();
  const std::string path = temporary_path("round_trip");
  write_sample_painting(path, written);
  const SamplePainting read = read_sample_painting(path);
  const Strokes &a = written.strokes, &b = read.strokes;
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.world_radius, b.world_radius);
  EXPECT_EQ(a.pressure, b.pressure);
  EXPECT_EQ(a.reference_screen, b.reference_screen);
  EXPECT_EQ(a.stroke_start, b.stroke_start);
  EXPECT_EQ(a.color, b.color);
  EXPECT_EQ(a.width_px, b.width_px);
  EXPECT_EQ(a.spacing, b.spacing);
  EXPECT_EQ(a.flow, b.flow);
  EXPECT_EQ(a.stroke_number, b.stroke_number);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.brush, b.brush);
  EXPECT_EQ(a.pressure_width, b.pressure_width);
  EXPECT_EQ(a.pressure_flow, b.pressure_flow);
  EXPECT_EQ(a.jitter_rotation, b.jitter_rotation);
  EXPECT_EQ(a.jitter_flow, b.jitter_flow);
  EXPECT_EQ(a.jitter_width, b.jitter_width);
  EXPECT_EQ(a.opacity, b.opacity);
  ASSERT_EQ(read.brush_alphas.size(), 2u);
  for (size_t k = 0; k < 2; ++k) expect_images_equal(written.brush_alphas[k], read.brush_alphas[k]);
  ASSERT_TRUE(read.canvas_alpha.has_value());
  expect_images_equal(*written.canvas_alpha, *read.canvas_alpha);
  EXPECT_EQ(read.canvas_tile_px, written.canvas_tile_px);
  const RenderSettings &s = written.settings, &t = read.settings;
  EXPECT_EQ(t.method, s.method);
  EXPECT_EQ(t.depth_offset_per_stroke, s.depth_offset_per_stroke);
  EXPECT_EQ(t.paint_order_window, s.paint_order_window);
  EXPECT_EQ(t.paint_order_window_growth, s.paint_order_window_growth);
  EXPECT_EQ(t.smoothing, s.smoothing);
  EXPECT_EQ(t.fragment_memory_budget, s.fragment_memory_budget);
  EXPECT_EQ(t.tile_size, s.tile_size);
  EXPECT_EQ(t.background, s.background);
  ASSERT_EQ(read.views.size(), 2u);
  for (size_t v = 0; v < 2; ++v) {
    const BlenderCameraParams &p = written.views[v].params, &q = read.views[v].params;
    EXPECT_EQ(read.views[v].name, written.views[v].name);
    EXPECT_EQ(q.world_from_camera, p.world_from_camera);
    EXPECT_EQ(q.perspective, p.perspective);
    EXPECT_EQ(q.lens_mm, p.lens_mm);
    EXPECT_EQ(q.ortho_scale, p.ortho_scale);
    EXPECT_EQ(q.sensor_width_mm, p.sensor_width_mm);
    EXPECT_EQ(q.sensor_height_mm, p.sensor_height_mm);
    EXPECT_EQ(q.sensor_fit, p.sensor_fit);
    EXPECT_EQ(q.shift_x, p.shift_x);
    EXPECT_EQ(q.shift_y, p.shift_y);
    EXPECT_EQ(q.clip_start, p.clip_start);
    EXPECT_EQ(q.clip_end, p.clip_end);
    EXPECT_EQ(q.resolution_x, p.resolution_x);
    EXPECT_EQ(q.resolution_y, p.resolution_y);
    EXPECT_EQ(q.pixel_aspect_x, p.pixel_aspect_x);
    EXPECT_EQ(q.pixel_aspect_y, p.pixel_aspect_y);
    // The same camera: a point projects to the same pixel and depth.
    const Camera camera = read.camera(read.views[v].name);
    const ScreenPoint expected = Camera::from_blender(p).project(Vec3(0.2, 0.1, -0.3));
    const ScreenPoint got = camera.project(Vec3(0.2, 0.1, -0.3));
    EXPECT_EQ(got.pixel, expected.pixel);
    EXPECT_EQ(got.depth, expected.depth);
  }
  EXPECT_THROW(read.camera("profile"), std::invalid_argument);
  std::remove(path.c_str());
}

TEST(SampleStrokesFile, EveryTruncationIsRefused) {
  const std::string path = temporary_path("whole"), cut = temporary_path("cut");
  write_sample_painting(path, small_painting());
  const std::vector<char> bytes = file_bytes(path);
  ASSERT_GT(bytes.size(), 100u);
  for (size_t length = 0; length < bytes.size(); ++length) {
    write_bytes(cut, bytes, length);
    const std::string error = read_error(cut);
    EXPECT_NE(error.find("truncated"), std::string::npos) << length << " bytes: '" << error << "'";
    EXPECT_NE(error.find(cut), std::string::npos) << length << " bytes: '" << error << "'";
  }
  std::remove(path.c_str());
  std::remove(cut.c_str());
}

TEST(SampleStrokesFile, TrailingBytesBadMagicAndMissingFileAreRefused) {
  const std::string path = temporary_path("corrupt");
  write_sample_painting(path, small_painting());
  std::vector<char> bytes = file_bytes(path);
  bytes.push_back('x');
  write_bytes(path, bytes, bytes.size());
  EXPECT_NE(read_error(path).find("1 bytes after its last entry"), std::string::npos) << read_error(path);
  bytes.pop_back();
  bytes[0] = 'X';
  write_bytes(path, bytes, bytes.size());
  EXPECT_NE(read_error(path).find("bad magic"), std::string::npos) << read_error(path);
  std::remove(path.c_str());
  const std::string missing = temporary_path("missing_file");
  EXPECT_NE(read_error(missing).find("'" + missing + "' cannot be opened"), std::string::npos)
      << read_error(missing);
}

TEST(SampleStrokesFile, InconsistentArraysAreRefused) {
  const std::string path = temporary_path("inconsistent");
  SamplePainting short_radii = small_painting();
  short_radii.strokes.world_radius.pop_back();
  write_sample_painting(path, short_radii);
  EXPECT_NE(read_error(path).find("entry 'strokes.world_radius' has shape"), std::string::npos)
      << read_error(path);
  SamplePainting bad_brush = small_painting();
  bad_brush.strokes.brush[1] = 2;  // two brushes
  write_sample_painting(path, bad_brush);
  EXPECT_NE(read_error(path).find("has bad strokes"), std::string::npos) << read_error(path);
  SamplePainting bad_view = small_painting();
  bad_view.views[1].params.resolution_x = 0;
  write_sample_painting(path, bad_view);
  EXPECT_NE(read_error(path).find("view 'three_quarter'"), std::string::npos) << read_error(path);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace impasto::bench
