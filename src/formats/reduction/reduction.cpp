// SPDX-License-Identifier: MIT
#include "wardtone/formats/reduction.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

#include "wardtone/core/errors.hpp"
#include "wardtone/core/fovea.hpp"
#include "wardtone/core/view_crop.hpp"

namespace wardtone {
namespace {

// Box edges are worked out as c * W / W' in 64 bits; sides up to 2^31 keep
// the products exact.
constexpr std::int64_t max_reduced_side = std::numeric_limits<std::int32_t>::max();
// Input pixels decoded at a time: the pipeline's own band size (tone_map.cpp).
constexpr std::int64_t band_pixels = std::int64_t{1} << 18;

struct Geometry {
  Region crop;                  // in the input's pixels
  std::int64_t width = 0, height = 0;  // reduced
};

// The first cropped pixel of reduced pixel `index`: ceil(index * from / to).
std::int64_t box_start(std::int64_t index, std::int64_t from, std::int64_t to) {
  return (index * from + to - 1) / to;
}

// The reduced pixels [first, last) whose boxes lie within cropped pixels [begin, end).
std::pair<std::int64_t, std::int64_t> boxes_within(std::int64_t begin, std::int64_t end, std::int64_t from,
                                                   std::int64_t to) {
  std::int64_t first = 0;
  while (first < to && box_start(first, from, to) < begin) ++first;
  std::int64_t last = first;
  while (last < to && box_start(last + 1, from, to) <= end) ++last;
  return {first, last};
}

Geometry geometry(const ImageInfo& input, const Reduction& reduction) {
  Geometry g;
  g.crop = reduction.crop.value_or(Region{0, 0, input.width, input.height});
  const Region& c = g.crop;
  if (!(c.x >= 0 && c.y >= 0 && c.width > 0 && c.height > 0 && c.x < input.width && c.y < input.height &&
        c.width <= input.width - c.x && c.height <= input.height - c.y))
    throw InvalidSetting("--crop", fmt::format("{},{},{},{} does not lie inside the {}x{} picture", c.x, c.y, c.width,
                                               c.height, input.width, input.height));
  if (c.width > max_reduced_side || c.height > max_reduced_side)
    throw InvalidSetting(reduction.crop ? "--crop" : "--downsample",
                         fmt::format("reduces pictures up to {} pixels a side, not {}x{}", max_reduced_side, c.width,
                                     c.height));
  if (reduction.downsample != 1 && reduction.resize)
    throw InvalidSetting("--resize", "give --downsample N or --resize WxH, not both");
  if (reduction.downsample < 1)
    throw InvalidSetting("--downsample", fmt::format("must be a whole number from 1, not {}", reduction.downsample));
  g.width = c.width;
  g.height = c.height;
  if (reduction.downsample > 1) {
    // pfilt's ncols = x_c * xres + .5, truncated.
    const std::int64_t n = reduction.downsample;
    g.width = (2 * c.width + n) / (2 * n);
    g.height = (2 * c.height + n) / (2 * n);
    if (g.width < 1 || g.height < 1)
      throw InvalidSetting("--downsample", fmt::format("{} leaves no pixel of the {}x{} picture", n, c.width, c.height));
  }
  if (reduction.resize) {
    const auto [w, h] = *reduction.resize;
    if (!(w >= 1 && h >= 1 && w <= c.width && h <= c.height))
      throw InvalidSetting("--resize", fmt::format("{}x{}: reduces the {}x{} picture, so each side must lie in 1 .. "
                                                   "its own",
                                                   w, h, c.width, c.height));
    g.width = w;
    g.height = h;
  }
  return g;
}

class ReducedReader final : public ImageReader {
 public:
  ReducedReader(std::unique_ptr<ImageReader> input, const Reduction& reduction)
      : input_(std::move(input)), info_(reduced_info(input_->info(), reduction)) {
    const Geometry g = geometry(input_->info(), reduction);
    crop_ = g.crop;
    input_floats_ = static_cast<std::size_t>(input_->info().width) * 3;
    band_rows_ = std::clamp<std::int64_t>(band_pixels / input_->info().width, 1, crop_.y + crop_.height);
    band_.resize(static_cast<std::size_t>(band_rows_) * input_floats_);
    sums_.resize(static_cast<std::size_t>(g.width) * 3);
    column_of_.resize(static_cast<std::size_t>(crop_.width));
    columns_.assign(static_cast<std::size_t>(g.width), 0);
    for (std::int64_t x = 0; x < crop_.width; ++x) {
      const auto column = static_cast<std::size_t>(x * g.width / crop_.width);
      column_of_[static_cast<std::size_t>(x)] = column;
      ++columns_[column];
    }
  }

  const ImageInfo& info() const override { return info_; }

  void read_row(std::span<float> row) override {
    if (row.size() != sums_.size()) throw std::invalid_argument("read_row: the row needs width * 3 floats");
    if (next_row_ >= info_.height) throw std::logic_error("read_row: past the last row of the reduced picture");
    const std::int64_t begin = crop_.y + box_start(next_row_, crop_.height, info_.height);
    const std::int64_t end = crop_.y + box_start(next_row_ + 1, crop_.height, info_.height);
    while (input_y_ < begin) next_input_row();
    std::fill(sums_.begin(), sums_.end(), 0.0);
    while (input_y_ < end) {
      const float* cropped = next_input_row() + static_cast<std::size_t>(crop_.x) * 3;
      for (std::size_t x = 0; x < column_of_.size(); ++x)
        for (std::size_t k = 0; k < 3; ++k) sums_[3 * column_of_[x] + k] += static_cast<double>(cropped[3 * x + k]);
    }
    const auto rows = static_cast<double>(end - begin);
    for (std::size_t c = 0; c < columns_.size(); ++c)
      for (std::size_t k = 0; k < 3; ++k)
        row[3 * c + k] = static_cast<float>(sums_[3 * c + k] / (rows * static_cast<double>(columns_[c])));
    ++next_row_;
  }

  void restart() override {
    input_->restart();
    input_y_ = 0;
    next_row_ = 0;
    band_first_ = band_filled_ = 0;
  }

 private:
  // Input rows come in bands through read_rows, which readers decode over
  // the threads; never past the crop's last row.
  const float* next_input_row() {
    if (input_y_ >= band_first_ + band_filled_) {
      band_first_ = input_y_;
      band_filled_ = std::min(band_rows_, crop_.y + crop_.height - input_y_);
      input_->read_rows(std::span(band_.data(), static_cast<std::size_t>(band_filled_) * input_floats_));
    }
    return band_.data() + static_cast<std::size_t>(input_y_++ - band_first_) * input_floats_;
  }

  std::unique_ptr<ImageReader> input_;
  ImageInfo info_;
  Region crop_;
  std::size_t input_floats_ = 0;        // floats in an input row
  std::vector<float> band_;             // input rows [band_first_, band_first_ + band_filled_)
  std::int64_t band_rows_ = 1, band_first_ = 0, band_filled_ = 0;
  std::vector<double> sums_;            // per reduced pixel and channel
  std::vector<std::size_t> column_of_;  // the reduced column of each cropped column
  std::vector<std::int64_t> columns_;   // cropped columns in each reduced column
  std::int64_t input_y_ = 0;            // the next input row to read
  std::int64_t next_row_ = 0;
};

}  // namespace

ImageInfo reduced_info(const ImageInfo& input, const Reduction& reduction) {
  const Geometry g = geometry(input, reduction);
  ImageInfo info = input;
  info.width = g.width;
  info.height = g.height;
  if (input.data_window) {
    const Region& w = *input.data_window;
    const std::int64_t x0 = std::max(w.x, g.crop.x) - g.crop.x, y0 = std::max(w.y, g.crop.y) - g.crop.y;
    const std::int64_t x1 = std::min(w.x + w.width, g.crop.x + g.crop.width) - g.crop.x;
    const std::int64_t y1 = std::min(w.y + w.height, g.crop.y + g.crop.height) - g.crop.y;
    const auto [c0, c1] = boxes_within(x0, x1, g.crop.width, g.width);
    const auto [r0, r1] = boxes_within(y0, y1, g.crop.height, g.height);
    info.data_window = c1 > c0 && r1 > r0 ? Region{c0, r0, c1 - c0, r1 - r0} : Region{0, 0, 0, 0};
  }
  // pfilt writes PIXASPECT = x_c / y_r, the reduced pixel's height over its
  // width in input pixels, unless FEQ(d, 1): within 2% of 1.
  const double ratio = (static_cast<double>(g.width) / static_cast<double>(g.crop.width)) /
                       (static_cast<double>(g.height) / static_cast<double>(g.crop.height));
  if (!(ratio >= 0.98 && ratio <= 1.02)) info.pixel_aspect *= ratio;
  // Without a VIEW line the statistics assume pcond's default for whatever
  // frame they get: a guess, which cropping would not make any better.
  if (reduction.crop && !input.view.empty()) {
    const View whole = parse_radiance_view(input.view, radiance_default_view());
    const std::optional<View> part = cropped_view(whole, input.width, input.height, g.crop);
    if (!part)
      throw InvalidSetting("--crop", fmt::format("the picture's {} view cannot follow a crop ({}); give the cropped "
                                                 "picture's view with --view",
                                                 to_string(whole.type),
                                                 has_image_circle(whole) ? "its image circle would leave the frame's "
                                                                           "centre"
                                                                         : "the shift would pass 1000 widths"));
    // Later options override earlier ones, so the position and direction stay.
    info.view = input.view + ' ' + radiance_view_options(*part);
  }
  return info;
}

std::unique_ptr<ImageReader> reduce(std::unique_ptr<ImageReader> input, const Reduction& reduction) {
  if (!reduction.reduces()) return input;
  return std::make_unique<ReducedReader>(std::move(input), reduction);
}

}  // namespace wardtone
