// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "wardtone/core/region.hpp"

namespace wardtone {

enum class AdaptationKind { mean, logmean, median, fixed };

/// An area of interest that is not a rectangle: foveal discs around fixation
/// points, a fisheye's image circle. It answers per pixel; the statistics ask
/// only inside AdaptationSettings::region, so that region should bound it.
class AreaOfInterest {
 public:
  virtual ~AreaOfInterest() = default;
  virtual bool contains(std::int64_t x, std::int64_t y) const = 0;
};

struct AdaptationSettings {
  AdaptationKind kind = AdaptationKind::mean;
  double fixed_luminance = 0.0;         ///< for AdaptationKind::fixed, cd/m²
  std::optional<Region> region;         ///< area of interest; the whole picture when unset
  std::shared_ptr<const AreaOfInterest> area;  ///< refines the region when set
  std::optional<double> exclude_above;  ///< pixels at or above this are left out (light sources)
};

std::string to_string(AdaptationKind kind);

/// logmean's floor, METHOD.md §1: ln(max(L, 1e-6)) over pixels with L > 0.
inline constexpr double logmean_floor = 1e-6;

/// The largest luminance a statistic takes, cd/m². A larger finite value is
/// left out and counted with the invalid pixels, like +Inf: below it no sum
/// can leave double range, since 2^63 pixels of it add up to 9.2e306 <
/// DBL_MAX. It lies far beyond any luminance (the sun's disc is 1.6e9 cd/m²)
/// and beyond float range (3.4e38), which a file value times 179 (Radiance)
/// or an OpenEXR whiteLuminance may well exceed.
inline constexpr double max_statistic_luminance = 1e288;

/// The display luminances wardtone accepts (--ldmax, --lda), cd/m²: from far
/// below any display to far above the sun's disc. Within them, and with
/// Lwa <= max_statistic_luminance, Ward's n = m / Ldmax stays a normal,
/// finite double (between about 1e-296 and 6e14).
inline constexpr double min_display_luminance = 1e-6;
inline constexpr double max_display_luminance = 1e9;

/// Luminance statistics over the pixels used for adaptation.
struct LuminanceSummary {
  std::int64_t pixels = 0;          ///< in the statistic
  std::int64_t positive_pixels = 0; ///< of those, L > 0 (the log-mean's pixels)
  std::int64_t invalid_pixels = 0;  ///< non-finite, negative or above max_statistic_luminance, anywhere in the picture
  std::int64_t too_large_pixels = 0; ///< of the invalid ones, finite but above max_statistic_luminance
  std::int64_t excluded_pixels = 0; ///< in the area, at or above exclude_above
  double min = 0.0, max = 0.0, mean = 0.0, logmean = 0.0;
  std::optional<double> median;     ///< present after the second pass
  /// The smallest fraction of the pixels whose luminances add up to half of
  /// the sum: small values mean a few light sources dominate the mean.
  double half_sum_pixel_fraction = 1.0;

  bool sum_positive() const { return pixels > 0 && mean > 0.0; }
};

/// The part of a row's contribution whose floating-point sum depends on the
/// order of addition. Threads that take rows in any order hand these back,
/// and adding them up in row order (add_totals) gives sums, and so an output,
/// that do not depend on how the rows were shared out.
struct RowTotals {
  double sum = 0.0;
  double log_sum = 0.0;
};

/// Streaming accumulation in double precision: rows arrive in any order and
/// partial results merge, so the pass can be split over threads. Everything
/// but RowTotals is exact in integers or order-free (min, max). The median
/// is exact for luminances rounded to float: a first pass histograms the high
/// 16 bits of each value's float pattern, a second pass the low 16 bits of the
/// values in the bins that hold the middle ranks. Luminances beyond float
/// range (up to max_statistic_luminance) take the patterns above float's
/// +Inf, 8192 per binade: their median is found to within 1 part in 16,000.
/// A region that reaches beyond the picture is clipped to it.
class LuminanceStatistics {
 public:
  LuminanceStatistics(const AdaptationSettings& settings, std::int64_t width, std::int64_t height);
  LuminanceStatistics(const LuminanceStatistics&);
  LuminanceStatistics& operator=(const LuminanceStatistics&);
  LuminanceStatistics(LuminanceStatistics&&) noexcept;
  LuminanceStatistics& operator=(LuminanceStatistics&&) noexcept;
  ~LuminanceStatistics();

  /// `luminance` is row y of the picture, width values in cd/m².
  void add_row(std::int64_t y, std::span<const double> luminance);
  /// As add_row, but the row's sums go to `totals` (overwritten), not into
  /// this object: for workers whose totals the caller adds in row order.
  void add_row(std::int64_t y, std::span<const double> luminance, RowTotals& totals);
  /// add_row(y, first, first_totals), then add_row(y + 1, second,
  /// second_totals), bit for bit; where both rows count whole, the two are
  /// summed together, each in its own order, in less time than one after
  /// the other.
  void add_two_rows(std::int64_t y, std::span<const double> first, std::span<const double> second,
                    RowTotals& first_totals, RowTotals& second_totals);
  void add_totals(const RowTotals& totals);
  void merge(const LuminanceStatistics& other);

  bool needs_second_pass() const;  ///< true for the median
  void begin_second_pass();        ///< after every add_row and merge
  void add_row_second_pass(std::int64_t y, std::span<const double> luminance);
  void merge_second_pass(const LuminanceStatistics& other);
  /// begin_second_pass() for the statistic of a part of the picture (a
  /// block, whose own first pass counts nothing here): the middle bins of
  /// `whole`, which began its second pass, so that the part's second pass
  /// merges into whole's with merge_second_pass.
  void begin_second_pass_as(const LuminanceStatistics& whole);

  LuminanceSummary summary() const;

  /// The state as bytes (host byte order; the second pass's counts too once
  /// it began), and a statistic rebuilt from them under the same settings
  /// and size: for statistics that travel between processes (Dask's
  /// workers). The sums travel as their bits, so a rebuilt statistic merges
  /// exactly as the original would.
  /// from_bytes throws std::invalid_argument for bytes that are not such a
  /// state.
  std::vector<std::uint8_t> to_bytes() const;
  static LuminanceStatistics from_bytes(const AdaptationSettings& settings, std::int64_t width, std::int64_t height,
                                        std::span<const std::uint8_t> bytes);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// The world adaptation luminance that the settings ask for.
double world_adaptation(const AdaptationSettings& settings, const LuminanceSummary& summary);

}  // namespace wardtone
