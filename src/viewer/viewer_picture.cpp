// SPDX-License-Identifier: MIT
#include "viewer/viewer_picture.hpp"

#include <algorithm>
#include <stdexcept>

namespace wardtone::detail {

std::int64_t viewer_reduction(std::int64_t width, std::int64_t height, std::int64_t max_size) {
  if (max_size < 0) throw std::invalid_argument("the viewer's size must be 0 (full) or positive");
  if (max_size == 0) return 1;
  const std::int64_t long_side = std::max(width, height);
  return std::max<std::int64_t>(1, (long_side + max_size - 1) / max_size);
}

ViewerPicture::ViewerPicture(std::int64_t width, std::int64_t height, std::int64_t max_size)
    : source_width_(width),
      source_height_(height),
      factor_(viewer_reduction(width, height, max_size)),
      width_((width + factor_ - 1) / factor_),
      height_((height + factor_ - 1) / factor_),
      sums_(static_cast<std::size_t>(width_) * 3, 0.0),
      pixels_(static_cast<std::size_t>(width_ * height_) * 3, 0.0F) {}

void ViewerPicture::observe(const RenderedRow& row) {
  const std::span<const float> stored = row.stored;
  for (std::int64_t x = 0; x < source_width_; ++x) {
    double* sum = &sums_[static_cast<std::size_t>(x / factor_) * 3];
    const float* value = &stored[static_cast<std::size_t>(x) * 3];
    sum[0] += value[0];
    sum[1] += value[1];
    sum[2] += value[2];
  }
  const bool last_of_box = (row.y + 1) % factor_ == 0 || row.y + 1 == source_height_;
  if (last_of_box) flush_row(row.y / factor_, row.y - (row.y / factor_) * factor_ + 1);
}

void ViewerPicture::flush_row(std::int64_t page_row, std::int64_t source_rows) {
  float* out = &pixels_[static_cast<std::size_t>(page_row * width_) * 3];
  for (std::int64_t x = 0; x < width_; ++x) {
    const std::int64_t columns = std::min(factor_, source_width_ - x * factor_);
    const double count = static_cast<double>(columns * source_rows);
    for (std::size_t c = 0; c < 3; ++c) {
      double& sum = sums_[static_cast<std::size_t>(x) * 3 + c];
      out[static_cast<std::size_t>(x) * 3 + c] = static_cast<float>(sum / count);
      sum = 0.0;
    }
  }
}

}  // namespace wardtone::detail
