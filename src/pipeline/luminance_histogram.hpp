// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "wardtone/pipeline/row_observer.hpp"

namespace wardtone {

// Histogram of log10 world luminance over the whole picture, for the HTML
// report. Fixed bins, so memory does not grow with the picture: the default
// 0.05-decade bins from 1e-4 to 1e8 cd/m² are 240 counters, and cover
// starlight to the sun's disc. Pixels that have no logarithm or fall outside
// the bins are counted apart rather than clamped into the end bins, where
// they would pass for data at those luminances.
class LuminanceHistogram : public RowObserver {
 public:
  // Bins of 1/bins_per_decade decades from 10^log10_min to 10^log10_max.
  // Throws std::invalid_argument unless log10_min < log10_max, both are
  // whole decades, and bins_per_decade is 1..1000.
  explicit LuminanceHistogram(int log10_min = -4, int log10_max = 8, int bins_per_decade = 20);

  void observe(const RenderedRow& row) override;
  bool needs_display_codes() const override { return false; }
  void finish() override {}

  // One world luminance, cd/m².
  void add(double luminance);

  int log10_min() const { return log10_min_; }
  int log10_max() const { return log10_max_; }
  int bins_per_decade() const { return bins_per_decade_; }
  std::size_t bin_count() const { return counts_.size(); }
  std::int64_t count(std::size_t bin) const { return counts_.at(bin); }
  const std::vector<std::int64_t>& counts() const { return counts_; }
  // Bin b holds luminances in [10^bin_lower_log10(b), 10^bin_lower_log10(b + 1)).
  double bin_lower_log10(std::size_t bin) const;

  std::int64_t zero() const { return zero_; }        // exactly 0 cd/m² (no data, or black)
  std::int64_t below() const { return below_; }      // above 0, below the first bin
  std::int64_t above() const { return above_; }      // at or above 10^log10_max (finite)
  std::int64_t invalid() const { return invalid_; }  // NaN, infinite or negative
  std::int64_t binned() const { return binned_; }    // in some bin
  std::int64_t total() const { return binned_ + zero_ + below_ + above_ + invalid_; }

 private:
  int log10_min_;
  int log10_max_;
  int bins_per_decade_;
  std::vector<std::int64_t> counts_;
  std::int64_t zero_ = 0, below_ = 0, above_ = 0, invalid_ = 0, binned_ = 0;
};

}  // namespace wardtone
