// SPDX-License-Identifier: MIT
// Visual acuity against luminance (METHOD.md §10.4), worked by hand.
#include "wardtone/core/acuity.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace wardtone {
namespace {

TEST(VisualAcuity, FollowsShalersFitAtWorkedValues) {
  // 17.25 atan(1.4 log10 La + 0.35) + 25.72: at 1 cd/m² atan(0.35) =
  // 0.336675, at 0.001 atan(-3.85) = -1.316672, at 10^4 atan(5.95) = 1.404285.
  EXPECT_NEAR(visual_acuity(1.0), 31.5276, 1e-4);
  EXPECT_NEAR(visual_acuity(1e-3), 3.0074, 1e-4);
  EXPECT_NEAR(visual_acuity(1e4), 49.9439, 1e-4);
  // The fit reaches 0 near 6e-10 cd/m²; below the eye's absolute threshold
  // (1e-6) acuity stays at that luminance's, atan(-8.05) = -1.447206: black
  // and NaN included, so that a darker pixel is never less blurred.
  EXPECT_NEAR(visual_acuity(1e-6), 0.7557, 1e-4);
  EXPECT_EQ(visual_acuity(1e-9), visual_acuity(1e-6));
  EXPECT_EQ(visual_acuity(0.0), visual_acuity(1e-6));
  EXPECT_EQ(visual_acuity(std::nan("")), visual_acuity(1e-6));
  EXPECT_GT(visual_acuity(2e-6), visual_acuity(1e-6));
}

TEST(VisualAcuity, TheBlurLevelIsTheHalfCyclesPixelsInOctaves) {
  // 51.15 pixels per degree at 0.001 cd/m²: a half cycle of 3.0074 cycles
  // per degree spans 51.15 / 6.0148 = 8.504 pixels, 3.088 octaves.
  EXPECT_NEAR(acuity_blur_level(1e-3, 51.15), std::log2(51.15 / (2.0 * 3.0074)), 1e-4);
  EXPECT_NEAR(acuity_blur_level(1e-3, 51.15), 3.088, 1e-3);
  // Daylight on the same picture, and dim light on a coarse one: nothing
  // finer than a pixel is lost, so no blur.
  EXPECT_EQ(acuity_blur_level(100.0, 51.15), 0.0);
  EXPECT_EQ(acuity_blur_level(1e-3, 5.0), 0.0);
}

TEST(VisualAcuity, PixelsPerDegreeOfAView) {
  View view;
  view.horizontal_degrees = 10.0;
  view.vertical_degrees = 5.0;
  EXPECT_DOUBLE_EQ(pixels_per_degree(view, 512, 256), 51.2);
  view.vertical_degrees = 20.0;  // 51.2 across, 12.8 down
  EXPECT_DOUBLE_EQ(pixels_per_degree(view, 512, 256), 25.6);
}

}  // namespace
}  // namespace wardtone
