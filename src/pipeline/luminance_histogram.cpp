// SPDX-License-Identifier: MIT
#include "pipeline/luminance_histogram.hpp"

#include <cmath>
#include <stdexcept>

namespace wardtone {

LuminanceHistogram::LuminanceHistogram(int log10_min, int log10_max, int bins_per_decade)
    : log10_min_(log10_min), log10_max_(log10_max), bins_per_decade_(bins_per_decade) {
  // Beyond ±300 decades 10^x leaves double range; the bound also keeps the
  // bin count (and so the memory) small.
  if (!(log10_min < log10_max) || log10_min < -300 || log10_max > 300)
    throw std::invalid_argument("luminance histogram: need -300 <= log10_min < log10_max <= 300");
  if (bins_per_decade < 1 || bins_per_decade > 1000)
    throw std::invalid_argument("luminance histogram: bins_per_decade must be 1 to 1000");
  counts_.assign(static_cast<std::size_t>(log10_max - log10_min) * static_cast<std::size_t>(bins_per_decade), 0);
}

double LuminanceHistogram::bin_lower_log10(std::size_t bin) const {
  // One division of integers: -4 + 81 / 20.0 would be 0.04999... rather than 0.05.
  return (static_cast<double>(log10_min_) * bins_per_decade_ + static_cast<double>(bin)) / bins_per_decade_;
}

void LuminanceHistogram::add(double luminance) {
  if (!std::isfinite(luminance) || luminance < 0.0) {
    ++invalid_;
    return;
  }
  if (luminance == 0.0) {
    ++zero_;
    return;
  }
  const double position = (std::log10(luminance) - log10_min_) * bins_per_decade_;
  if (position < 0.0) {
    ++below_;
    return;
  }
  // Compared as a double before the conversion: a huge position would not fit the integer.
  if (position >= static_cast<double>(counts_.size())) {
    ++above_;
    return;
  }
  ++counts_[static_cast<std::size_t>(position)];
  ++binned_;
}

void LuminanceHistogram::observe(const RenderedRow& row) {
  for (double luminance : row.luminance) add(luminance);
}

}  // namespace wardtone
