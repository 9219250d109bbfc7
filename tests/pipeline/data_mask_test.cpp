// SPDX-License-Identifier: MIT
#include "wardtone/pipeline/data_mask.hpp"

#include <gtest/gtest.h>

#include "support/picture_info.hpp"
#include "wardtone/core/fovea.hpp"

namespace wardtone {
namespace {

using testing::radiance_like_info;

// The mask's spans hold exactly the pixels that have a viewing ray.
TEST(DataMask, HoldsTheImageCirclesPixels) {
  for (View::Type type : {View::Type::angular_fisheye, View::Type::hemispherical_fisheye}) {
    View view;
    view.type = type;
    view.horizontal_degrees = 180.0;
    view.vertical_degrees = 150.0;
    view.shift = 0.13;
    view.lift = -0.07;
    const ImageInfo info = radiance_like_info(47, 31);
    const DataMask mask(info, view);
    const ImageCircle circle(view, info.width, info.height);
    std::int64_t inside = 0;
    for (std::int64_t y = -1; y <= info.height; ++y)
      for (std::int64_t x = -1; x <= info.width; ++x) {
        const bool on_picture = x >= 0 && y >= 0 && x < info.width && y < info.height;
        const bool expected = on_picture && circle.contains(x, y);
        EXPECT_EQ(mask.contains(x, y), expected) << to_string(type) << " " << x << "," << y;
        inside += expected ? 1 : 0;
      }
    EXPECT_EQ(mask.pixel_count(), inside);
    EXPECT_GT(inside, 0);
    EXPECT_LT(inside, info.width * info.height);
    EXPECT_FALSE(mask.whole());
  }
}

TEST(DataMask, IsTheDataWindowOtherwise) {
  ImageInfo info = radiance_like_info(10, 8);
  EXPECT_TRUE(DataMask(info, View{}).whole());
  EXPECT_EQ(DataMask(info, View{}).pixel_count(), 80);
  info.data_window = Region{2, 3, 4, 2};
  const DataMask mask(info, View{});
  EXPECT_FALSE(mask.whole());
  EXPECT_EQ(mask.pixel_count(), 8);
  EXPECT_TRUE(mask.contains(2, 3));
  EXPECT_TRUE(mask.contains(5, 4));
  EXPECT_FALSE(mask.contains(6, 4));
  EXPECT_FALSE(mask.contains(2, 5));
  EXPECT_FALSE(mask.contains(1, 3));
}

}  // namespace
}  // namespace wardtone
