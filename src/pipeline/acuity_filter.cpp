// SPDX-License-Identifier: MIT
#include "pipeline/acuity_filter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "parallel/parallel_for.hpp"
#include "wardtone/core/acuity.hpp"
#include "wardtone/core/errors.hpp"

namespace wardtone::detail {
namespace {

std::int64_t blocks(std::int64_t pixels, int level) { return (pixels + (std::int64_t{1} << level) - 1) >> level; }

}  // namespace

AcuityFilter::AcuityFilter(ImageReader& inner, const Mapping& mapping)
    : inner_(inner), width_(inner.info().width), height_(inner.info().height), mask_(mapping) {
  if (!mapping.foveal)
    throw InvalidSetting("--acuity",
                         "needs the whole picture's foveal samples, which this path does not gather (statistics "
                         "merged from blocks)");
  foveal_ = mapping.foveal.get();
  strip_rows_ = std::min<std::int64_t>(std::int64_t{1} << max_level, height_);
  pixels_per_degree_ = pixels_per_degree(mapping.view, width_, height_);
  // The eye adapts to what it sees of each cell, its veil included.
  const std::vector<double> seen = foveal_->seen();
  cell_levels_.resize(seen.size());
  // A cell without data (NaN: outside a data window) has no adaptation of
  // its own; it takes no part in the interpolation rather than pull its
  // neighbours' blur toward none.
  for (std::size_t c = 0; c < seen.size(); ++c)
    cell_levels_[c] = std::isnan(seen[c]) ? seen[c] : acuity_blur_level(seen[c], pixels_per_degree_);
}

void AcuityFilter::restart() {
  inner_.restart();
  loaded_ = -1;
  next_row_ = 0;
}

void AcuityFilter::load(std::int64_t index) {
  Strip& strip = strips_[static_cast<std::size_t>(index % 3)];
  strip.first = index * strip_rows_;
  strip.rows = std::min(strip_rows_, height_ - strip.first);
  const auto width = static_cast<std::size_t>(width_);
  strip.pixels.resize(static_cast<std::size_t>(strip.rows) * width * 3);
  strip.valid.resize(static_cast<std::size_t>(strip.rows) * width);
  inner_.read_rows(strip.pixels);
  parallel::for_each_index(strip.rows, [&](std::int64_t r, int) {
    const std::size_t at = static_cast<std::size_t>(r) * width;
    for (std::size_t x = 0; x < width; ++x) {
      const float* p = &strip.pixels[3 * (at + x)];
      const bool finite = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
      strip.valid[at + x] = finite && mask_.contains(static_cast<std::int64_t>(x), strip.first + r) ? 1.0f : 0.0f;
    }
  });
  // Level 1 from the pixels, each further level from the one below it.
  for (int level = 1; level <= max_level; ++level) {
    const std::int64_t columns = blocks(width_, level), rows = blocks(strip.rows, level);
    const std::int64_t below_columns = level == 1 ? width_ : blocks(width_, level - 1);
    const std::int64_t below_rows = level == 1 ? strip.rows : blocks(strip.rows, level - 1);
    auto& sums = strip.means[static_cast<std::size_t>(level - 1)];
    auto& counts = strip.counts[static_cast<std::size_t>(level - 1)];
    sums.assign(static_cast<std::size_t>(columns * rows) * 3, 0.0f);
    counts.assign(static_cast<std::size_t>(columns * rows), 0.0f);
    const float* below_sums = level == 1 ? nullptr : strip.means[static_cast<std::size_t>(level - 2)].data();
    const float* below_counts =
        level == 1 ? strip.valid.data() : strip.counts[static_cast<std::size_t>(level - 2)].data();
    parallel::for_each_index(rows, [&](std::int64_t j, int) {
      for (std::int64_t i = 0; i < columns; ++i) {
        const auto block = static_cast<std::size_t>(j * columns + i);
        for (std::int64_t b = 2 * j; b < std::min(2 * j + 2, below_rows); ++b)
          for (std::int64_t a = 2 * i; a < std::min(2 * i + 2, below_columns); ++a) {
            const auto child = static_cast<std::size_t>(b * below_columns + a);
            const float count = below_counts[child];
            if (count == 0.0f) continue;
            // Level 1 sums the pixels themselves, weighted by their validity.
            const float* values = level == 1 ? &strip.pixels[3 * child] : &below_sums[3 * child];
            const float weight = level == 1 ? count : 1.0f;
            for (int c = 0; c < 3; ++c) sums[3 * block + static_cast<std::size_t>(c)] += weight * values[c];
            counts[block] += count;
          }
      }
    });
  }
  // Means only once every level is built, since each sums the one below.
  for (std::size_t level = 0; level < max_level; ++level) {
    auto& means = strip.means[level];
    const auto& counts = strip.counts[level];
    for (std::size_t block = 0; block < counts.size(); ++block)
      if (counts[block] > 0.0f)
        for (std::size_t c = 0; c < 3; ++c) means[3 * block + c] /= counts[block];
  }
  loaded_ = index;
}

AcuityFilter::LevelRows AcuityFilter::level_rows(int level, std::int64_t y) const {
  LevelRows result;
  result.columns = blocks(width_, level);
  const std::int64_t rows = blocks(height_, level);
  const double v = std::clamp((static_cast<double>(y) + 0.5) / static_cast<double>(std::int64_t{1} << level) - 0.5, 0.0,
                              static_cast<double>(rows - 1));
  const auto j0 = static_cast<std::int64_t>(v);
  const std::int64_t js[2] = {j0, std::min(j0 + 1, rows - 1)};
  result.below = 1.0 - (v - static_cast<double>(j0));
  for (int b = 0; b < 2; ++b) {
    const Strip& strip = strip_of_row(js[b] << level);
    const auto at = static_cast<std::size_t>((js[b] - (strip.first >> level)) * result.columns);
    result.means[b] = strip.means[static_cast<std::size_t>(level - 1)].data() + 3 * at;
    result.counts[b] = strip.counts[static_cast<std::size_t>(level - 1)].data() + at;
  }
  return result;
}

bool AcuityFilter::sample(const LevelRows& rows, int level, std::int64_t x, float* out) {
  const double u = std::clamp((static_cast<double>(x) + 0.5) / static_cast<double>(std::int64_t{1} << level) - 0.5, 0.0,
                              static_cast<double>(rows.columns - 1));
  const auto i0 = static_cast<std::size_t>(u);
  const std::size_t is[2] = {i0, std::min(i0 + 1, static_cast<std::size_t>(rows.columns - 1))};
  const double fu = u - static_cast<double>(i0);
  const double wu[2] = {1.0 - fu, fu}, wv[2] = {rows.below, 1.0 - rows.below};
  double sum[3] = {0.0, 0.0, 0.0}, weight = 0.0;
  for (int b = 0; b < 2; ++b)
    for (int a = 0; a < 2; ++a) {
      if (rows.counts[b][is[a]] == 0.0f) continue;
      const double w = wu[a] * wv[b];
      const float* mean = rows.means[b] + 3 * is[a];
      for (int c = 0; c < 3; ++c) sum[c] += w * mean[c];
      weight += w;
    }
  if (!(weight > 0.0)) return false;
  for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(sum[c] / weight);
  return true;
}

void AcuityFilter::filter_row(std::int64_t y, std::span<float> out) const {
  const Strip& strip = strip_of_row(y);
  const auto width = static_cast<std::size_t>(width_);
  const std::size_t at = static_cast<std::size_t>(y - strip.first) * width;
  std::copy_n(&strip.pixels[3 * at], 3 * width, out.data());
  std::array<LevelRows, max_level + 1> levels;
  for (int level = 1; level <= max_level; ++level) levels[static_cast<std::size_t>(level)] = level_rows(level, y);
  for (std::size_t x = 0; x < width; ++x) {
    if (strip.valid[at + x] == 0.0f) continue;
    const double level = std::min(foveal_->interpolate(cell_levels_, static_cast<double>(x), static_cast<double>(y)),
                                  static_cast<double>(max_level));
    if (!(level > 0.0)) continue;
    const int lower = static_cast<int>(level);
    const double share = level - lower;
    const auto column = static_cast<std::int64_t>(x);
    float coarse[3], fine[3];
    std::copy_n(&strip.pixels[3 * (at + x)], 3, fine);
    if (lower > 0 && !sample(levels[static_cast<std::size_t>(lower)], lower, column, fine)) continue;
    if (share > 0.0 && lower < max_level &&
        sample(levels[static_cast<std::size_t>(lower + 1)], lower + 1, column, coarse))
      for (int c = 0; c < 3; ++c) fine[c] = static_cast<float>((1.0 - share) * fine[c] + share * coarse[c]);
    std::copy_n(fine, 3, &out[3 * x]);
  }
}

void AcuityFilter::read_rows(std::span<float> rows) {
  const auto samples = static_cast<std::size_t>(width_) * 3;
  const auto count = static_cast<std::int64_t>(rows.size() / samples);
  if (next_row_ + count > height_) throw std::logic_error("AcuityFilter: a row past the picture's last");
  for (std::int64_t done = 0; done < count;) {
    // The rows of one strip at a time, with the strips on either side read.
    const std::int64_t strip = next_row_ / strip_rows_;
    const std::int64_t last_strip = (height_ - 1) / strip_rows_;
    while (loaded_ < std::min(strip + 1, last_strip)) load(loaded_ + 1);
    const std::int64_t in_strip = std::min(count - done, (strip + 1) * strip_rows_ - next_row_);
    const std::int64_t first = next_row_;
    parallel::for_each_index(in_strip, [&](std::int64_t r, int) {
      filter_row(first + r, rows.subspan(static_cast<std::size_t>(done + r) * samples, samples));
    });
    next_row_ += in_strip;
    done += in_strip;
  }
}

}  // namespace wardtone::detail
