// SPDX-License-Identifier: MIT
#include "wardtone/core/view_crop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace wardtone {
namespace {

// A crop keeps every pixel's ray: the ray of cropped pixel (x, y) is the
// ray of pixel (x + crop.x, y + crop.y) of the whole picture.
void expect_same_rays(const View& view, std::int64_t width, std::int64_t height, const Region& crop) {
  const std::optional<View> part = cropped_view(view, width, height, crop);
  ASSERT_TRUE(part.has_value());
  for (std::int64_t y = 0; y < crop.height; y += 3) {
    for (std::int64_t x = 0; x < crop.width; x += 5) {
      const auto whole = view_ray(view, width, height, static_cast<double>(x + crop.x), static_cast<double>(y + crop.y));
      const auto cropped = view_ray(*part, crop.width, crop.height, static_cast<double>(x), static_cast<double>(y));
      ASSERT_TRUE(whole && cropped);
      for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR((*whole)[k], (*cropped)[k], 1e-12) << x << "," << y;
    }
  }
}

TEST(CroppedView, KeepsEveryPixelsRayForEachViewTypeWithoutACircle) {
  const Region crop{17, 9, 40, 23};
  for (View::Type type : {View::Type::perspective, View::Type::planisphere, View::Type::cylindrical}) {
    View view;
    view.type = type;
    view.horizontal_degrees = type == View::Type::perspective ? 70.0 : 200.0;
    view.vertical_degrees = type == View::Type::planisphere ? 150.0 : 50.0;
    view.shift = 0.1;
    view.lift = -0.2;
    SCOPED_TRACE(to_string(type));
    expect_same_rays(view, 101, 61, crop);
  }
}

TEST(CroppedView, TheCentreHalfOfAPerspectiveViewHalvesTheTangents) {
  View view;  // 45 x 45 degrees
  const std::optional<View> part = cropped_view(view, 100, 100, Region{25, 25, 50, 50});
  ASSERT_TRUE(part);
  const double expected = 2.0 * std::atan(std::tan(22.5 * std::numbers::pi / 180.0) / 2.0) * 180.0 / std::numbers::pi;
  EXPECT_NEAR(part->horizontal_degrees, expected, 1e-12);
  EXPECT_NEAR(part->vertical_degrees, expected, 1e-12);
  EXPECT_NEAR(part->shift, 0.0, 1e-15);
  EXPECT_NEAR(part->lift, 0.0, 1e-15);
  // The left half is centred half its width left of the axis.
  const std::optional<View> left = cropped_view(view, 100, 100, Region{0, 0, 50, 100});
  ASSERT_TRUE(left);
  EXPECT_NEAR(left->shift, -0.5, 1e-15);
  EXPECT_NEAR(left->lift, 0.0, 1e-15);
}

TEST(CroppedView, AFisheyeCannotFollowACrop) {
  View view;
  view.type = View::Type::angular_fisheye;
  view.horizontal_degrees = view.vertical_degrees = 180.0;
  EXPECT_FALSE(cropped_view(view, 100, 100, Region{10, 10, 50, 50}));
  view.type = View::Type::hemispherical_fisheye;
  EXPECT_FALSE(cropped_view(view, 100, 100, Region{10, 10, 50, 50}));
}

TEST(RadianceViewOptions, ReadBackAsTheSameView) {
  View view;
  view.type = View::Type::cylindrical;
  view.horizontal_degrees = 123.456789012345;
  view.vertical_degrees = 0.1 + 0.2;
  view.shift = -1.0 / 3.0;
  view.lift = 2.5e-7;
  const View back = parse_radiance_view(radiance_view_options(view), radiance_default_view());
  EXPECT_EQ(back.type, view.type);
  EXPECT_EQ(back.horizontal_degrees, view.horizontal_degrees);
  EXPECT_EQ(back.vertical_degrees, view.vertical_degrees);
  EXPECT_EQ(back.shift, view.shift);
  EXPECT_EQ(back.lift, view.lift);
  EXPECT_EQ(radiance_view_options(View{}), "-vtv -vh 45 -vv 45 -vs 0 -vl 0");
}

}  // namespace
}  // namespace wardtone
