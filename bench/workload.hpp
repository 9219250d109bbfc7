// SPDX-License-Identifier: MIT
// What every micro-benchmark shares: the picture size (environment), the
// tiled sample held in memory with its luminances, the analysis of Ward's
// defaults, the display codes the encoders take, and a scratch folder.
#pragma once

#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "tiled_scene.hpp"
#include "wardtone/core/color.hpp"
#include "wardtone/formats/image.hpp"
#include "wardtone/formats/memory_image.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone::bench {

struct PictureSize {
  std::int64_t width = 2048;
  std::int64_t height = 1024;
  std::int64_t pixels() const { return width * height; }
};

// WARDTONE_BENCH_WIDTH (8..32767, new-style RLE's range) and
// WARDTONE_BENCH_HEIGHT (1..65536) override the default 2048 x 1024, so that
// CI can run every benchmark on a tiny picture.
PictureSize picture_size();

// Made on first use and kept for the process: the micro-benchmarks time one
// stage each, so the picture may sit whole in memory here (unlike in the
// library, which streams).
class Workload {
 public:
  static const Workload& get();

  PictureSize size;
  TiledScene scene;
  ImageInfo info;     // the sample's: Radiance RGBE, stored value * 179 = cd/m²
  Mapping analysis;   // Ward's method with the command line's defaults
  Mat3 display;       // stored RGB to linear display RGB (n included)

  std::span<const float> stored() const { return stored_; }
  std::span<const float> stored_row(std::int64_t y) const { return row_of(stored_, y, 3); }
  std::span<const double> luminance_row(std::int64_t y) const { return row_of(luminance_, y, 1); }
  // 8-bit sRGB codes with channel clipping, as bytes for ImageWriter::write_row.
  std::span<const std::byte> codes8_row(std::int64_t y) const {
    return std::as_bytes(row_of(codes8_, y, 3));
  }
  std::span<const std::byte> codes16_row(std::int64_t y) const {
    return std::as_bytes(row_of(codes16_, y, 3));
  }

 private:
  Workload();
  template <typename T>
  std::span<const T> row_of(const std::vector<T>& all, std::int64_t y, std::int64_t per_pixel) const {
    const auto length = static_cast<std::size_t>(size.width * per_pixel);
    return std::span<const T>(all).subspan(static_cast<std::size_t>(y) * length, length);
  }

  std::vector<float> stored_;
  std::vector<double> luminance_;  // cd/m²
  std::vector<std::uint8_t> codes8_;
  std::vector<std::uint16_t> codes16_;
};


// A folder for the benchmarks' files, removed when the process ends normally.
const std::filesystem::path& scratch_directory();

// Sets the "Mpx/s" counter: megapixels a second of wall time, per thread.
void count_pixels(benchmark::State& state, std::int64_t pixels_per_iteration);

// Wall time (the stages may run threads of their own) in milliseconds.
void timed_in_milliseconds(benchmark::internal::Benchmark* benchmark);

}  // namespace wardtone::bench
