// SPDX-License-Identifier: MIT
#include "wardtone/core/color.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace wardtone {
namespace {

void expect_matrix_near(const Mat3& actual, const Mat3& expected, double tolerance) {
  for (int row = 0; row < 3; ++row)
    for (int column = 0; column < 3; ++column)
      EXPECT_NEAR(actual[row][column], expected[row][column], tolerance) << "at [" << row << "][" << column << "]";
}

void expect_vector_near(const Vec3& actual, const Vec3& expected, double tolerance) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(actual[i], expected[i], tolerance) << "at [" << i << "]";
}

const Mat3 identity{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};

// The chromaticity of a white given as XYZ, so that tests can use published
// white points in the form their sources quote them.
Chromaticity chromaticity_of(const Vec3& xyz) {
  double sum = xyz[0] + xyz[1] + xyz[2];
  return {xyz[0] / sum, xyz[1] / sum};
}

TEST(ColorMatrix, MultiplyAndDiagonal) {
  Mat3 a{{{1, 2, 3}, {4, 5, 6}, {7, 8, 10}}};
  Mat3 product = multiply(a, diagonal({2, 3, 4}));
  expect_matrix_near(product, Mat3{{{2, 6, 12}, {8, 15, 24}, {14, 24, 40}}}, 0);
  expect_vector_near(multiply(a, Vec3{1, -1, 2}), Vec3{5, 11, 19}, 0);
}

TEST(ColorMatrix, InverseOfRegularMatrixGivesIdentity) {
  Mat3 a{{{1, 2, 3}, {4, 5, 6}, {7, 8, 10}}};
  auto inv = inverse(a);
  ASSERT_TRUE(inv);
  expect_matrix_near(multiply(a, *inv), identity, 1e-14);
  expect_matrix_near(multiply(*inv, a), identity, 1e-14);
}

TEST(ColorMatrix, InverseOfSingularMatrixIsNullopt) {
  EXPECT_FALSE(inverse(Mat3{{{1, 2, 3}, {4, 5, 6}, {7, 8, 9}}}));
  EXPECT_FALSE(inverse(Mat3{}));
  EXPECT_FALSE(inverse(Mat3{{{1, 2, 3}, {2, 4, 6}, {0, 0, 1}}}));
  double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(inverse(Mat3{{{nan, 0, 0}, {0, 1, 0}, {0, 0, 1}}}));
  // Tiny but well-conditioned: the test is relative to the matrix's scale.
  auto tiny = inverse(diagonal({1e-30, 1e-30, 1e-30}));
  ASSERT_TRUE(tiny);
  EXPECT_DOUBLE_EQ((*tiny)[0][0], 1e30);
}

TEST(ColorPrimaries, RadianceDefaultLuminanceWeights) {
  auto weights = luminance_weights(radiance_primaries);
  ASSERT_TRUE(weights);
  expect_vector_near(*weights, Vec3{0.265106, 0.670106, 0.064788}, 1e-6);
  EXPECT_NEAR((*weights)[0] + (*weights)[1] + (*weights)[2], 1.0, 1e-15);
}

TEST(ColorPrimaries, SrgbMatchesPublishedMatrices) {
  // Lindbloom's sRGB matrix, computed with his D65 white (XYZ 0.95047 1
  // 1.08883) rather than from x, y = 0.3127, 0.3290; the two whites differ by
  // 2.3e-4 in Z, more than the tolerance.
  Primaries lindbloom = srgb_primaries;
  lindbloom.white = chromaticity_of({0.95047, 1.0, 1.08883});
  auto lindbloom_matrix = rgb_to_xyz(lindbloom);
  ASSERT_TRUE(lindbloom_matrix);
  expect_matrix_near(
      *lindbloom_matrix,
      Mat3{{{0.4124564, 0.3575761, 0.1804375}, {0.2126729, 0.7151522, 0.0721750}, {0.0193339, 0.1191920, 0.9503041}}},
      1e-4);
  // IEC 61966-2-1's own four-digit matrix, from the chromaticities we use.
  auto matrix = rgb_to_xyz(srgb_primaries);
  ASSERT_TRUE(matrix);
  expect_matrix_near(*matrix, Mat3{{{0.4124, 0.3576, 0.1805}, {0.2126, 0.7152, 0.0722}, {0.0193, 0.1192, 0.9505}}},
                     1e-4);
  auto white = multiply(*matrix, Vec3{1, 1, 1});
  expect_vector_near(white, Vec3{0.3127 / 0.3290, 1.0, (1 - 0.3127 - 0.3290) / 0.3290}, 1e-14);
}

TEST(ColorPrimaries, XyzPrimariesGiveIdentity) {
  auto matrix = rgb_to_xyz(xyz_primaries);
  ASSERT_TRUE(matrix);
  expect_matrix_near(*matrix, identity, 1e-15);
}

TEST(ColorPrimaries, PrimaryBelowTheSpectralLocusIsAccepted) {
  // ACES AP0 has a blue primary at y < 0; its published NPM (SMPTE ST 2065-1).
  Primaries ap0{{0.7347, 0.2653}, {0.0, 1.0}, {0.0001, -0.0770}, {0.32168, 0.33767}};
  auto matrix = rgb_to_xyz(ap0);
  ASSERT_TRUE(matrix);
  expect_matrix_near(
      *matrix,
      Mat3{{{0.9525523959, 0.0, 0.0000936786}, {0.3439664498, 0.7281660966, -0.0721325464}, {0.0, 0.0, 1.0088251844}}},
      1e-8);
}

TEST(ColorPrimaries, UnusablePrimariesGiveNullopt) {
  double nan = std::numeric_limits<double>::quiet_NaN();
  double inf = std::numeric_limits<double>::infinity();
  const Primaries all_zero{};
  const Primaries collinear{{0.2, 0.2}, {0.4, 0.4}, {0.6, 0.6}, {1.0 / 3, 1.0 / 3}};
  const Primaries nan_red{{nan, 0.33}, {0.29, 0.6}, {0.15, 0.06}, {1.0 / 3, 1.0 / 3}};
  const Primaries infinite_blue{{0.64, 0.33}, {0.29, 0.6}, {0.15, inf}, {1.0 / 3, 1.0 / 3}};
  const Primaries white_y_zero{{0.64, 0.33}, {0.29, 0.6}, {0.15, 0.06}, {0.3, 0.0}};
  const Primaries white_y_negative{{0.64, 0.33}, {0.29, 0.6}, {0.15, 0.06}, {0.3, -0.1}};
  const Primaries nan_white{{0.64, 0.33}, {0.29, 0.6}, {0.15, 0.06}, {0.3, nan}};
  const Primaries white_outside_triangle{{0.64, 0.33}, {0.29, 0.6}, {0.15, 0.06}, {0.7, 0.2}};
  const Primaries white_on_an_edge{{0.64, 0.33}, {0.29, 0.6}, {0.15, 0.06}, {0.465, 0.465}};
  for (const Primaries& p : {all_zero, collinear, nan_red, infinite_blue, white_y_zero, white_y_negative, nan_white,
                             white_outside_triangle, white_on_an_edge}) {
    EXPECT_FALSE(rgb_to_xyz(p)) << p.red.x << " " << p.red.y << " " << p.white.x << " " << p.white.y;
    EXPECT_FALSE(luminance_weights(p));
    EXPECT_FALSE(rgb_to_rgb(p, srgb_primaries));
    EXPECT_FALSE(rgb_to_rgb(srgb_primaries, p));
  }
}

TEST(ColorBradford, D50ToD65MatchesPublishedMatrix) {
  // Lindbloom's whites and his Bradford D50 -> D65 matrix.
  Chromaticity d50 = chromaticity_of({0.96422, 1.0, 0.82521});
  Chromaticity d65 = chromaticity_of({0.95047, 1.0, 1.08883});
  expect_matrix_near(
      bradford_adaptation(d50, d65),
      Mat3{
          {{0.9555766, -0.0230393, 0.0631636}, {-0.0282895, 1.0099416, 0.0210077}, {0.0122982, -0.0204830, 1.3299098}}},
      1e-4);
}

TEST(ColorBradford, MapsOneWhiteExactlyOntoTheOther) {
  Chromaticity e{1.0 / 3, 1.0 / 3};
  Chromaticity d65{0.3127, 0.3290};
  Mat3 adaptation = bradford_adaptation(e, d65);
  expect_vector_near(multiply(adaptation, Vec3{1.0, 1.0, 1.0}),
                     Vec3{0.3127 / 0.3290, 1.0, (1 - 0.3127 - 0.3290) / 0.3290}, 1e-14);
  expect_matrix_near(bradford_adaptation(d65, d65), identity, 1e-15);
  // There and back again.
  expect_matrix_near(multiply(bradford_adaptation(d65, e), adaptation), identity, 1e-14);
}

TEST(ColorConversion, RadianceToSrgbKeepsWhiteNeutral) {
  auto matrix = rgb_to_rgb(radiance_primaries, srgb_primaries);
  ASSERT_TRUE(matrix);
  expect_vector_near(multiply(*matrix, Vec3{1, 1, 1}), Vec3{1, 1, 1}, 1e-12);
  // A grey of any level keeps its luminance: Y in the source equals Y in the target.
  auto source_y = *luminance_weights(radiance_primaries);
  auto target_y = *luminance_weights(srgb_primaries);
  for (double level : {0.01, 0.18, 1.0, 250.0}) {
    Vec3 grey{level, level, level};
    Vec3 converted = multiply(*matrix, grey);
    double y_before = source_y[0] * level + source_y[1] * level + source_y[2] * level;
    double y_after = target_y[0] * converted[0] + target_y[1] * converted[1] + target_y[2] * converted[2];
    EXPECT_NEAR(y_after, y_before, 1e-12 * level);
    EXPECT_NEAR(y_after, level, 1e-12 * level);
  }
  // Not the identity: Radiance's green differs from Rec.709's and its white is E.
  EXPECT_GT(std::abs((*matrix)[0][1]), 1e-3);
}

TEST(ColorConversion, SameWhiteSkipsAdaptation) {
  // Radiance primaries to XYZ share the E white, so the conversion is the NPM itself.
  auto matrix = rgb_to_rgb(radiance_primaries, xyz_primaries);
  ASSERT_TRUE(matrix);
  expect_matrix_near(*matrix, *rgb_to_xyz(radiance_primaries), 1e-15);
  auto same = rgb_to_rgb(srgb_primaries, srgb_primaries);
  ASSERT_TRUE(same);
  expect_matrix_near(*same, identity, 1e-14);
}

TEST(ColorConversion, XyzToSrgbIsBradfordThenInverseNpm) {
  auto matrix = rgb_to_rgb(xyz_primaries, srgb_primaries);
  ASSERT_TRUE(matrix);
  Mat3 expected =
      multiply(*inverse(*rgb_to_xyz(srgb_primaries)), bradford_adaptation({1.0 / 3, 1.0 / 3}, {0.3127, 0.3290}));
  expect_matrix_near(*matrix, expected, 1e-15);
  expect_vector_near(multiply(*matrix, Vec3{1, 1, 1}), Vec3{1, 1, 1}, 1e-12);
}

}  // namespace
}  // namespace wardtone
