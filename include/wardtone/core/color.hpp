// SPDX-License-Identifier: MIT
#pragma once

#include <array>
#include <optional>

namespace wardtone {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<Vec3, 3>;  ///< row-major: m[row][column]

struct Chromaticity {
  double x = 0.0;
  double y = 0.0;
};

/// The chromaticities of a file's three channels and of its white.
/// CIE XYZ itself is expressed as primaries r(1,0) g(0,1) b(0,0) w(1/3,1/3),
/// the convention OpenEXR uses, so XYZ pictures need no special path.
struct Primaries {
  Chromaticity red, green, blue, white;
};

/// Radiance's defaults (equal-energy white), METHOD.md §2.
inline constexpr Primaries radiance_primaries{{0.640, 0.330}, {0.290, 0.600}, {0.150, 0.060}, {1.0 / 3.0, 1.0 / 3.0}};
/// ITU-R BT.709 / sRGB with D65 white.
inline constexpr Primaries srgb_primaries{{0.640, 0.330}, {0.300, 0.600}, {0.150, 0.060}, {0.3127, 0.3290}};
/// Display P3: DCI-P3's primaries with D65 white (METHOD.md §9).
inline constexpr Primaries display_p3_primaries{{0.680, 0.320}, {0.265, 0.690}, {0.150, 0.060}, {0.3127, 0.3290}};
/// ITU-R BT.2020 / BT.2100 with D65 white.
inline constexpr Primaries bt2020_primaries{{0.708, 0.292}, {0.170, 0.797}, {0.131, 0.046}, {0.3127, 0.3290}};
inline constexpr Primaries xyz_primaries{{1.0, 0.0}, {0.0, 1.0}, {0.0, 0.0}, {1.0 / 3.0, 1.0 / 3.0}};

Mat3 multiply(const Mat3& a, const Mat3& b);
Vec3 multiply(const Mat3& m, const Vec3& v);
std::optional<Mat3> inverse(const Mat3& m);  ///< nullopt when singular
Mat3 diagonal(const Vec3& d);

/// The normalised primary matrix: linear RGB to CIE XYZ with white at Y = 1.
/// nullopt when the chromaticities cannot define one (zeros, collinear
/// primaries, non-finite values, a white with y <= 0, a white outside or on
/// the edge of the primaries' triangle). A primary may have y <= 0 (XYZ's Z,
/// ACES AP0's blue): primaries are taken as (x, y, 1 - x - y) columns.
std::optional<Mat3> rgb_to_xyz(const Primaries& primaries);

/// Luminance weights of the channels: the Y row of rgb_to_xyz.
std::optional<Vec3> luminance_weights(const Primaries& primaries);

/// Bradford chromatic adaptation of XYZ from one white to another: maps the
/// XYZ of `from_white` (Y = 1) onto that of `to_white`. Identity when either
/// white is unusable (y <= 0, non-finite); rgb_to_rgb rejects those first.
Mat3 bradford_adaptation(Chromaticity from_white, Chromaticity to_white);

/// Linear RGB in `source` to linear RGB in `target`, the source white mapped
/// to the target white by Bradford so that (1,1,1) stays neutral.
/// nullopt when either set of primaries is unusable.
std::optional<Mat3> rgb_to_rgb(const Primaries& source, const Primaries& target);

}  // namespace wardtone
