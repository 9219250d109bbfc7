// SPDX-License-Identifier: MIT
#include "wardtone/core/view.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace wardtone {
namespace {

double angle_degrees(const Vec3& a, const Vec3& b) {
  double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  return std::acos(std::clamp(d, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

TEST(RadianceView, ParsesTypesAnglesAndOverrides) {
  View view = parse_radiance_view("-vta -vv 182 -vh 182", View{});
  EXPECT_EQ(view.type, View::Type::angular_fisheye);
  EXPECT_DOUBLE_EQ(view.horizontal_degrees, 182.0);
  EXPECT_DOUBLE_EQ(view.vertical_degrees, 182.0);
  view = parse_radiance_view("-vtv -vp 1 2 3 -vd 0 1 0 -vh 45 -vv 30 -vs 0.1 -vl -0.2 -vtc -vh 360", View{});
  EXPECT_EQ(view.type, View::Type::cylindrical);
  EXPECT_DOUBLE_EQ(view.horizontal_degrees, 360.0);
  EXPECT_DOUBLE_EQ(view.vertical_degrees, 30.0);
  EXPECT_DOUBLE_EQ(view.shift, 0.1);
  EXPECT_DOUBLE_EQ(view.lift, -0.2);
  View base;
  base.horizontal_degrees = 12.0;
  EXPECT_DOUBLE_EQ(parse_radiance_view("-vth -vh oops", base).horizontal_degrees, 12.0);
  EXPECT_EQ(parse_radiance_view("-vth", base).type, View::Type::hemispherical_fisheye);
  EXPECT_EQ(parse_radiance_view("-vts", base).type, View::Type::planisphere);
  EXPECT_EQ(parse_radiance_view("-vtl", base).type, View::Type::parallel);
}

TEST(RadianceView, DefaultIsPcondsFortyDegrees) {
  View view = default_view(400, 200);
  EXPECT_EQ(view.type, View::Type::perspective);
  EXPECT_DOUBLE_EQ(view.horizontal_degrees, 40.0);
  EXPECT_NEAR(std::tan(view.vertical_degrees / 2 * std::numbers::pi / 180), std::tan(20 * std::numbers::pi / 180) / 2,
              1e-12);
}

TEST(ViewRay, PerspectiveEdgesAreHalfTheFieldOffAxis) {
  View view;
  view.horizontal_degrees = 60.0;
  view.vertical_degrees = 40.0;
  const Vec3 axis{0, 0, 1};
  // The left edge of the picture is x = -0.5 in pixel-centre coordinates.
  EXPECT_NEAR(angle_degrees(*view_ray(view, 300, 200, -0.5, 99.5), axis), 30.0, 1e-9);
  EXPECT_NEAR(angle_degrees(*view_ray(view, 300, 200, 149.5, -0.5), axis), 20.0, 1e-9);
  Vec3 right = *view_ray(view, 300, 200, 299.5, 99.5);
  EXPECT_GT(right[0], 0.0);
  Vec3 top = *view_ray(view, 300, 200, 149.5, -0.5);
  EXPECT_GT(top[1], 0.0);  // up is +y
}

TEST(ViewRay, AngularFisheyeAngleIsProportionalToRadius) {
  View view;
  view.type = View::Type::angular_fisheye;
  view.horizontal_degrees = view.vertical_degrees = 180.0;
  const Vec3 axis{0, 0, 1};
  // 360 pixels over 180 degrees: two pixels a degree from the centre (179.5).
  EXPECT_NEAR(angle_degrees(*view_ray(view, 360, 360, 179.5 + 40.0, 179.5), axis), 20.0, 1e-9);
  EXPECT_NEAR(angle_degrees(*view_ray(view, 360, 360, 179.5, 179.5 - 170.0), axis), 85.0, 1e-9);
  EXPECT_FALSE(view_ray(view, 360, 360, 0.0, 0.0).has_value());  // a corner, outside the circle
}

TEST(ViewRay, HemisphericalFisheyeRadiusIsTheSine) {
  View view;
  view.type = View::Type::hemispherical_fisheye;
  view.horizontal_degrees = view.vertical_degrees = 180.0;
  // Radius r (in half-widths) sees asin(r) off axis: r = 0.5 at 30 degrees.
  EXPECT_NEAR(angle_degrees(*view_ray(view, 200, 200, 99.5 + 50.0, 99.5), Vec3{0, 0, 1}), 30.0, 1e-9);
  EXPECT_FALSE(view_ray(view, 200, 200, 2.0, 2.0).has_value());
}

TEST(ViewRay, PlanisphereRadiusIsTheTangentOfHalfTheAngle) {
  View view;
  view.type = View::Type::planisphere;
  view.horizontal_degrees = view.vertical_degrees = 180.0;
  // The edge is 90 degrees off axis (tan 45 = 1); half-way, 2 atan(0.5).
  EXPECT_NEAR(angle_degrees(*view_ray(view, 200, 200, 199.5, 99.5), Vec3{0, 0, 1}), 90.0, 1e-9);
  EXPECT_NEAR(angle_degrees(*view_ray(view, 200, 200, 149.5, 99.5), Vec3{0, 0, 1}),
              2.0 * std::atan(0.5) * 180.0 / std::numbers::pi, 1e-9);
}

TEST(ViewRay, CylindricalIsAnglesAcrossAndPerspectiveUp) {
  View view;
  view.type = View::Type::cylindrical;
  view.horizontal_degrees = 360.0;
  view.vertical_degrees = 65.0;
  Vec3 quarter = *view_ray(view, 128, 26, 63.5 + 32.0, 12.5);  // a quarter turn right
  EXPECT_NEAR(quarter[0], 1.0, 1e-12);
  EXPECT_NEAR(quarter[2], 0.0, 1e-12);
  Vec3 back = *view_ray(view, 128, 26, -0.5, 12.5);
  EXPECT_NEAR(back[2], -1.0, 1e-12);
  EXPECT_NEAR(angle_degrees(*view_ray(view, 128, 26, 63.5, -0.5), Vec3{0, 0, 1}), 32.5, 1e-9);
}

TEST(ViewRay, ShiftAndLiftMoveTheCentre) {
  View view;
  view.shift = 0.25;
  Vec3 ray = *view_ray(view, 100, 100, 24.5, 49.5);  // a quarter width left of centre, shifted back
  EXPECT_NEAR(ray[0], 0.0, 1e-12);
  view = View{};
  view.lift = -0.5;
  ray = *view_ray(view, 100, 100, 49.5, -0.5);  // the top edge, lifted to the axis
  EXPECT_NEAR(ray[1], 0.0, 1e-12);
}

}  // namespace
}  // namespace wardtone
