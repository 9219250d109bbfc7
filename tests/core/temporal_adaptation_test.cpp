// SPDX-License-Identifier: MIT
#include "wardtone/core/temporal_adaptation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace wardtone {
namespace {

// The tunnel of the sequence issue: 25 fps for 3 s, 5000 cd/m² outside, 5
// inside from t = 1 s, out again at t = 2 s.
std::vector<FrameTarget> tunnel() {
  std::vector<FrameTarget> frames;
  for (int k = 0; k < 75; ++k) frames.push_back({k / 25.0, k >= 25 && k < 50 ? 5.0 : 5000.0, std::nullopt});
  return frames;
}

TEST(TemporalAdaptation, PattanaikStepsExactlyAfterEachStep) {
  TemporalSettings settings;
  settings.model = TemporalModel::pattanaik;
  const auto frames = adapt_over_time(tunnel(), settings);
  ASSERT_EQ(frames.size(), 75u);
  // Frame 0 is adapted to 5000: B = 1 / (1 + 5000 * 110 / 2.2e8) = 1 / 1.0025.
  EXPECT_DOUBLE_EQ(frames[0].cones.adaptation, 5000.0);
  EXPECT_DOUBLE_EQ(frames[0].cones.unbleached, 1.0 / 1.0025);
  EXPECT_DOUBLE_EQ(frames[0].cone_sensitivity, 1.0);
  // Frame 25, the first inside, seen for 0.04 s: A = 5 + 4995 e^-0.5.
  const double a25 = 5.0 + 4995.0 * std::exp(-0.5);
  EXPECT_NEAR(frames[25].cones.adaptation, a25, 1e-9 * a25);
  const double b_inside = 1.0 / (1.0 + 5.0 * 110.0 / 2.2e8);
  const double rate = 1.0 / 110.0 + 5.0 / 2.2e8;
  const double b25 = b_inside + (1.0 / 1.0025 - b_inside) * std::exp(-rate * 0.04);
  EXPECT_NEAR(frames[25].cones.unbleached, b25, 1e-15);
  EXPECT_NEAR(frames[25].cone_sensitivity, b25 * (1.0 + a25 * 110.0 / 2.2e8), 1e-15);
  // Frame 26: the state of 25 seen for another 0.04 s.
  const double a26 = 5.0 + (a25 - 5.0) * std::exp(-0.5);
  EXPECT_NEAR(frames[26].cones.adaptation, a26, 1e-9 * a26);
  // Frame 50, the first outside again, from the state of frame 49.
  const double a49 = 5.0 + 4995.0 * std::exp(-0.5 * 25);
  const double a50 = 5000.0 + (a49 - 5000.0) * std::exp(-0.5);
  EXPECT_NEAR(frames[50].cones.adaptation, a50, 1e-9 * a50);
  // Bleaching recovers slowly (tau = 110 s): one second in the dark leaves
  // B below its steady state, so the display after it is darker.
  EXPECT_LT(frames[50].cone_sensitivity, 1.0);
}

TEST(TemporalAdaptation, TheExactStepCannotOvershootWhereEulerDoes) {
  // Rods at 25 fps under 10^4 cd/m²: dt G / K = 25, where an explicit Euler
  // step of pfstools would drive B far below zero.
  PhotoreceptorState rods = steady_state(0.01, rod_constants);
  for (int k = 0; k < 10; ++k) {
    rods = pattanaik_step(rods, 1e4, 0.04, rod_constants);
    EXPECT_GT(rods.unbleached, 0.0);
    EXPECT_LE(rods.unbleached, 1.0);
  }
  EXPECT_NEAR(rods.unbleached, steady_unbleached(1e4, rod_constants), 1e-12);
}

TEST(TemporalAdaptation, RateModelMovesAtMostSoManyStopsASecond) {
  TemporalSettings settings;
  settings.model = TemporalModel::rate;
  settings.rate_up = 3.0;
  settings.rate_down = 1.0;
  const auto frames = adapt_over_time(tunnel(), settings);
  // Into the tunnel: down 1 stop a second, 0.04 stop a frame.
  EXPECT_NEAR(frames[25].cones.adaptation, 5000.0 * std::exp2(-0.04), 1e-9);
  EXPECT_NEAR(frames[49].cones.adaptation, 5000.0 * std::exp2(-0.04 * 25), 1e-9);
  // Out again: up 3 stops a second from where it had got to.
  EXPECT_NEAR(frames[50].cones.adaptation, 5000.0 * std::exp2(-1.0 + 0.12), 1e-9);
  // Brightening by 1 stop takes 1/3 s: from frame 58 on the target holds.
  EXPECT_DOUBLE_EQ(frames[59].cones.adaptation, 5000.0);
  EXPECT_DOUBLE_EQ(frames[30].cone_sensitivity, 1.0);
}

TEST(TemporalAdaptation, NoneIsEachFrameAdaptedToItself) {
  TemporalSettings settings;
  settings.model = TemporalModel::none;
  settings.initial_adaptation = 1.0;
  const auto frames = adapt_over_time(tunnel(), settings);
  for (std::size_t k : {0u, 24u, 25u, 49u, 50u})
    EXPECT_DOUBLE_EQ(frames[k].cones.adaptation, k >= 25 && k < 50 ? 5.0 : 5000.0) << k;
}

TEST(TemporalAdaptation, AGivenStartAndRodsInProportion) {
  TemporalSettings settings;
  settings.initial_adaptation = 0.5;
  const auto frames = adapt_over_time({{0.0, 100.0, 40.0}, {0.5, 100.0, 40.0}}, settings);
  EXPECT_DOUBLE_EQ(frames[0].cones.adaptation, 0.5);
  ASSERT_TRUE(frames[0].rods);
  EXPECT_DOUBLE_EQ(frames[0].rods->adaptation, 0.2);
  const double rods = 40.0 + (0.2 - 40.0) * std::exp(-0.5 / 0.150);
  EXPECT_NEAR(frames[1].rods->adaptation, rods, 1e-12);
}

TEST(TemporalAdaptation, RefusesBadTargetsAndTimes) {
  EXPECT_THROW(adapt_over_time({{0.0, -1.0, std::nullopt}}, {}), std::invalid_argument);
  EXPECT_THROW(adapt_over_time({{0.0, NAN, std::nullopt}}, {}), std::invalid_argument);
  EXPECT_THROW(adapt_over_time({{0.0, 1.0, std::nullopt}, {0.0, 1.0, std::nullopt}}, {}), std::invalid_argument);
  EXPECT_EQ(temporal_model_from("rate"), TemporalModel::rate);
  EXPECT_EQ(temporal_model_from("Rate"), std::nullopt);
}

}  // namespace
}  // namespace wardtone
