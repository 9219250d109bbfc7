// SPDX-License-Identifier: MIT
#include "tiled_scene.hpp"

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <stdexcept>

#include <fmt/format.h>

#include "wardtone/formats/format_table.hpp"
#include "wardtone/io/input_file.hpp"

namespace wardtone::bench {

std::int64_t whole_argument(std::string_view text, std::int64_t low, std::int64_t high) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || value < low || value > high) return -1;
  return value;
}

namespace {

std::uint32_t hash(std::int64_t x, std::int64_t y) {
  auto h = static_cast<std::uint32_t>(x) * 73856093u ^ static_cast<std::uint32_t>(y) * 19349663u;
  h = (h ^ (h >> 13)) * 1274126177u;
  return h ^ (h >> 16);
}

double unit(std::uint32_t h) { return static_cast<double>(h & 0xFFFFu) / 65535.0; }

}  // namespace

std::string default_sample_path() { return WARDTONE_BENCH_SAMPLE; }

TiledScene::TiledScene(const std::string& sample_path) {
  auto reader = open_image(InputFile::open(sample_path));
  info_ = reader->info();
  tile_width_ = info_.width;
  tile_height_ = info_.height;
  if (tile_width_ <= 0 || tile_height_ <= 0 || tile_width_ * tile_height_ > (std::int64_t{1} << 24))
    throw std::invalid_argument(
        fmt::format("{}: a tile of {}x{} pixels; expected a small picture such as the sample", sample_path,
                    tile_width_, tile_height_));
  const auto row_floats = static_cast<std::size_t>(tile_width_) * 3;
  tile_.resize(row_floats * static_cast<std::size_t>(tile_height_));
  for (std::int64_t y = 0; y < tile_height_; ++y)
    reader->read_row(std::span(tile_).subspan(static_cast<std::size_t>(y) * row_floats, row_floats));
}

void TiledScene::fill_row(std::int64_t y, std::span<float> row) const {
  const std::int64_t width = static_cast<std::int64_t>(row.size() / 3);
  const std::int64_t tile_y = y / tile_height_;
  const std::int64_t sample_y = y % tile_height_;
  const float* sample_row = tile_.data() + static_cast<std::size_t>(sample_y * tile_width_ * 3);
  for (std::int64_t tile_x = 0; tile_x * tile_width_ < width; ++tile_x) {
    const std::uint32_t tile_hash = hash(tile_x, tile_y);
    // At most half a stop down, so that the range stays the sample's: the
    // brightest tiles keep the 10^5 cd/m² sun, the darkest reach 0.07 cd/m².
    const double exposure = 1.0 - 0.1 * static_cast<double>(tile_hash % 4);
    const bool mirrored = (tile_hash >> 8) & 1u;
    const std::int64_t end = std::min(width, (tile_x + 1) * tile_width_);
    for (std::int64_t x = tile_x * tile_width_; x < end; ++x) {
      const std::int64_t offset = x - tile_x * tile_width_;
      const std::int64_t sample_x = mirrored ? tile_width_ - 1 - offset : offset;
      const double gain = exposure * (1.0 + 0.04 * (unit(hash(x, y)) - 0.5));
      for (std::int64_t c = 0; c < 3; ++c)
        row[static_cast<std::size_t>(3 * x + c)] =
            static_cast<float>(gain * sample_row[static_cast<std::size_t>(3 * sample_x + c)]);
    }
  }
}

}  // namespace wardtone::bench
