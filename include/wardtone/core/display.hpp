// SPDX-License-Identifier: MIT
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "wardtone/core/color.hpp"
#include "wardtone/core/ferwerda.hpp"

namespace wardtone {

// The display's transfer function, applied after clipping.
struct TransferFunction {
  enum class Kind { srgb, gamma, linear };
  Kind kind = Kind::srgb;
  double gamma = 2.2;  // for Kind::gamma: encoded = linear^(1/gamma)

  double encode(double linear) const;  // linear in 0..1 to code value in 0..1
  double decode(double encoded) const;
  std::string name() const;            // "srgb", "gamma=2.2", "linear"
};

// Linear display value to code: exactly std::lround(transfer.encode(v) *
// (2^bits - 1)) for every double v in 0..1, without evaluating the transfer
// function per sample. It holds the linear value at which each code starts
// (refined to the exact double) and an index on the value's exponent and top
// mantissa bits that narrows the search to a few candidates.
class DisplayQuantiser {
 public:
  // bits: 1..16; the transfer's gamma must be finite and positive.
  // Throws std::invalid_argument otherwise.
  DisplayQuantiser(const TransferFunction& transfer, int bits);

  // The quantiser's tables as plain values, for loops that store codes
  // through byte pointers: those may alias any member, so a loop that reads
  // the tables through `this` reloads them after every store, which halved
  // the mapping's speed; a local copy of this view cannot be aliased.
  // Boundaries per index bucket that code() counts without a search: 8-bit
  // buckets hold at most 2, 16-bit ones mostly 4 or fewer.
  static constexpr std::uint32_t short_bucket = 4;

  struct Table {
    const double* code_starts;
    const std::uint16_t* bucket_first;
    int bucket_shift;
    std::uint64_t bucket_base;
    std::uint32_t max_code;
    // Where no bucket holds more than one code boundary (8-bit codes of the
    // usual curves), one 64-bit word per bucket that SIMD gathers can load:
    // the code at the bucket's lower edge in the top 16 bits, and below them
    // the low `bucket_shift` bits of the boundary's double (the rest of its
    // bits are the bucket's own), or 2^bucket_shift where none lies in the
    // bucket. The code is then the edge's, plus 1 where the value's low bits
    // reach the boundary's. Null otherwise.
    const std::uint64_t* single_boundary_buckets;

    // NaN and values <= 0 give 0, values >= 1 give max_code.
    std::uint32_t code(double linear) const {
      if (!(linear > 0.0)) return 0;
      if (linear >= 1.0) return max_code;
      return clipped_code(linear);
    }
    // For a value already in 0..1 (after clip_to_display): the same code
    // without the two range tests, which mispredict on pictures whose
    // pixels clip often. 0 lands in the first bucket, below every start;
    // 1 in the last, above all but the sentinels.
    std::uint32_t clipped_code(double linear) const {
      const std::uint64_t index = std::bit_cast<std::uint64_t>(linear) >> bucket_shift;
      const std::uint64_t bucket = index > bucket_base ? index - bucket_base : 0;
      // Every code start before `first` is <= linear and every one from
      // `last` on is above it, so counting the starts <= linear among any
      // `short_bucket` from `first` on gives the code (the table is padded
      // past its end). Without branches: a data-dependent scan mispredicted
      // on every other sample. Buckets holding more boundaries (the first,
      // for steep gammas) are searched.
      const std::uint32_t first = bucket_first[bucket];
      const std::uint32_t last = bucket_first[bucket + 1];
      if (last - first > short_bucket)
        return static_cast<std::uint32_t>(std::upper_bound(code_starts + first, code_starts + last, linear) -
                                          code_starts);
      std::uint32_t code = first;
      for (std::uint32_t k = 0; k < short_bucket; ++k) code += code_starts[first + k] <= linear ? 1u : 0u;
      return code;
    }
  };
  Table table() const {
    return {code_starts_.data(), bucket_first_.data(), bucket_shift_, bucket_base_, max_code_,
            single_boundary_buckets_.empty() ? nullptr : single_boundary_buckets_.data()};
  }

  // NaN and values <= 0 give 0, values >= 1 give max_code().
  std::uint32_t code(double linear) const { return table().code(linear); }
  std::uint32_t max_code() const { return max_code_; }

 private:
  TransferFunction transfer_;
  std::uint32_t max_code_;
  std::vector<double> code_starts_;          // [q]: smallest linear value of code q + 1; +inf padding after
  std::vector<std::uint16_t> bucket_first_;  // codes below each index bucket
  std::vector<std::uint64_t> single_boundary_buckets_;  // see Table; empty when a bucket holds 2 or more
  int bucket_shift_ = 0;
  std::uint64_t bucket_base_ = 0;
};

enum class ClipMode {
  channel,  // clamp each channel to 0..1 (the method's own behaviour)
  hue,      // divide the pixel by its largest channel when that exceeds 1
};

struct DisplayEncoding {
  TransferFunction transfer;
  int bits = 8;  // 8 or 16
  ClipMode clip = ClipMode::channel;
};

// The rods' share of the display value in Ferwerda et al.'s operator,
// scale * Lscot(pixel), added to each of R, G and B alike: rods see no
// colour, and equal linear sRGB channels are the display's white.
struct ScotopicTerm {
  Mat3 to_xyz;         // stored RGB -> absolute CIE XYZ (Y in cd/m²), no white adaptation
  double scale = 0.0;  // k * ms / Ldmax

  // Non-finite and negative results are 0 (see scotopic_luminance), so the
  // matrix term alone decides what a non-finite pixel becomes.
  double display_value(double r, double g, double b) const {
    const Mat3& m = to_xyz;
    return scale * scotopic_luminance(m[0][0] * r + m[0][1] * g + m[0][2] * b, m[1][0] * r + m[1][1] * g + m[1][2] * b,
                                      m[2][0] * r + m[2][1] * g + m[2][2] * b);
  }
};

// One display channel: row . (r, g, b). IEEE arithmetic makes 0 x Inf a
// NaN, but a zero weight means the channel takes no part, so an infinite
// channel must not blank the others: the rare NaN is recomputed without
// the zero-weight terms.
inline double display_channel(const Vec3& row, double r, double g, double b) {
  double sum = row[0] * r + row[1] * g + row[2] * b;
  if (sum != sum) {
    sum = (row[0] != 0.0 ? row[0] * r : 0.0) + (row[1] != 0.0 ? row[1] * g : 0.0) +
          (row[2] != 0.0 ? row[2] * b : 0.0);
  }
  return sum;
}

// The display's clipping of one linear pixel, in place. Channel mode clamps
// each channel to 0..1 (NaN fails the first comparison and goes to 0, +Inf
// to 1). Hue mode first sets negatives, -Inf and NaN to 0, then divides by
// the largest channel when it exceeds 1: a true division, so no channel
// rounds above 1; an infinite maximum leaves 1 in the infinite channels and
// 0 in the others, the limit of dividing by ever larger values.
inline Vec3 clip_to_display(Vec3 d, ClipMode mode) {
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

// Maps rows of file values to quantised display codes: one 3x3 matrix
// (n * colour conversion * units), an optional achromatic scotopic term,
// clipping, the transfer function and round(v * (2^bits - 1)). No I/O; one
// instance per thread.
class DisplayMapper {
 public:
  // `to_display_linear` takes a stored RGB triple to linear display RGB in 0..1;
  // `scotopic`, when set, adds its display_value to every channel before
  // clipping.
  // Throws std::invalid_argument as DisplayQuantiser does (bits, gamma).
  DisplayMapper(const Mat3& to_display_linear, const DisplayEncoding& encoding,
                std::optional<ScotopicTerm> scotopic = std::nullopt);

  // in: width * 3 floats; out: width * 3 codes. Returns how many pixels had a
  // channel above 1 before clipping (NaN is not counted, +Inf is).
  // Non-finite results: NaN maps to 0, +Inf to full scale, -Inf to 0. They
  // are results of the matrix, so a NaN stored channel makes every channel
  // NaN (0 * NaN) and blanks the pixel, and an infinite one does the same to
  // the channels in which it has zero weight. In hue mode a pixel with an
  // infinite channel keeps full scale in its infinite channels and 0 in the
  // finite ones (the limit of dividing by an ever larger maximum).
  // Throws std::invalid_argument when the sizes differ or are not a multiple
  // of 3, or when the code type cannot hold 2^bits - 1.
  std::int64_t map_row(std::span<const float> in, std::span<std::uint8_t> out) const;
  std::int64_t map_row(std::span<const float> in, std::span<std::uint16_t> out) const;

 private:
  template <typename Code>
  std::int64_t map_row_impl(std::span<const float> in, std::span<Code> out) const;
  template <bool with_scotopic, typename Code>
  std::int64_t map_pixels(std::span<const float> in, std::span<Code> out) const;

  Mat3 matrix_;
  DisplayEncoding encoding_;
  DisplayQuantiser quantiser_;
  std::optional<ScotopicTerm> scotopic_;
};

}  // namespace wardtone
