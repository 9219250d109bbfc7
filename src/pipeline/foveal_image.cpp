// SPDX-License-Identifier: MIT
#include "wardtone/pipeline/foveal_image.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>

#include "parallel/parallel_for.hpp"
#include "pipeline/foveal_accumulator.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/core/histogram.hpp"

namespace wardtone {
namespace {

// Where cell centre i lies in pixel coordinates (whole numbers are pixel
// centres), and the inverse.
double cell_centre(std::int64_t i, std::int64_t cells, std::int64_t pixels) {
  return (static_cast<double>(i) + 0.5) * static_cast<double>(pixels) / static_cast<double>(cells) - 0.5;
}
double cell_coordinate(double pixel, std::int64_t cells, std::int64_t pixels) {
  return (pixel + 0.5) * static_cast<double>(cells) / static_cast<double>(pixels) - 0.5;
}

bool has_direction(const Vec3& d) { return d[0] != 0.0 || d[1] != 0.0 || d[2] != 0.0; }

}  // namespace

std::pair<std::int64_t, std::int64_t> foveal_grid(const View& view, std::int64_t width, std::int64_t height,
                                                  const char* option) {
  if (view.type == View::Type::parallel)
    throw InvalidSetting(option,
                         "a parallel view (-vtl) has no visual angles to place foveal samples by; give "
                         "--fov or --view");
  auto cells = [](double degrees, std::int64_t pixels) {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(degrees / foveal_sample_degrees - 1e-9)), 1,
                                    pixels);
  };
  return {cells(view.horizontal_degrees, width), cells(view.vertical_degrees, height)};
}

std::vector<double> FovealImage::seen() const {
  if (veil.empty()) return luminance;
  std::vector<double> result(luminance.size());
  for (std::size_t i = 0; i < luminance.size(); ++i) result[i] = (1.0 - veil_share) * luminance[i] + veil[i];
  return result;
}

std::size_t FovealImage::cell_of(std::int64_t x, std::int64_t y) const {
  const std::int64_t column = std::clamp<std::int64_t>(x * columns / width, 0, columns - 1);
  const std::int64_t row = std::clamp<std::int64_t>(y * rows / height, 0, rows - 1);
  return static_cast<std::size_t>(row * columns + column);
}

double FovealImage::veil_at(double x, double y) const { return veil.empty() ? 0.0 : interpolate(veil, x, y); }

double FovealImage::interpolate(std::span<const double> per_cell, double x, double y) const {
  const double u = std::clamp(cell_coordinate(x, columns, width), 0.0, static_cast<double>(columns - 1));
  const double v = std::clamp(cell_coordinate(y, rows, height), 0.0, static_cast<double>(rows - 1));
  const auto i0 = static_cast<std::int64_t>(u), j0 = static_cast<std::int64_t>(v);
  const std::int64_t i1 = std::min(i0 + 1, columns - 1), j1 = std::min(j0 + 1, rows - 1);
  const double fu = u - static_cast<double>(i0), fv = v - static_cast<double>(j0);
  // Corners without a direction (outside a fisheye's circle) take no part,
  // so the edge of the circle is not darkened.
  double sum = 0.0, weight = 0.0;
  const std::int64_t is[2] = {i0, i1}, js[2] = {j0, j1};
  const double wu[2] = {1.0 - fu, fu}, wv[2] = {1.0 - fv, fv};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const auto cell = static_cast<std::size_t>(js[b] * columns + is[a]);
      if (!has_direction(directions[cell]) || std::isnan(per_cell[cell])) continue;
      const double w = wu[a] * wv[b];
      sum += w * per_cell[cell];
      weight += w;
    }
  return weight > 0.0 ? sum / weight : 0.0;
}

void FovealImage::veil_row(std::int64_t y, std::span<double> out) const {
  for (std::size_t x = 0; x < out.size(); ++x) out[x] = veil_at(static_cast<double>(x), static_cast<double>(y));
}

void weight_fixations(FovealImage& image, const View& view, const std::vector<FixationPoint>& points,
                      double fovea_degrees, double weight) {
  image.weights.assign(image.luminance.size(), 1.0);
  if (points.empty()) return;
  const double cos_radius = std::cos(fovea_degrees / 2.0 * std::numbers::pi / 180.0);
  std::vector<bool> inside(image.luminance.size(), false);
  for (const FixationPoint& point : points) {
    inside[image.cell_of(fixation_pixel(point.x), fixation_pixel(point.y))] = true;
    const std::optional<Vec3> ray = view_ray(view, image.width, image.height, point.x, point.y);
    if (!ray) continue;
    for (std::size_t cell = 0; cell < inside.size(); ++cell) {
      const Vec3& d = image.directions[cell];
      if ((*ray)[0] * d[0] + (*ray)[1] * d[1] + (*ray)[2] * d[2] >= cos_radius) inside[cell] = true;
    }
  }
  double in = 0.0, out = 0.0;
  for (std::size_t cell = 0; cell < inside.size(); ++cell) {
    if (!(image.luminance[cell] > 0.0)) continue;
    (inside[cell] ? in : out) += 1.0;
  }
  const double total = in + out;
  for (std::size_t cell = 0; cell < inside.size(); ++cell) {
    if (inside[cell])
      image.weights[cell] = in > 0.0 ? weight * total / in : 0.0;
    else
      image.weights[cell] = out > 0.0 ? (1.0 - weight) * total / out : 0.0;
  }
}

void add_glare(FovealImage& image) { image.veil = glare_veil(image.luminance, image.directions); }

namespace detail {

namespace {
// The bin of a pixel without data, and the counts kept per bin with it.
constexpr std::uint16_t no_bin = SamplePixels::bins;
constexpr std::size_t counted_bins = SamplePixels::bins + 1;
constexpr std::size_t used_words = (counted_bins + 63) / 64;
}  // namespace

FovealAccumulator::FovealAccumulator(const ImageInfo& info, const View& view, std::int64_t rows_per_band,
                                     const char* option, bool with_pixel_luminances)
    : mask_(info, view), view_(view), rows_per_band_(rows_per_band) {
  image_.width = info.width;
  image_.height = info.height;
  std::tie(image_.columns, image_.rows) = foveal_grid(view, info.width, info.height, option);
  // Pixel x lies in column x * columns / width: column c starts at the
  // first x with x * columns >= c * width.
  column_start_.resize(static_cast<std::size_t>(image_.columns) + 1);
  for (std::int64_t c = 0; c <= image_.columns; ++c)
    column_start_[static_cast<std::size_t>(c)] =
        static_cast<std::size_t>((c * info.width + image_.columns - 1) / image_.columns);
  const auto columns = static_cast<std::size_t>(image_.columns);
  slots_.assign(static_cast<std::size_t>(rows_per_band) * columns * 2, 0.0);
  sums_.assign(columns * static_cast<std::size_t>(image_.rows), 0.0);
  counts_.assign(sums_.size(), 0.0);
  if (with_pixel_luminances) {
    pixel_bins_.resize(static_cast<std::size_t>(rows_per_band) * static_cast<std::size_t>(info.width));
    cell_row_counts_.assign(columns * 2 * counted_bins, 0);
    cell_row_used_.assign(columns * used_words, 0);
    pixels_.first.push_back(0);
  }
}

void FovealAccumulator::add_row(std::int64_t y, std::span<const double> luminance) {
  const auto columns = static_cast<std::size_t>(image_.columns);
  double* slot = slots_.data() + static_cast<std::size_t>(y % rows_per_band_) * columns * 2;
  const bool whole = mask_.whole();
  for (std::size_t column = 0; column < columns; ++column) {
    // Four running sums: one would wait on each addition before the next
    // (after the statistics' own, the pass's hottest loop); their order is
    // fixed, so the sums are the same on every run.
    double sum[4] = {0.0, 0.0, 0.0, 0.0}, count[4] = {0.0, 0.0, 0.0, 0.0};
    for (std::size_t x = column_start_[column]; x < column_start_[column + 1]; ++x) {
      const double value = luminance[x];
      const bool valid = value >= 0.0 && value < std::numeric_limits<double>::infinity() &&
                         (whole || mask_.contains(static_cast<std::int64_t>(x), y));
      sum[x & 3] += valid ? value : 0.0;
      count[x & 3] += valid ? 1.0 : 0.0;
    }
    slot[2 * column] = (sum[0] + sum[1]) + (sum[2] + sum[3]);
    slot[2 * column + 1] = (count[0] + count[1]) + (count[2] + count[3]);
  }
}

void FovealAccumulator::band_done(std::int64_t first, std::int64_t rows) {
  const auto columns = static_cast<std::size_t>(image_.columns);
  for (std::int64_t y = first; y < first + rows; ++y) {
    const double* slot = slots_.data() + static_cast<std::size_t>(y % rows_per_band_) * columns * 2;
    const auto cell_row = static_cast<std::size_t>(y * image_.rows / image_.height);
    for (std::size_t column = 0; column < columns; ++column) {
      sums_[cell_row * columns + column] += slot[2 * column];
      counts_[cell_row * columns + column] += slot[2 * column + 1];
    }
  }
}

void FovealAccumulator::add_pixel_luminances(std::int64_t y, std::span<const double> luminance) {
  std::uint16_t* bins = pixel_bins_.data() + static_cast<std::size_t>(y % rows_per_band_) * luminance.size();
  for (std::size_t x = 0; x < luminance.size(); ++x) {
    const double value = luminance[x];
    const bool valid = value > 0.0 && value < std::numeric_limits<double>::infinity();
    bins[x] = valid ? static_cast<std::uint16_t>(SamplePixels::bin(value)) : no_bin;
  }
  // Apart, so that the loop above has no branch for the common whole picture.
  if (mask_.whole()) return;
  for (std::size_t x = 0; x < luminance.size(); ++x)
    if (!mask_.contains(static_cast<std::int64_t>(x), y)) bins[x] = no_bin;
}

// Each cell has one set of counts rather than one per row or per thread:
// the band's rows of one cell row are counted column by column, the
// columns spread over the threads.
void FovealAccumulator::pixel_luminances_done(std::int64_t first, std::int64_t rows) {
  const auto width = static_cast<std::size_t>(image_.width);
  for (std::int64_t y = first; y < first + rows;) {
    const std::int64_t cell_row = y * image_.rows / image_.height;
    while (cell_row_ < cell_row) finish_cell_row();
    // The rows of this band in this cell row.
    std::int64_t end = y + 1;
    while (end < first + rows && end * image_.rows / image_.height == cell_row) ++end;
    parallel::for_each_index(image_.columns, [&](std::int64_t c, int) {
      const auto column = static_cast<std::size_t>(c);
      std::uint32_t* counts = cell_row_counts_.data() + column * 2 * counted_bins;
      // Two interleaved sets of counts, so that neighbours in one bin do
      // not wait on each other's increment; pixels without data go to the
      // bin past the last.
      std::uint32_t* odd = counts + counted_bins;
      // Which bins were used, so that the cell's end reads only those: a
      // cell of a few pixels touches a few of the 1,490.
      std::uint64_t* used = cell_row_used_.data() + column * used_words;
      for (std::int64_t row = y; row < end; ++row) {
        const std::uint16_t* bins = pixel_bins_.data() + static_cast<std::size_t>(row % rows_per_band_) * width;
        std::size_t x = column_start_[column];
        const std::size_t stop = column_start_[column + 1];
        for (; x + 1 < stop; x += 2) {
          const std::uint16_t a = bins[x], b = bins[x + 1];
          ++counts[a];
          ++odd[b];
          used[a >> 6] |= std::uint64_t{1} << (a & 63);
          used[b >> 6] |= std::uint64_t{1} << (b & 63);
        }
        if (x < stop) {
          ++counts[bins[x]];
          used[bins[x] >> 6] |= std::uint64_t{1} << (bins[x] & 63);
        }
      }
    });
    y = end;
  }
}

void FovealAccumulator::finish_cell_row() {
  const auto columns = static_cast<std::size_t>(image_.columns);
  for (std::size_t column = 0; column < columns; ++column) {
    std::uint32_t* counts = cell_row_counts_.data() + column * 2 * counted_bins;
    std::uint64_t* used = cell_row_used_.data() + column * used_words;
    for (std::size_t word = 0; word < used_words; ++word) {
      for (std::uint64_t bits = used[word]; bits != 0; bits &= bits - 1) {
        const std::size_t bin = word * 64 + static_cast<std::size_t>(std::countr_zero(bits));
        if (bin != no_bin)
          pixels_.counts.push_back({static_cast<std::uint16_t>(bin), counts[bin] + counts[counted_bins + bin]});
        counts[bin] = counts[counted_bins + bin] = 0;
      }
      used[word] = 0;
    }
    pixels_.first.push_back(pixels_.counts.size());
  }
  ++cell_row_;
}

SamplePixels FovealAccumulator::pixels() {
  while (cell_row_ < image_.rows) finish_cell_row();
  return std::move(pixels_);
}

FovealImage FovealAccumulator::finish() const {
  FovealImage image = image_;
  const std::size_t cells = sums_.size();
  image.luminance.resize(cells);
  image.directions.resize(cells);
  image.weights.assign(cells, 1.0);
  for (std::size_t cell = 0; cell < cells; ++cell) {
    image.luminance[cell] =
        counts_[cell] > 0.0 ? sums_[cell] / counts_[cell] : std::numeric_limits<double>::quiet_NaN();
    const auto column = static_cast<std::int64_t>(cell % static_cast<std::size_t>(image.columns));
    const auto row = static_cast<std::int64_t>(cell / static_cast<std::size_t>(image.columns));
    const std::optional<Vec3> ray =
        view_ray(view_, image.width, image.height, cell_centre(column, image.columns, image.width),
                 cell_centre(row, image.rows, image.height));
    image.directions[cell] = ray.value_or(Vec3{0.0, 0.0, 0.0});
  }
  return image;
}

}  // namespace detail
}  // namespace wardtone
