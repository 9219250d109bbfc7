// SPDX-License-Identifier: MIT
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "wardtone/core/color.hpp"
#include "wardtone/core/ferwerda.hpp"
#include "wardtone/core/icc_display.hpp"

namespace wardtone {

/// The display's transfer function, applied after clipping.
/// pq and hlg are BT.2100's (METHOD.md §9). PQ is absolute: linear 1 is
/// `peak` cd/m², stored as PQ(peak / 10000), so codes above that of the peak
/// are never written. HLG is relative to its nominal peak: encode() is the
/// OETF of the scene signal, which DisplayMapper finds by inverting the OOTF
/// (HlgOotf) before the curve.
struct TransferFunction {
  enum class Kind { srgb, gamma, linear, pq, hlg };
  Kind kind = Kind::srgb;
  double gamma = 2.2;    ///< for Kind::gamma: encoded = linear^(1/gamma)
  double peak = 100.0;   ///< for pq and hlg: the display's peak (Ldmax), cd/m², at linear 1

  double encode(double linear) const;  ///< linear in 0..1 to code value in 0..1
  double decode(double encoded) const;
  std::string name() const;            ///< "srgb", "gamma=2.2", "linear", "pq", "hlg"
  /// BT.2100's HLG system gamma for `peak`: 1.2 + 0.42 log10(peak / 1000).
  double hlg_system_gamma() const;
};

/// SMPTE ST 2084 (PQ): absolute luminance in cd/m² (clamped to 0..10000) to
/// the signal in 0..1, and back.
double pq_encode(double luminance);
double pq_decode(double signal);
/// BT.2100 HLG OETF, scene light in 0..1 to signal in 0..1, and its inverse.
double hlg_oetf(double scene);
double hlg_inverse_oetf(double signal);

/// BT.2100's HLG OOTF with black level 0, relative to the nominal peak: a
/// display light Fd = Ys^(gamma - 1) · Es (1 = the peak), Ys the scene
/// luminance through the display primaries' weights.
struct HlgOotf {
  Vec3 weights;        ///< luminance weights of the display primaries
  double gamma = 1.2;  ///< TransferFunction::hlg_system_gamma()

  /// Display light (0..1 of the peak, after clipping) to the scene signal
  /// whose OOTF gives it, clamped to 1 (a saturated colour may ask for more).
  Vec3 scene_from_display(const Vec3& display) const;
  /// The display luminance, 0..1 of the peak, that scene signal `scene` shows.
  double display_luminance(const Vec3& scene) const;
};

class DisplayQuantiser;  ///< the code tables (src/core/display_quantiser.hpp)
namespace detail {
class IccTransform;  ///< Little CMS's transform to a measured display (src/icc/icc_transform.hpp)
}

enum class ClipMode {
  channel,     ///< clamp each channel to 0..1 (the method's own behaviour)
  hue,         ///< divide the pixel by its largest channel when that exceeds 1
  desaturate,  ///< move the colour toward the grey of its own luminance until it fits (Radiance's clipgamut)
};

/// The --clip word for `mode`: "channel", "hue" or "desaturate".
constexpr const char* clip_mode_name(ClipMode mode) {
  return mode == ClipMode::hue ? "hue" : mode == ClipMode::desaturate ? "desaturate" : "channel";
}

struct DisplayEncoding {
  TransferFunction transfer;
  int bits = 8;  ///< 8 or 16 (10 or 12 for the formats that hold them)
  ClipMode clip = ClipMode::channel;
  Primaries primaries = srgb_primaries;  ///< the display's primaries and white
  std::string display = "srgb";          ///< the display's name (a --display preset, or "icc"), for reports
  /// A measured display's ICC profile (--icc): Little CMS takes the clipped
  /// linear values, in `primaries` (icc_working_primaries), to its codes, and
  /// the outputs embed it. Empty: the display is `transfer`'s.
  std::vector<std::uint8_t> icc_profile{};
  IccIntent intent = IccIntent::relative;
};

/// The rods' share of the display value in Ferwerda et al.'s operator,
/// scale * Lscot(pixel), added to each of R, G and B alike: rods see no
/// colour, and equal linear sRGB channels are the display's white.
struct ScotopicTerm {
  Mat3 to_xyz;         ///< stored RGB -> absolute CIE XYZ (Y in cd/m²), no white adaptation
  double scale = 0.0;  ///< k * ms / Ldmax

  /// Non-finite and negative results are 0 (see scotopic_luminance), so the
  /// matrix term alone decides what a non-finite pixel becomes.
  double display_value(double r, double g, double b) const {
    const Mat3& m = to_xyz;
    return scale * scotopic_luminance(m[0][0] * r + m[0][1] * g + m[0][2] * b, m[1][0] * r + m[1][1] * g + m[1][2] * b,
                                      m[2][0] * r + m[2][1] * g + m[2][2] * b);
  }
};

/// One display channel: row . (r, g, b). IEEE arithmetic makes 0 x Inf a
/// NaN, but a zero weight means the channel takes no part, so an infinite
/// channel must not blank the others: the rare NaN is recomputed without
/// the zero-weight terms.
inline double display_channel(const Vec3& row, double r, double g, double b) {
  double sum = row[0] * r + row[1] * g + row[2] * b;
  if (sum != sum) {
    sum = (row[0] != 0.0 ? row[0] * r : 0.0) + (row[1] != 0.0 ? row[1] * g : 0.0) +
          (row[2] != 0.0 ? row[2] * b : 0.0);
  }
  return sum;
}

/// The display's clipping of one linear pixel, in place; `weights` are the
/// display primaries' luminance weights (they add up to 1), used by
/// desaturate alone. Channel mode clamps each channel to 0..1 (NaN fails the
/// first comparison and goes to 0, +Inf to 1). Hue mode first sets
/// negatives, -Inf and NaN to 0, then divides by the largest channel when it
/// exceeds 1: a true division, so no channel rounds above 1; an infinite
/// maximum leaves 1 in the infinite channels and 0 in the others, the limit
/// of dividing by ever larger values. Desaturate: see desaturate_to_display.
inline Vec3 clip_to_display(Vec3 d, ClipMode mode, const Vec3& weights);

/// Every channel within the display's 0..1 (NaN is not).
inline bool inside_display(const Vec3& d) {
  return d[0] >= 0.0 && d[0] <= 1.0 && d[1] >= 0.0 && d[1] <= 1.0 && d[2] >= 0.0 && d[2] <= 1.0;
}

/// A pixel with a channel outside 0..1 whose luminance Y = weights . d lies
/// in (0, 1] becomes Y + t (d - Y), t the largest that brings every channel
/// into 0..1: the luminance and the hue stay, the saturation gives way, as
/// Radiance's clipgamut does with a grey of the pixel's own luminance. What
/// no colour of the display can show goes to its end: Y above 1 (and +Inf)
/// to white, Y at or below 0 to black. NaN channels are 0 first. A pixel
/// already inside is channel mode's, bit for bit.
inline Vec3 desaturate_to_display(Vec3 d, const Vec3& weights) {
  for (double& v : d) v = v == v ? v : 0.0;
  if (!inside_display(d)) {
    const double y = weights[0] * d[0] + weights[1] * d[1] + weights[2] * d[2];
    if (!(y < 1.0)) return Vec3{1.0, 1.0, 1.0};  // also +Inf and Inf - Inf
    if (!(y > 0.0)) return Vec3{0.0, 0.0, 0.0};
    double t = 1.0;
    for (double v : d) {
      if (v > 1.0) t = std::min(t, (1.0 - y) / (v - y));
      if (v < 0.0) t = std::min(t, y / (y - v));
    }
    for (double& v : d) v = y + t * (v - y);
  }
  // Rounding may leave a channel a hair outside.
  for (double& v : d) v = v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0;
  return d;
}

inline Vec3 clip_to_display(Vec3 d, ClipMode mode, const Vec3& weights) {
  if (mode == ClipMode::desaturate) return desaturate_to_display(d, weights);
  if (mode == ClipMode::hue) {
    for (double& v : d) v = v > 0.0 ? v : 0.0;
    double largest = d[0] > d[1] ? d[0] : d[1];
    largest = largest > d[2] ? largest : d[2];
    if (largest > 1.0) {
      if (largest == std::numeric_limits<double>::infinity()) {
        for (double& v : d) v = v == largest ? 1.0 : 0.0;
      } else {
        for (double& v : d) v /= largest;
      }
    }
    return d;
  }
  for (double& v : d) v = v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0;
  return d;
}

/// Whether clip_to_display shows the pixel darker than asked because it
/// exceeds the display's peak: a channel above 1 under channel and hue
/// clipping; under desaturate (which keeps any luminance up to the peak) a
/// pixel outside 0..1 whose luminance is above 1. A pixel inside is never
/// counted: white's own luminance may round a hair above 1 (sRGB's weights
/// add up to 1 + 2^-52). NaN is not counted (it is 0), +Inf is.
inline bool clipped_high(const Vec3& d, ClipMode mode, const Vec3& weights) {
  if (mode == ClipMode::desaturate) {
    Vec3 c = d;
    for (double& v : c) v = v == v ? v : 0.0;
    if (inside_display(c)) return false;
    return weights[0] * c[0] + weights[1] * c[1] + weights[2] * c[2] > 1.0;
  }
  return d[0] > 1.0 || d[1] > 1.0 || d[2] > 1.0;
}

/// Maps rows of file values to quantised display codes: one 3x3 matrix
/// (n * colour conversion * units), an optional achromatic scotopic term,
/// clipping, the transfer function and round(v * (2^bits - 1)). No I/O; one
/// instance per thread.
class DisplayMapper {
 public:
  /// `to_display_linear` takes a stored RGB triple to linear display RGB in 0..1;
  /// `scotopic`, when set, adds its display_value to every channel before
  /// clipping.
  /// Throws std::invalid_argument as DisplayQuantiser does (bits, gamma).
  DisplayMapper(const Mat3& to_display_linear, const DisplayEncoding& encoding,
                std::optional<ScotopicTerm> scotopic = std::nullopt);

  /// in: width * 3 floats; out: width * 3 codes. Returns how many pixels
  /// clipping showed darker than asked (clipped_high).
  /// Non-finite results: NaN maps to 0, +Inf to full scale, -Inf to 0. They
  /// are results of the matrix, so a NaN stored channel makes every channel
  /// NaN (0 * NaN) and blanks the pixel, and an infinite one does the same to
  /// the channels in which it has zero weight. In hue mode a pixel with an
  /// infinite channel keeps full scale in its infinite channels and 0 in the
  /// finite ones (the limit of dividing by an ever larger maximum).
  /// Throws std::invalid_argument when the sizes differ or are not a multiple
  /// of 3, or when the code type cannot hold 2^bits - 1.
  std::int64_t map_row(std::span<const float> in, std::span<std::uint8_t> out) const;
  std::int64_t map_row(std::span<const float> in, std::span<std::uint16_t> out) const;

 private:
  template <typename Code>
  std::int64_t map_row_impl(std::span<const float> in, std::span<Code> out) const;
  template <bool with_scotopic, bool with_hlg, typename Code>
  std::int64_t map_pixels(std::span<const float> in, std::span<Code> out) const;
  template <typename Code>
  std::int64_t map_pixels_icc(std::span<const float> in, std::span<Code> out) const;

  Mat3 matrix_;
  DisplayEncoding encoding_;
  Vec3 weights_{};  ///< the display primaries' luminance weights, for desaturate
  std::optional<HlgOotf> hlg_;  ///< set for the HLG transfer
  std::shared_ptr<const detail::IccTransform> icc_;  ///< set for a measured display
  std::shared_ptr<const DisplayQuantiser> quantiser_;
  std::optional<ScotopicTerm> scotopic_;
};

}  // namespace wardtone
