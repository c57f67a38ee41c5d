#include "animation/temporal_keys.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace impasto {
namespace {

// Slots: 0 = the configuration-space result's slot, 1..3 = temporal values.
const Eigen::VectorXd slot_values = (Eigen::VectorXd(4) << 0.0, 10.0, 20.0, 5.0).finished();

TemporalTrack example_track() {
  // Fig. 4.8: a sentinel, two normal keys, a sentinel; then a lone normal key bounded by a
  // sentinel on its left only.
  return TemporalTrack({{10.0, -1, true}, {20.0, 1, false}, {30.0, 2, false}, {40.0, -1, true},
                        {60.0, -1, true}, {70.0, 3, false}},
                       4);
}

double value(const TemporalTrack& track, double frame, const Eigen::VectorXd& configuration) {
  return track.blend(frame, configuration).dot(slot_values);
}

TEST(TemporalKeys, OverrideConfigurationKeysBetweenNormalKeys) {
  const TemporalTrack track = example_track();
  const Eigen::VectorXd a = (Eigen::VectorXd(4) << 1.0, 0.0, 0.0, 0.0).finished();
  const Eigen::VectorXd b = (Eigen::VectorXd(4) << 0.2, 0.0, 0.0, 0.8).finished();
  for (double t = 20.0; t <= 30.0; t += 0.5) {
    EXPECT_EQ(track.evaluate(t).temporal_share, 1.0);
    EXPECT_NEAR(value(track, t, a), value(track, t, b), 1e-12) << t;
  }
  EXPECT_NEAR(value(track, 20.0, a), 10.0, 1e-12);
  EXPECT_NEAR(value(track, 30.0, a), 20.0, 1e-12);
  // After a last normal key with no sentinel: in force until the end.
  EXPECT_NEAR(value(track, 500.0, a), 5.0, 1e-12);
}

TEST(TemporalKeys, InactiveOutsideSentinels) {
  const TemporalTrack track = example_track();
  const Eigen::VectorXd configuration = (Eigen::VectorXd(4) << 0.3, 0.0, 0.0, 0.7).finished();
  for (double t : {-100.0, 0.0, 10.0, 40.0, 45.0, 59.0, 60.0}) {
    EXPECT_EQ(track.evaluate(t).temporal_share, 0.0) << t;
    EXPECT_LT((track.blend(t, configuration) - configuration).cwiseAbs().maxCoeff(), 1e-15) << t;
  }
  const TemporalTrack empty({}, 4);
  EXPECT_LT((empty.blend(3.0, configuration) - configuration).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(TemporalKeys, BlendBetweenSentinelAndKeyIsContinuous) {
  const TemporalTrack track = example_track();
  const Eigen::VectorXd configuration = (Eigen::VectorXd(4) << 1.0, 0.0, 0.0, 0.0).finished();
  // Strictly between, both results contribute.
  const TemporalBlend middle = track.evaluate(15.0);
  EXPECT_GT(middle.temporal_share, 0.0);
  EXPECT_LT(middle.temporal_share, 1.0);
  // Walk the whole timeline in small steps: no jumps anywhere, sentinels included.
  double previous = value(track, 0.0, configuration);
  const double step = 1e-3;
  for (double t = step; t <= 90.0; t += step) {
    const double v = value(track, t, configuration);
    ASSERT_LT(std::abs(v - previous), 0.01) << t;
    previous = v;
  }
}

TEST(TemporalKeys, SlotWeightsSumSharedSlots) {
  const Eigen::VectorXd w = slot_weights((Eigen::VectorXd(3) << 0.5, 0.25, 0.25).finished(), {2, 0, 2}, 3);
  EXPECT_EQ(w(0), 0.25);
  EXPECT_EQ(w(1), 0.0);
  EXPECT_EQ(w(2), 0.75);
  EXPECT_THROW(slot_weights(Eigen::VectorXd::Ones(2), {0, 1, 2}, 3), std::invalid_argument);
  EXPECT_THROW(slot_weights(Eigen::VectorXd::Ones(1), {3}, 3), std::invalid_argument);
}

TEST(TemporalKeys, BadInputIsRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(TemporalTrack({{1.0, 0, false}, {1.0, -1, true}}, 2), std::invalid_argument);
  EXPECT_THROW(TemporalTrack({{nan, 0, false}}, 2), std::invalid_argument);
  EXPECT_THROW(TemporalTrack({{1.0, 2, false}}, 2), std::invalid_argument);
  EXPECT_THROW(TemporalTrack({{1.0, -1, false}}, 2), std::invalid_argument);
  const TemporalTrack track = example_track();
  EXPECT_THROW(track.blend(1.0, Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(track.evaluate(nan), std::invalid_argument);
}

}  // namespace
}  // namespace impasto
