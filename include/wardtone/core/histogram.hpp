// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Ward Larson, Rushmeier and Piatko, "A Visibility Matching Tone
/// Reproduction Operator for High Dynamic Range Scenes", IEEE TVCG 3(4),
/// 1997 (METHOD.md §10): the histogram of the foveal samples' brightness
/// becomes a tone curve whose slope never exaggerates a contrast, and the
/// veiling glare of bright samples on the others. Luminances in cd/m². Pure
/// functions: no I/O, no options.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "wardtone/core/color.hpp"

namespace wardtone {

/// How steep the tone curve may be (METHOD.md §10.2).
enum class Ceiling {
  human,      ///< dLd/dLw <= dLt(Ld) / dLt(Lw), dLt the lower of Ferwerda's cone and rod TVI (pcond's htcontrs)
  blackwell,  ///< the same ratio with Blackwell's threshold (Ward 1994, METHOD.md §1.1)
  linear,     ///< dLd/dLw <= Ld / Lw: no contrast is stretched beyond the linear mapping's
};

/// "human", "blackwell", "linear".
std::string_view to_string(Ceiling ceiling);

/// The samples' spacing, degrees of visual angle: the fovea's size.
inline constexpr double foveal_sample_degrees = 1.0;
/// Bins of the brightness histogram.
inline constexpr int histogram_bins = 100;
/// The share of the samples whose trimming ends the ceiling iteration, and
/// below which so few are left that no compression is needed.
inline constexpr double ceiling_tolerance = 0.025;
/// Radiance pcond's scotopic-to-photopic ratio of white: a grey seen by the
/// rods alone keeps a white's luminance when its scotopic one is divided by it.
inline constexpr double scotopic_white_ratio = 2.26;
/// Foveal samples are bounded to this range before their logarithm.
inline constexpr double histogram_min_luminance = 1e-7;
inline constexpr double histogram_max_luminance = 1e7;

/// The threshold function that the human ceiling uses: the lower of
/// Ferwerda's cone and rod fits at photopic adaptation `la`, which is
/// Radiance pcond's htcontrs (rods below 0.96 cd/m², cones above).
double human_threshold(double la);

/// The tone curve: ln Ld piecewise linear in ln Lw between bins + 1 knots
/// equally spaced from ln Lw_min to ln Lw_max. Below the first knot the
/// curve continues proportionally (black stays black); above the last it
/// stays at the last knot's Ld (Ldmax), as pcond's does.
struct ToneCurve {
  double log_world_min = 0.0;       ///< ln Lw of the first knot
  double log_world_step = 0.0;      ///< ln Lw between knots
  std::vector<double> log_display;  ///< ln Ld at each knot
  std::vector<double> counts;       ///< the samples per bin before the ceiling (weighted)
  std::vector<double> adjusted;     ///< the counts after the ceiling
  int passes = 0;                   ///< ceiling passes made
  /// True: the ceiling also held at the samples where the curve's pixels
  /// lie (SamplePixels); false: at the pixels' own luminance alone.
  bool ceiling_at_cells = false;
  /// False: fewer than ceiling_tolerance of the samples were left, or the
  /// samples span no range; the method falls back to the linear mapping.
  bool compressed = false;

  double world_luminance(std::size_t knot) const;
  /// Ld for Lw; NaN stays NaN, Lw <= 0 gives 0.
  double display_luminance(double lw) const;
};

/// How many of each foveal sample's pixels lie at each luminance (METHOD.md
/// §10.2), in bins a 32nd of an octave wide (the top 14 bits of a float:
/// finer than the histogram's bins wherever a curve compresses a range wider
/// than 9:1) over [histogram_min_luminance, histogram_max_luminance]. A cell
/// holds pixels far darker or brighter than its mean, and the eye sees them
/// adapted to the cell, not to themselves: the ceiling must hold there too.
struct SamplePixels {
  static constexpr int bins = 1490;
  struct Count {
    std::uint16_t bin = 0;
    std::uint32_t pixels = 0;
    bool operator==(const Count&) const = default;
  };
  /// Sample i's counts are counts[first[i] .. first[i + 1]), by bin.
  std::vector<std::size_t> first{};
  std::vector<Count> counts{};

  bool empty() const { return first.empty(); }
  /// The bin of a positive luminance, clamped to the range.
  static constexpr int bin(double luminance) {
    const auto f = static_cast<float>(std::clamp(luminance, histogram_min_luminance, histogram_max_luminance));
    return static_cast<int>((std::bit_cast<std::uint32_t>(f) >> 18) - first_bits);
  }
  /// The luminance at a bin's lower edge; bin(lower_edge(b)) == b, and
  /// lower_edge(bins) is the last bin's upper edge.
  static double lower_edge(int b);

 private:
  static constexpr std::uint32_t first_bits =
      std::bit_cast<std::uint32_t>(static_cast<float>(histogram_min_luminance)) >> 18;
};
static_assert(SamplePixels::bins == SamplePixels::bin(histogram_max_luminance) + 1);

struct HistogramCurveSettings {
  double ldmin = 1.0;    ///< the display's lowest luminance, cd/m²
  double ldmax = 100.0;  ///< its highest
  Ceiling ceiling = Ceiling::human;
};

/// The curve of the samples `luminance` (cd/m²), each counted with its
/// `weight` (equal sizes; empty: weight 1 each). Samples that are not
/// positive and finite carry no brightness and are left out. `pixels`
/// (for every sample, or empty) say where the samples' pixels lie: under
/// the human and Blackwell ceilings the slope at a bin is also bounded by
/// the threshold ratios at the samples that hold its pixels, where the eye
/// adapts, all but the strictest for ceiling_tolerance of the bin's pixels,
/// each sample's pixels counted with its weight (METHOD.md §10.2); empty,
/// pcond's ceiling alone. Throws std::invalid_argument when the sizes
/// differ, `pixels` is not a well-formed table or ldmin >= ldmax.
ToneCurve histogram_tone_curve(std::span<const double> luminance, std::span<const double> weights,
                               const HistogramCurveSettings& settings, const SamplePixels& pixels = {});

/// pcond's veil: each sample i receives 0.08 times the average of the other
/// samples j weighted by cos(θij) / (2 (1 - cos θij)), an approximation of
/// cos θ / θ², θij the angle between their unit directions; a sample behind
/// (cos <= 0) or in the same direction adds nothing. Samples whose
/// luminance is not finite and non-negative give no light but get a veil.
/// O(samples²).
inline constexpr double veil_share = 0.08;
std::vector<double> glare_veil(std::span<const double> luminance, std::span<const Vec3> directions);

/// The table the rendering pass looks the curve up in: Ld at the value of
/// every high half of a float's bits (128 per octave), linear in between,
/// so a pixel costs one conversion and two loads rather than a log and an
/// exp.
class ToneCurveTable {
 public:
  ToneCurveTable() = default;
  explicit ToneCurveTable(const ToneCurve& curve);
  /// Ld / Lw for luminance lw (the gain a pixel's channels take); lw <= 0
  /// and NaN take the gain of the darkest entry, +infinity that of the
  /// brightest knot.
  double gain(double lw) const;

 private:
  std::vector<double> display_;  ///< Ld at the bottom of each bin from base_ on
  std::vector<double> gain_;     ///< the same over Lw
  std::uint32_t base_ = 0;       ///< the high bits of the first entry
  float low_ = 0.0f, high_ = 0.0f;  ///< the first and last knots' Lw
  double low_gain_ = 0.0, high_gain_ = 0.0;  ///< Ld / Lw at the first and last knots
};

}  // namespace wardtone
