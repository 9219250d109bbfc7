// SPDX-License-Identifier: MIT
#include "wardtone/core/color.hpp"

#include <algorithm>
#include <cmath>

namespace wardtone {
namespace {

// Bradford's "sharpened" cone response (Lam 1985, as used by ICC and Lindbloom).
constexpr Mat3 bradford_cone{{{0.8951, 0.2664, -0.1614}, {-0.7502, 1.7135, 0.0367}, {0.0389, -0.0685, 1.0296}}};

// A determinant this small relative to the product of the row lengths (the
// largest it could be, Hadamard's bound) means the rows are parallel to
// within rounding: the inverse would be noise, not a colour transform.
constexpr double singular_tolerance = 1e-10;

double determinant(const Mat3& m) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

double length(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

bool finite(Chromaticity c) { return std::isfinite(c.x) && std::isfinite(c.y); }

// XYZ of a white of chromaticity w scaled to Y = 1; nullopt when y <= 0.
std::optional<Vec3> white_xyz(Chromaticity w) {
  if (!finite(w) || !(w.y > 0.0)) return std::nullopt;
  return Vec3{w.x / w.y, 1.0, (1.0 - w.x - w.y) / w.y};
}

// The chromaticity column (x, y, z) rather than XYZ at Y = 1, because a
// primary may legally sit on y = 0 (XYZ's own Z primary) where X/Y is undefined.
Vec3 chromaticity_column(Chromaticity c) { return {c.x, c.y, 1.0 - c.x - c.y}; }

}  // namespace

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 product{};
  for (int row = 0; row < 3; ++row)
    for (int column = 0; column < 3; ++column)
      product[row][column] = a[row][0] * b[0][column] + a[row][1] * b[1][column] + a[row][2] * b[2][column];
  return product;
}

Vec3 multiply(const Mat3& m, const Vec3& v) {
  return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2], m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
          m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

std::optional<Mat3> inverse(const Mat3& m) {
  double det = determinant(m);
  double bound = length(m[0]) * length(m[1]) * length(m[2]);
  if (!std::isfinite(det) || !std::isfinite(bound) || !(std::abs(det) > singular_tolerance * bound))
    return std::nullopt;
  // The adjugate: exact in the sense that m * inverse(m) is the identity to rounding.
  Mat3 inv{};
  inv[0][0] = (m[1][1] * m[2][2] - m[1][2] * m[2][1]) / det;
  inv[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det;
  inv[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det;
  inv[1][0] = (m[1][2] * m[2][0] - m[1][0] * m[2][2]) / det;
  inv[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det;
  inv[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det;
  inv[2][0] = (m[1][0] * m[2][1] - m[1][1] * m[2][0]) / det;
  inv[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det;
  inv[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det;
  return inv;
}

Mat3 diagonal(const Vec3& d) { return Mat3{{{d[0], 0.0, 0.0}, {0.0, d[1], 0.0}, {0.0, 0.0, d[2]}}}; }

std::optional<Mat3> rgb_to_xyz(const Primaries& primaries) {
  if (!finite(primaries.red) || !finite(primaries.green) || !finite(primaries.blue)) return std::nullopt;
  std::optional<Vec3> white = white_xyz(primaries.white);
  if (!white) return std::nullopt;

  Vec3 red = chromaticity_column(primaries.red);
  Vec3 green = chromaticity_column(primaries.green);
  Vec3 blue = chromaticity_column(primaries.blue);
  Mat3 columns{{{red[0], green[0], blue[0]}, {red[1], green[1], blue[1]}, {red[2], green[2], blue[2]}}};
  // All-zero PRIMARIES lines and collinear primaries both end here.
  std::optional<Mat3> columns_inverse = inverse(columns);
  if (!columns_inverse) return std::nullopt;

  // Scale each primary so that R = G = B = 1 gives the white (SMPTE RP 177).
  Vec3 scales = multiply(*columns_inverse, *white);
  // A non-positive scale means the white lies outside the primaries'
  // triangle: (1,1,1) would need a negative amount of some primary. One that
  // is zero to rounding (a white on an edge) is as unusable.
  double largest_scale = std::max({scales[0], scales[1], scales[2]});
  for (double s : scales)
    if (!std::isfinite(s) || !(s > 1e-9 * largest_scale)) return std::nullopt;
  return multiply(columns, diagonal(scales));
}

std::optional<Vec3> luminance_weights(const Primaries& primaries) {
  std::optional<Mat3> matrix = rgb_to_xyz(primaries);
  if (!matrix) return std::nullopt;
  return (*matrix)[1];
}

Mat3 bradford_adaptation(Chromaticity from_white, Chromaticity to_white) {
  std::optional<Vec3> from = white_xyz(from_white);
  std::optional<Vec3> to = white_xyz(to_white);
  // There is no adaptation to or from a white that does not exist; callers
  // (rgb_to_rgb) have already rejected such whites, so identity is only a
  // harmless answer to a meaningless question.
  if (!from || !to) return diagonal({1.0, 1.0, 1.0});
  Vec3 cone_from = multiply(bradford_cone, *from);
  Vec3 cone_to = multiply(bradford_cone, *to);
  Vec3 gain{};
  for (int i = 0; i < 3; ++i) {
    if (!(std::abs(cone_from[i]) > 0.0)) return diagonal({1.0, 1.0, 1.0});
    gain[i] = cone_to[i] / cone_from[i];
  }
  static const Mat3 cone_inverse = *inverse(bradford_cone);
  return multiply(cone_inverse, multiply(diagonal(gain), bradford_cone));
}

std::optional<Mat3> rgb_to_rgb(const Primaries& source, const Primaries& target) {
  std::optional<Mat3> source_to_xyz = rgb_to_xyz(source);
  std::optional<Mat3> target_to_xyz = rgb_to_xyz(target);
  if (!source_to_xyz || !target_to_xyz) return std::nullopt;
  std::optional<Mat3> xyz_to_target = inverse(*target_to_xyz);
  if (!xyz_to_target) return std::nullopt;
  // The same primaries convert by the exact identity, not by a product that
  // rounds to one: zero weights must stay zero (see display_channel).
  auto same = [](Chromaticity a, Chromaticity b) { return a.x == b.x && a.y == b.y; };
  if (same(source.red, target.red) && same(source.green, target.green) && same(source.blue, target.blue) &&
      same(source.white, target.white))
    return diagonal({1.0, 1.0, 1.0});
  bool same_white = source.white.x == target.white.x && source.white.y == target.white.y;
  Mat3 adaptation = same_white ? diagonal({1.0, 1.0, 1.0}) : bradford_adaptation(source.white, target.white);
  return multiply(*xyz_to_target, multiply(adaptation, *source_to_xyz));
}

}  // namespace wardtone
