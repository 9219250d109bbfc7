// SPDX-License-Identifier: MIT
// --clip desaturate (clip_to_display): a colour outside the display's gamut
// keeps its luminance and hue and gives up saturation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "wardtone/core/display.hpp"

namespace wardtone {
namespace {

const Vec3 weights = luminance_weights(srgb_primaries).value();

double luminance(const Vec3& d) { return weights[0] * d[0] + weights[1] * d[1] + weights[2] * d[2]; }

// Hue kept: the displayed colour lies on the line from the grey of the
// pixel's luminance through its asked-for colour, on the same side.
void expect_same_hue(const Vec3& asked, const Vec3& shown) {
  const double y = luminance(asked);
  const double t = (shown[0] - y) / (asked[0] - y);
  EXPECT_GT(t, 0.0);
  EXPECT_LT(t, 1.0);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(shown[c] - y, t * (asked[c] - y), 1e-12) << c;
}

TEST(DesaturateClip, ASaturatedColourFitsWithItsLuminanceAndHue) {
  // Sunlit red: luminance 0.562 of the peak, red far above it.
  const Vec3 asked{1.6, 0.3, 0.1};
  const Vec3 shown = clip_to_display(asked, ClipMode::desaturate, weights);
  EXPECT_NEAR(luminance(shown), luminance(asked), 1e-12);
  EXPECT_DOUBLE_EQ(*std::max_element(shown.begin(), shown.end()), 1.0);
  EXPECT_GE(*std::min_element(shown.begin(), shown.end()), 0.0);
  expect_same_hue(asked, shown);
  // Worked by hand with the weights rounded to 0.2126, 0.7152, 0.0722:
  // Y = 0.56194, t = (1 - Y) / (1.6 - Y) = 0.42200, green = Y + t (0.3 - Y).
  const double y = 0.56194, t = (1.0 - y) / (1.6 - y);
  EXPECT_NEAR(shown[1], y + t * (0.3 - y), 1e-4);
  // Not clipped: the display shows its luminance. The channel clip would
  // have lost 0.128 of the peak's luminance.
  EXPECT_FALSE(clipped_high(asked, ClipMode::desaturate, weights));
  EXPECT_TRUE(clipped_high(asked, ClipMode::channel, weights));
  EXPECT_NEAR(luminance(asked) - luminance(clip_to_display(asked, ClipMode::channel, weights)), 0.2126 * 0.6, 1e-4);
}

TEST(DesaturateClip, ANegativeChannelIsDesaturatedAway) {
  const Vec3 asked{-0.05, 0.4, 0.02};  // greener than the display's green
  const Vec3 shown = clip_to_display(asked, ClipMode::desaturate, weights);
  EXPECT_NEAR(luminance(shown), luminance(asked), 1e-12);
  EXPECT_DOUBLE_EQ(shown[0], 0.0);
  expect_same_hue(asked, shown);
  EXPECT_FALSE(clipped_high(asked, ClipMode::desaturate, weights));
}

TEST(DesaturateClip, InsideTheGamutNothingChangesAndBeyondThePeakIsWhite) {
  const Vec3 inside{0.9, 0.2, 0.0};
  EXPECT_EQ(clip_to_display(inside, ClipMode::desaturate, weights), clip_to_display(inside, ClipMode::channel, weights));
  const Vec3 too_bright{3.0, 1.2, 0.5};  // luminance 1.53 of the peak
  EXPECT_EQ(clip_to_display(too_bright, ClipMode::desaturate, weights), (Vec3{1.0, 1.0, 1.0}));
  EXPECT_TRUE(clipped_high(too_bright, ClipMode::desaturate, weights));
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(clip_to_display(Vec3{inf, 0.0, 0.0}, ClipMode::desaturate, weights), (Vec3{1.0, 1.0, 1.0}));
  EXPECT_EQ(clip_to_display(Vec3{nan, nan, nan}, ClipMode::desaturate, weights), (Vec3{0.0, 0.0, 0.0}));
  EXPECT_EQ(clip_to_display(Vec3{-0.5, 0.1, 0.0}, ClipMode::desaturate, weights), (Vec3{0.0, 0.0, 0.0}));
}

TEST(DesaturateClip, WhiteAtThePeakIsNotClipped) {
  // sRGB's weights add up to 1 + 2^-52: white's luminance rounds above 1,
  // yet the display shows it as asked.
  ASSERT_GT(weights[0] * 1.0 + weights[1] * 1.0 + weights[2] * 1.0, 1.0);
  EXPECT_FALSE(clipped_high(Vec3{1.0, 1.0, 1.0}, ClipMode::desaturate, weights));
  EXPECT_FALSE(clipped_high(Vec3{1.0, 1.0, 1.0}, ClipMode::channel, weights));
  // Just outside, with the luminance above the peak, it is.
  EXPECT_TRUE(clipped_high(Vec3{1.0 + 1e-9, 1.0, 1.0}, ClipMode::desaturate, weights));
  // Outside but below the peak it is desaturated, not clipped; NaN is 0.
  EXPECT_FALSE(clipped_high(Vec3{1.5, 0.2, 0.1}, ClipMode::desaturate, weights));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(clipped_high(Vec3{nan, 0.5, 0.5}, ClipMode::desaturate, weights));
}

}  // namespace
}  // namespace wardtone
