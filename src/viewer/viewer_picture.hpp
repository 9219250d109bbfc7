// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "wardtone/pipeline/row_observer.hpp"

namespace wardtone::detail {

// The picture the viewer page embeds: the stored values (file primaries,
// file units), reduced by a whole factor so that its long side is at most
// `max_size` (0: full resolution). Each page pixel is the box mean of the
// factor x factor stored pixels it covers (fewer at the right and bottom
// edges): a mean of linear values, so the page's luminance is the box mean
// of the picture's. It rides along the rendering pass and keeps only the
// reduced picture and one row of sums.
class ViewerPicture final : public RowObserver {
 public:
  ViewerPicture(std::int64_t width, std::int64_t height, std::int64_t max_size);

  void observe(const RenderedRow& row) override;
  bool needs_display_rows() const override { return false; }  // the page maps the stored values itself
  void finish() override {}

  std::int64_t factor() const { return factor_; }
  std::int64_t width() const { return width_; }
  std::int64_t height() const { return height_; }
  // width() * height() * 3 floats, top row first.
  std::span<const float> pixels() const { return pixels_; }

 private:
  void flush_row(std::int64_t page_row, std::int64_t source_rows);

  std::int64_t source_width_, source_height_;
  std::int64_t factor_, width_, height_;
  std::vector<double> sums_;
  std::vector<float> pixels_;
};

// The reduction factor for a width x height picture: the smallest whole
// number that brings the long side to max_size or below (1 for max_size 0).
std::int64_t viewer_reduction(std::int64_t width, std::int64_t height, std::int64_t max_size);

}  // namespace wardtone::detail
