// SPDX-License-Identifier: MIT
#pragma once

// The share of pixels whose colour lies outside the display's gamut: a
// linear display channel below 0 before clipping, which no clip mode can
// show (channels above 1 are too bright, not out of gamut: clipped_pixels
// counts those). Rides along the rendering pass for the report.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "wardtone/core/display.hpp"
#include "wardtone/pipeline/mapping.hpp"
#include "wardtone/pipeline/row_observer.hpp"

namespace wardtone {

class GamutCounter final : public RowObserver {
 public:
  // The mapping's own matrix and rods, applied to the stored values: the
  // count needs no rendered rows, so a run with a report alone keeps the
  // rendering pass's fast path.
  explicit GamutCounter(const Mapping& mapping) : matrix_(mapping.to_display), rods_(mapping.scotopic) {}
  void observe(const RenderedRow& row) override;
  void finish() override {}
  bool needs_display_rows() const override { return false; }

  std::int64_t outside() const { return outside_; }
  std::int64_t pixels() const { return pixels_; }
  // "out_of_gamut_pixels" and "out_of_gamut_fraction".
  std::vector<std::pair<std::string, double>> report_fields() const;

 private:
  Mat3 matrix_;
  std::optional<ScotopicTerm> rods_;
  std::int64_t outside_ = 0;
  std::int64_t pixels_ = 0;
};

}  // namespace wardtone
