// SPDX-License-Identifier: MIT
#include "wardtone/core/fovea.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace wardtone {
namespace {

TEST(FovealArea, PerspectiveDiscHasTheHandComputedRadius) {
  // 40 degree view, 384 px wide: focal length 192 / tan(20°) = 527.51 px, so
  // a 1 degree fovea at the centre spans 527.51 tan(0.5°) = 4.604 px.
  View view = default_view(384, 256);
  FovealArea area(view, 384, 256, {{191.5, 127.5}}, 1.0);
  // Pixel centres 4.5 px from the fixation point lie inside, 5.5 px outside.
  EXPECT_TRUE(area.contains(191 + 5, 127));   // 4.5 right
  EXPECT_FALSE(area.contains(191 + 6, 127));  // 5.5 right
  EXPECT_TRUE(area.contains(191 - 4, 127));   // 4.5 left
  EXPECT_FALSE(area.contains(191 - 5, 127));
  EXPECT_TRUE(area.contains(191, 127 + 5));
  EXPECT_FALSE(area.contains(191, 127 + 6));
  // Disc of radius 4.604 px on a half-integer lattice: pixel count close to pi r².
  EXPECT_NEAR(static_cast<double>(area.pixel_count()), std::numbers::pi * 4.604 * 4.604, 6.0);
  Region bounds = area.bounds();
  EXPECT_EQ(bounds.x, 187);
  EXPECT_EQ(bounds.width, 10);
}

TEST(FovealArea, AngularFisheyeDiscIsRoundInDegrees) {
  // 180 degrees over 360 px: 2 px a degree; a 10 degree fovea at the centre
  // has a radius of 10 px.
  View view;
  view.type = View::Type::angular_fisheye;
  view.horizontal_degrees = view.vertical_degrees = 180.0;
  FovealArea area(view, 360, 360, {{179.5, 179.5}}, 10.0);
  EXPECT_TRUE(area.contains(179 + 9, 179));   // 8.5 px away: 4.25°
  EXPECT_FALSE(area.contains(179 + 11, 179)); // 10.5 px away: 5.25°
  EXPECT_TRUE(area.contains(179, 179 - 9));
  EXPECT_FALSE(area.contains(179, 179 - 11));
  // Off centre the disc stays 10 px across radially: 60° off axis at x = 299.5.
  FovealArea off(view, 360, 360, {{299.5, 179.5}}, 10.0);
  EXPECT_TRUE(off.contains(299 + 9, 179));
  EXPECT_FALSE(off.contains(299 + 11, 179));
  // ... and wider tangentially, where 5° at 60° off axis spans 5.77° of
  // azimuth: 12.1 px at a radius of 120 px (4.76° at row 191, 5.17° at 192).
  EXPECT_TRUE(off.contains(299, 179 + 11));
  EXPECT_TRUE(off.contains(299, 191));
  EXPECT_FALSE(off.contains(299, 192));
}

TEST(FovealArea, HemisphericalDiscFollowsTheSine) {
  // 180 degrees over 200 px: a ray theta off axis lies sin(theta) * 100 px
  // from the centre, so a 10 degree fovea at the centre has a radius of
  // 100 sin 5° = 8.72 px.
  View view;
  view.type = View::Type::hemispherical_fisheye;
  view.horizontal_degrees = view.vertical_degrees = 180.0;
  FovealArea area(view, 200, 200, {{99.5, 99.5}}, 10.0);
  EXPECT_TRUE(area.contains(99 + 9, 99));    // 8.5 px
  EXPECT_FALSE(area.contains(99 + 10, 99));  // 9.5 px
  EXPECT_TRUE(area.contains(99, 99 - 8));
  EXPECT_FALSE(area.contains(99, 99 - 9));
}

TEST(FovealArea, PlanisphereDiscFollowsTheHalfAngleTangent) {
  // Stereographic, 180 degrees over 200 px: r = 100 tan(theta / 2) / tan(45°),
  // so a 10 degree fovea at the centre has a radius of 100 tan 2.5° = 4.37 px.
  View view;
  view.type = View::Type::planisphere;
  view.horizontal_degrees = view.vertical_degrees = 180.0;
  FovealArea area(view, 200, 200, {{99.5, 99.5}}, 10.0);
  EXPECT_TRUE(area.contains(99 + 4, 99));   // 3.5 px
  EXPECT_FALSE(area.contains(99 + 5, 99));  // 4.5 px
}

TEST(FovealArea, CylindricalDiscIsDegreesAcrossAndPerspectiveUp) {
  // 360 degrees over 360 px: one pixel a degree across, so a 10 degree fovea
  // on the horizon reaches 5 px left and right; vertically the view is a
  // perspective of 90 degrees over 100 px, f = 50 px, so 50 tan 5° = 4.37 px.
  View view;
  view.type = View::Type::cylindrical;
  view.horizontal_degrees = 360.0;
  view.vertical_degrees = 90.0;
  FovealArea area(view, 360, 100, {{179.5, 49.5}}, 10.0);
  EXPECT_TRUE(area.contains(179 + 5, 49));   // 4.5°
  EXPECT_FALSE(area.contains(179 + 6, 49));  // 5.5°
  EXPECT_TRUE(area.contains(179, 49 + 4));   // 3.5 px up
  EXPECT_FALSE(area.contains(179, 49 + 5));  // 4.5 px
}

TEST(FovealArea, SeveralPointsUniteTheirDiscs) {
  View view = default_view(384, 256);
  FovealArea one(view, 384, 256, {{50, 50}}, 1.0);
  FovealArea two(view, 384, 256, {{50, 50}, {300, 200}}, 1.0);
  EXPECT_TRUE(two.contains(50, 50));
  EXPECT_TRUE(two.contains(300, 200));
  EXPECT_FALSE(one.contains(300, 200));
  EXPECT_NEAR(static_cast<double>(two.pixel_count()), 2.0 * static_cast<double>(one.pixel_count()), 4.0);
}

TEST(FovealArea, ATinyFoveaStillHoldsItsPixel) {
  FovealArea area(default_view(100, 100), 100, 100, {{10.2, 20.4}}, 0.001);
  EXPECT_EQ(area.pixel_count(), 1);
  EXPECT_TRUE(area.contains(10, 20));
}

TEST(FovealArea, PointsOutsideThePictureOrCircleAreRefused) {
  EXPECT_THROW(FovealArea(default_view(100, 100), 100, 100, {{100.0, 5.0}}, 1.0), std::invalid_argument);
  View fisheye;
  fisheye.type = View::Type::angular_fisheye;
  fisheye.horizontal_degrees = fisheye.vertical_degrees = 180.0;
  EXPECT_THROW(FovealArea(fisheye, 100, 100, {{1.0, 1.0}}, 1.0), std::invalid_argument);
}

TEST(ImageCircle, HoldsTheFisheyesPixelsOnly) {
  View fisheye;
  fisheye.type = View::Type::angular_fisheye;
  fisheye.horizontal_degrees = fisheye.vertical_degrees = 180.0;
  ImageCircle circle(fisheye, 100, 100);
  EXPECT_TRUE(circle.contains(50, 50));
  EXPECT_TRUE(circle.contains(0, 50));
  EXPECT_FALSE(circle.contains(0, 0));
  EXPECT_FALSE(circle.contains(99, 99));
  EXPECT_TRUE(has_image_circle(fisheye));
  EXPECT_FALSE(has_image_circle(default_view(10, 10)));
}

}  // namespace
}  // namespace wardtone
