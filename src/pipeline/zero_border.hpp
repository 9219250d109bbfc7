// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>

#include "wardtone/core/region.hpp"

namespace wardtone::detail {

/// Whether a picture looks like a fisheye photograph that nobody said was
/// one: every pixel outside the circle inscribed in its frame exactly 0
/// (hdrgen and camera HDRs leave it so), with light inside. Counted in the
/// statistics pass, rows in any order, so that the copies of the threads
/// merge; only integers, so the order does not matter.
class ZeroBorder {
 public:
  /// Pixels outside `data` (ImageInfo::data_window) take no part: they
  /// are black by definition and no statistic counts them.
  ZeroBorder(std::int64_t width, std::int64_t height, const Region& data)
      : width_(width), height_(height), data_(data) {}

  void add_row(std::int64_t y, std::span<const double> luminance);
  void merge(const ZeroBorder& other);
  /// The warning that suggests --view, when the border is all zero.
  std::optional<std::string> warning() const;

 private:
  std::int64_t width_, height_;
  Region data_;
  std::int64_t outside_ = 0;          // pixels whose centre lies outside the circle
  std::int64_t outside_not_zero_ = 0; // of those, any luminance but exactly 0 (NaN too); counting stops at one
  std::int64_t inside_lit_ = 0;       // pixels inside with a luminance above 0
  struct Box {
    static constexpr std::int64_t none_above = std::numeric_limits<std::int64_t>::max();
    static constexpr std::int64_t none_below = std::numeric_limits<std::int64_t>::min();
    std::int64_t x0 = none_above, y0 = none_above, x1 = none_below, y1 = none_below;
  };
  Box lit_;                           // [x0, x1) x [y0, y1) holds every pixel above 0 (all are inside when it is read)
};

}  // namespace wardtone::detail
