#include "stroke/strokes.h"

#include "../test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

namespace impasto {
namespace {

// Three valid strokes of 3, 2 and 4 points.
Strokes three_strokes() {
  Strokes s;
  test::add_stroke(s, {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(2, 0, 0)}, {0.1f});
  test::add_stroke(s, {Vec3f(0, 1, 0), Vec3f(1, 1, 0)}, {0.1f});
  test::add_stroke(s, {Vec3f(0, 2, 0), Vec3f(1, 2, 0), Vec3f(2, 2, 0), Vec3f(3, 2, 0)}, {0.1f});
  return s;
}

// Expects validate_strokes to throw std::invalid_argument with every `needle` in its message.
void expect_invalid(const Strokes& s, int brush_count, const std::vector<std::string>& needles) {
  try {
    validate_strokes(s, brush_count);
    ADD_FAILURE() << "validate_strokes accepted invalid strokes";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    for (const std::string& needle : needles)
      EXPECT_NE(message.find(needle), std::string::npos)
          << "message '" << message << "' lacks '" << needle << "'";
  }
}

TEST(Strokes, ValidStrokesPass) {
  const Strokes s = three_strokes();
  EXPECT_EQ(s.stroke_count(), 3);
  EXPECT_EQ(s.point_count(), 9);
  EXPECT_EQ(s.points_in(2), 4);
  EXPECT_NO_THROW(validate_strokes(s, 1));
  EXPECT_NO_THROW(validate_strokes(Strokes(), 0));
}

TEST(Strokes, ValidateNanPositionNamesStrokeAndPoint) {
  Strokes s = three_strokes();
  s.position[size_t(s.stroke_start[2] + 1)].y = std::nanf("");
  expect_invalid(s, 1, {"stroke 2", "point 1"});
  Strokes t = three_strokes();
  t.position[1].z = INFINITY;
  expect_invalid(t, 1, {"stroke 0", "point 1"});
}

TEST(Strokes, ValidateNegativeRadiusNamesStrokeAndPoint) {
  Strokes s = three_strokes();
  s.world_radius[size_t(s.stroke_start[1])] = -0.5f;
  expect_invalid(s, 1, {"stroke 1", "point 0"});
  Strokes t = three_strokes();
  t.world_radius[size_t(t.stroke_start[2] + 3)] = std::nanf("");
  expect_invalid(t, 1, {"stroke 2", "point 3"});
}

TEST(Strokes, ValidateEmptyStrokeNamesStroke) {
  Strokes s = three_strokes();
  // Stroke 1 gets no points: its start moves up to stroke 2's.
  s.stroke_start[1] = 3;
  s.stroke_start[2] = 3;
  expect_invalid(s, 1, {"stroke 1"});
}

TEST(Strokes, ValidateBadBrushIndexNamesStroke) {
  Strokes s = three_strokes();
  s.brush[2] = 3;
  expect_invalid(s, 2, {"stroke 2", "brush 3"});
  s.brush[2] = -1;
  expect_invalid(s, 2, {"stroke 2"});
  s.brush[2] = 1;
  EXPECT_NO_THROW(validate_strokes(s, 2));
}

TEST(Strokes, ValidateMismatchedArraysThrow) {
  {
    Strokes s = three_strokes();
    s.world_radius.pop_back();
    expect_invalid(s, 1, {"world_radius"});
  }
  {
    Strokes s = three_strokes();
    s.pressure.push_back(1.0f);
    expect_invalid(s, 1, {"pressure"});
  }
  {
    Strokes s = three_strokes();
    s.reference_screen.pop_back();
    expect_invalid(s, 1, {"reference_screen"});
  }
  // Each per-stroke array, one entry short.
  const std::vector<std::function<void(Strokes&)>> shorten = {
      [](Strokes& s) { s.color.pop_back(); },          [](Strokes& s) { s.width_px.pop_back(); },
      [](Strokes& s) { s.spacing.pop_back(); },        [](Strokes& s) { s.flow.pop_back(); },
      [](Strokes& s) { s.stroke_number.pop_back(); },  [](Strokes& s) { s.seed.pop_back(); },
      [](Strokes& s) { s.brush.pop_back(); },          [](Strokes& s) { s.pressure_width.pop_back(); },
      [](Strokes& s) { s.pressure_flow.pop_back(); },  [](Strokes& s) { s.jitter_rotation.pop_back(); },
      [](Strokes& s) { s.jitter_flow.pop_back(); },    [](Strokes& s) { s.jitter_width.pop_back(); },
      [](Strokes& s) { s.opacity.pop_back(); }};
  for (const auto& edit : shorten) {
    Strokes s = three_strokes();
    edit(s);
    expect_invalid(s, 1, {"per-stroke"});
  }
  {
    Strokes s = three_strokes();
    s.stroke_start.back() = 8;  // does not end at the point count
    expect_invalid(s, 1, {"stroke_start"});
  }
  {
    Strokes s = three_strokes();
    s.stroke_start.clear();  // points without offsets
    expect_invalid(s, 1, {"stroke_start"});
  }
}

TEST(Strokes, ValidateOutOfRangeValuesNameStroke) {
  const std::vector<std::pair<std::function<void(Strokes&)>, std::string>> cases = {
      {[](Strokes& s) { s.width_px[1] = 0.0f; }, "stroke 1"},
      {[](Strokes& s) { s.spacing[1] = 0.001f; }, "stroke 1"},
      {[](Strokes& s) { s.flow[0] = 1.5f; }, "stroke 0"},
      {[](Strokes& s) { s.color[2].x = std::nanf(""); }, "stroke 2"},
      {[](Strokes& s) { s.pressure_width[2] = -0.1f; }, "stroke 2"},
      {[](Strokes& s) { s.jitter_flow[0] = 2.0f; }, "stroke 0"},
      {[](Strokes& s) { s.jitter_rotation[1] = INFINITY; }, "stroke 1"},
      {[](Strokes& s) { s.opacity[2] = std::nanf(""); }, "stroke 2"},
      {[](Strokes& s) { s.opacity[0] = 1.01f; }, "stroke 0"},
      {[](Strokes& s) { s.pressure[4] = 1.5f; }, "stroke 1"},
      {[](Strokes& s) { s.reference_screen[8].x = std::nanf(""); }, "stroke 2"},
  };
  for (const auto& [edit, needle] : cases) {
    Strokes s = three_strokes();
    edit(s);
    expect_invalid(s, 1, {needle});
  }
}

TEST(Strokes, AppendOffsetsTheSecondSet) {
  Strokes a = three_strokes();
  Strokes b;
  test::add_stroke(b, {Vec3f(5, 5, 5), Vec3f(6, 5, 5)}, {0.2f});
  test::add_stroke(b, {Vec3f(7, 5, 5)}, {0.3f});
  a.append(b);
  EXPECT_EQ(a.stroke_count(), 5);
  EXPECT_EQ(a.point_count(), 12);
  EXPECT_EQ(a.stroke_start, (std::vector<int32_t>{0, 3, 5, 9, 11, 12}));
  EXPECT_EQ(a.position[11], Vec3f(7, 5, 5));
  EXPECT_EQ(a.world_radius[11], 0.3f);
  EXPECT_NO_THROW(validate_strokes(a, 1));
  // Appending to nothing gives the appended set.
  Strokes empty;
  empty.append(b);
  EXPECT_EQ(empty.stroke_start, (std::vector<int32_t>{0, 2, 3}));
  EXPECT_NO_THROW(validate_strokes(empty, 1));
}

}  // namespace
}  // namespace impasto
