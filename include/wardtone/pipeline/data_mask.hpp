// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Which pixels of a picture carry data: those inside its data window
/// (OpenEXR) and, under a fisheye view, inside the image circle. The
/// statistics leave the rest out (resolve_adaptation_area), and the
/// visibility map and the false colour ask this one predicate, so that the
/// black outside a fisheye's circle is never taken for a dark scene.

#include <cstdint>
#include <utility>
#include <vector>

#include "wardtone/core/region.hpp"
#include "wardtone/core/view.hpp"
#include "wardtone/formats/image.hpp"

namespace wardtone {

struct Mapping;

class DataMask {
 public:
  /// `view` is the one the statistics used (Mapping::view).
  DataMask(const ImageInfo& info, const View& view);
  explicit DataMask(const Mapping& mapping);

  /// Whether pixel (x, y) holds data; false off the picture.
  bool contains(std::int64_t x, std::int64_t y) const {
    if (y < 0 || y >= static_cast<std::int64_t>(rows_.size())) return false;
    const auto& [begin, end] = rows_[static_cast<std::size_t>(y)];
    return x >= begin && x < end;
  }
  /// Whether every pixel of the picture holds data.
  bool whole() const { return whole_; }
  /// The pixels that hold data.
  std::int64_t pixel_count() const;

 private:
  // Per row, the [begin, end) of its data: a data window is a rectangle and
  // an image circle is convex, so each row holds one span.
  std::vector<std::pair<std::int64_t, std::int64_t>> rows_;
  bool whole_ = true;
};

}  // namespace wardtone
